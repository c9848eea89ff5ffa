#include "freeway/core/motion_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "freeway/core/clearance.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"

namespace freeway {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// True when some edge line of the counter-clockwise convex polygon `a` has every point
/// of `pts` on its closed outer side (exact).
bool edge_separates(const std::vector<Vec2>& a, const std::vector<Vec2>& pts) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec2 p = a[i], q = a[(i + 1) % a.size()];
    if (std::all_of(pts.begin(), pts.end(), [&](Vec2 v) { return orient2d(p, q, v) <= 0; })) {
      return true;
    }
  }
  return false;
}

/// Exact: does the convex set hull(`s`) (1, 2 or >= 3 counter-clockwise points) meet the
/// interior of the convex counter-clockwise polygon `o`? Two convex sets with disjoint
/// interiors are weakly separated by a line through an edge of one of them (or through
/// a segment's own line).
bool enters_interior(const std::vector<Vec2>& s, const std::vector<Vec2>& o) {
  if (edge_separates(o, s)) return false;
  if (s.size() >= 3) return !edge_separates(s, o);
  if (s.size() == 2) {
    const bool left = std::all_of(o.begin(), o.end(), [&](Vec2 v) { return orient2d(s[0], s[1], v) >= 0; });
    const bool right = std::all_of(o.begin(), o.end(), [&](Vec2 v) { return orient2d(s[0], s[1], v) <= 0; });
    return !(left || right);
  }
  return true;  // a point not weakly outside any edge is inside
}

/// Penetration depth of two overlapping convex sets: the smallest overlap of their
/// projections over the edge normals of both (for a segment, its normal), which is the
/// shortest separating translation for convex polygons. Floating point, >= 0.
double overlap_depth(const std::vector<Vec2>& s, const std::vector<Vec2>& o) {
  double depth = kInf;
  auto along = [&](Vec2 n) {
    const double len = norm(n);
    if (!(len > 0.0)) return;
    n = n / len;
    double smin = kInf, smax = -kInf, omin = kInf, omax = -kInf;
    for (const Vec2& v : s) {
      smin = std::min(smin, dot(n, v));
      smax = std::max(smax, dot(n, v));
    }
    for (const Vec2& v : o) {
      omin = std::min(omin, dot(n, v));
      omax = std::max(omax, dot(n, v));
    }
    depth = std::min(depth, std::min(smax - omin, omax - smin));
  };
  for (const auto* poly : {&s, &o}) {
    if (poly->size() < 2) continue;
    const std::size_t edges = poly->size() == 2 ? 1 : poly->size();
    for (std::size_t i = 0; i < edges; ++i) along(perp((*poly)[(i + 1) % poly->size()] - (*poly)[i]));
  }
  return std::isfinite(depth) ? std::max(0.0, depth) : 0.0;
}

/// Distance between hull(`s`) and the convex polygon `o`.
DistanceResult set_distance(const std::vector<Vec2>& s, const Polygon& o) {
  if (s.size() >= 3) return convex_distance(Polygon{s}, o);
  if (s.size() == 1) return point_polygon_distance(s[0], o);
  if (contains(o, s[0])) return {0.0, s[0], s[0]};
  DistanceResult best{kInf, {}, {}};
  for (std::size_t i = 0; i < o.size(); ++i) {
    DistanceResult d = segment_segment_distance(s[0], s[1], o[i], o.at_cyclic(i + 1));
    if (d.distance < best.distance) best = d;
  }
  return best;
}

struct Target {
  const Polygon* polygon;
  Box box;
  const std::string* name;
};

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
    for (int j = 0; j < n; ++j) {
      const double u0 = static_cast<double>(j) / n, u1 = static_cast<double>(j + 1) / n;
      const Vec2 pa = j == 0 ? from.position() : from.position() + (to.position() - from.position()) * u0;
      const Vec2 pb = j + 1 == n ? to.position() : from.position() + (to.position() - from.position()) * u1;
      const double ta = from.theta + turn * u0, tb = j + 1 == n ? to.theta : from.theta + turn * u1;
      const double half = 0.5 * (tb - ta);
      const double apex_scale = rotating ? 1.0 / std::cos(half) : 1.0;
      for (const auto& piece : pieces) {
        pts.clear();
        if (!rotating) {
          append_translation_points(piece, ta, pa, pb, pts);
        } else {
          for (const Vec2& v : piece) {
            const Vec2 va = rotate(v, ta), vb = rotate(v, tb);
            for (const Vec2& p : {pa, pb}) {
              pts.push_back(p + va);
              pts.push_back(p + vb);
              if (norm2(v) > 0.0) pts.push_back(p + rotate(v, ta + half) * apex_scale);
            }
          }
        }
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
