#pragma once
/// Physics-verified execution of a plan: a Box2D rigid body tracks the plan's
/// time-parameterised reference while every step is validated (contacts, exact
/// geometric clearance, continuity, tracking). Value types only; the record is written
/// out by the caller.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/sim/reference.hpp"

namespace freeway::sim {

/// How the controller drives the body.
enum class ControlMode {
  velocity,  ///< sets linear/angular velocity = reference velocity + gain * pose error
  force      ///< PD force and torque from the body's mass and inertia
};
/// External force applied to the robot's centre of mass every step.
enum class DisturbanceKind {
  none,
  constant,  ///< `disturbance_force` every step
  noise      ///< Gaussian force per axis, std-dev `disturbance_noise`, seeded
};

std::string to_string(ControlMode m);
std::string to_string(DisturbanceKind d);

/// Everything execute() needs besides the scenario and the plan. from_params() reads
/// the scenario's `sim` block names; a default-constructed value uses the fixed defaults
/// shown here (sized for a robot of radius 0.3 m).
struct SimOptions {
  double dt = 1.0 / 120.0;      ///< s, fixed time step
  int velocity_iterations = 8;  ///< Box2D velocity iterations per step
  int position_iterations = 3;  ///< Box2D position iterations per step
  ControlMode control = ControlMode::velocity;
  MotionLimits limits;            ///< reference speed/acceleration limits
  double density = 1.0;           ///< kg/m^2 of the robot's pieces
  double friction = 0.3;          ///< Coulomb friction of the robot's pieces
  double position_gain = 10.0;    ///< 1/s, velocity control: correction per metre of error
  double angle_gain = 10.0;       ///< 1/s, velocity control: correction per radian of error
  double force_bandwidth = 10.0;  ///< rad/s, force control: PD natural frequency (damping 1)
  /// s; the run stops here at the latest. Unset: the reference's duration + 5 s.
  std::optional<double> time_limit;
  double settle_time = 0.25;         ///< s within tolerance after the reference ends to stop
  double position_tolerance = 0.02;  ///< m, goal position tolerance
  double angle_tolerance = 0.02;     ///< rad, goal heading tolerance (ignored for a point)
  /// m, the tracking error a plan's margin must absorb; from_params sets it to
  /// position_tolerance.
  double allowed_tracking_error = 0.02;
  /// m, smallest acceptable geometric clearance. Unset: max(0, plan.margin -
  /// allowed_tracking_error).
  std::optional<double> required_clearance;
  DisturbanceKind disturbance = DisturbanceKind::none;
  Vec2 disturbance_force;          ///< N, for DisturbanceKind::constant
  double disturbance_noise = 0.0;  ///< N, std-dev per axis for DisturbanceKind::noise
  std::uint32_t disturbance_seed = 0;
  double point_robot_radius = 1e-3;  ///< m, the disk simulated for a point robot
  /// false: step the same world with the same controller but skip every check (contacts,
  /// clearance, continuity, tracking) and record no trajectory; for measuring overhead.
  bool validate = true;
  bool record_trajectory = true;  ///< keep one TrajectorySample per step
  /// Keep every moving obstacle's pose after every step (Execution::obstacle_poses).
  bool record_obstacle_poses = false;

