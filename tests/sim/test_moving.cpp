// Moving obstacles in Box2D: kinematic bodies that follow their keyframes, timed plans
// that wait for them, and a plan made without regard to motion that runs into one at the
// time the geometry predicts. Scenarios are built in memory.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "freeway/core/distance.hpp"
#include "freeway/sim/execute.hpp"
#include "freeway/sim/world.hpp"

using namespace freeway;
using namespace freeway::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;

Obstacle moving_obstacle(const std::string& name, const Polygon& p, std::vector<Keyframe> keys, Repeat repeat,
                         std::optional<Vec2> pivot = std::nullopt) {
  Obstacle o;
  o.name = name;
  o.polygon = p;
  ObstacleMotion m;
  m.keyframes = std::move(keys);
  m.repeat = repeat;
  m.pivot = pivot ? *pivot : centroid(p);
  o.motion = m;
  return o;
}

/// A 10 m x 4 m corridor with a square robot of side 0.4 m at (1, 1.5), the goal at (9, 1.5).
Scenario corridor(std::vector<Obstacle> obstacles) {
  Scenario s;
  s.name = "moving-test";
  s.bounds = {{0, 0}, {10, 4}};
  s.robot.polygon = rectangle(-0.2, -0.2, 0.4, 0.4);
  s.obstacles = std::move(obstacles);
  s.start = {1, 1.5, 0};
  s.goal = {9, 1.5, 0};
  finalize(s);
  return s;
}

Plan hand_plan(std::vector<Pose> waypoints, std::vector<double> times, double margin) {
  Plan p;
  p.scenario = "moving-test";
  p.method = "hand";
  p.status = PlanStatus::found;
  p.waypoints = std::move(waypoints);
  p.motions.assign(p.waypoints.size() - 1, Motion::translate);
  p.times = std::move(times);
  p.margin = margin;
  return p;
}

/// A door across the corridor at x in [5, 5.4], closed at t = 0, that slides up by 3.5 m
/// between t = 4 s and t = 6 s and stays open.
Obstacle opening_door() {
  return moving_obstacle("door", rectangle(5, 0, 0.4, 4), {{0, 0, 0, 0}, {4, 0, 0, 0}, {6, 0, 3.5, 0}}, Repeat::once);
}

/// A door above the corridor at t = 0 that slides down between t = 3 s and t = 5 s and
/// closes it.
Obstacle closing_door() {
  return moving_obstacle("door", rectangle(5, 3.9, 0.4, 4), {{0, 0, 0, 0}, {3, 0, 0, 0}, {5, 0, -3.9, 0}},
                         Repeat::once);
}

/// The exact distance between the robot at `pose` and an obstacle at time t.
double distance_at(const Scenario& s, const Pose& pose, const Obstacle& o, double t) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& rp : s.robot.pieces) {
    Polygon placed = rp;
    for (Vec2& v : placed.vertices) v = pose.apply(v);
    for (const Polygon& op : o.pieces_at(t)) best = std::min(best, convex_distance(placed, op).distance);
  }
  return best;
}

}  // namespace

