// Timing a path past the moving obstacles, and planning in time for the static planners.

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "freeway/core/clearance.hpp"
#include "freeway/core/moving_check.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {

namespace {

std::string seconds(double t) {
  std::ostringstream os;
  os.precision(4);
  os << t << " s";
  return os.str();
}

std::string where(Vec2 p) {
  std::ostringstream os;
  os.precision(4);
  os << "(" << p.x << ", " << p.y << ")";
  return os.str();
}

}  // namespace

TimingResult time_path(const Scenario& scenario, const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                       const TimingOptions& options) {
  TimingResult out;
  if (waypoints.empty()) {
    out.message = "no path to time";
    return out;
  }
  if (auto name = moving_obstacle_at_start(scenario, waypoints.front(), options.margin)) {
    out.status = PlanStatus::invalid_start;
    out.message = "the robot at the start is within the margin of the moving obstacle \"" + *name + "\" at t = 0";
    return out;
  }
  const std::vector<double> progress = path_progress(waypoints, motions, options.limits);
  const double length = progress.back();
  const double horizon = options.horizon > 0 ? options.horizon : default_horizon(scenario, length);
  const std::vector<ForbiddenRegion> regions =
      forbidden_regions(scenario, waypoints, motions, progress, options, horizon);
  out.regions = regions.size();
  const Schedule schedule = fastest_schedule(regions, length, horizon);
  out.nodes = schedule.nodes;
  if (!schedule.found) {
    std::ostringstream os;
    os << "no schedule along the path passes the moving obstacles within " << seconds(horizon);
    if (schedule.blocking) {
      const Pose at = pose_at_progress(waypoints, progress, schedule.reach);
      os << ": \"" << scenario.obstacles[*schedule.blocking].name << "\" blocks it at " << where(at.position())
         << " from t = " << seconds(schedule.blocked_from) << " to "
         << (schedule.blocked_until >= horizon ? "the horizon" : "t = " + seconds(schedule.blocked_until));
    }
    out.message = os.str();
    return out;
  }
  out.status = PlanStatus::found;
  out.arrival = schedule.arrival;
  out.path = apply_schedule(waypoints, motions, progress, schedule.points);
  return out;
}

Plan plan_in_time(const Scenario& scenario, const ParamMap& options, const StaticPlanner& static_planner) {
  if (!scenario.has_moving_obstacles()) return static_planner(scenario, options);
  if (param_string(options, "moving", "plan") == "ignore") return static_planner(world_at(scenario, 0.0), options);

  Plan plan = static_planner(static_world(scenario), options);
  if (plan.status == PlanStatus::invalid_start || plan.status == PlanStatus::timeout) return plan;
  const auto t0 = std::chrono::steady_clock::now();
  TimingOptions o;
  o.margin = plan.margin;
  o.limits = motion_limits(scenario.sim, scenario.robot);
  if (auto name = moving_obstacle_at_start(scenario, scenario.start, o.margin)) {
    plan.status = PlanStatus::invalid_start;
    plan.message = "the robot at the start is within the margin of the moving obstacle \"" + *name + "\" at t = 0";
    plan.waypoints.clear();
    plan.motions.clear();
    plan.alternatives.clear();
    plan.length = 0.0;
    plan.min_clearance.reset();
    return plan;
  }
  if (!plan.found()) return plan;

  // The routes in order: the best, then its alternatives.
  std::vector<std::pair<std::vector<Pose>, std::vector<Motion>>> routes;
  routes.emplace_back(plan.waypoints, plan.motions);
  for (const auto& r : plan.alternatives) routes.emplace_back(r, motions_of_route(r));
  const double best_translation = path_length(plan.waypoints);
  double best_turn = 0.0;
  for (std::size_t i = 0; i + 1 < plan.waypoints.size(); ++i)
    if (plan.motions[i] != Motion::translate)  // rotate and translate_rotate turn (and are costed for it)
      best_turn += std::abs(wrap_angle(plan.waypoints[i + 1].theta - plan.waypoints[i].theta));
  const double rotation_weight = best_turn > 0 ? (plan.length - best_translation) / best_turn : 0.0;

  std::string reasons;
  for (std::size_t k = 0; k < routes.size(); ++k) {
    const TimingResult r = time_path(scenario, routes[k].first, routes[k].second, o);
    if (r.status == PlanStatus::found) {
      if (k > 0) {
        plan.length = motion_cost(routes[k].first, routes[k].second, rotation_weight);
        plan.min_clearance = path_clearance(static_world(scenario), routes[k].first);
      }
      plan.waypoints = r.path.waypoints;
      plan.motions = r.path.motions;
      plan.times = r.path.times;
      // The plan's clearance is the smaller of the static path's and the closest approach
      // to each moving obstacle along the schedule (the space-time check's).
      try {
        const TimedMotionCheck c = check_timed_motion(scenario, plan.waypoints, plan.times);
        for (const ClosestApproach& a : c.closest)
          if (!plan.min_clearance || a.distance < *plan.min_clearance) plan.min_clearance = a.distance;
      } catch (const std::invalid_argument&) {
        // Motions too fine to check piece by piece: the static path's clearance stays.
      }
      plan.stats.query_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      return plan;
    }
    if (!reasons.empty()) reasons += "; ";
    reasons += (routes.size() > 1 ? "route " + std::to_string(k + 1) + ": " : std::string()) + r.message;
  }
  plan.status = PlanStatus::no_path;
  plan.message = "the path" + std::string(routes.size() > 1 ? "s" : "") + " among the static obstacles cannot be " +
                 "timed past the moving ones (" + reasons + ")";
  plan.waypoints.clear();
  plan.motions.clear();
  plan.alternatives.clear();
  plan.length = 0.0;
  plan.min_clearance.reset();
  plan.stats.query_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace freeway::planner
