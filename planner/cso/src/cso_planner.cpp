#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "freeway/core/clearance.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {
namespace detail {
namespace {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace
}  // namespace detail

Plan CsoPlanner::plan(const Scenario& s, const ParamMap& options) {
  if (s.has_moving_obstacles()) {
    return plan_in_time(s, options, [this](const Scenario& w, const ParamMap& o) { return plan(w, o); });
  }
  Plan plan;
  plan.scenario = s.name;
  plan.method = "cso";
  const std::string search_name = param_string(options, "search", "astar");
  const SearchAlgorithm algorithm = parse_search(search_name).value_or(SearchAlgorithm::astar);
  plan.search = std::string(to_string(algorithm));
  const double margin = std::max(0.0, param_number(options, "margin", 0.0));
  const double alt = param_number(options, "alternatives", 0.0);
  const std::size_t alternatives = alt > 0 ? static_cast<std::size_t>(alt) : 0;
  const bool geometry = param_bool(options, "geometry", false);
  plan.margin = margin;
  const double theta = s.start.theta;
  if (param_bool(options, "rotation", true)) {
    Se2Options o;
    o.margin = margin;
    o.theta_slices = static_cast<std::size_t>(std::max(1.0, param_number(options, "theta_slices", 32.0)));
    o.rotation_weight = param_number(options, "rotation_weight", -1.0);
    o.search = algorithm;
    o.alternatives = alternatives;
    o.geometry = geometry;
    return plan_se2(s, o);
  }

  // Translation only: the goal orientation must be the start's.
  if (std::remainder(s.goal.theta - theta, 2.0 * M_PI) != 0.0) {
    const auto t0 = detail::Clock::now();
    const std::shared_ptr<const CsoSpace> space = shared_space(s, theta, margin);
    plan.stats.preprocess_ms = space->preprocess_ms();
    if (!space->region().is_free(s.start.position())) {
      plan.status = PlanStatus::invalid_start;
      plan.message = "the robot at the start overlaps an obstacle or leaves the world bounds";
    } else if (!c_obstacle_region(s, s.goal.theta, margin).is_free(s.goal.position())) {
      plan.status = PlanStatus::invalid_goal;
      plan.message = "the robot at the goal overlaps an obstacle or leaves the world bounds";
    } else {
      plan.status = PlanStatus::no_path;
      plan.message =
          "the goal orientation differs from the start's and translation alone cannot turn the robot "
          "(rotation is off)";
    }
    plan.stats.query_ms = detail::ms_since(t0);
    return plan;
  }

  const std::shared_ptr<const CsoSpace> space = shared_space(s, theta, margin);
  const CsoQueryResult q = space->query(s.start.position(), s.goal.position(), algorithm, alternatives);
  plan.status = q.status;
  plan.stats.preprocess_ms = space->preprocess_ms();
  plan.stats.query_ms = q.query_ms;
  plan.stats.nodes = space->roadmap().node_count();
  plan.stats.edges = space->roadmap().edge_count();
  plan.stats.expanded = q.expanded;
  switch (q.status) {
    case PlanStatus::invalid_start:
      plan.message = "the robot at the start overlaps an obstacle or leaves the world bounds";
      break;
    case PlanStatus::invalid_goal:
      plan.message = "the robot at the goal overlaps an obstacle or leaves the world bounds";
      break;
    case PlanStatus::no_path:
      plan.message = "the goal cannot be reached from the start at this orientation";
      break;
    default:
      break;
  }
  if (q.status == PlanStatus::found) {
    for (const Vec2& p : q.path) plan.waypoints.push_back({p.x, p.y, theta});
    plan.motions.assign(plan.waypoints.size() - 1, Motion::translate);
    plan.length = path_length(plan.waypoints);
    plan.min_clearance = path_clearance(s, plan.waypoints);
    for (const auto& route : q.alternatives) {
      std::vector<Pose> poses;
      for (const Vec2& p : route) poses.push_back({p.x, p.y, theta});
      plan.alternatives.push_back(std::move(poses));
    }
    plan.waypoints.back().theta = s.goal.theta;  // the same heading, as the goal writes it
  }
  if (geometry) {
    PlanGeometry g;
    g.cso = space->region().rings;
    g.roadmap = space->roadmap().edge_segments();
    g.roadmap.insert(g.roadmap.end(), q.connections.begin(), q.connections.end());
    plan.geometry = std::move(g);
  }
  return plan;
}

PlannerInfo cso_planner_info() {
  PlannerInfo info;
  info.name = "cso";
  info.summary =
      "C-obstacles (Minkowski sums with the reflected robot) and exact shortest paths on the "
      "reduced visibility graph; with rotation, K orientation slices joined by checked rotations in place";
  info.params = declared_params(info.name, {"search", "margin", "alternatives", "geometry", "rotation", "theta_slices",
                                            "rotation_weight", "moving"});
  info.make = [] { return std::make_unique<CsoPlanner>(); };
  return info;
}

}  // namespace freeway::planner