TEST(KinematicBodies, FollowTheirKeyframesAtEveryStep) {
  // Keyframe times off the step grid, so that steps straddle them; a rotation about a
  // pivot that is not the centroid, a ping-pong, and a loop.
  std::vector<Obstacle> obstacles = {
      moving_obstacle("slide", rectangle(2, 3, 0.5, 0.3), {{0, 0, 0, 0}, {0.503, 0.4, -0.2, 0}, {1.3337, 0.4, -0.7, 0}},
                      Repeat::once),
      moving_obstacle("swing", rectangle(6, 3, 1.5, 0.2), {{0, 0, 0, 0}, {0.7771, 0.1, 0, 1.1}, {1.9, 0.1, 0, -0.4}},
                      Repeat::ping_pong, Vec2{6.0, 3.1}),
      moving_obstacle("round", rectangle(8.5, 0.5, 0.4, 0.4),
                      {{0, 0, 0, 0}, {0.61, 0.5, 0, 0}, {1.07, 0.5, 0.5, 0.9}, {1.5, 0, 0.5, 0.9}, {2.01, 0, 0, 0}},
                      Repeat::loop),
  };
  const Scenario s = corridor(obstacles);
  SimOptions o = SimOptions::from_params({}, s);
  o.record_obstacle_poses = true;
  o.time_limit = 6.0;
  o.settle_time = 100.0;  // the robot stays at its start: run to the time limit
  const Execution ex = execute(s, hand_plan({s.start}, {}, 0.0), o);
  ASSERT_EQ(ex.steps, 720u);
  ASSERT_EQ(ex.obstacle_poses.size(), ex.steps * obstacles.size());
  std::size_t straddling = 0;
  for (std::size_t i = 0; i < ex.obstacle_poses.size(); ++i) {
    const ObstaclePose& p = ex.obstacle_poses[i];
    const Obstacle& ob = s.obstacles[i % obstacles.size()];
    ASSERT_EQ(p.obstacle, ob.name);
    const Displacement want = ob.motion->at(p.t);
    // The velocities commanded, integrated over the steps, land on the keyframed pose.
    EXPECT_NEAR(p.commanded.dx, want.dx, 1e-9) << ob.name << " t=" << p.t;
    EXPECT_NEAR(p.commanded.dy, want.dy, 1e-9) << ob.name << " t=" << p.t;
    EXPECT_NEAR(wrap_angle(p.commanded.dtheta - want.dtheta), 0.0, 1e-9) << ob.name << " t=" << p.t;
    // Box2D's body is there to its single precision.
    EXPECT_NEAR(p.box2d.dx, want.dx, 2e-6) << ob.name << " t=" << p.t;
    EXPECT_NEAR(p.box2d.dy, want.dy, 2e-6) << ob.name << " t=" << p.t;
    EXPECT_NEAR(wrap_angle(p.box2d.dtheta - want.dtheta), 0.0, 2e-6) << ob.name << " t=" << p.t;
    if (!ob.motion->breakpoints(p.t - o.dt, p.t).empty()) ++straddling;
  }
  EXPECT_GT(straddling, 10u);
  // Nothing touched the robot; the kinematic bodies met no static body.
  EXPECT_EQ(ex.contacts, 0);
  ASSERT_TRUE(ex.waiting_time.has_value());
  ASSERT_EQ(ex.closest_approach.size(), obstacles.size());
  EXPECT_EQ(ex.closest_approach[1].obstacle, "swing");
}

TEST(KinematicBodies, ARunWithoutMovingObstaclesOrTimesReportsNoTiming) {
  const Scenario s = corridor({});
  const Execution ex = execute(s, hand_plan({s.start, s.goal}, {}, 0.0), SimOptions::from_params({}, s));
  EXPECT_TRUE(ex.pass);
  EXPECT_FALSE(ex.waiting_time.has_value());
  EXPECT_FALSE(ex.time_to_goal.has_value());
  EXPECT_TRUE(ex.closest_approach.empty());
}

TEST(MovingObstacles, TimedPlanWaitsForTheSlidingDoorAndPasses) {
  const Scenario s = corridor({opening_door()});
  const SimOptions o = SimOptions::from_params(s.sim, s);
  // Within the robot's limits (max speed ~0.943 m/s): 0.78 m/s to the door, a wait
  // until it is open at t = 6 s, 0.9 m/s to the goal. The margin of the bundled runs.
  const Plan plan = hand_plan({s.start, {4.5, 1.5, 0}, {4.5, 1.5, 0}, s.goal}, {0, 4.5, 6, 11}, 0.05);
  ASSERT_LE(3.5 / 4.5, o.limits.max_speed);
  ASSERT_LE(4.5 / 5.0, o.limits.max_speed);
  const Execution ex = execute(s, plan, o);
  EXPECT_TRUE(ex.pass) << (ex.reasons.empty() ? "" : ex.reasons[0]);
  EXPECT_EQ(ex.contacts, 0);
  EXPECT_DOUBLE_EQ(ex.reference_duration, 11.0);
  ASSERT_TRUE(ex.waiting_time.has_value());
  EXPECT_NEAR(*ex.waiting_time, 1.5, 1e-12);
  ASSERT_TRUE(ex.time_to_goal.has_value());
  // The robot tracks the schedule: it is within the goal tolerance (0.0189 m) at most a
  // few steps before the schedule ends, and stays.
  EXPECT_NEAR(*ex.time_to_goal, 11.0, 0.05);
  EXPECT_LE(*ex.time_to_goal, 11.0 + o.dt);
  // Closest approach to the door: the sampled minimum over the trajectory (sub-sampled
  // steps may find a little less between the samples, never more).
  ASSERT_EQ(ex.closest_approach.size(), 1u);
  EXPECT_EQ(ex.closest_approach[0].obstacle, "door");
  double sampled = std::numeric_limits<double>::infinity(), sampled_t = 0.0;
  for (const TrajectorySample& ts : ex.trajectory) {
    const double d = distance_at(s, ts.pose, s.obstacles[0], ts.t);
    if (d < sampled) {
      sampled = d;
      sampled_t = ts.t;
    }
  }
  EXPECT_LE(ex.closest_approach[0].distance, sampled + 1e-12);
  EXPECT_GE(ex.closest_approach[0].distance, sampled - 0.01);
  EXPECT_NEAR(ex.closest_approach[0].distance, 0.3, 0.01);
  EXPECT_GT(sampled_t, 4.0);
  EXPECT_GE(ex.min_clearance, ex.required_clearance);
}

