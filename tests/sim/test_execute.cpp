#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "freeway/core/motion_check.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/sim/execute.hpp"
#include "freeway/sim/world.hpp"

using namespace freeway;
using namespace freeway::sim;

namespace {

Scenario make_scenario(const Polygon& robot, std::vector<Obstacle> obstacles, Pose start, Pose goal) {
  Scenario s;
  s.name = "sim-test";
  s.bounds = {{0, 0}, {20, 10}};
  s.robot.polygon = robot;
  s.obstacles = std::move(obstacles);
  s.start = start;
  s.goal = goal;
  finalize(s);
  return s;
}

Plan make_plan(std::vector<Pose> waypoints, std::vector<Motion> motions, double margin = 0.0) {
  Plan p;
  p.scenario = "sim-test";
  p.method = "hand";
  p.status = PlanStatus::found;
  p.waypoints = std::move(waypoints);
  p.motions = std::move(motions);
  p.margin = margin;
  return p;
}

Plan straight(Pose a, Pose b, double margin = 0.0) {
  return make_plan({a, b}, {Motion::translate}, margin);
}

Polygon square(double half) {
  return rectangle(-half, -half, 2 * half, 2 * half);
}

/// Options with round-number limits, so analytic times are easy to write down.
SimOptions plain_options(const Scenario& s) {
  SimOptions o = SimOptions::from_params({}, s);
  o.limits = {1.0, 2.0, 1.5, 3.0};
  return o;
}

}  // namespace

TEST(Execute, PlanThroughAnObstacleFailsWithAContactAtTheAnalyticTime) {
  Scenario s = make_scenario(square(0.2), {{"block", rectangle(8, 3, 1, 4), {}}}, {2, 5, 0}, {12, 5, 0});
  SimOptions o = plain_options(s);
  Execution ex = execute(s, straight(s.start, s.goal), o);
  EXPECT_FALSE(ex.pass);
  EXPECT_EQ(ex.verdict, "fail");
  EXPECT_GE(ex.contacts, 1);
  ASSERT_TRUE(ex.first_contact.has_value());
  EXPECT_EQ(ex.first_contact->obstacle, "block");
  // Box2D touches once the core shapes are within both skins: the robot's front
  // (x + 0.2) at 8 - 2 * skin, i.e. 5.78 m along a 10 m trapezoid (1 m/s, 2 m/s^2).
  const double d = 8.0 - 2 * ex.skin - 0.2 - 2.0;
  const double t_contact = Trapezoid::make(10.0, 1.0, 2.0).time_at(d);
  EXPECT_NEAR(ex.first_contact->t, t_contact, o.dt + 1e-9);
  EXPECT_NEAR(ex.first_contact->point.x, 8.0, 2 * ex.skin);
  EXPECT_NEAR(ex.first_contact->point.y, 5.0, 0.2 + 1e-6);
  // Box2D's contact solver holds the core shapes about a skin apart.
  EXPECT_LT(ex.min_clearance, 2 * ex.skin);
  EXPECT_EQ(ex.min_clearance_at.obstacle, "block");
  EXPECT_FALSE(ex.reached_goal);
  ASSERT_FALSE(ex.reasons.empty());
  EXPECT_NE(ex.reasons[0].find(" contact"), std::string::npos) << ex.reasons[0];
  EXPECT_NE(ex.reasons[0].find("with \"block\", first at t="), std::string::npos) << ex.reasons[0];
  EXPECT_GT(ex.contact_steps, 0u);
  EXPECT_EQ(ex.skin, polygon_skin());
}

