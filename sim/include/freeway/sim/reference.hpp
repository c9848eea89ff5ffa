#pragma once
/// The time-parameterised reference motion of a plan: for an untimed plan trapezoidal
/// velocity profiles per segment, stopping at every waypoint; for a timed plan its own
/// schedule, the pose linear in time between waypoints.

#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/moving.hpp"
#include "freeway/core/plan.hpp"

namespace freeway::sim {

/// Kinematic limits of the reference (the core's, shared with the planners' timing).
using freeway::MotionLimits;

/// A rest-to-rest trapezoidal (or, when too short to reach the peak rate, triangular)
/// profile over a distance: accelerate at `accel`, cruise at `peak_rate`, decelerate.
struct Trapezoid {
  double length = 0.0;     ///< distance covered (m, or rad for turns)
  double peak_rate = 0.0;  ///< highest rate reached (m/s or rad/s)
  double accel = 0.0;      ///< m/s^2 or rad/s^2
  double t_ramp = 0.0;     ///< s, duration of the acceleration (= deceleration) phase
  double t_cruise = 0.0;   ///< s, duration of the constant-rate phase

  /// The fastest profile over `length` within `max_rate` and `max_accel` (both > 0).
  static Trapezoid make(double length, double max_rate, double max_accel);
  /// s.
  double duration() const { return 2.0 * t_ramp + t_cruise; }
  /// Distance covered after t seconds (clamped to [0, length]).
  double position(double t) const;
  /// Rate at time t.
  double rate(double t) const;
  /// Earliest time at which `position(t) >= d` (0 for d <= 0, duration() for d >= length).
  double time_at(double d) const;
};

/// One segment of the reference, from one waypoint to the next. Position and heading
/// move together, in proportion, along one profile: the one of the distance (within the
/// linear limits) or of the turn (within the turn limits), whichever takes longer. For a
/// pure translation that is the distance, for a rotation in place the turn.
struct ReferenceSegment {
  Motion motion = Motion::translate;
  double t0 = 0.0;  ///< s, start time
  Pose from;        ///< heading unwrapped: continuous along the reference
  Pose to;          ///< heading = from.theta + the shortest signed turn
  /// Over the distance (m) or the turn (rad), see above. A timed plan's segment has a
  /// constant rate over its whole span instead (no ramps: `t_cruise` is the span), so its
  /// pose moves linearly in time.
  Trapezoid profile;
  bool turn_profile = false;  ///< true when `profile` is over the turn
  double duration() const { return profile.duration(); }
  /// Whether the reference stands still on this segment (a timed plan's wait).
  bool at_rest() const { return from == to; }
};

/// The reference motion for a plan's waypoints and motions: rest to rest on every
/// segment, so corners are followed exactly. Every segment turns by the shortest signed
/// angle between its waypoints' headings; headings are unwrapped so that the reference
/// is continuous.
class Reference {
 public:
  /// `start_theta` picks the unwrapping branch (the body's initial heading, rad).
  /// Throws std::invalid_argument when motions.size() + 1 != waypoints.size() or the
  /// waypoint list is empty.
  Reference(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions, const MotionLimits& limits,
            double start_theta);
  /// A timed plan's reference (`times` not empty): the robot is at waypoints[i] at
  /// times[i] and moves between them at constant velocity and turn rate (the shortest
  /// signed turn), whatever the motion says; the limits are not consulted. Empty `times`:
  /// the rest-to-rest reference above. Throws std::invalid_argument also when times and
  /// waypoints differ in number, times[0] is not 0, a time is not finite or decreases, or
  /// two different poses have the same time.
  Reference(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions, const std::vector<double>& times,
            const MotionLimits& limits, double start_theta);

  /// s.
  double duration() const { return duration_; }
  /// The reference pose at time t (clamped to [0, duration()]); heading unwrapped.
  Pose pose_at(double t) const;
  const std::vector<ReferenceSegment>& segments() const { return segments_; }
  /// The final pose (heading unwrapped).
  Pose final_pose() const { return final_; }
  /// s the reference stands still before its last motion ends: a timed plan's waits
  /// (0 for a rest-to-rest reference, which stops only for an instant).
  double waiting_time() const;

 private:
  std::vector<ReferenceSegment> segments_;
  Pose final_;
  double duration_ = 0.0;
};

/// The angle wrapped to (-pi, pi], rad (the core's).
using freeway::wrap_angle;

}  // namespace freeway::sim
