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
