#include "se2_shortcut.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/pieces.hpp"

namespace freeway::planner {
namespace {

/// check_motion() calls one shortcut pass may spend (rejected candidates included).
constexpr int kMaxChecks = 400;
/// Samples a shortcut spans at most.
constexpr std::size_t kMaxSpan = 24;
/// Shortcuts taken at most (each restarts the pass on the new path).
constexpr int kMaxRounds = 40;
/// Robot radii between samples along a translation.
constexpr double kSpacing = 0.25;
/// m beyond the required clearance that the ends of a shortcut keep.
constexpr double kEndRoom = 1e-3;

/// The pose a fraction f along the motion from a to b (position and heading in
/// proportion, the heading by the shortest signed turn); exactly a at 0 and b at 1.
Pose along(const Pose& a, const Pose& b, double f) {
  if (f == 0.0) return a;
  if (f == 1.0) return b;
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * wrap_angle(b.theta - a.theta)};
}

/// Exact clearance of the robot at single poses, for rejecting candidates before the
/// swept check (which decides).
class PoseClearance {
 public:
  explicit PoseClearance(const Scenario& s) {
    for (const Obstacle& o : s.obstacles) {
      for (const Polygon& p : o.pieces) targets_.push_back({p, bounding_box(p)});
    }
    for (const Polygon& w : world_walls(s.bounds, std::max(s.bounds.width(), s.bounds.height()) + 1.0)) {
      targets_.push_back({w, bounding_box(w)});
    }
    pieces_ = s.robot.pieces;
  }

  /// Whether the robot at `pose` keeps at least `clearance` from every obstacle piece and the bounds.
  bool clear(const Pose& pose, double clearance) const {
    for (const Polygon& piece : pieces_) {
      Polygon placed;
      placed.vertices.reserve(piece.vertices.size());
      for (const Vec2& v : piece.vertices) placed.vertices.push_back(pose.apply(v));
      const Box pb = bounding_box(placed);
      for (const BoxedPiece& t : targets_) {
        if (box_gap(pb, t.box) >= clearance) continue;
        if (convex_distance(placed, t.polygon).distance < clearance) return false;
      }
    }
    return true;
  }

 private:
  std::vector<BoxedPiece> targets_;
  std::vector<Polygon> pieces_;
};

/// A pose on the path: `step` is the motion it lies on (fraction f in [0, 1) of it; the
/// last waypoint is step = motions.size(), f = 0); `cost` the path's cost up to it.
struct Sample {
  Pose pose;
  std::size_t step;
  double f;
  double cost;
};

double step_cost(const Pose& a, const Pose& b, Motion m, double w) {
  return motion_cost({a, b}, {m}, w);
}

/// The motion type of a direct move from a to b.
Motion direct_motion(const Pose& a, const Pose& b) {
  if (wrap_angle(b.theta - a.theta) == 0.0) return Motion::translate;
  if (a.position() == b.position()) return Motion::rotate;
  return Motion::translate_rotate;
}

std::vector<Sample> samples_of(const std::vector<Pose>& wps, const std::vector<Motion>& motions, double w,
                               double spacing) {
  std::vector<Sample> out;
  double cost = 0.0;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const Pose& a = wps[i];
    const Pose& b = wps[i + 1];
    const double turn = std::abs(wrap_angle(b.theta - a.theta));
    const double len = distance(a.position(), b.position());
    const int n = std::max(1, static_cast<int>(std::max(std::ceil(len / spacing), std::ceil(turn / (M_PI / 16.0)))));
    const double c = step_cost(a, b, motions[i], w);
    for (int k = 0; k < n; ++k) {
      const double f = static_cast<double>(k) / n;
      out.push_back({along(a, b, f), i, f, cost + c * f});
    }
    cost += c;
  }
  out.push_back({wps.back(), motions.size(), 0.0, cost});
  return out;
}

/// Whether the robot clears `clearance` at poses along the direct move from a to b, the
/// middle first (a cheap rejection; the ends are poses of a checked path).
bool samples_clear(const PoseClearance& pc, const Pose& a, const Pose& b, double clearance, double spacing) {
  const double len = distance(a.position(), b.position());
  const double turn = std::abs(wrap_angle(b.theta - a.theta));
  const int n = std::max(4, static_cast<int>(std::max(std::ceil(4.0 * len / spacing), std::ceil(turn / 0.02))));
  for (int step = 1 << static_cast<int>(std::ceil(std::log2(n))); step >= 1; step /= 2) {
    for (int k = step; k < n; k += 2 * step) {
      if (!pc.clear(along(a, b, static_cast<double>(k) / n), clearance)) return false;
    }
  }
  return true;
}

bool turns(const std::vector<Motion>& motions) {
  return std::find(motions.begin(), motions.end(), Motion::rotate) != motions.end();
}

}  // namespace