TEST(Execute, PassingAWallMeasuresTheAnalyticClearance) {
  // The square's top (y = 5.2) runs 0.3 m below the wall's face (y = 5.5).
  Scenario s = make_scenario(square(0.2), {{"wall", rectangle(6, 5.5, 2, 1), {}}}, {2, 5, 0}, {12, 5, 0});
  Execution ex = execute(s, straight(s.start, s.goal, 0.3), plain_options(s));
  EXPECT_TRUE(ex.pass) << (ex.reasons.empty() ? "" : ex.reasons[0]);
  EXPECT_EQ(ex.verdict, "pass");
  EXPECT_TRUE(ex.reasons.empty());
  EXPECT_EQ(ex.contacts, 0);
  EXPECT_FALSE(ex.first_contact.has_value());
  EXPECT_NEAR(ex.min_clearance, 0.3, 1e-4);
  EXPECT_EQ(ex.min_clearance_at.obstacle, "wall");
  EXPECT_NEAR(ex.min_clearance_at.robot_point.y, 5.2, 1e-4);
  EXPECT_NEAR(ex.min_clearance_at.obstacle_point.y, 5.5, 1e-12);
  EXPECT_GE(ex.min_clearance_at.robot_point.x, 6.0 - 0.2 - 1e-4);
  EXPECT_LE(ex.min_clearance_at.robot_point.x, 8.0 + 0.2 + 1e-4);
  EXPECT_TRUE(ex.reached_goal);
  EXPECT_LT(ex.max_tracking_error, 1e-4);
  EXPECT_NEAR(ex.required_clearance, 0.3 - ex.allowed_tracking_error, 1e-15);
  // 1 m/s at 120 Hz: 8.3 mm per step, under the skin: no sub-sampling needed.
  EXPECT_NEAR(ex.max_step_displacement, 1.0 / 120.0, 1e-5);
  EXPECT_EQ(ex.substepped_steps, 0u);
  ASSERT_EQ(ex.trajectory.size(), ex.steps + 1);
  EXPECT_EQ(ex.trajectory.front().t, 0.0);
  EXPECT_NEAR(ex.trajectory.back().t, ex.sim_time, 1e-12);
  for (const TrajectorySample& sample : ex.trajectory) {
    EXPECT_GE(sample.clearance, ex.min_clearance);
    EXPECT_EQ(sample.contacts, 0);
  }
  EXPECT_NEAR(ex.final_pose.x, 12.0, 1e-4);
  // The physics-free check of the same motion agrees.
  const MotionCheck m = check_motion(s, {s.start, s.goal}, {Motion::translate});
  EXPECT_NEAR(ex.min_clearance, m.min_clearance, 1e-4);
}

TEST(Execute, DisturbanceFailsAZeroMarginPlanAndPassesAMarginPlan) {
  // A wall face at y = 6 along x in [4, 16]; the square (half 0.2) on the C-obstacle
  // boundary runs at y = 5.8, with a 0.2 m margin at y = 5.6. A constant 0.16 N push
  // towards the wall, under force control (0.16 kg robot, 10 rad/s PD), holds it
  // 0.16 / (0.16 * 100) = 0.01 m off its reference.
  const Polygon robot = square(0.2);
  std::vector<Obstacle> wall = {{"wall", rectangle(4, 6, 12, 1), {}}};
  Scenario s0 = make_scenario(robot, wall, {2, 5.8, 0}, {18, 5.8, 0});
  Scenario s2 = make_scenario(robot, wall, {2, 5.6, 0}, {18, 5.6, 0});
  ParamMap params = {
      {"control", std::string("force")}, {"disturbance", std::string("constant")}, {"disturbance_force_y", 0.16}};
  SimOptions o0 = SimOptions::from_params(params, s0);
  SimOptions o2 = SimOptions::from_params(params, s2);
  EXPECT_EQ(o0.control, ControlMode::force);
  EXPECT_EQ(o0.disturbance, DisturbanceKind::constant);

  Execution zero = execute(s0, straight(s0.start, s0.goal, 0.0), o0);
  EXPECT_FALSE(zero.pass);
  EXPECT_GE(zero.contacts, 1);
  ASSERT_TRUE(zero.first_contact.has_value());
  EXPECT_EQ(zero.first_contact->obstacle, "wall");
  EXPECT_LT(zero.min_clearance, 2 * zero.skin);

  Execution margin = execute(s2, straight(s2.start, s2.goal, 0.2), o2);
  EXPECT_TRUE(margin.pass) << (margin.reasons.empty() ? "" : margin.reasons[0]);
  EXPECT_EQ(margin.contacts, 0);
  EXPECT_NEAR(margin.min_clearance, 0.19, 2e-3);
  EXPECT_GE(margin.min_clearance, margin.required_clearance);
  EXPECT_NEAR(margin.max_tracking_error, 0.01, 2e-3);
  EXPECT_EQ(margin.disturbance, "constant");
  EXPECT_EQ(margin.control, "force");

  // Without the push the same controller tracks the margin plan almost exactly.
  SimOptions calm = o2;
  calm.disturbance = DisturbanceKind::none;
  Execution quiet = execute(s2, straight(s2.start, s2.goal, 0.2), calm);
  EXPECT_TRUE(quiet.pass);
  EXPECT_LT(quiet.max_tracking_error, 1e-3);
  EXPECT_GT(quiet.min_clearance, margin.min_clearance);
}

