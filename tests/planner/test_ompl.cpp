// The OMPL baselines (built with FREEWAY_WITH_OMPL): each wrapped planner solves the
// open-space and piano-mover scenarios within its time limit, and its plans pass the exact
// continuous motion check; statuses, costs, seeds and console output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

const std::vector<std::string> kMethods = {"ompl-rrtconnect", "ompl-rrtstar", "ompl-prmstar", "ompl-bitstar"};

fw::Scenario bundled(const std::string& name) {
  return fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json");
}

bool declares(const fp::PlannerInfo& info, const std::string& param) {
  for (const fp::ParamSpec& p : info.params) {
    if (p.name == param) return true;
  }
  return false;
}

fw::Plan plan_with(const std::string& method, const fw::Scenario& s, fw::ParamMap overrides = {}) {
  const fp::PlannerInfo* info = fp::find_planner(method);
  if (!info) throw std::runtime_error("no planner " + method);
  return info->make()->plan(s, fp::resolve_options(*info, s.planner, overrides));
}

/// Generous limits (the tests never depend on the machine's speed), and the optimizing
/// planners stop at their first solution.
fw::ParamMap quick(const std::string& method) {
  fw::ParamMap o{{"time_limit", 10.0}};
  if (declares(*fp::find_planner(method), "first_solution")) o["first_solution"] = true;
  return o;
}

double wrap(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

/// The plan is made of pure motions from the start to the goal, its length is the
/// translation plus the weighted rotation, and the exact check accepts it with at least
/// the margin (a graze of 1e-9 m tolerated).
void expect_sound(const fw::Plan& p, const fw::Scenario& s, double w, const std::string& what) {
  ASSERT_EQ(p.status, fw::PlanStatus::found) << what << ": " << p.message;
  ASSERT_GE(p.waypoints.size(), 2u) << what;
  ASSERT_EQ(p.motions.size() + 1, p.waypoints.size()) << what;
  EXPECT_EQ(p.waypoints.front(), s.start) << what;
  EXPECT_EQ(p.waypoints.back().position(), s.goal.position()) << what;
  EXPECT_NEAR(wrap(p.waypoints.back().theta - s.goal.theta), 0.0, 1e-12) << what;
  double translation = 0.0, rotation = 0.0;
  for (std::size_t i = 0; i < p.motions.size(); ++i) {
    const fw::Pose& a = p.waypoints[i];
    const fw::Pose& b = p.waypoints[i + 1];
    if (p.motions[i] == fw::Motion::translate) {
      EXPECT_EQ(a.theta, b.theta) << what << " motion " << i;
      translation += fw::distance(a.position(), b.position());
    } else {
      EXPECT_EQ(a.position(), b.position()) << what << " motion " << i;
      EXPECT_LE(std::abs(b.theta - a.theta), M_PI) << what << " motion " << i;
      rotation += std::abs(b.theta - a.theta);
    }
  }
  EXPECT_NEAR(p.length, translation + w * rotation, 1e-9) << what;
  const fw::MotionCheck c = fw::check_motion(s, p.waypoints, p.motions);
  EXPECT_TRUE(c.collision_free || c.penetration <= 1e-9)
      << what << ": motion " << c.collision_segment.value_or(0) << " enters " << c.collision_obstacle << " by "
      << c.penetration;
  ASSERT_TRUE(p.min_clearance.has_value()) << what;
  EXPECT_EQ(*p.min_clearance, c.min_clearance) << what;
  EXPECT_GE(c.min_clearance, p.margin - 1e-9) << what;
}

}  // namespace

TEST(OmplPlanners, AreRegisteredWithTheirParameters) {
  for (const std::string& m : kMethods) {
    const fp::PlannerInfo* info = fp::find_planner(m);
    ASSERT_NE(info, nullptr) << m;
    EXPECT_FALSE(info->summary.empty()) << m;
    for (const char* p : {"time_limit", "seed", "margin", "rotation_weight", "simplify", "iterations", "geometry"}) {
      EXPECT_TRUE(declares(*info, p)) << m << " " << p;
    }
    const fw::ParamMap o = fp::resolve_options(*info, {}, {});
    EXPECT_EQ(std::get<double>(o.at("time_limit")), 1.0) << m;
    EXPECT_EQ(std::get<double>(o.at("seed")), 1.0) << m;
    EXPECT_THROW(fp::resolve_options(*info, {}, {{"seed", -1.0}}), std::invalid_argument) << m;
    EXPECT_NO_THROW(fp::resolve_options(*info, {}, {{"seed", 0.0}})) << m;  // a sweep's first seed
    EXPECT_THROW(fp::resolve_options(*info, {}, {{"time_limit", 0.0}}), std::invalid_argument) << m;
  }
  EXPECT_FALSE(declares(*fp::find_planner("ompl-rrtconnect"), "first_solution"));
}

