#pragma once
/// Planning in time by path-velocity decomposition: a path planned among the static
/// obstacles is timed past the moving ones.
///
/// The (progress, time) plane. A path of waypoints and motions is parameterised by its
/// progress tau, in seconds at full speed: segment i takes at least
/// d_i = max(|translation| / max_speed, |turn| / max_turn_rate) and covers tau in
/// [tau_i, tau_i + d_i], its pose linear in tau. A schedule tau(t) with 0 <= dtau/dt <= 1
/// is then within the speed and turn-rate limits on every segment, and dtau/dt = 0 is a
/// wait. A moving obstacle piece casts a forbidden region on the plane: the (tau, t) at
/// which the robot is closer to it than the margin.
///
/// Regions. For a translating robot piece on one segment against a translating obstacle
/// piece on one constant-velocity interval of its motion, the offset robot - obstacle is
/// affine in (tau, t), so the region is the affine preimage of the convex C-obstacle piece
/// (obstacle piece ⊕ -robot piece, grown by the margin through a circumscribed polygon whose
/// corners reach at most 1 % of the margin beyond the exact rounded set): a convex polygon,
/// exact but for that growth. A rotating robot (a turn split into sub-turns) or a rotating
/// obstacle (its interval split into sub-intervals) is replaced on each sub-interval by a
/// convex hull that contains what it sweeps (the piece at both ends and the tangent apexes
/// of its vertices' arcs, as check_motion() bounds rotations): conservative.
///
/// Schedule. The fastest schedule is a shortest-time path from (0, 0) to the line
/// tau = length that stays out of the regions' interiors and moves within the cone
/// 0 <= dtau <= dt: a visibility graph over the regions' vertices with that slope
/// constraint (an optimal path bends only at region vertices; its last leg is at full
/// speed). Progress never goes backwards. After arrival the robot is not considered.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::planner {

/// The world at time t with every obstacle frozen there (motions dropped): what a planner
/// that ignores motion plans in (at t = 0).
Scenario world_at(const Scenario& scenario, double t);
/// The scenario without the obstacles that move (moves()): the static world.
Scenario static_world(const Scenario& scenario);

/// Progress tau_i (s at full speed) of every waypoint; motions.size() + 1 == waypoints.size().
std::vector<double> path_progress(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                                  const MotionLimits& limits);

/// The pose at progress tau (clamped to the path), linear within a segment, the heading by
/// the shortest signed turn.
Pose pose_at_progress(const std::vector<Pose>& waypoints, const std::vector<double>& progress, double tau);

/// A convex forbidden region of the (tau, t) plane.
struct ForbiddenRegion {
  std::vector<Vec2> vertices;  ///< counter-clockwise, x = tau (s), y = t (s)
  Box box;                     ///< bounding box of the vertices
  std::size_t obstacle = 0;    ///< index into Scenario::obstacles
};

struct TimingOptions {
  double margin = 0.0;          ///< m, clearance kept from moving obstacles
  MotionLimits limits;          ///< speed and turn-rate limits
  double horizon = 0.0;         ///< s, latest time considered; 0: default_horizon()
  double arc_tolerance = 1e-3;  ///< m, how far rotation bounds may reach beyond the arcs
};

/// The latest time the timing looks at, s: the end of the last `once` motion plus twice the
/// path's time at full speed plus four times the longest period of a repeating motion plus 10 s.
double default_horizon(const Scenario& scenario, double path_time);

/// The forbidden regions that the moving obstacles cast on the path within [0, horizon].
/// Regions are closed convex polygons slightly (1e-9 s) larger than the exact preimages so
/// that neighbouring regions overlap rather than meet at an edge.
std::vector<ForbiddenRegion> forbidden_regions(const Scenario& scenario, const std::vector<Pose>& waypoints,
                                               const std::vector<Motion>& motions, const std::vector<double>& progress,
                                               const TimingOptions& options, double horizon);

/// A schedule: the polyline (tau, t) from (0, 0) to (length, arrival).
struct Schedule {
  bool found = false;
  std::vector<Vec2> points;  ///< x = tau, y = t
  double arrival = 0.0;      ///< s
  /// When not found: how far along the path (progress, s) any schedule gets, and the
  /// obstacle whose region lies ahead there (index into Scenario::obstacles, or none).
  double reach = 0.0;
  std::optional<std::size_t> blocking;
  double blocked_from = 0.0, blocked_until = 0.0;  ///< s, that region's time span
  std::size_t nodes = 0;                           ///< visibility-graph nodes
};

/// The fastest schedule past `regions` to progress `length` within [0, horizon].
Schedule fastest_schedule(const std::vector<ForbiddenRegion>& regions, double length, double horizon);

/// Whether the polyline `points` (tau, t) enters the interior of one of the regions; the
/// first such region's index, or nullopt.
std::optional<std::size_t> schedule_collision(const std::vector<ForbiddenRegion>& regions,
                                              const std::vector<Vec2>& points);

/// A timed path: waypoints (the path's, plus one wherever the speed changes or the robot
/// waits), their motions and times.
struct TimedPath {
  std::vector<Pose> waypoints;
  std::vector<Motion> motions;
  std::vector<double> times;
};

/// The path run on the schedule `points` (tau, t).
TimedPath apply_schedule(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                         const std::vector<double>& progress, const std::vector<Vec2>& points);

/// The (tau, t) polyline of a timed plan on its own waypoints (progress by path_progress()).
std::vector<Vec2> schedule_of(const std::vector<double>& progress, const std::vector<double>& times);

/// What timing one path gave.
struct TimingResult {
  PlanStatus status = PlanStatus::no_path;  ///< found, no_path or invalid_start
  std::string message;                      ///< why, when not found
  TimedPath path;
  double arrival = 0.0;  ///< s
  std::size_t regions = 0, nodes = 0;
};

/// Times a path of the scenario (planned among its static obstacles) past its moving
/// obstacles: invalid_start when the robot at the first waypoint is within the margin of a
/// moving obstacle at t = 0, no_path with the obstacle that blocks and when, or found.
TimingResult time_path(const Scenario& scenario, const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                       const TimingOptions& options);

/// The robot within `margin` of a moving obstacle at t = 0 at pose `p` (the name, or nullopt).
std::optional<std::string> moving_obstacle_at_start(const Scenario& scenario, const Pose& p, double margin);

/// The motions of a route given as poses only (an alternative): a rotation where the
/// position stays and the heading changes, else a translation.
std::vector<Motion> motions_of_route(const std::vector<Pose>& route);

/// A static planner: plans in a scenario without moving obstacles.
using StaticPlanner = std::function<Plan(const Scenario&, const ParamMap&)>;

/// Planning in time for a planner of the static world (option `moving`): with `ignore`,
/// the plan of the world frozen at t = 0, untimed; with `plan`, the path among the static
/// obstacles (the best route, then its alternatives in order) timed past the moving ones;
/// no_path when none can be timed, with the reason in the message. Scenarios without
/// moving obstacles go straight to the static planner.
Plan plan_in_time(const Scenario& scenario, const ParamMap& options, const StaticPlanner& static_planner);

}  // namespace freeway::planner
