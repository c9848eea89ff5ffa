#pragma once
/// The in-memory scenario: a world, a robot and a query. Plain values, validated by
/// the scenarios module's loader before they reach a planner, simulator or renderer.

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/moving.hpp"
#include "freeway/core/polygon.hpp"

namespace freeway {

/// A named option value as written in a scenario's `planner`, `sim` or `render` block.
using ParamValue = std::variant<bool, double, std::string>;
/// Options by name; stages read the names they declare and ignore none silently
/// (the loader rejects unknown names).
using ParamMap = std::map<std::string, ParamValue>;

/// A number option, or `fallback` when absent or not a number.
double param_number(const ParamMap& m, const std::string& key, double fallback);
/// A string option, or `fallback` when absent or not a string.
std::string param_string(const ParamMap& m, const std::string& key, const std::string& fallback);
/// A boolean option, or `fallback` when absent or not a boolean.
bool param_bool(const ParamMap& m, const std::string& key, bool fallback);

/// A static obstacle: a simple polygon (normalised counter-clockwise) and its convex
/// pieces (each at most 8 vertices, as Box2D needs).
struct Obstacle {
  std::string name;
  Polygon polygon;
  std::vector<Polygon> pieces;
  /// The loader made the name up ("obstacle-3", "map-12"): pictures leave it out.
  bool generated_name = false;
  /// Set for a moving obstacle; `polygon` and `pieces` are then its file pose.
  std::optional<ObstacleMotion> motion = std::nullopt;

  bool moves() const { return motion.has_value() && !motion->is_static(); }
  /// The polygon at time t (the file polygon for a static obstacle).
  Polygon polygon_at(double t) const { return motion ? motion->polygon_at(polygon, t) : polygon; }
  /// The convex pieces at time t.
  std::vector<Polygon> pieces_at(double t) const;
};

/// The robot: a simple polygon in its own frame at theta = 0 with the reference point at
/// the origin (the origin need not be inside). An empty polygon is a point robot.
struct Robot {
  Polygon polygon;
  std::vector<Polygon> pieces;

  bool is_point() const { return polygon.vertices.empty(); }
  /// Largest distance from the reference point to the robot, metres (0 for a point).
  double radius() const;
};

/// Expected outcomes that tests and sweeps check against. Every field is optional.
struct Expectation {
  std::optional<std::string> status;    ///< planner status, e.g. "found" or "no_path"
  std::optional<double> length;         ///< path length, metres
  double tol = 1e-6;                    ///< absolute tolerance on `length` (metres) and `arrival_time` (s)
  std::optional<double> min_clearance;  ///< expected lower bound of the path clearance
  std::optional<std::string> verdict;   ///< execution verdict, "pass" or "fail"
  /// Arrival time of a timed plan at the goal (plan.times.back()), s.
  std::optional<double> arrival_time;
  /// Per-method overrides, e.g. {"grid": {...}}: one level deep.
  std::map<std::string, Expectation> methods;

  /// The expectation for a method: its override where it has one, else this one.
  const Expectation& for_method(const std::string& method) const;
};

/// A MovingAI grid whose blocked cells are added to the obstacles.
struct GridMapRef {
  std::string path;   ///< as resolved by the loader (relative to the scenario's folder)
  double cell = 1.0;  ///< cell size, metres
};

struct Scenario {
  std::string name;
  std::string source;  ///< the file it was read from ("" when built in memory)
  Box bounds;
  Robot robot;
  std::vector<Obstacle> obstacles;
  Pose start;
  Pose goal;
  std::optional<GridMapRef> map;
  ParamMap planner;
  ParamMap sim;
  ParamMap render;
  Expectation expect;

  std::size_t vertex_count() const;
  /// Whether any obstacle moves.
  bool has_moving_obstacles() const;
};

/// The robot's size factor k = min(max(r, 0.1 m) / 0.3 m, 3) for its radius r (0 for a
/// point): the unset kinematic limits and tolerances scale with it.
double robot_scale(const Robot& robot);

/// The robot's kinematic limits from a sim block (max_speed, max_accel, max_turn_rate,
/// max_turn_accel), the unset ones scaled by robot_scale(): planners time their plans
/// within them and the simulator drives the robot within them.
MotionLimits motion_limits(const ParamMap& sim, const Robot& robot);

/// Fills `pieces` of the robot and every obstacle from their polygons (normalising
/// them). Call after building a Scenario by hand; the loader does it itself.
void finalize(Scenario& s);

}  // namespace freeway