TEST(OmplPlanners, EachSolvesOpenSpaceAndPianoMoverWithSoundPlans) {
  for (const std::string name : {"open-space", "piano-mover"}) {
    const fw::Scenario s = bundled(name);
    for (const std::string& m : kMethods) {
      const fw::Plan p = plan_with(m, s, quick(m));
      EXPECT_EQ(p.method, m);
      expect_sound(p, s, s.robot.radius(), m + " on " + name);
      if (name == "piano-mover") {
        // The corridor's vertical leg cannot be entered lengthwise without turning.
        EXPECT_TRUE(std::find(p.motions.begin(), p.motions.end(), fw::Motion::rotate) != p.motions.end()) << m;
        EXPECT_EQ(p.margin, 0.05) << m;  // the scenario's planner.margin
      } else {
        EXPECT_NEAR(p.length, fw::distance(s.start.position(), s.goal.position()), 1e-9) << m;
      }
    }
  }
}

TEST(OmplPlanners, DefaultsRefineForOneSecond) {
  // Open space: the first solution comes at once (goal bias), then RRT* refines for its
  // default 1 s and answers with what it has.
  const fw::Scenario s = bundled("open-space");
  const fw::Plan p = plan_with("ompl-rrtstar", s);
  expect_sound(p, s, s.robot.radius(), "ompl-rrtstar with its defaults");
  EXPECT_NEAR(p.length, fw::distance(s.start.position(), s.goal.position()), 1e-9);
}

TEST(OmplPlanners, QuarterTurnInPlaceIsOneRotationAtTheScenarioWeight) {
  const fw::Scenario s = bundled("rotate-in-place");
  const fw::Plan p = plan_with("ompl-rrtconnect", s, quick("ompl-rrtconnect"));
  expect_sound(p, s, 0.5, "rotate-in-place");
  ASSERT_EQ(p.motions.size(), 1u);
  EXPECT_EQ(p.motions[0], fw::Motion::rotate);
  EXPECT_NEAR(p.length, 0.5 * M_PI / 2.0, 1e-12);
}

TEST(OmplPlanners, SameSeedSamePlan) {
  const fw::Scenario s = bundled("piano-mover");
  const fw::Plan a = plan_with("ompl-rrtconnect", s, {{"seed", 8.0}, {"time_limit", 10.0}});
  const fw::Plan b = plan_with("ompl-rrtconnect", s, {{"seed", 8.0}, {"time_limit", 10.0}});
  const fw::Plan c = plan_with("ompl-rrtconnect", s, {{"seed", 7.0}, {"time_limit", 10.0}});
  ASSERT_TRUE(a.found() && b.found() && c.found());
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.length, b.length);
  EXPECT_NE(a.waypoints, c.waypoints);
  const fw::Plan z = plan_with("ompl-rrtconnect", s, {{"seed", 0.0}, {"time_limit", 10.0}});
  EXPECT_TRUE(z.found()) << z.message;
  // An iteration-bounded optimizing run is reproducible too.
  const fw::Scenario trap = bundled("bug-trap");
  const fw::ParamMap bounded{{"iterations", 1000.0}, {"time_limit", 60.0}, {"seed", 3.0}};
  const fw::Plan r1 = plan_with("ompl-rrtstar", trap, bounded);
  const fw::Plan r2 = plan_with("ompl-rrtstar", trap, bounded);
  EXPECT_EQ(r1.status, fw::PlanStatus::found) << r1.message;
  EXPECT_EQ(r1.status, r2.status);
  EXPECT_EQ(r1.waypoints, r2.waypoints);
  EXPECT_EQ(r1.stats.nodes, r2.stats.nodes);
}

