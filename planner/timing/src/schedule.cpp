// The fastest schedule past forbidden regions: reachability on the slope-constrained
// visibility graph of the (progress, time) plane.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "freeway/planner/budget.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {
namespace {

/// How deep inside a region a point must be to count as inside, s: the regions' boundaries
/// (and points on them) are free.
constexpr double kInside = 1e-10;
/// Relative slack of the slope constraint dtau <= dt.
constexpr double kSlope = 1e-12;

/// A uniform bucket grid over the regions' boxes.
class RegionIndex {
 public:
  RegionIndex(const std::vector<ForbiddenRegion>& regions, Box extent) : regions_(regions), extent_(extent) {
    const double n = std::sqrt(static_cast<double>(regions.size()));
    cols_ = rows_ = std::clamp(static_cast<int>(n), 1, 256);
    cw_ = std::max(extent.width(), 1e-9) / cols_;
    ch_ = std::max(extent.height(), 1e-9) / rows_;
    buckets_.resize(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_));
    stamp_.assign(regions.size(), 0);
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const auto [c0, r0] = cell(regions[i].box.min);
      const auto [c1, r1] = cell(regions[i].box.max);
      for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c) buckets_[index(c, r)].push_back(static_cast<std::uint32_t>(i));
    }
  }

  /// The first region whose interior the segment p-q enters.
  std::optional<std::size_t> blocking(Vec2 p, Vec2 q) {
    ++generation_;
    const Vec2 lo{std::min(p.x, q.x), std::min(p.y, q.y)}, hi{std::max(p.x, q.x), std::max(p.y, q.y)};
    const auto [c0, r0] = cell(lo);
    const auto [c1, r1] = cell(hi);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        for (std::uint32_t i : buckets_[index(c, r)]) {
          if (stamp_[i] == generation_) continue;
          stamp_[i] = generation_;
          const ForbiddenRegion& reg = regions_[i];
          if (reg.box.max.x < lo.x || reg.box.min.x > hi.x || reg.box.max.y < lo.y || reg.box.min.y > hi.y) continue;
          if (enters(reg.vertices, p, q)) return i;
        }
      }
    }
    return std::nullopt;
  }

  /// Whether the segment p-q (a point when p == q) enters the interior of the convex
  /// counter-clockwise polygon by more than kInside.
  static bool enters(const std::vector<Vec2>& poly, Vec2 p, Vec2 q) {
    double lo = 0.0, hi = 1.0;
    const Vec2 d = q - p;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Vec2 a = poly[k], e = poly[(k + 1) % poly.size()] - a;
      const double len = norm(e);
      if (!(len > 0.0)) continue;
      // f(s) = cross(e, p + s d - a) / len must exceed kInside.
      const double f0 = cross(e, p - a) / len - kInside, fd = cross(e, d) / len;
      if (fd == 0.0) {
        if (f0 <= 0.0) return false;
      } else if (fd > 0.0) {
        lo = std::max(lo, -f0 / fd);
      } else {
        hi = std::min(hi, -f0 / fd);
      }
      if (!(lo < hi) && !(lo == hi && d.x == 0.0 && d.y == 0.0)) return false;
    }
    return lo <= hi;
  }

 private:
  std::pair<int, int> cell(Vec2 p) const {
    const int c = std::clamp(static_cast<int>(std::floor((p.x - extent_.min.x) / cw_)), 0, cols_ - 1);
    const int r = std::clamp(static_cast<int>(std::floor((p.y - extent_.min.y) / ch_)), 0, rows_ - 1);
    return {c, r};
  }
  std::size_t index(int c, int r) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c);
  }

  const std::vector<ForbiddenRegion>& regions_;
  Box extent_;
  int cols_ = 1, rows_ = 1;
  double cw_ = 1.0, ch_ = 1.0;
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 0;
};

/// Whether the direction at angle x lies on the arc from a1 counter-clockwise by sweep.
bool on_arc(double x, double a1, double sweep) {
  double d = std::fmod(x - a1, 2.0 * M_PI);
  if (d < 0) d += 2.0 * M_PI;
  return d <= sweep + 1e-12 || d >= 2.0 * M_PI - 1e-12;
}

