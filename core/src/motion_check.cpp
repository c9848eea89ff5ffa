#include "freeway/core/motion_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "convex_sets.hpp"
#include "freeway/core/clearance.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"

namespace freeway {

namespace {

using detail::enters_interior;
using detail::overlap_depth;
using detail::set_distance;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Target {
  const Polygon* polygon;
  Box box;
  const std::string* name;
};

/// Appends the points whose convex hull contains the region the convex piece sweeps from
/// pose (pa, ta) to pose (pb, tb), position and heading moving in proportion: at a fixed
/// heading the piece at both ends (exact); turning, each vertex at both headings and the
/// apex of its arc's end tangents, each placed at both positions (the sum of the arc's
/// triangle and the segment).
void append_sweep_points(const std::vector<Vec2>& piece, Vec2 pa, Vec2 pb, double ta, double tb, bool rotating,
                         std::vector<Vec2>& pts) {
  if (!rotating) {
    append_translation_points(piece, ta, pa, pb, pts);
    return;
  }
  const double half = 0.5 * (tb - ta);
  const double apex_scale = 1.0 / std::cos(half);
  for (const Vec2& v : piece) {
    const Vec2 va = rotate(v, ta), vb = rotate(v, tb);
    for (const Vec2& p : {pa, pb}) {
      pts.push_back(p + va);
      pts.push_back(p + vb);
      if (norm2(v) > 0.0) pts.push_back(p + rotate(v, ta + half) * apex_scale);
    }
  }
}

/// The smallest distance from the hulls of append_sweep_points() (every robot piece) to
/// the targets, where attained, and whether a hull enters an obstacle's interior.
struct SweepBound {
  double distance = kInf;
  Vec2 robot_point, obstacle_point;
  const std::string* obstacle = nullptr;
  bool enters = false;
  const std::string* entered = nullptr;  ///< the first obstacle entered
  double depth = 0.0;                    ///< deepest overlap where a hull enters
};

SweepBound sweep_bound(const std::vector<std::vector<Vec2>>& pieces, const std::vector<Target>& targets, Vec2 pa,
                       Vec2 pb, double ta, double tb, std::vector<Vec2>& pts) {
  SweepBound out;
  const bool rotating = tb != ta;
  for (const auto& piece : pieces) {
    pts.clear();
    append_sweep_points(piece, pa, pb, ta, tb, rotating, pts);
    const std::vector<Vec2> hull = convex_hull_points(pts);
    const Box hb = bounding_box(hull);
    const double scale =
        std::max({std::abs(hb.min.x), std::abs(hb.max.x), std::abs(hb.min.y), std::abs(hb.max.y), 1.0});
    for (const Target& tg : targets) {
      if (box_gap(hb, tg.box) > out.distance) continue;
      DistanceResult d = set_distance(hull, *tg.polygon);
      if (d.distance <= 1e-9 * scale && enters_interior(hull, tg.polygon->vertices)) {
        d.distance = 0.0;
        out.depth = std::max(out.depth, overlap_depth(hull, tg.polygon->vertices));
        if (!out.enters) out.entered = tg.name;
        out.enters = true;
      }
      if (d.distance < out.distance) {
        out.distance = d.distance;
        out.robot_point = d.a;
        out.obstacle_point = d.b;
        out.obstacle = tg.name;
      }
    }
  }
  return out;
}

}  // namespace

MotionCheck check_motion(const Scenario& s, const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                         double arc_tolerance) {
  if (waypoints.empty()) throw std::invalid_argument("check_motion: no waypoints");
  if (motions.size() + 1 != waypoints.size()) {
    throw std::invalid_argument("check_motion: " + std::to_string(waypoints.size()) + " waypoints need " +
                                std::to_string(waypoints.size() - 1) + " motions, got " +
                                std::to_string(motions.size()));
  }
  if (!(arc_tolerance > 0.0)) throw std::invalid_argument("check_motion: arc_tolerance must be > 0");

  // Obstacles: every convex piece, and the outside of the bounds as four slabs.
  static const std::string bounds_name = "bounds";
  const std::array<Polygon, 4> walls = world_walls(s.bounds, std::max(s.bounds.width(), s.bounds.height()) + 1.0);
  std::vector<Target> targets;
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& p : o.pieces) targets.push_back({&p, bounding_box(p), &o.name});
  }
  for (const Polygon& w : walls) targets.push_back({&w, bounding_box(w), &bounds_name});

  // The robot's pieces (a point robot is one degenerate piece at the reference point)
  // and each piece's largest vertex radius.
  std::vector<std::vector<Vec2>> pieces;
  for (const Polygon& p : s.robot.pieces) pieces.push_back(p.vertices);
  if (pieces.empty()) pieces.push_back({Vec2{0.0, 0.0}});
  double r_max = 0.0;
  for (const auto& p : pieces) {
    for (const Vec2& v : p) r_max = std::max(r_max, norm(v));
  }
  // Sub-turn: the tangent apex of an arc of radius r over angle phi lies
  // r (1 / cos(phi / 2) - 1) beyond the arc; keep that below arc_tolerance.
  double max_sub = M_PI / 4.0;
  if (r_max > 0.0) max_sub = std::min(max_sub, 2.0 * std::acos(1.0 / (1.0 + arc_tolerance / r_max)));

  MotionCheck out;
  out.min_clearance = kInf;
  const std::size_t segments = std::max<std::size_t>(motions.size(), 1);
  out.segment_clearance.assign(segments, kInf);

  std::vector<Vec2> pts;
  // A translate_rotate segment: branch and bound over its parameter. Each interval's
  // hull bound (append_sweep_points) is kept once it is within arc_tolerance of the
  // smallest exact clearance of the robot at a sampled pose (an upper bound of the true
  // minimum) and enters no obstacle while that sample clears them all; otherwise it is
  // halved and the robot at its midpoint measured. The segment's clearance is the
  // smallest kept bound: a lower bound within arc_tolerance of the true minimum (to
  // floating point, and to a depth of kMaxDepth halvings).
  auto combined_segment = [&](std::size_t i, const Pose& from, const Pose& to, int n) {
    constexpr int kMaxDepth = 30;
    // Intervals measured at most per segment: past that the rest are kept as they are
    // (still lower bounds), so that a tiny arc_tolerance on a motion that keeps one
    // clearance all along cannot take forever.
    constexpr std::size_t kMaxIntervals = std::size_t{1} << 12;
    std::size_t measured = 0;
    const Vec2 d = to.position() - from.position();
    const double turn = to.theta - from.theta;
    auto pose_at = [&](double u) {
      if (u == 0.0) return std::pair{from.position(), from.theta};
      if (u == 1.0) return std::pair{to.position(), to.theta};
      return std::pair{from.position() + d * u, from.theta + turn * u};
    };
    auto exact_at = [&](double u) {
      const auto [p, t] = pose_at(u);
      const SweepBound e = sweep_bound(pieces, targets, p, p, t, t, pts);
      return e.enters ? 0.0 : e.distance;
    };
    double upper = std::min(exact_at(0.0), exact_at(1.0));
    struct Interval {
      double u0, u1;
      int depth;
    };
    std::vector<Interval> stack;
    for (int j = n - 1; j >= 0; --j) {
      stack.push_back({static_cast<double>(j) / n, j + 1 == n ? 1.0 : static_cast<double>(j + 1) / n, 0});
    }
    double& seg_best = out.segment_clearance[i];
    while (!stack.empty()) {
      const Interval iv = stack.back();
      stack.pop_back();
      const auto [pa, ta] = pose_at(iv.u0);
      const auto [pb, tb] = pose_at(iv.u1);
      const SweepBound b = sweep_bound(pieces, targets, pa, pb, ta, tb, pts);
      const bool conclusive = b.distance >= upper - arc_tolerance && !(b.enters && upper > 0.0);
      if (!conclusive && iv.depth < kMaxDepth && ++measured < kMaxIntervals) {
        const double um = 0.5 * (iv.u0 + iv.u1);
        upper = std::min(upper, exact_at(um));
        stack.push_back({um, iv.u1, iv.depth + 1});
        stack.push_back({iv.u0, um, iv.depth + 1});
        continue;
      }
      if (b.enters) {
        out.penetration = std::max(out.penetration, b.depth);
        if (out.collision_free) {
          out.collision_free = false;
          out.collision_segment = i;
          out.collision_obstacle = *b.entered;
        }
      }
      seg_best = std::min(seg_best, b.distance);
      if (b.distance < out.min_clearance) {
        out.min_clearance = b.distance;
        out.exact = false;
        out.segment = i;
        out.robot_point = b.robot_point;
        out.obstacle_point = b.obstacle_point;
        if (b.obstacle) out.obstacle = *b.obstacle;
      }
    }
  };
  double theta = waypoints[0].theta;
  for (std::size_t i = 0; i < segments; ++i) {
    const Pose from{waypoints[i].x, waypoints[i].y, theta};
    const Pose& w1 = motions.empty() ? waypoints[0] : waypoints[i + 1];
    const Pose to{w1.x, w1.y, theta + wrap_angle(w1.theta - theta)};
    theta = to.theta;
    const double turn = to.theta - from.theta;
    const bool rotating = turn != 0.0;
    const int n = rotating ? std::max(1, static_cast<int>(std::ceil(std::abs(turn) / max_sub))) : 1;
    double& seg_best = out.segment_clearance[i];
    if (!motions.empty() && motions[i] == Motion::translate_rotate) {
      combined_segment(i, from, to, n);
      continue;
    }
    for (int j = 0; j < n; ++j) {
      const double u0 = static_cast<double>(j) / n, u1 = static_cast<double>(j + 1) / n;
      const Vec2 pa = j == 0 ? from.position() : from.position() + (to.position() - from.position()) * u0;
      const Vec2 pb = j + 1 == n ? to.position() : from.position() + (to.position() - from.position()) * u1;
      const double ta = from.theta + turn * u0, tb = j + 1 == n ? to.theta : from.theta + turn * u1;
      for (const auto& piece : pieces) {
        pts.clear();
        append_sweep_points(piece, pa, pb, ta, tb, rotating, pts);
        const std::vector<Vec2> hull = convex_hull_points(pts);
        const Box hb = bounding_box(hull);
        for (const Target& tg : targets) {
          if (box_gap(hb, tg.box) > seg_best) continue;
          DistanceResult d = set_distance(hull, *tg.polygon);
          const double scale =
              std::max({std::abs(hb.min.x), std::abs(hb.max.x), std::abs(hb.min.y), std::abs(hb.max.y), 1.0});
          if (d.distance <= 1e-9 * scale && enters_interior(hull, tg.polygon->vertices)) {
            d.distance = 0.0;
            out.penetration = std::max(out.penetration, overlap_depth(hull, tg.polygon->vertices));
            if (out.collision_free) {
              out.collision_free = false;
              out.collision_segment = i;
              out.collision_obstacle = *tg.name;
            }
          }
          if (d.distance < seg_best) seg_best = d.distance;
          if (d.distance < out.min_clearance) {
            out.min_clearance = d.distance;
            out.exact = !rotating;
            out.segment = i;
            out.robot_point = d.a;
            out.obstacle_point = d.b;
            out.obstacle = *tg.name;
          }
        }
      }
    }
  }
  return out;
}

}  // namespace freeway
