// The "ep" planner: options, the process-wide preprocessing cache and the Plan.

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/planner/cspace/clearance.hpp"
#include "freeway/planner/cspace/space_cache.hpp"
#include "freeway/planner/ep/ep.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {
namespace detail {
namespace {

/// Everything an EpSpace depends on, compared exactly.
struct EpCacheKey {
  Box bounds;
  std::vector<Polygon> obstacles;
  Polygon robot;
  EpMode mode = EpMode::rotate_anywhere;
  double margin = 0, arc_tolerance = 0, theta = 0;
  bool operator==(const EpCacheKey&) const = default;
};

EpCacheKey ep_key_of(const Scenario& s, EpMode mode, double margin, double arc_tolerance, double theta) {
  EpCacheKey k;
  k.bounds = s.bounds;
  for (const Obstacle& o : s.obstacles) k.obstacles.push_back(o.polygon);
  k.robot = s.robot.polygon;
  k.mode = mode;
  k.margin = margin;
  k.arc_tolerance = arc_tolerance;
  k.theta = mode == EpMode::fixed ? theta : 0.0;
  return k;
}

/// The last space built (process-wide).
SpaceCache<EpCacheKey, const EpSpace> ep_cache;

std::shared_ptr<const EpSpace> ep_space_for(const Scenario& s, EpMode mode, double margin, double arc_tolerance,
                                            double theta) {
  return ep_cache.get(ep_key_of(s, mode, margin, arc_tolerance, theta),
                      [&] { return std::make_shared<const EpSpace>(s, mode, margin, arc_tolerance, theta); });
}

EpObjective parse_objective(const std::string& s) {
  if (s == "max-clearance") return EpObjective::max_clearance;
  if (s == "weighted") return EpObjective::weighted;
  return EpObjective::shortest;
}

}  // namespace
}  // namespace detail

Plan EpPlanner::plan(const Scenario& s, const ParamMap& options) {
  if (s.has_moving_obstacles()) {
    return plan_in_time(s, options, [this](const Scenario& w, const ParamMap& o) { return plan(w, o); });
  }
  Plan plan;
  plan.scenario = s.name;
  plan.method = "ep";
  const SearchAlgorithm algorithm =
      parse_search(param_string(options, "search", "astar")).value_or(SearchAlgorithm::astar);
  plan.search = std::string(to_string(algorithm));
  const double margin = std::max(0.0, param_number(options, "margin", 0.0));
  const double tol = param_number(options, "arc_tolerance", 1e-3);
  const double arc_tolerance = tol > 0 && std::isfinite(tol) ? tol : 1e-3;
  const EpMode mode =
      param_string(options, "mode", "rotate-anywhere") == "fixed" ? EpMode::fixed : EpMode::rotate_anywhere;
  EpQueryOptions q;
  q.objective = detail::parse_objective(param_string(options, "objective", "shortest"));
  q.search = algorithm;
  q.clearance_weight = std::max(0.0, param_number(options, "clearance_weight", 1.0));
  const bool geometry = param_bool(options, "geometry", false);
  plan.margin = margin;
  const double theta = s.start.theta;
  const double rotation_weight = effective_rotation_weight(s, param_number(options, "rotation_weight", -1.0));

  const std::shared_ptr<const EpSpace> space = detail::ep_space_for(s, mode, margin, arc_tolerance, theta);
  const EpQueryResult r = space->query(s.start.position(), s.goal.position(), q);
  plan.status = r.status;
  plan.message = r.message;
  plan.stats.preprocess_ms = space->preprocess_ms();
  plan.stats.query_ms = r.query_ms;
  plan.stats.nodes = space->graph().nodes().size();
  plan.stats.edges = space->graph().edges().size();
  plan.stats.expanded = r.expanded;
  if (r.status == PlanStatus::found) {
    for (const Vec2& p : r.path) plan.waypoints.push_back({p.x, p.y, theta});
    plan.motions.assign(plan.waypoints.size() - 1, Motion::translate);
    // The graph is built on an integer grid (space->graph().unit() m): an obstacle thinner
    // than that vanishes from the Voronoi input, and a route could cross it. The exact
    // check of the translations has the last word (1e-9 m: a touching route's rounding).
    const MotionCheck exact = check_motion(s, plan.waypoints, plan.motions);
    if (!exact.collision_free && exact.penetration > 1e-9) {
      std::ostringstream os;
      os << "the route on the equidistant-path graph enters obstacle \"" << exact.collision_obstacle << "\" by "
         << exact.penetration << " m: obstacles thinner than the graph's grid (" << space->graph().unit()
         << " m) are not resolved";
      plan.status = PlanStatus::no_path;
      plan.message = os.str();
      plan.waypoints.clear();
      plan.motions.clear();
    }
  }
  if (plan.found()) {
    double s_along = 0;
    for (std::size_t i = 0; i < r.path.size(); ++i) {
      if (i > 0) s_along += distance(r.path[i - 1], r.path[i]);
      plan.clearance_profile.push_back({s_along, r.clearance[i]});
    }
    double clearance = space->translation_clearance(plan.waypoints);
    if (s.goal.theta != theta) {
      if (mode == EpMode::rotate_anywhere) {
        // Turning in place at the goal: the robot stays inside the disk of its radius
        // around the reference point, whose clearance is at least radius + margin.
        plan.waypoints.push_back({s.goal.x, s.goal.y, s.goal.theta});
        plan.motions.push_back(Motion::rotate);
        plan.clearance_profile.push_back({s_along, r.clearance.back()});
        clearance = std::min(clearance, std::max(0.0, space->clearance(s.goal.position()) - s.robot.radius()));
      } else {
        plan.message = "fixed orientation: the goal orientation is not honoured";
      }
    }
    // A turn costs what the cso and sampling planners charge for it, so lengths compare.
    plan.length = motion_cost(plan.waypoints, plan.motions, rotation_weight);
    if (std::isfinite(clearance)) plan.min_clearance = clearance;
  }
  if (geometry) {
    PlanGeometry g;
    g.ep_graph = space->graph().drawable();
    g.roadmap = r.connections;
    plan.geometry = std::move(g);
  }
  return plan;
}

PlannerInfo ep_planner_info() {
  PlannerInfo info;
  info.name = "ep";
  info.summary =
      "equidistant paths (\"freeways\"): routes along the generalised Voronoi diagram of the obstacles and walls, "
      "pruned below robot radius + margin so the robot may turn anywhere on it; shortest, max-clearance or "
      "clearance-weighted";
  info.params = declared_params(info.name, {"objective", "search", "margin", "clearance_weight", "arc_tolerance",
                                            "mode", "rotation_weight", "geometry", "moving"});
  info.make = [] { return std::make_unique<EpPlanner>(); };
  return info;
}

}  // namespace freeway::planner