/// Whether a schedule may bend at vertex k of the convex region: a taut schedule bends
/// around a region only where a line in the cone of directions (between a wait, (0, 1),
/// and full speed, (1, 1)) supports it, so the vertex's normal cone must meet the normals
/// of such lines: angles [3 pi / 4, pi] (the region below and to the right) or
/// [-pi / 4, 0] (above and to the left).
bool may_bend_at(const std::vector<Vec2>& poly, std::size_t k) {
  const std::size_t n = poly.size();
  const Vec2 e1 = poly[k] - poly[(k + n - 1) % n], e2 = poly[(k + 1) % n] - poly[k];
  const double a1 = std::atan2(-e1.x, e1.y);  // outward normal (e.y, -e.x) of a ccw edge
  double sweep = std::atan2(-e2.x, e2.y) - a1;
  while (sweep < 0) sweep += 2.0 * M_PI;
  for (const auto& [r0, r1] : {std::pair{0.75 * M_PI, M_PI}, std::pair{-0.25 * M_PI, 0.0}}) {
    if (on_arc(r0, a1, sweep) || on_arc(a1, r0, r1 - r0)) return true;
  }
  return false;
}

bool in_cone(Vec2 from, Vec2 to) {
  const double dt = to.y - from.y, dtau = to.x - from.x;
  return dt >= 0.0 && dtau >= -kSlope * std::max(1.0, std::abs(to.x)) && dtau <= dt * (1.0 + kSlope) + 1e-15;
}

}  // namespace

Schedule fastest_schedule(const std::vector<ForbiddenRegion>& regions, double length, double horizon) {
  Schedule out;
  const Box extent{{0.0, 0.0}, {std::max(length, 0.0), std::max(horizon, 0.0)}};
  RegionIndex index(regions, extent);

  // Nodes: the start and every region vertex inside the plane and outside every region.
  std::vector<Vec2> nodes{{0.0, 0.0}};
  for (const ForbiddenRegion& r : regions) {
    for (std::size_t k = 0; k < r.vertices.size(); ++k) {
      const Vec2 v = r.vertices[k];
      if (v.x < 0.0 || v.x > length || v.y < 0.0 || v.y > horizon || v.y < v.x) continue;
      if (!may_bend_at(r.vertices, k)) continue;
      if (index.blocking(v, v)) continue;
      nodes.push_back(v);
    }
  }
  check_budget(nodes.size());
  std::vector<std::size_t> order(nodes.size() - 1);
  std::iota(order.begin(), order.end(), std::size_t{1});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return nodes[a].y != nodes[b].y ? nodes[a].y < nodes[b].y : nodes[a].x < nodes[b].x;
  });
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> parent(nodes.size(), kNone);
  std::vector<std::size_t> reached{0};
  for (std::size_t w : order) {
    check_budget();
    // Latest reached nodes first: they are the likeliest to see w.
    for (std::size_t k = reached.size(); k-- > 0;) {
      const std::size_t u = reached[k];
      if (!in_cone(nodes[u], nodes[w])) continue;
      if (index.blocking(nodes[u], nodes[w])) continue;
      parent[w] = u;
      reached.push_back(w);
      break;
    }
  }
  out.nodes = nodes.size();

  // The last leg runs at full speed from a reached node to tau = length.
  std::vector<std::size_t> by_arrival = reached;
  std::sort(by_arrival.begin(), by_arrival.end(), [&](std::size_t a, std::size_t b) {
    return nodes[a].y + (length - nodes[a].x) < nodes[b].y + (length - nodes[b].x);
  });
  for (std::size_t u : by_arrival) {
    const Vec2 end{length, nodes[u].y + (length - nodes[u].x)};
    if (end.y > horizon) break;
    if (index.blocking(nodes[u], end)) continue;
    out.found = true;
    out.arrival = end.y;
    std::vector<Vec2> pts{end};
    for (std::size_t v = u; v != kNone; v = parent[v]) pts.push_back(nodes[v]);
    std::reverse(pts.begin(), pts.end());
    if (pts.size() >= 2 && pts[pts.size() - 2] == pts.back()) pts.pop_back();
    // Among schedules of the same arrival, one that drives at full speed and then waits:
    // a slow leg becomes full speed up to its end's progress and a wait there, when that
    // is free too.
    out.points.push_back(pts.front());
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const Vec2 a = pts[k], b = pts[k + 1];
      const Vec2 c{b.x, a.y + (b.x - a.x)};
      if (b.x > a.x && c.y < b.y && !index.blocking(a, c) && !index.blocking(c, b)) out.points.push_back(c);
      out.points.push_back(b);
    }
    return out;
  }

  // No schedule: how far any gets, and the region just ahead there.
  // Every reached node's full-speed leg, followed until it is blocked (bisection).
  Vec2 stop_from{0.0, 0.0}, stop_to{0.0, 0.0};
  for (std::size_t u : reached) {
    const Vec2 a = nodes[u];
    const double room = std::min(length - a.x, horizon - a.y);
    if (!(room > 0.0)) continue;
    double lo = 0.0, hi = room;
    if (!index.blocking(a, a + Vec2{hi, hi})) continue;  // blocked only by the horizon
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (index.blocking(a, a + Vec2{mid, mid}) ? hi : lo) = mid;
    }
    if (a.x + lo >= out.reach) {
      out.reach = a.x + lo;
      stop_from = a + Vec2{lo, lo};
      stop_to = a + Vec2{hi + 1e-6, hi + 1e-6};
    }
  }
  if (auto r = index.blocking(stop_from, stop_to)) {
    const ForbiddenRegion& reg = regions[*r];
    out.blocking = reg.obstacle;
    out.blocked_from = std::max(0.0, reg.box.min.y);
    out.blocked_until = std::min(horizon, reg.box.max.y);
  }
  return out;
}

