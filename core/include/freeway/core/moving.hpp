#pragma once
/// Moving obstacles: keyframed rigid motions, the pose of an obstacle at any time, and the
/// robot's kinematic limits that planners (timing) and the simulator (execution) share.

#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"

namespace freeway {

/// One keyframe of an obstacle's motion: at time `t` (s) the obstacle is its file polygon
/// rotated by `dtheta` (rad) about the motion's pivot and then translated by (dx, dy) (m).
struct Keyframe {
  double t = 0.0;
  double dx = 0.0;
  double dy = 0.0;
  double dtheta = 0.0;
  bool operator==(const Keyframe&) const = default;
};

/// What happens after the last keyframe.
enum class Repeat {
  once,      ///< hold the last pose
  loop,      ///< jump back to the first keyframe (which must equal the last)
  ping_pong  ///< play backwards to the first keyframe, then forwards again
};
std::string_view to_string(Repeat r);
std::optional<Repeat> parse_repeat(std::string_view s);

/// A rigid displacement of an obstacle from its file pose: rotation by `dtheta` about the
/// pivot, then translation by (dx, dy). The same three numbers as a keyframe's.
struct Displacement {
  double dx = 0.0;
  double dy = 0.0;
  double dtheta = 0.0;
  bool operator==(const Displacement&) const = default;
};

/// A keyframed motion. Between keyframes dx, dy and dtheta change linearly in time: each
/// interval has a constant velocity and turn rate.
struct ObstacleMotion {
  /// Strictly increasing times, the first at t = 0 (the loader inserts [0, 0, 0, 0] when the
  /// file's first keyframe is later), at least one keyframe.
  std::vector<Keyframe> keyframes;
  Repeat repeat = Repeat::once;
  /// World-frame centre of the rotation (the loader puts the polygon's area centroid here
  /// when the file gives none).
  Vec2 pivot;

  /// Time of the last keyframe, s.
  double duration() const { return keyframes.empty() ? 0.0 : keyframes.back().t; }
  /// Time after which the motion repeats itself, s: infinite for `once` (and for a motion
  /// of a single keyframe), the duration for `loop`, twice that for `ping-pong`.
  double period() const;
  /// The keyframe-table time that world time t plays (t < 0 plays 0).
  double local_time(double t) const;
  /// The displacement at time t.
  Displacement at(double t) const;
  /// dx/dt, dy/dt, dtheta/dt on the constant-velocity piece that starts at or before t and
  /// ends after it (the right derivative), in world time.
  Displacement rate_at(double t) const;
  /// The world times strictly inside (t0, t1) at which the velocity may change (keyframe
  /// times, and their repeats), sorted. On every interval between consecutive breakpoints
  /// (and t0, t1) the motion has one constant velocity and turn rate.
  std::vector<double> breakpoints(double t0, double t1) const;
  /// Whether the obstacle never leaves its pose at t = 0.
  bool is_static() const;
  /// Maps a point of the file polygon to where it is under displacement d.
  Vec2 apply(const Displacement& d, Vec2 p) const { return rotate(p - pivot, d.dtheta) + pivot + Vec2{d.dx, d.dy}; }
  /// The polygon `file_polygon` at time t.
  Polygon polygon_at(const Polygon& file_polygon, double t) const;
};

/// Kinematic limits of the robot's motion: the simulator's reference motion and the
/// planners' timing both read them (sim block options max_speed, max_accel, max_turn_rate,
/// max_turn_accel; unset ones scale with the robot's radius).
struct MotionLimits {
  double max_speed = 1.0;       ///< m/s
  double max_accel = 2.0;       ///< m/s^2
  double max_turn_rate = 1.5;   ///< rad/s
  double max_turn_accel = 3.0;  ///< rad/s^2
  bool operator==(const MotionLimits&) const = default;
};

}  // namespace freeway
