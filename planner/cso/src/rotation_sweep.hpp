#pragma once
// The rotation mode's turn geometry: swept regions of rotations in place bounded by
// hulls of arcs' tangent triangles, and the grid of elementary turns and slices.
// Private to cso/src/rotation_slices.cpp, the one file that includes it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/space_cache.hpp"
#include "freeway/planner/cspace/voronoi.hpp"

namespace freeway::planner {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * M_PI;
/// Elementary turns: the circle is split into at least this many equal parts.
constexpr std::size_t kGridParts = 256;

Box box_around(Vec2 p, double r) {
  return {{p.x - r, p.y - r}, {p.x + r, p.y + r}};
}

// ---------------------------------------------------------------------------------------
// The swept region of a rotation in place, bounded by hulls of arcs' tangent triangles.

class Sweeper {
 public:
  explicit Sweeper(const Scenario& s) {
    for (const Obstacle& o : s.obstacles) {
      for (Polygon& p : pieces_of(o.polygon, o.pieces)) pieces_.push_back(boxed(std::move(p)));
    }
    // The outside of the world bounds, as in check_motion.
    const Box& b = s.bounds;
    for (Polygon& w : world_walls(b, std::max(b.width(), b.height()) + 1.0)) pieces_.push_back(boxed(std::move(w)));
    for (const Polygon& p : pieces_of(s.robot.polygon, s.robot.pieces)) robot_.push_back(p.vertices);
    for (const auto& p : robot_) {
      for (const Vec2& v : p) r_max_ = std::max(r_max_, norm(v));
    }
  }

  double r_max() const { return r_max_; }

  /// Distance from the point p to the nearest obstacle piece or wall.
  double point_clearance(Vec2 p) const {
    double best = kInf;
    const Box pb{p, p};
    for (const BoxedPiece& o : pieces_) {
      if (box_gap(pb, o.box) >= best) continue;
      best = std::min(best, point_polygon_distance(p, o.polygon).distance);
      if (best <= 0) break;
    }
    return best;
  }

  /// Indices of the pieces that may come closer than `reach` to a robot rotating at p.
  std::vector<std::uint32_t> near(Vec2 p, double reach) const {
    std::vector<std::uint32_t> out;
    const Box around = box_around(p, r_max_ * 1.001 + 1e-9);
    for (std::size_t i = 0; i < pieces_.size(); ++i) {
      if (box_gap(around, pieces_[i].box) < reach) out.push_back(static_cast<std::uint32_t>(i));
    }
    return out;
  }

  /// Lower bound of the clearance of the rotation at p from theta0 by `turn` (|turn| <
  /// pi), on sub-turns of at most max_step, against the listed pieces (all when null).
  /// Returns as soon as the bound is below `stop`.
  double rotation(Vec2 p, double theta0, double turn, double max_step, const std::vector<std::uint32_t>* list,
                  double stop) const {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / max_step)));
    double best = kInf;
    std::vector<Vec2> pts;
    for (int j = 0; j < n; ++j) {
      const double ta = theta0 + turn * (static_cast<double>(j) / n);
      const double tb = j + 1 == n ? theta0 + turn : theta0 + turn * (static_cast<double>(j + 1) / n);
      const double half = 0.5 * (tb - ta);
      const double apex = 1.0 / std::cos(half);
      for (const auto& piece : robot_) {
        pts.clear();
        for (const Vec2& v : piece) {
          pts.push_back(p + rotate(v, ta));
          pts.push_back(p + rotate(v, tb));
          if (half != 0.0 && norm2(v) > 0.0) pts.push_back(p + rotate(v, ta + half) * apex);
        }
        const Polygon hull = convex_hull(pts);
        if (hull.size() < 3) return 0.0;  // a degenerate robot piece: no bound, refuse
        const Box hb = bounding_box(hull);
        const std::size_t count = list ? list->size() : pieces_.size();
        for (std::size_t k = 0; k < count; ++k) {
          const BoxedPiece& o = pieces_[list ? (*list)[k] : k];
          if (box_gap(hb, o.box) >= best) continue;
          best = std::min(best, convex_distance(hull, o.polygon).distance);
          if (best < stop) return best;
        }
      }
    }
    return best;
  }

 private:
  std::vector<BoxedPiece> pieces_;
  std::vector<std::vector<Vec2>> robot_;
  double r_max_ = 0.0;
};