std::optional<std::size_t> schedule_collision(const std::vector<ForbiddenRegion>& regions,
                                              const std::vector<Vec2>& points) {
  if (points.empty()) return std::nullopt;
  Box extent = bounding_box(points);
  for (const ForbiddenRegion& r : regions) {
    extent.min = {std::min(extent.min.x, r.box.min.x), std::min(extent.min.y, r.box.min.y)};
    extent.max = {std::max(extent.max.x, r.box.max.x), std::max(extent.max.y, r.box.max.y)};
  }
  RegionIndex index(regions, extent);
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    if (auto hit = index.blocking(points[i], points[i + 1])) return hit;
  if (points.size() == 1) return index.blocking(points[0], points[0]);
  return std::nullopt;
}

TimedPath apply_schedule(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                         const std::vector<double>& progress, const std::vector<Vec2>& points) {
  TimedPath out;
  if (waypoints.empty() || points.empty()) return out;
  // Samples (tau, t): the schedule's corners and every waypoint's progress in between.
  std::vector<Vec2> samples;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const Vec2 a = points[k], b = points[k + 1];
    samples.push_back(a);
    for (double tau : progress) {
      if (tau > a.x && tau < b.x) samples.push_back({tau, a.y + (b.y - a.y) * (tau - a.x) / (b.x - a.x)});
    }
  }
  samples.push_back(points.back());
  // Progress values that differ by rounding alone are one place: a sample at a waypoint's
  // progress up to rounding is at that waypoint, and one at the previous sample's is there
  // too (a wait, or nothing), so that no segment joins two poses a rounding error apart.
  for (Vec2& s : samples) {
    const double eps = 1e-12 * std::max(1.0, std::abs(s.x));
    const auto it = std::lower_bound(progress.begin(), progress.end(), s.x - eps);
    if (it != progress.end() && std::abs(*it - s.x) <= eps) s.x = *it;
  }
  for (std::size_t j = 1; j < samples.size(); ++j)
    if (samples[j].x - samples[j - 1].x <= 1e-12 * std::max(1.0, std::abs(samples[j].x)))
      samples[j].x = samples[j - 1].x;
  auto pose_at = [&](double tau) {
    // At a waypoint's progress, the waypoint itself (the last of several at the same progress).
    const auto it = std::upper_bound(progress.begin(), progress.end(), tau);
    if (it != progress.begin() && *(it - 1) == tau)
      return waypoints[static_cast<std::size_t>(it - progress.begin()) - 1];
    return pose_at_progress(waypoints, progress, tau);
  };
  auto motion_at = [&](double tau) {
    if (motions.empty()) return Motion::translate;
    const auto it = std::upper_bound(progress.begin(), progress.end(), tau);
    std::size_t i = it == progress.begin() ? 0 : static_cast<std::size_t>(it - progress.begin()) - 1;
    return motions[std::min(i, motions.size() - 1)];
  };
  // The first waypoints (identical poses at progress 0) stay as they are.
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const Vec2 s = samples[j];
    const Pose p = j == 0 ? waypoints.front() : j + 1 == samples.size() ? waypoints.back() : pose_at(s.x);
    if (!out.waypoints.empty()) {
      if (p == out.waypoints.back() && s.y == out.times.back()) continue;
      // A wait that continues a wait is one wait.
      if (out.waypoints.size() >= 2 && p == out.waypoints.back() && out.waypoints[out.waypoints.size() - 2] == p &&
          j + 1 < samples.size()) {
        out.times.back() = s.y;
        continue;
      }
      const double mid = 0.5 * (samples[j - 1].x + s.x);
      out.motions.push_back(motion_at(mid));
    }
    out.waypoints.push_back(p);
    out.times.push_back(j == 0 ? 0.0 : s.y);
  }
  // Equal times only for equal poses: a sample pair that rounding left at the same time
  // but at different poses takes the later time.
  for (std::size_t i = 1; i < out.times.size(); ++i) out.times[i] = std::max(out.times[i], out.times[i - 1]);
  return out;
}

std::vector<Vec2> schedule_of(const std::vector<double>& progress, const std::vector<double>& times) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < progress.size() && i < times.size(); ++i) out.push_back({progress[i], times[i]});
  return out;
}

}  // namespace freeway::planner
