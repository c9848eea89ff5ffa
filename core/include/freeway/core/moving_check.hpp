#pragma once
/// Space-time checks against moving obstacles, independent of any physics: the region an
/// obstacle sweeps over a time interval, the robot's timed motion on one interval against one
/// obstacle's motion on that interval, and a whole timed plan against every moving obstacle.
///
/// On every interval between two waypoint times and the obstacle's breakpoints() both the
/// robot and the obstacle have a constant velocity and turn rate. When neither turns, the
/// motion of the robot relative to the obstacle is a translation: the robot touches the
/// obstacle at time t exactly when the relative displacement lies in the C-obstacle (the
/// obstacle piece minus the robot piece, convex), so the clearance over the interval is the
/// exact distance from the relative displacement's segment to that C-obstacle, and the first
/// contact is where the segment enters it. When either turns, both are bounded as
/// check_motion() bounds a rotation (sub-turns; the hull of the piece at both ends and the
/// arcs' tangent apexes) on sub-intervals refined until each moves at most `arc_tolerance`:
/// the clearance is a lower bound and the collision test may report a collision closer than
/// about `arc_tolerance` that a finer bound would not.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/moving.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway {

/// Convex polygons whose union contains every pose of the obstacle over [t0, t1] (s): for each
/// constant-velocity piece of its motion and each convex piece of the obstacle, the hull of
/// the piece at both ends (a translation: exactly the swept region), a rotation split into
/// sub-turns whose tangent apexes reach at most `arc_tolerance` (m, > 0) beyond the arcs. A
/// static obstacle (or t1 <= t0): its pieces at t0.
std::vector<Polygon> swept_region(const Obstacle& obstacle, double t0, double t1, double arc_tolerance = 1e-3);

/// The robot's motion on one time interval [t0, t1] (s): the position from `from` to `to` at
/// constant velocity, the heading from from.theta to to.theta at a constant rate (not wrapped:
/// the caller gives the turn it means). t0 == t1 only for equal poses (an instant).
struct TimedSegment {
  Pose from;
  Pose to;
  double t0 = 0.0;
  double t1 = 0.0;
  /// The pose at time t in [t0, t1].
  Pose at(double t) const;
};

/// The timed segments of a timed plan: segment i from waypoints[i] at times[i] to
/// waypoints[i + 1] at times[i + 1], turning by wrap_angle() of the heading difference. One
/// waypoint: one instant at times[0]. Throws std::invalid_argument when the sizes differ or
/// there are no waypoints.
std::vector<TimedSegment> timed_segments(const std::vector<Pose>& waypoints, const std::vector<double>& times);

/// What check_interval() found for one robot interval against one obstacle.
struct IntervalCheck {
  /// m, the smallest distance between the robot and the obstacle over the interval (0 when
  /// they touch or overlap): exact when neither turns, else a lower bound.
  double clearance = 0.0;
  double time = 0.0;    ///< s, when `clearance` is attained
  bool exact = true;    ///< whether `clearance` is exact
  Vec2 robot_point;     ///< m, witness on the robot at `time`
  Vec2 obstacle_point;  ///< m, witness on the obstacle at `time`
  /// s, the first time the robot enters the obstacle's interior (touching is allowed).
  std::optional<double> contact_time;
  /// m, the deepest overlap found (the shortest separating translation); 0 without contact.
  double penetration = 0.0;
};

/// The robot (its convex pieces; a point robot is its reference point) moving on `segment`
/// against `obstacle` moving by its motion (static without one) over the same interval.
/// Throws std::invalid_argument as check_timed_motion() does.
IntervalCheck check_interval(const Robot& robot, const TimedSegment& segment, const Obstacle& obstacle,
                             double arc_tolerance = 1e-3);

/// The closest approach of a timed plan to one moving obstacle.
struct ClosestApproach {
  std::string obstacle;   ///< its name
  double distance = 0.0;  ///< m, exact or a lower bound (see `exact`)
  double time = 0.0;      ///< s
  bool exact = true;
  Pose robot;               ///< the robot's pose at `time`
  std::size_t segment = 0;  ///< the plan segment (motion index) of `time`
  Vec2 robot_point;         ///< m, witnesses at `time`
  Vec2 obstacle_point;
};

/// The first time the robot enters a moving obstacle's interior.
struct Contact {
  std::string obstacle;
  double time = 0.0;         ///< s
  Pose robot;                ///< the robot's pose then
  std::size_t segment = 0;   ///< the plan segment (motion index)
  double penetration = 0.0;  ///< m, the deepest overlap with this obstacle over the plan
};

/// What check_timed_motion() found.
struct TimedMotionCheck {
  /// No contact with a moving obstacle (grazes included: compare `penetration` with a
  /// tolerance to tell them from collisions).
  bool collision_free = true;
  double penetration = 0.0;              ///< m, the deepest overlap with any moving obstacle
  std::optional<Contact> first_contact;  ///< the earliest contact, over all moving obstacles
  std::vector<Contact> contacts;         ///< the first contact with each obstacle touched, by time
  std::vector<ClosestApproach> closest;  ///< one per moving obstacle, in the scenario's order
};

/// Checks the timed plan (waypoints at times, the timed-plan semantics of plan.hpp) against
/// every obstacle that moves() over [times.front(), times.back()]. Static obstacles and the
/// world bounds are check_motion()'s (on without_moving_obstacles()). Throws
/// std::invalid_argument as timed_segments() does, and when an obstacle's motion repeats more
/// than 1e6 times within one segment (or the plan lies beyond 1e12 of its periods).
TimedMotionCheck check_timed_motion(const Scenario& scenario, const std::vector<Pose>& waypoints,
                                    const std::vector<double>& times, double arc_tolerance = 1e-3);

/// The scenario without the obstacles that move.
Scenario without_moving_obstacles(const Scenario& scenario);
/// The scenario with every obstacle fixed at its pose at time t (s): polygons and pieces moved
/// there, motions dropped.
Scenario frozen_at(const Scenario& scenario, double t);

/// Whether a schedule keeps to the robot's limits: every segment's speed <= max_speed and turn
/// rate <= max_turn_rate, with a relative slack of 1e-9 (acceleration is not limited).
struct ScheduleCheck {
  bool within_limits = true;
  double max_speed = 0.0;                      ///< m/s, the largest segment speed
  double max_turn_rate = 0.0;                  ///< rad/s, the largest segment turn rate
  std::optional<std::size_t> first_violation;  ///< the first segment beyond a limit
};
ScheduleCheck check_schedule(const std::vector<Pose>& waypoints, const std::vector<double>& times,
                             const MotionLimits& limits);

}  // namespace freeway