// ---------------------------------------------------------------------------------------
// Slices and the grid of elementary turns.

/// The headings at which rotations are split, in increasing angle from the start
/// heading over one turn, and which of them are slices.
struct Circle {
  std::vector<double> theta;       ///< breakpoint headings
  std::vector<std::size_t> slice;  ///< breakpoint index of each slice, increasing
  std::size_t goal_slice = 0;
  std::vector<double> gap_turn;  ///< rad, turn from slice g to slice g + 1 (mod count)

  std::size_t slices() const { return slice.size(); }
  std::size_t points() const { return theta.size(); }
  std::size_t gaps() const { return slices() >= 2 ? slices() : 0; }
  /// Turn of the elementary step from breakpoint j to the next (positive, small).
  double step(std::size_t j) const { return wrap_angle(theta[(j + 1) % points()] - theta[j]); }
  /// Breakpoints of gap g, from slice g to the next slice, inclusive.
  std::vector<std::size_t> gap_points(std::size_t g) const {
    const std::size_t a = slice[g], b = g + 1 < slices() ? slice[g + 1] : points();
    std::vector<std::size_t> out;
    for (std::size_t j = a; j <= b; ++j) out.push_back(j % points());
    return out;
  }
};

Circle make_circle(double theta_start, double theta_goal, std::size_t K) {
  const std::size_t per = K >= kGridParts ? 1 : (kGridParts + K - 1) / K;
  const std::size_t N = K * per;
  auto offset = [&](std::size_t i) { return (kTwoPi * static_cast<double>(i)) / static_cast<double>(N); };
  Circle c;
  c.theta.resize(N);
  for (std::size_t i = 0; i < N; ++i) c.theta[i] = i == 0 ? theta_start : wrap_angle(theta_start + offset(i));
  std::vector<bool> is_slice(N, false);
  for (std::size_t k = 0; k < K; ++k) is_slice[k * per] = true;

  // The goal heading: a slice already, a grid point made a slice, or a new breakpoint.
  double d = wrap_angle(theta_goal - theta_start);
  if (d < 0) d += kTwoPi;
  std::size_t i = std::min(N - 1, static_cast<std::size_t>(std::max(0.0, std::floor(d / offset(1)))));
  while (i > 0 && offset(i) > d) --i;
  while (i + 1 < N && offset(i + 1) <= d) ++i;
  std::optional<std::size_t> same;
  for (std::size_t j : {i, (i + 1) % N, (i + N - 1) % N}) {
    if (!same && wrap_angle(c.theta[j] - theta_goal) == 0.0) same = j;
  }
  std::size_t goal_point = 0;
  if (same) {
    goal_point = *same;
    if (!is_slice[goal_point]) {
      c.theta[goal_point] = theta_goal;
      is_slice[goal_point] = true;
    }
  } else {
    goal_point = i + 1;
    c.theta.insert(c.theta.begin() + static_cast<std::ptrdiff_t>(goal_point), theta_goal);
    is_slice.insert(is_slice.begin() + static_cast<std::ptrdiff_t>(goal_point), true);
  }
  for (std::size_t j = 0; j < c.theta.size(); ++j) {
    if (!is_slice[j]) continue;
    if (j == goal_point) c.goal_slice = c.slice.size();
    c.slice.push_back(j);
  }
  for (std::size_t g = 0; g < c.gaps(); ++g) {
    double t = 0;
    const auto pts = c.gap_points(g);
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) t += c.step(pts[k]);
    c.gap_turn.push_back(t);
  }
  return c;
}

}  // namespace
}  // namespace freeway::planner