  /// Options from a `sim` parameter block (names as in the scenario format: dt, control,
  /// max_speed, max_accel, max_turn_rate, max_turn_accel, density, friction,
  /// required_clearance, time_limit, position_tolerance, angle_tolerance, disturbance,
  /// disturbance_force_x, disturbance_force_y, disturbance_noise, disturbance_seed).
  /// Unset limits and tolerances scale with the robot: k = max(radius, 0.1 m) / 0.3 m
  /// clamped to at most 3; max_speed = k m/s, max_accel = 2k m/s^2, max_turn_rate =
  /// max_speed / (2 max(radius, 0.1 m)) rad/s (the farthest point moves at half the top
  /// speed), max_turn_accel = 2 max_turn_rate rad/s^2, position_tolerance = 0.02k m.
  /// Throws std::invalid_argument on an unknown `control` or `disturbance` value.
  static SimOptions from_params(const ParamMap& params, const Scenario& scenario);
  bool operator==(const SimOptions&) const = default;
};

/// The robot's state after one step.
struct TrajectorySample {
  double t = 0.0;          ///< s
  Pose pose;               ///< body pose (reference point), heading unwrapped
  double clearance = 0.0;  ///< m, exact distance robot-nearest obstacle at this pose
  int contacts = 0;        ///< touching Box2D contacts of the robot after the step
  bool operator==(const TrajectorySample&) const = default;
};

/// The first touching contact reported by Box2D.
struct ContactEvent {
  double t = 0.0;        ///< s (within the step when Box2D's time of impact found it)
  Vec2 point;            ///< world manifold point, m
  std::string obstacle;  ///< obstacle name ("wall-south" etc. for the world bounds)
  bool operator==(const ContactEvent&) const = default;
};

/// Touching contacts with one obstacle.
struct ObstacleContacts {
  std::string obstacle;
  int count = 0;         ///< begin-contact events
  double first_t = 0.0;  ///< s
  bool operator==(const ObstacleContacts&) const = default;
};

/// Where the smallest clearance of the run was measured.
struct ClearanceWitness {
  double t = 0.0;       ///< s
  Vec2 robot_point;     ///< m, on the robot's (core) shape
  Vec2 obstacle_point;  ///< m, on the obstacle
  std::string obstacle;
  bool operator==(const ClearanceWitness&) const = default;
};

/// The closest the robot came to one moving obstacle.
struct ClosestApproach {
  std::string obstacle;
  double distance = 0.0;  ///< m, exact, robot against the obstacle at its pose at `t`
  double t = 0.0;         ///< s
  bool operator==(const ClosestApproach&) const = default;
};

/// A moving obstacle's pose after a step, as displacements from its file pose: the one
/// the commanded velocities lead to (integrated in double precision) and the kinematic
/// body's in Box2D (single precision).
struct ObstaclePose {
  double t = 0.0;  ///< s
  std::string obstacle;
  Displacement commanded;
  Displacement box2d;
  bool operator==(const ObstaclePose&) const = default;
};

/// The record of one execution.
struct Execution {
  std::vector<TrajectorySample> trajectory;  ///< t = 0 and every step after it
  std::string control;                       ///< "velocity" or "force"
  std::string disturbance;                   ///< "none", "constant" or "noise"
  double dt = 0.0;                           ///< s
  std::size_t steps = 0;
  double sim_time = 0.0;            ///< s simulated
  double reference_duration = 0.0;  ///< s
  double time_limit = 0.0;          ///< s
  double skin = 0.0;                ///< m, Box2D's polygon skin (contacts start at 2 skins)
  /// m, the disk simulated for a point robot (clearance is measured from the reference
  /// point); unset for a polygon robot.
  std::optional<double> point_robot_radius;

  int contacts = 0;                                    ///< touching begin-contact events, all obstacles
  std::size_t contact_steps = 0;                       ///< steps in which the robot touched anything
  std::vector<ObstacleContacts> contacts_by_obstacle;  ///< in order of first contact
  std::optional<ContactEvent> first_contact;

  double min_clearance = 0.0;  ///< m, smallest exact clearance over the run
  ClearanceWitness min_clearance_at;
  double required_clearance = 0.0;      ///< m, as applied to the verdict
  double allowed_tracking_error = 0.0;  ///< m

  /// m, largest displacement of any robot point in one step (|dp| + radius |dtheta|).
  double max_step_displacement = 0.0;
  /// m, displacement above which a step's clearance is sampled at interpolated poses:
  /// min(skin, half the narrowest piece).
  double continuity_bound = 0.0;
  std::size_t substepped_steps = 0;  ///< steps whose clearance was sub-sampled

  double max_tracking_error = 0.0;  ///< m, largest |position - reference position|
  double rms_tracking_error = 0.0;  ///< m

  bool reached_goal = false;
  Pose final_pose;                   ///< heading unwrapped
  double goal_position_error = 0.0;  ///< m
  double goal_angle_error = 0.0;     ///< rad, wrapped (0 for a point robot)

  /// Set for a run among moving obstacles or of a timed plan (unset otherwise, and the
  /// run record then has none of the three keys below).
  std::optional<double> waiting_time;  ///< s the reference stands still before the goal
  /// s, the first time after which the robot stays within the goal tolerances to the end
  /// of the run; unset when it did not reach the goal (or `waiting_time` is unset).
  std::optional<double> time_to_goal;
  std::vector<ClosestApproach> closest_approach;  ///< one per moving obstacle, in file order
  std::vector<ObstaclePose> obstacle_poses;       ///< with SimOptions::record_obstacle_poses

  bool pass = false;
  std::string verdict;               ///< "pass" or "fail"
  std::vector<std::string> reasons;  ///< why it failed, human-readable; empty on a pass
  std::vector<std::string> notes;    ///< modelling notes (e.g. the point robot's disk)
  bool operator==(const Execution&) const = default;
};

/// Runs the plan's waypoints and motions in Box2D and validates every step (the plan's
/// status is not consulted; its margin sets the default required clearance). A timed plan
/// runs on its schedule (Reference's timed constructor). Moving obstacles are kinematic
/// bodies that follow their keyframes; contacts with them are reported like any other and
/// the clearance is measured against them at their pose at each instant.
/// Deterministic: the same inputs give the same record. Throws std::invalid_argument
/// when the plan has no waypoints, when motions and waypoints do not match, when the
/// options are out of range (dt, limits), or when the scenario cannot be simulated (a
/// piece Box2D would reject).
Execution execute(const Scenario& scenario, const Plan& plan, const SimOptions& options);

}  // namespace freeway::sim