bool shortcut_se2(const Scenario& s, double clearance, double w, std::vector<Pose>& waypoints,
                  std::vector<Motion>& motions) {
  if (!turns(motions) || s.robot.pieces.empty()) return false;
  const double spacing = kSpacing * s.robot.radius();
  if (!(spacing > 0.0)) return false;
  const PoseClearance pc(s);
  std::vector<Pose> wps = waypoints;
  std::vector<Motion> ms = motions;
  int checks = 0;
  bool changed = false;
  for (int round = 0; round < kMaxRounds && checks < kMaxChecks; ++round) {
    const std::vector<Sample> smp = samples_of(wps, ms, w, spacing);
    // Every pair of samples whose direct move saves cost, the greatest saving first.
    // Ends only where the robot clears `clearance` with room to spare: at a pose as close as
    // that, a turning motion's bound falls below it.
    std::vector<char> end_ok(smp.size());
    for (std::size_t a = 0; a < smp.size(); ++a) end_ok[a] = pc.clear(smp[a].pose, clearance + kEndRoom);
    std::vector<std::tuple<double, std::size_t, std::size_t>> cand;
    for (std::size_t a = 0; a < smp.size(); ++a) {
      if (!end_ok[a]) continue;
      for (std::size_t b = a + 2; b < std::min(smp.size(), a + kMaxSpan + 1); ++b) {
        if (!end_ok[b]) continue;
        const Pose& pa = smp[a].pose;
        const Pose& pb = smp[b].pose;
        if (std::abs(wrap_angle(pb.theta - pa.theta)) >= M_PI - 1e-9) continue;
        const double saving = (smp[b].cost - smp[a].cost) - step_cost(pa, pb, direct_motion(pa, pb), w);
        if (saving > 1e-9 * std::max(1.0, smp.back().cost)) cand.emplace_back(-saving, a, b);
      }
    }
    std::sort(cand.begin(), cand.end());
    // The greatest savings that pass, as long as they do not overlap (each ends on an
    // earlier motion than the next one starts on).
    std::vector<std::pair<std::size_t, std::size_t>> taken;
    std::vector<Motion> taken_motion;
    auto overlaps = [&](std::size_t a, std::size_t b) {
      for (const auto& [ta, tb] : taken) {
        if (!(smp[b].step < smp[ta].step || smp[tb].step < smp[a].step)) return true;
      }
      return false;
    };
    for (const auto& [neg_saving, a, b] : cand) {
      if (checks >= kMaxChecks) break;
      if (overlaps(a, b)) continue;
      const Sample& sa = smp[a];
      const Sample& sb = smp[b];
      if (!samples_clear(pc, sa.pose, sb.pose, clearance, spacing)) continue;
      ++checks;
      const Motion m = direct_motion(sa.pose, sb.pose);
      const MotionCheck mc = check_motion(s, {sa.pose, sb.pose}, {m});
      if (!mc.collision_free || !(mc.min_clearance >= clearance)) continue;
      taken.emplace_back(a, b);
      taken_motion.push_back(m);
    }
    if (taken.empty()) break;
    // Replaced from the last to the first, so that each replacement finds the path before
    // its start as it was.
    std::vector<std::size_t> order(taken.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](std::size_t x, std::size_t y) { return taken[x].first > taken[y].first; });
    for (std::size_t k : order) {
      const Sample& sa = smp[taken[k].first];
      const Sample& sb = smp[taken[k].second];
      // The path up to sa, the direct move, then the rest from sb.
      std::vector<Pose> nw(wps.begin(), wps.begin() + static_cast<std::ptrdiff_t>(sa.step) + 1);
      std::vector<Motion> nm(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(sa.step));
      if (sa.f > 0.0) {
        nw.push_back(sa.pose);
        nm.push_back(ms[sa.step]);
      }
      nw.push_back(sb.pose);
      nm.push_back(taken_motion[k]);
      // From sb on: the rest of its motion (all of it when sb is its first waypoint).
      for (std::size_t i = sb.step; i < ms.size(); ++i) {
        nw.push_back(wps[i + 1]);
        nm.push_back(ms[i]);
      }
      wps = std::move(nw);
      ms = std::move(nm);
    }
    changed = true;
  }
  if (!changed) return false;
  // The whole new plan, as check_motion sees it: every combined motion clear by
  // `clearance` (the rest are pieces of the checked path), and cheaper than before.
  const MotionCheck all = check_motion(s, wps, ms);
  for (std::size_t i = 0; i < ms.size(); ++i) {
    if (ms[i] == Motion::translate_rotate && !(all.segment_clearance[i] >= clearance - 1e-9)) return false;
  }
  if (!(motion_cost(wps, ms, w) < motion_cost(waypoints, motions, w))) return false;
  waypoints = std::move(wps);
  motions = std::move(ms);
  return true;
}

}  // namespace freeway::planner
