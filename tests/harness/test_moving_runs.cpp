// Moving obstacles end to end: the bundled moving scenarios and seeded random moving worlds
// (the traffic and doors generators), planned in time by cso, ep and grid, checked by the
// exact space-time check and by brute force (time sampled finely, the robot placed by the
// plan, the obstacles by their motion), and executed in Box2D, where they must pass.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "freeway/core/distance.hpp"
#include "freeway/core/moving_check.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/sim/execute.hpp"

using namespace freeway;

namespace {

Plan plan_with(const Scenario& s, const std::string& method, const ParamMap& extra = {}) {
  const planner::PlannerInfo* info = planner::find_planner(method);
  EXPECT_NE(info, nullptr) << method;
  if (!info) return {};
  return planner::run_planner(*info, s, planner::resolve_options(*info, s.planner, extra));
}

/// The robot's pose at time t of a timed plan: linear in time between waypoints, the
/// heading by the shortest signed turn.
Pose pose_at(const Plan& p, double t) {
  if (t <= p.times.front()) return p.waypoints.front();
  for (std::size_t i = 0; i + 1 < p.times.size(); ++i) {
    if (t > p.times[i + 1]) continue;
    const double h = p.times[i + 1] - p.times[i];
    const double f = h > 0 ? (t - p.times[i]) / h : 1.0;
    const Pose &a = p.waypoints[i], &b = p.waypoints[i + 1];
    return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * wrap_angle(b.theta - a.theta)};
  }
  return p.waypoints.back();
}

/// The smallest distance between the robot placed by the plan and the moving obstacles,
/// sampled every `step` seconds and at every waypoint time.
double sampled_clearance(const Scenario& s, const Plan& p, double step) {
  std::vector<double> times(p.times.begin(), p.times.end());
  for (double t = 0; t < p.times.back(); t += step) times.push_back(t);
  double best = std::numeric_limits<double>::infinity();
  for (double t : times) {
    const Pose pose = pose_at(p, t);
    for (const Obstacle& o : s.obstacles) {
      if (!o.moves()) continue;
      for (const Polygon& op : o.pieces_at(t))
        for (const Polygon& rp : s.robot.pieces) {
          Polygon placed = rp;
          for (Vec2& v : placed.vertices) v = pose.apply(v);
          best = std::min(best, convex_distance(placed, op).distance);
        }
    }
  }
  return best;
}

/// Everything a found timed plan must satisfy; returns the Box2D verdict.
std::string verify(const Scenario& s, const Plan& p, const std::string& what) {
  EXPECT_TRUE(p.timed()) << what;
  if (!p.timed()) return "";
  EXPECT_EQ(p.times.size(), p.waypoints.size()) << what;
  const MotionLimits limits = motion_limits(s.sim, s.robot);
  EXPECT_TRUE(check_schedule(p.waypoints, p.times, limits).within_limits) << what;
  const TimedMotionCheck c = check_timed_motion(s, p.waypoints, p.times);
  EXPECT_TRUE(c.collision_free) << what;
  for (const auto& a : c.closest) EXPECT_GE(a.distance, p.margin - 1e-6) << what << " " << a.obstacle;
  EXPECT_GE(sampled_clearance(s, p, 2e-3), p.margin - 1e-6) << what;
  const sim::Execution ex = sim::execute(s, p, sim::SimOptions::from_params(s.sim, s));
  EXPECT_EQ(ex.verdict, "pass") << what << (ex.reasons.empty() ? "" : ": " + ex.reasons[0]);
  if (ex.time_to_goal) {
    EXPECT_NEAR(*ex.time_to_goal, p.times.back(), 0.25) << what;
  }
  return ex.verdict;
}

}  // namespace

TEST(MovingRuns, BundledScenariosMeetTheirExpectationsAndPassInBox2D) {
  int files = 0, passed = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(FREEWAY_SCENARIO_DIR) + "/moving")) {
    if (e.path().extension() != ".json") continue;
    ++files;
    const Scenario s = scenarios::load_scenario(e.path().string());
    for (const std::string method : {"cso", "ep", "grid"}) {
      const std::string what = s.name + " " + method;
      const Plan p = plan_with(s, method);
      const Expectation& x = s.expect.for_method(method);
      if (x.status) {
        EXPECT_EQ(std::string(to_string(p.status)), *x.status) << what << ": " << p.message;
      }
      if (!p.found()) {
        EXPECT_FALSE(p.message.empty()) << what;
        continue;
      }
      if (x.arrival_time) {
        EXPECT_NEAR(p.times.back(), *x.arrival_time, x.tol) << what;
      }
      if (verify(s, p, what) == "pass") ++passed;
    }
  }
  EXPECT_GE(files, 3);
  EXPECT_GE(passed, 7);
}

TEST(MovingRuns, RandomMovingWorldsArePlannedSafelyAndPassInBox2D) {
  int found = 0, tried = 0;
  for (const std::string generator : {"traffic", "doors"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const ParamMap params = generator == "traffic" ? ParamMap{{"obstacles", 3.0}, {"width", 12.0}}
                                                     : ParamMap{{"doors", 2.0}, {"width", 10.0}};
      const Scenario s = scenarios::generate(generator, params, seed).scenario;
      for (const std::string method : {"cso", "grid"}) {
        ++tried;
        const Plan p = plan_with(s, method, {{"margin", 0.05}});
        const std::string what = generator + " seed " + std::to_string(seed) + " " + method;
        if (!p.found()) {
          EXPECT_FALSE(p.message.empty()) << what;
          continue;
        }
        if (verify(s, p, what) == "pass") ++found;
      }
    }
  }
  EXPECT_GE(found, tried / 2) << "of " << tried;
}