TEST(Execute, ALargeDisturbanceFailsTheMarginPlanToo) {
  const Polygon robot = square(0.2);
  Scenario s = make_scenario(robot, {{"wall", rectangle(4, 6, 12, 1), {}}}, {2, 5.6, 0}, {18, 5.6, 0});
  SimOptions o = SimOptions::from_params(
      {{"control", std::string("force")}, {"disturbance", std::string("constant")}, {"disturbance_force_y", 1.6}}, s);
  Execution ex = execute(s, straight(s.start, s.goal, 0.2), o);
  EXPECT_FALSE(ex.pass);
  // Pushed 0.1 m off: the clearance drops below the required 0.2 m - tolerance.
  EXPECT_LT(ex.min_clearance, ex.required_clearance);
  EXPECT_TRUE(std::any_of(ex.reasons.begin(), ex.reasons.end(),
                          [](const std::string& r) { return r.find("min clearance") != std::string::npos; }));
}

TEST(Execute, RunsAreDeterministic) {
  Scenario s = make_scenario(square(0.2), {{"wall", rectangle(4, 6, 12, 1), {}}}, {2, 5.6, 0}, {18, 5.6, 0});
  SimOptions o = SimOptions::from_params({{"control", std::string("force")},
                                          {"disturbance", std::string("noise")},
                                          {"disturbance_noise", 0.5},
                                          {"disturbance_seed", 7.0}},
                                         s);
  const Plan plan = make_plan({{2, 5.6, 0}, {10, 5.6, 0}, {10, 5.6, 1.0}, {18, 5.6, 1.0}},
                              {Motion::translate, Motion::rotate, Motion::translate}, 0.2);
  Execution a = execute(s, plan, o);
  Execution b = execute(s, plan, o);
  EXPECT_TRUE(a == b);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i], b.trajectory[i]) << "sample " << i;
  }
  EXPECT_EQ(a.min_clearance, b.min_clearance);
  EXPECT_EQ(a.min_clearance_at, b.min_clearance_at);
  EXPECT_EQ(a.rms_tracking_error, b.rms_tracking_error);
  EXPECT_EQ(a.final_pose, b.final_pose);
  EXPECT_EQ(a.reasons, b.reasons);
  EXPECT_GT(a.max_tracking_error, 0.0);
  // Another seed: another run.
  o.disturbance_seed = 8;
  Execution c = execute(s, plan, o);
  EXPECT_NE(a.trajectory, c.trajectory);
}

TEST(Execute, RotationInPlaceIsExecutedAsARotation) {
  // 3/2 pi from 0 is a quarter turn clockwise the short way.
  Scenario s = make_scenario(rectangle(-0.3, -0.1, 0.6, 0.2), {}, {5, 5, 0}, {5, 5, 1.5 * M_PI});
  Execution ex = execute(s, make_plan({{5, 5, 0}, {5, 5, 1.5 * M_PI}}, {Motion::rotate}), plain_options(s));
  EXPECT_TRUE(ex.pass) << (ex.reasons.empty() ? "" : ex.reasons[0]);
  EXPECT_NEAR(ex.final_pose.theta, -0.5 * M_PI, 1e-3);
  EXPECT_LT(ex.goal_angle_error, 1e-3);
  EXPECT_LT(ex.max_tracking_error, 1e-4);
  double prev = 0.0;
  for (const TrajectorySample& p : ex.trajectory) {
    EXPECT_LE(p.pose.theta, prev + 1e-6);
    prev = p.pose.theta;
    EXPECT_NEAR(p.pose.x, 5.0, 1e-4);
    EXPECT_NEAR(p.pose.y, 5.0, 1e-4);
  }
  EXPECT_NEAR(ex.reference_duration, Trapezoid::make(0.5 * M_PI, 1.5, 3.0).duration(), 1e-12);
}

