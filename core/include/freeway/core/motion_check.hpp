#pragma once
/// Exact continuous collision check of a planned motion, independent of any physics.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway {

/// What check_motion() found.
///
/// Translations: the region swept by a convex robot piece moving along a segment at a
/// fixed heading is exactly the convex hull of the piece at both ends, so the clearance
/// of a translation is exact. Rotations (and any segment whose heading changes): the
/// turn is split into sub-turns; in each, every vertex sweeps an arc, contained in the
/// triangle of its chord and the two end tangents, and the swept piece is contained in
/// the hull of the piece at both sub-poses plus those tangent apexes (moved along the
/// sub-segment's translation). The clearance of such a segment is a conservative lower
/// bound: the tangent apexes reach at most `arc_tolerance` beyond the arcs, but the hull
/// also fills the concave parts of the true swept region (the notch between the piece's
/// two sub-poses), so the bound can be lower than the true clearance by more than
/// `arc_tolerance` (at the piano-mover corner: 0.039 m reported where 0.071 m is true),
/// and its collision test may report a collision that a finer bound would not.
/// translate_rotate segments are bounded by the same hulls, refined where needed: an
/// interval of the segment is halved until its bound is within `arc_tolerance` of the
/// exact clearance of the robot at a pose sampled on the segment and, unless such a pose
/// overlaps an obstacle, enters none. Their clearance is a lower bound at most
/// `arc_tolerance` below the true one (to floating point), and a collision is reported
/// only where the robot at a sampled pose overlaps an obstacle or the bound of an interval
/// of 2^-30 of the segment still enters one. At most 2^12 intervals are halved per
/// segment; past that the bound stays a lower bound but may be looser than that.
struct MotionCheck {
  /// No swept region enters the interior of an obstacle piece (exact predicate on the
  /// swept regions as computed); touching is allowed.
  bool collision_free = true;
  /// m, smallest distance between a swept region and an obstacle piece (0 when they
  /// touch or overlap); +infinity when there is nothing to measure against.
  double min_clearance = 0.0;
  /// true when `min_clearance` was attained on a translation (an exact value); false
  /// when on a rotating segment (a lower bound).
  bool exact = true;
  std::size_t segment = 0;  ///< motion index where `min_clearance` is attained
  Vec2 robot_point;         ///< m, witness on the swept region
  Vec2 obstacle_point;      ///< m, witness on the obstacle
  std::string obstacle;     ///< obstacle name; "bounds" for the outside of the world bounds
  /// The first motion whose swept region enters an obstacle, and that obstacle.
  std::optional<std::size_t> collision_segment;
  std::string collision_obstacle;
  /// m, the deepest overlap of a swept region with an obstacle piece (the shortest
  /// translation that would separate them, in floating point); 0 when collision_free.
  /// A plan that only touches an obstacle in exact arithmetic can overlap it by about
  /// 1e-15 m once its waypoints are rounded to doubles: collision_free is false, and
  /// this tells such a graze from a real collision.
  double penetration = 0.0;
  /// m, clearance of each motion (same exactness rules as `min_clearance`).
  std::vector<double> segment_clearance;
};

/// Checks the motion through `waypoints` (motions[i] from waypoints[i] to
/// waypoints[i + 1]; each segment turns by the shortest signed angle between its
/// waypoints' headings, position and heading moving in proportion) against every
/// obstacle piece of the scenario and the outside of its bounds. With no motions the
/// single waypoint is checked as a static pose. A point robot sweeps segments.
/// `arc_tolerance` (m, > 0) bounds how far the arcs' tangent apexes may reach beyond the
/// arcs (it sets the sub-turn size). Throws std::invalid_argument when there are no waypoints or
/// motions.size() + 1 != waypoints.size().
MotionCheck check_motion(const Scenario& scenario, const std::vector<Pose>& waypoints,
                         const std::vector<Motion>& motions, double arc_tolerance = 1e-3);

}  // namespace freeway
