#pragma once
/// The planner's answer: a status and, when found, a piecewise motion.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"

namespace freeway {

/// Expected outcomes of a planning request (not exceptions).
enum class PlanStatus { found, no_path, invalid_start, invalid_goal, timeout };

std::string_view to_string(PlanStatus s);
std::optional<PlanStatus> parse_plan_status(std::string_view s);

/// How the robot moves from one waypoint to the next: `translate` at a fixed heading,
/// `rotate` in place, or `translate_rotate` ("translate-rotate") along the straight
/// segment while turning, position and heading moving together at constant rates (the
/// heading by the shortest signed turn, |turn| < π). Every motion turns by the shortest
/// signed angle between its waypoints' headings and moves its position in proportion;
/// the type says which of the two a planner meant to change.
enum class Motion { translate, rotate, translate_rotate };
std::string_view to_string(Motion m);
std::optional<Motion> parse_motion(std::string_view s);
/// The motion names, quoted and comma separated (`"translate", "rotate", ...`), for messages.
std::string motion_names();

struct PlanStats {
  double preprocess_ms = 0.0;  ///< building C-obstacles and roadmap (once per world)
  double query_ms = 0.0;       ///< connecting start/goal and searching
  std::size_t nodes = 0;       ///< roadmap nodes
  std::size_t edges = 0;       ///< roadmap edges
  std::size_t expanded = 0;    ///< nodes expanded by the search
};

/// One edge of an equidistant-path (generalised Voronoi) graph, for drawing and reports.
struct EpEdge {
  std::vector<Vec2> points;  ///< polyline from one junction to the other (arcs sampled)
  std::string type;          ///< "edge-edge", "vertex-vertex" or "vertex-edge" (parabolic)
  double min_clearance = 0;  ///< smallest clearance along the edge, metres
};

/// Shapes a renderer may draw: C-obstacles and the roadmap the planner searched.
struct PlanGeometry {
  std::vector<Polygon> cso;                    ///< C-obstacle region outlines
  std::vector<std::pair<Vec2, Vec2>> roadmap;  ///< roadmap edges
  std::vector<EpEdge> ep_graph;                ///< equidistant-path graph (EP planner)
};

struct Plan {
  std::string scenario;
  std::string method;
  std::string search;
  PlanStatus status = PlanStatus::no_path;
  std::string message;  ///< human-readable detail for a non-found status
  double length = 0.0;  ///< translation length (+ weighted rotation), metres
  std::vector<Pose> waypoints;
  std::vector<Motion> motions;  ///< motions[i] goes from waypoints[i] to waypoints[i+1]
  /// A timed plan's schedule: times[i] (s from the start, non-decreasing) is when the robot
  /// is at waypoints[i]; between two waypoints it moves at constant velocity (and turn
  /// rate). A repeated pose at a later time is a wait. Empty: untimed (the executor picks
  /// the timing).
  std::vector<double> times;
  double margin = 0.0;                  ///< safety margin the plan was made with, metres
  std::optional<double> min_clearance;  ///< smallest robot–obstacle distance along the path
  PlanStats stats;
  std::vector<std::vector<Pose>> alternatives;  ///< further routes, best first
  std::optional<PlanGeometry> geometry;
  /// Clearance along the path: pairs (arc length s, clearance R), metres (EP planner).
  std::vector<std::pair<double, double>> clearance_profile;
  /// Freeman chain code of a grid path (0 = +x, counter-clockwise in 45 degree steps).
  std::optional<std::string> chain_code;
  std::optional<std::size_t> cells;  ///< pixel (cell) count of a grid path

  bool found() const { return status == PlanStatus::found; }
  bool timed() const { return !times.empty(); }
};

/// Sum of the Euclidean lengths of the translations of a waypoint list, metres.
double path_length(const std::vector<Pose>& waypoints);

/// Cost of a motion, metres: the length of its translations plus rotation_weight (metres
/// per radian) times each rotation's turn, taken the shorter way round as it is executed;
/// a translate_rotate step costs both (its length plus rotation_weight times its turn).
/// Steps beyond `motions` are translations (a plan without motions translates only).
double motion_cost(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions, double rotation_weight);

}  // namespace freeway
