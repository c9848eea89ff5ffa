#pragma once
// Properties every loaded polygon must have, checked by the loader fuzz targets.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/scenario.hpp"
#include "fuzz_support.hpp"

namespace freeway::fuzz {

/// Bound on the rounding error of the shoelace sums of `p`'s pieces against its own,
/// m^2: a few ulps of the squared extent per vertex.
inline double area_tolerance(const Polygon& p, std::size_t piece_vertices) {
  double r = 0;
  for (const Vec2& v : p.vertices) r = std::max({r, std::abs(v.x), std::abs(v.y)});
  return 64.0 * static_cast<double>(p.size() + piece_vertices) * std::numeric_limits<double>::epsilon() * r * r;
}

/// Exact orientation of a simple polygon: the turn at its lowest (then leftmost) vertex,
/// which is convex. (The shoelace area of a valid sliver can round to 0.)
inline bool counter_clockwise(const Polygon& p) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].y < p[k].y || (p[i].y == p[k].y && p[i].x < p[k].x)) k = i;
  }
  return orient2d(p.at_cyclic(k + p.size() - 1), p[k], p.at_cyclic(k + 1)) > 0;
}

/// A normalised simple polygon and its convex pieces: counter-clockwise, 3..8 vertices
/// each, convex without collinear consecutive vertices, areas summing to the polygon's.
inline void check_pieces(const Polygon& p, const std::vector<Polygon>& pieces, const std::string& what) {
  if (p.size() < 3) fail(what + ": fewer than 3 vertices after loading");
  if (!counter_clockwise(p)) fail(what + ": not counter-clockwise after loading");
  if (!is_simple(p)) fail(what + ": not simple after loading");
  if (pieces.empty()) fail(what + ": no convex pieces");
  double sum = 0;
  std::size_t piece_vertices = 0;
  for (const Polygon& q : pieces) {
    if (q.size() < 3 || q.size() > 8) fail(what + ": a piece with " + std::to_string(q.size()) + " vertices");
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (orient2d(q.at_cyclic(i), q.at_cyclic(i + 1), q.at_cyclic(i + 2)) <= 0)
        fail(what + ": a piece that is not strictly convex and counter-clockwise");
    }
    sum += signed_area(q);
    piece_vertices += q.size();
  }
  const double a = signed_area(p);
  if (std::abs(sum - a) > area_tolerance(p, piece_vertices))
    fail(what + ": pieces' areas sum to " + std::to_string(sum) + ", polygon area " + std::to_string(a));
}

/// Every obstacle and the robot of a loaded scenario, and its start and goal.
/// A loaded motion: keyframes from t = 0, strictly increasing, finite; a loop that closes;
/// never a motion that does not move (the loader makes those static).
inline void check_motion_of(const Obstacle& o) {
  if (!o.motion) return;
  const ObstacleMotion& m = *o.motion;
  if (m.keyframes.empty() || m.keyframes.front().t != 0.0) fail("obstacle " + o.name + ": keyframes not from t = 0");
  for (std::size_t i = 0; i < m.keyframes.size(); ++i) {
    const Keyframe& k = m.keyframes[i];
    if (!std::isfinite(k.t) || !std::isfinite(k.dx) || !std::isfinite(k.dy) || !std::isfinite(k.dtheta))
      fail("obstacle " + o.name + ": a keyframe that is not finite");
    if (i > 0 && !(k.t > m.keyframes[i - 1].t)) fail("obstacle " + o.name + ": keyframe times not increasing");
  }
  if (!std::isfinite(m.pivot.x) || !std::isfinite(m.pivot.y)) fail("obstacle " + o.name + ": pivot not finite");
  if (m.is_static()) fail("obstacle " + o.name + ": a motion that never moves was kept");
  if (m.repeat == Repeat::loop &&
      (m.keyframes.front().dx != m.keyframes.back().dx || m.keyframes.front().dy != m.keyframes.back().dy))
    fail("obstacle " + o.name + ": a loop that does not close");
}

inline void check_scenario(const Scenario& s) {
  for (const Obstacle& o : s.obstacles) check_pieces(o.polygon, o.pieces, "obstacle " + o.name);
  for (const Obstacle& o : s.obstacles) check_motion_of(o);
  if (!s.robot.is_point()) check_pieces(s.robot.polygon, s.robot.pieces, "robot");
  if (!(s.bounds.min.x < s.bounds.max.x && s.bounds.min.y < s.bounds.max.y)) fail("empty bounds accepted");
  if (!s.bounds.contains(s.start.position()) || !s.bounds.contains(s.goal.position()))
    fail("start or goal outside the bounds accepted");
  if (!std::isfinite(s.start.theta) || !std::isfinite(s.goal.theta)) fail("a heading that is not finite");
}

}  // namespace freeway::fuzz