TEST(Execute, ForceControlRotatesAboutTheReferencePointNotTheCentreOfMass) {
  // A triangle with its reference point at a corner: the centre of mass is 0.2 m off.
  Scenario s = make_scenario(Polygon{{{0, 0}, {0.6, 0}, {0, 0.6}}}, {}, {5, 5, 0}, {5, 5, 2.0});
  SimOptions o = SimOptions::from_params({{"control", std::string("force")}}, s);
  Execution ex = execute(s, make_plan({{5, 5, 0}, {5, 5, 2.0}}, {Motion::rotate}), o);
  EXPECT_TRUE(ex.pass) << (ex.reasons.empty() ? "" : ex.reasons[0]);
  EXPECT_NEAR(ex.final_pose.theta, 2.0, o.angle_tolerance);
  EXPECT_LT(ex.max_tracking_error, 1e-3);
}

TEST(Execute, CornersAreFollowedExactly) {
  Scenario s = make_scenario(square(0.2), {{"block", rectangle(6, 0, 2, 6), {}}}, {2, 2, 0}, {12, 8, 0});
  const Plan plan = make_plan({{2, 2, 0}, {2, 8, 0}, {12, 8, 0}}, {Motion::translate, Motion::translate}, 0.5);
  SimOptions o = plain_options(s);
  Execution ex = execute(s, plan, o);
  EXPECT_TRUE(ex.pass) << (ex.reasons.empty() ? "" : ex.reasons[0]);
  EXPECT_LT(ex.max_tracking_error, 1e-4);
  // The first corner is reached when the first segment's profile ends.
  const double t_corner = Trapezoid::make(6.0, 1.0, 2.0).duration();
  const auto k = static_cast<std::size_t>(std::llround(t_corner / o.dt));
  ASSERT_LT(k, ex.trajectory.size());
  EXPECT_NEAR(ex.trajectory[k].pose.x, 2.0, 1e-4);
  EXPECT_NEAR(ex.trajectory[k].pose.y, 8.0, 1e-4);
  // Clearance to the block's corner (6, 6): from the robot at (2, 8) it is 4 - 0.2 in x.
  EXPECT_NEAR(ex.min_clearance, 1.8, 1e-4);
}

TEST(Execute, PointRobotIsASmallDiskMeasuredFromItsReferencePoint) {
  Scenario s = make_scenario(Polygon{}, {{"wall", rectangle(6, 5.5, 2, 1), {}}}, {2, 5, 0}, {12, 5, 0});
  SimOptions o = plain_options(s);
  Execution ex = execute(s, straight(s.start, s.goal, 0.5), o);
  EXPECT_TRUE(ex.pass) << (ex.reasons.empty() ? "" : ex.reasons[0]);
  ASSERT_TRUE(ex.point_robot_radius.has_value());
  EXPECT_EQ(*ex.point_robot_radius, 1e-3);
  ASSERT_FALSE(ex.notes.empty());
  EXPECT_NE(ex.notes[0].find("disk"), std::string::npos);
  EXPECT_NEAR(ex.min_clearance, 0.5, 1e-4);
  EXPECT_EQ(ex.goal_angle_error, 0.0);
}

TEST(Execute, FastStepsAreSubSampledForClearance) {
  // A diamond robot's top vertex passes a downward-pointing obstacle vertex: the
  // clearance is smallest only when they are aligned, between two 5 m/s steps.
  Polygon diamond{{{0, -0.2}, {0.2, 0}, {0, 0.2}, {-0.2, 0}}};
  Polygon spike{{{7.013, 5.5}, {7.2, 5.7}, {7.013, 5.9}, {6.826, 5.7}}};
  Scenario s = make_scenario(diamond, {{"spike", spike, {}}}, {2, 5, 0}, {12, 5, 0});
  SimOptions o = plain_options(s);
  o.limits.max_speed = 5.0;
  o.limits.max_accel = 20.0;
  Execution ex = execute(s, straight(s.start, s.goal, 0.3), o);
  EXPECT_GT(ex.substepped_steps, 0u);
  EXPECT_NEAR(ex.max_step_displacement, 5.0 / 120.0, 1e-4);
  EXPECT_EQ(ex.continuity_bound, ex.skin);
  // Samples at most one bound apart: the measured minimum is within half a bound.
  EXPECT_GE(ex.min_clearance, 0.3 - 1e-4);
  EXPECT_LE(ex.min_clearance, 0.3 + 0.5 * ex.continuity_bound + 1e-4);
  EXPECT_EQ(ex.min_clearance_at.obstacle, "spike");
}

