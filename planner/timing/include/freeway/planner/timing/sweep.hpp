#pragma once
// Swept shapes on sub-intervals and the clipping that turns a pair of them into a forbidden
// region: the timing module's geometry, shared with the space-time grid.

#include <optional>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::planner::detail {

/// How much larger than the exact preimage a region is made on every side, s.
inline constexpr double kRegionGrowth = 1e-9;

/// How far (a fraction of the margin) the grown C-obstacles' polygonal corners may reach
/// beyond the exact rounded ones: 1 % (a quarter turn of corner takes 6 sides).
inline constexpr double kMarginExcess = 1e-2;

/// The closed half-plane n·x <= c.
struct HalfPlane {
  Vec2 n;
  double c = 0.0;
};

/// A convex shape moving at constant velocity over the parameter interval [t0, t1]
/// (progress for the robot, time for an obstacle): at parameter u it is shape + pos +
/// vel (u - t0). A rotating piece's sub-interval is a shape that contains all it sweeps,
/// with vel 0.
struct Sweep {
  double t0 = 0.0, t1 = 0.0;
  std::vector<Vec2> shape;
  Vec2 pos, vel;
  Box box;  ///< bounding box of everything it covers on the interval
};

/// The largest sub-turn for which the arcs' tangent apexes stay within arc_tolerance of
/// arcs of radius `radius` (pi / 4 at most), rad.
double max_sub_turn(double radius, double arc_tolerance);
/// Appends the points whose hull bounds a vertex's arc from va to vb (apex the tangent
/// apex) at both positions pa and pb.
void append_arc_bound(Vec2 va, Vec2 vb, double half, Vec2 apex, Vec2 pa, Vec2 pb, bool with_apex,
                      std::vector<Vec2>& out);
/// The half-planes of the counter-clockwise convex hull grown by `margin` (the rounded
/// corners replaced by circumscribed polygons reaching at most kMarginExcess * margin beyond them);
/// none for fewer than 3 points.
std::vector<HalfPlane> grown_half_planes(const std::vector<Vec2>& hull, double margin);
/// The convex polygon clipped to a x + b y <= e.
std::vector<Vec2> clip(const std::vector<Vec2>& poly, double a, double b, double e);
/// Signed area of a polygon, positive counter-clockwise.
double area(const std::vector<Vec2>& poly);

/// The robot's pieces along the path, per segment (translation) or sub-turn (rotation).
std::vector<Sweep> robot_sweeps(const Robot& robot, const std::vector<Pose>& waypoints,
                                const std::vector<double>& progress, double arc_tolerance);
/// A moving obstacle's pieces per constant-velocity interval within [0, horizon] (a rotating
/// interval split into sub-turns).
std::vector<Sweep> obstacle_sweeps(const Obstacle& o, double horizon, double arc_tolerance);
/// The (tau, t) region where robot sweep r and obstacle sweep o come within the margin,
/// grown by kRegionGrowth; nullopt when empty.
std::optional<std::vector<Vec2>> region_of(const Sweep& r, const Sweep& o, double margin);

}  // namespace freeway::planner::detail