TEST(MovingObstacles, StaticWorldPlanHitsTheClosingDoorAtThePredictedTime) {
  const Scenario s = corridor({closing_door()});
  const SimOptions o = SimOptions::from_params(s.sim, s);
  // Straight through where the door is at t = 0, untimed (rest to rest).
  const Plan plan = hand_plan({s.start, s.goal}, {}, 0.05);
  const Execution ex = execute(s, plan, o);
  EXPECT_FALSE(ex.pass);
  ASSERT_TRUE(ex.first_contact.has_value());
  EXPECT_EQ(ex.first_contact->obstacle, "door");
  ASSERT_EQ(ex.contacts_by_obstacle.size(), 1u);
  EXPECT_EQ(ex.contacts_by_obstacle[0].obstacle, "door");
  ASSERT_FALSE(ex.reasons.empty());
  EXPECT_NE(ex.reasons[0].find("with \"door\", first at t="), std::string::npos) << ex.reasons[0];
  // The prediction: the reference trajectory against the door's polygon at each time,
  // sampled finely, first overlap.
  const Reference ref(plan.waypoints, plan.motions, o.limits, s.start.theta);
  double overlap = -1.0;
  for (double t = 0.0; t <= ref.duration(); t += 1e-4) {
    if (distance_at(s, ref.pose_at(t), s.obstacles[0], t) == 0.0) {
      overlap = t;
      break;
    }
  }
  ASSERT_GT(overlap, 3.0);
  // Box2D touches at two skins' distance, before the shapes overlap.
  EXPECT_NEAR(ex.first_contact->t, overlap, 4 * o.dt) << "predicted " << overlap;
  EXPECT_LE(ex.first_contact->t, overlap + o.dt);
  EXPECT_FALSE(ex.reached_goal);
  ASSERT_EQ(ex.closest_approach.size(), 1u);
  EXPECT_LT(ex.closest_approach[0].distance, 2 * ex.skin);
  EXPECT_EQ(ex.min_clearance_at.obstacle, "door");
}

TEST(MovingObstacles, TheSameTimedPlanAmongStaticObstaclesReportsItsTiming) {
  // A timed plan in a static world runs on its schedule too, and reports its waiting.
  const Scenario s = corridor({});
  const Plan plan = hand_plan({s.start, {4.5, 1.5, 0}, {4.5, 1.5, 0}, s.goal}, {0, 4.5, 6, 11}, 0.05);
  const Execution ex = execute(s, plan, SimOptions::from_params(s.sim, s));
  EXPECT_TRUE(ex.pass);
  ASSERT_TRUE(ex.waiting_time.has_value());
  EXPECT_NEAR(*ex.waiting_time, 1.5, 1e-12);
  EXPECT_TRUE(ex.closest_approach.empty());
}

TEST(MovingObstacles, AQuarterTurnOfARevolvingBarIsAboutItsPivot) {
  // A bar pinned at one end turns by pi/2 in 1 s: Box2D's body turns about the pivot.
  Obstacle bar =
      moving_obstacle("bar", rectangle(6, 2, 2, 0.2), {{0, 0, 0, 0}, {1, 0, 0, kPi / 2}}, Repeat::once, Vec2{6, 2.1});
  const Scenario s = corridor({bar});
  SimOptions o = SimOptions::from_params({}, s);
  o.record_obstacle_poses = true;
  o.time_limit = 1.5;
  o.settle_time = 100.0;
  const Execution ex = execute(s, hand_plan({s.start}, {}, 0.0), o);
  ASSERT_FALSE(ex.obstacle_poses.empty());
  const ObstaclePose& last = ex.obstacle_poses.back();
  EXPECT_NEAR(last.box2d.dtheta, kPi / 2, 2e-6);
  EXPECT_NEAR(last.box2d.dx, 0.0, 2e-6);
  EXPECT_NEAR(last.box2d.dy, 0.0, 2e-6);
}

TEST(KinematicBodies, AreOneBodyPerObstacleNotStaticOnesAndKeepTheirNames) {
  const Scenario s = corridor({opening_door(), {"post", rectangle(7, 3, 0.3, 0.3), {}}});
  const World w(s);
  EXPECT_EQ(w.static_body_count(), 1u + 4u);  // the post and the four walls
  EXPECT_EQ(w.static_fixture_count(), 1u + 4u);
  // At the file pose the door closes the corridor.
  EXPECT_EQ(w.overlapping_obstacles({5.2, 1.5, 0}), std::vector<std::string>{"door"});
}