TEST(Execute, WallsOfTheBoundsAreObstacles) {
  Scenario s = make_scenario(square(0.2), {}, {2, 0.5, 0}, {12, 0.5, 0});
  Execution ex = execute(s, straight(s.start, s.goal, 0.3), plain_options(s));
  EXPECT_NEAR(ex.min_clearance, 0.3, 1e-4);
  EXPECT_EQ(ex.min_clearance_at.obstacle, "wall-south");
  EXPECT_TRUE(ex.pass);
}

TEST(Execute, GoalNotReachedIsAReason) {
  // The plan stops short of the scenario's goal.
  Scenario s = make_scenario(square(0.2), {}, {2, 5, 0}, {12, 5, 0});
  SimOptions o = plain_options(s);
  o.time_limit = 8.0;
  o.position_tolerance = 0.02;
  Execution ex = execute(s, straight(s.start, {6, 5, 0}, 0.3), o);
  EXPECT_FALSE(ex.pass);
  EXPECT_FALSE(ex.reached_goal);
  EXPECT_NEAR(ex.sim_time, 8.0, 1e-9);
  ASSERT_EQ(ex.reasons.size(), 1u);
  EXPECT_EQ(ex.reasons[0], "did not reach the goal within 8 s: ended 6 m from it (tolerance 0.02 m)");
  EXPECT_NEAR(ex.goal_position_error, 6.0, 1e-4);
}

TEST(Execute, SettlesAndStopsAfterTheReference) {
  Scenario s = make_scenario(square(0.2), {}, {2, 5, 0}, {4, 5, 0});
  SimOptions o = plain_options(s);
  Execution ex = execute(s, straight(s.start, s.goal, 0.3), o);
  EXPECT_TRUE(ex.reached_goal);
  EXPECT_NEAR(ex.time_limit, ex.reference_duration + 5.0, 1e-12);
  EXPECT_LE(ex.sim_time, ex.reference_duration + o.settle_time + 2 * o.dt);
  EXPECT_GE(ex.sim_time, ex.reference_duration);
}

TEST(Execute, SingleWaypointPlanHoldsStill) {
  Scenario s = make_scenario(square(0.2), {}, {2, 5, 0}, {2, 5, 0});
  Execution ex = execute(s, make_plan({{2, 5, 0}}, {}), plain_options(s));
  EXPECT_TRUE(ex.pass);
  EXPECT_EQ(ex.reference_duration, 0.0);
}

TEST(Execute, RejectsPlansWithoutAPath) {
  Scenario s = make_scenario(square(0.2), {}, {2, 5, 0}, {12, 5, 0});
  EXPECT_THROW(execute(s, make_plan({}, {}), plain_options(s)), std::invalid_argument);
  EXPECT_THROW(execute(s, make_plan({{2, 5, 0}, {3, 5, 0}}, {}), plain_options(s)), std::invalid_argument);
}

TEST(Execute, UnvalidatedRunStepsTheSameWorld) {
  Scenario s = make_scenario(square(0.2), {{"wall", rectangle(6, 5.5, 2, 1), {}}}, {2, 5, 0}, {12, 5, 0});
  SimOptions o = plain_options(s);
  Execution full = execute(s, straight(s.start, s.goal, 0.3), o);
  o.validate = false;
  Execution raw = execute(s, straight(s.start, s.goal, 0.3), o);
  EXPECT_EQ(raw.steps, full.steps);
  EXPECT_EQ(raw.final_pose, full.final_pose);
  EXPECT_TRUE(raw.trajectory.empty());
  EXPECT_FALSE(raw.pass);
}