TEST(OmplPlanners, InvalidStartGoalAndTimeout) {
  fw::Scenario s = bundled("open-space");
  s.start = {0.1, 0.1, 0.0};  // the robot pokes out of the world bounds
  fw::Plan p = plan_with("ompl-rrtconnect", s);
  EXPECT_EQ(p.status, fw::PlanStatus::invalid_start);
  EXPECT_FALSE(p.message.empty());

  s = bundled("open-space");
  s.goal = {9.95, 5.0, 0.0};
  p = plan_with("ompl-prmstar", s);
  EXPECT_EQ(p.status, fw::PlanStatus::invalid_goal);

  // A margin the start pose cannot keep from the bounds.
  s = bundled("open-space");
  p = plan_with("ompl-bitstar", s, {{"margin", 1.5}});
  EXPECT_EQ(p.status, fw::PlanStatus::invalid_start);

  const fw::Scenario walled = bundled("unreachable");
  p = plan_with("ompl-rrtconnect", walled, {{"time_limit", 0.2}});
  EXPECT_EQ(p.status, fw::PlanStatus::timeout);
  EXPECT_NE(p.message.find("no solution within 0.2 s"), std::string::npos) << p.message;
  EXPECT_TRUE(p.waypoints.empty());
  p = plan_with("ompl-rrtstar", walled, {{"iterations", 500.0}, {"time_limit", 60.0}});
  EXPECT_EQ(p.status, fw::PlanStatus::timeout);
  EXPECT_NE(p.message.find("500 iterations"), std::string::npos) << p.message;
  p = fp::run_planner(*fp::find_planner("ompl-bitstar"), walled,
                      fp::resolve_options(*fp::find_planner("ompl-bitstar"), walled.planner,
                                          {{"node_budget", 300.0}, {"time_limit", 60.0}}));
  EXPECT_EQ(p.status, fw::PlanStatus::timeout);
  EXPECT_NE(p.message.find("node budget of 300"), std::string::npos) << p.message;
}

TEST(OmplPlanners, PrintNothingAndReportTheirGraph) {
  const fw::Scenario s = bundled("narrow-gap");
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const fw::Plan p = plan_with("ompl-rrtconnect", s, {{"geometry", true}, {"margin", 0.05}, {"time_limit", 10.0}});
  const fw::Plan q = plan_with("ompl-bitstar", s, {{"time_limit", 0.3}, {"seed", 2.0}});
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  expect_sound(p, s, s.robot.radius(), "narrow-gap");
  ASSERT_TRUE(p.geometry.has_value());
  EXPECT_FALSE(p.geometry->roadmap.empty());
  EXPECT_GT(p.stats.nodes, 1u);
  expect_sound(q, s, s.robot.radius(), "narrow-gap, bit*");
}

TEST(OmplPlanners, ExplicitRotationWeightIsTheCostOfATurn) {
  const fw::Scenario s = bundled("piano-mover");
  const fw::Plan p = plan_with("ompl-rrtconnect", s, {{"rotation_weight", 2.0}, {"time_limit", 10.0}});
  expect_sound(p, s, 2.0, "piano-mover at 2 m/rad");
}

// The sampling planners ignore motion: they plan in the world frozen at t = 0 and return
// untimed plans. A door below the corridor at t = 0 slides into it between t = 4 and 6: the
// plans go straight through where it will be; with the door in the corridor at t = 0 and
// sliding out later, there is no way through (the planners say so by not finding one).
TEST(OmplPlanners, IgnoreMovingObstacles) {
  auto corridor = [](double door_y, std::vector<fw::Keyframe> keys) {
    fw::Scenario s;
    s.name = "door";
    s.bounds = {{0, 0}, {10, 2}};
    s.robot.polygon = fw::rectangle(-0.1, -0.1, 0.2, 0.2);
    fw::Obstacle door;
    door.name = "door";
    door.polygon = fw::rectangle(5, door_y, 0.4, 2);
    door.motion = fw::ObstacleMotion{std::move(keys), fw::Repeat::once, {5.2, door_y + 1}};
    s.obstacles.push_back(std::move(door));
    s.start = {1, 1, 0};
    s.goal = {9, 1, 0};
    fw::finalize(s);
    return s;
  };
  const fw::Scenario closing = corridor(-3.5, {{0, 0, 0, 0}, {4, 0, 0, 0}, {6, 0, 3.5, 0}});
  const fw::Scenario opening = corridor(0.0, {{0, 0, 0, 0}, {4, 0, 0, 0}, {6, 0, 3.5, 0}});
  ASSERT_TRUE(closing.has_moving_obstacles());
  for (const std::string method : {"ompl-rrtconnect", "ompl-prmstar"}) {
    fw::ParamMap o = quick(method);
    const fw::Plan p = plan_with(method, closing, o);
    ASSERT_TRUE(p.found()) << method << ": " << p.message;
    EXPECT_FALSE(p.timed()) << method;
    // Through the door's place at x in [5, 5.4], which it closes from t = 4 on.
    EXPECT_TRUE(std::any_of(p.waypoints.begin(), p.waypoints.end(), [](const fw::Pose& w) { return w.x > 5.4; }));
    o["time_limit"] = 0.3;
    EXPECT_FALSE(plan_with(method, opening, o).found()) << method;
  }
}