TEST(SimOptions, DefaultsScaleWithTheRobot) {
  Scenario small = make_scenario(square(0.2), {}, {1, 1, 0}, {2, 2, 0});  // radius 0.283
  Scenario big = make_scenario(square(1.0), {}, {2, 2, 0}, {5, 5, 0});    // radius 1.41
  Scenario point = make_scenario(Polygon{}, {}, {1, 1, 0}, {2, 2, 0});
  SimOptions a = SimOptions::from_params({}, small);
  const double k = std::sqrt(0.08) / 0.3;
  EXPECT_NEAR(a.limits.max_speed, k, 1e-12);
  EXPECT_NEAR(a.limits.max_accel, 2 * k, 1e-12);
  EXPECT_NEAR(a.limits.max_turn_rate, 0.5 * k / std::sqrt(0.08), 1e-12);
  EXPECT_NEAR(a.position_tolerance, 0.02 * k, 1e-12);
  EXPECT_EQ(a.allowed_tracking_error, a.position_tolerance);
  EXPECT_EQ(a.dt, 1.0 / 120.0);
  EXPECT_EQ(a.control, ControlMode::velocity);
  EXPECT_FALSE(a.time_limit.has_value());
  EXPECT_FALSE(a.required_clearance.has_value());
  EXPECT_NEAR(SimOptions::from_params({}, big).limits.max_speed, 3.0, 1e-12);
  EXPECT_NEAR(SimOptions::from_params({}, point).limits.max_speed, 1.0 / 3.0, 1e-12);

  SimOptions b = SimOptions::from_params({{"dt", 0.005},
                                          {"max_speed", 0.7},
                                          {"time_limit", 30.0},
                                          {"required_clearance", 0.1},
                                          {"density", 2.0},
                                          {"disturbance", std::string("noise")},
                                          {"disturbance_noise", 0.3},
                                          {"disturbance_seed", 42.0}},
                                         small);
  EXPECT_EQ(b.dt, 0.005);
  EXPECT_EQ(b.limits.max_speed, 0.7);
  EXPECT_NEAR(b.limits.max_turn_rate, 0.35 / std::sqrt(0.08), 1e-12);
  EXPECT_EQ(*b.time_limit, 30.0);
  EXPECT_EQ(*b.required_clearance, 0.1);
  EXPECT_EQ(b.density, 2.0);
  EXPECT_EQ(b.disturbance, DisturbanceKind::noise);
  EXPECT_EQ(b.disturbance_seed, 42u);
  EXPECT_THROW(SimOptions::from_params({{"control", std::string("torque")}}, small), std::invalid_argument);
}

TEST(Execute, EveryBundledScenarioHoldsStillAtItsStartWithTheExactClearance) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    if (entry.path().extension() != ".json" || entry.path().filename().string().find("schema") != std::string::npos)
      continue;
    Scenario s = scenarios::load_scenario(entry.path().string());
    SimOptions o = SimOptions::from_params(s.sim, s);
    o.time_limit = 0.5;
    Execution ex = execute(s, make_plan({s.start}, {}), o);
    EXPECT_EQ(ex.contacts, 0) << s.name;
    ASSERT_FALSE(ex.trajectory.empty()) << s.name;
    // The broadphase-restricted clearance equals the clearance against every piece (at
    // the body's single-precision pose).
    const MotionCheck m = check_motion(s, {s.start}, {});
    EXPECT_NEAR(ex.trajectory.front().clearance, m.min_clearance, 1e-6) << s.name;
    EXPECT_LT(ex.max_tracking_error, 1e-6) << s.name;
    ++count;
  }
  EXPECT_GE(count, 8);
}

TEST(Execute, NonConvexRobotIsMeasuredByAllItsPieces) {
  // An L-shaped robot: its tall arm (top at y + 0.3) passes 0.2 m under the wall.
  const Polygon ell{{{-0.3, -0.3}, {0.3, -0.3}, {0.3, -0.1}, {-0.1, -0.1}, {-0.1, 0.3}, {-0.3, 0.3}}};
  Scenario s = make_scenario(ell, {{"wall", rectangle(6, 5.5, 2, 1), {}}}, {2, 5, 0}, {12, 5, 0});
  ASSERT_GE(s.robot.pieces.size(), 2u);
  Execution ex = execute(s, straight(s.start, s.goal, 0.2), plain_options(s));
  EXPECT_TRUE(ex.pass) << (ex.reasons.empty() ? "" : ex.reasons[0]);
  EXPECT_NEAR(ex.min_clearance, 0.2, 1e-4);
  EXPECT_NEAR(ex.min_clearance_at.robot_point.y, 5.3, 1e-4);
  EXPECT_NEAR(check_motion(s, {s.start, s.goal}, {Motion::translate}).min_clearance, 0.2, 1e-12);
}
