// Moving obstacles in scenario files (the obstacle key "motion", issue 16), timed plans in
// plan files ("times"), and the bundled moving scenarios in scenarios/data/moving/.

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "freeway/core/moving_check.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "support_files.hpp"

namespace freeway::scenarios {
namespace {

using nlohmann::json;
using testing::expect_issue;
using testing::issues_of;

/// A scenario whose one obstacle (a 1 x 2 rect at (4, 0)) carries `motion` (JSON text).
std::string with_motion(const std::string& motion, const std::string& expect = "") {
  return R"({"format": "freeway/scenario@1", "name": "m", "bounds": [0, 0, 10, 10],
             "obstacles": [{"name": "door", "rect": [4, 0, 1, 2], "motion": )" +
         motion + R"(}], "start": [1, 1], "goal": [9, 9])" + (expect.empty() ? "" : ", \"expect\": " + expect) + "}";
}

Scenario parse(const std::string& text) {
  return parse_scenario(text, "inline.json", "");
}

std::vector<InputIssue> issues(const std::string& motion) {
  return issues_of([&] { parse(with_motion(motion)); });
}

TEST(LoadMotion, DefaultsFirstKeyframeRepeatAndPivot) {
  const Scenario s = parse(with_motion(R"({"keyframes": [[2, 0, 3, 0], [4, 1, 3, 0.5]]})"));
  ASSERT_EQ(s.obstacles.size(), 1u);
  const Obstacle& o = s.obstacles[0];
  ASSERT_TRUE(o.motion.has_value());
  EXPECT_TRUE(o.moves());
  EXPECT_TRUE(s.has_moving_obstacles());
  ASSERT_EQ(o.motion->keyframes.size(), 3u);
  EXPECT_EQ(o.motion->keyframes[0], (Keyframe{0, 0, 0, 0}));  // inserted: the file pose at t = 0
  EXPECT_EQ(o.motion->keyframes[1], (Keyframe{2, 0, 3, 0}));
  EXPECT_EQ(o.motion->repeat, Repeat::once);
  EXPECT_EQ(o.motion->pivot, (Vec2{4.5, 1.0}));  // the rect's area centroid
  // The polygon and pieces stay the file pose.
  EXPECT_EQ(bounding_box(o.polygon).min, (Vec2{4, 0}));
  EXPECT_EQ(bounding_box(o.polygon_at(2)).min.y, 3.0);
}

TEST(LoadMotion, RepeatAndPivotAsWritten) {
  const Scenario s =
      parse(with_motion(R"({"keyframes": [[0, 0, 0, 0], [1, 0, 0, 0.5]], "repeat": "ping-pong", "pivot": [4, 0]})"));
  EXPECT_EQ(s.obstacles[0].motion->repeat, Repeat::ping_pong);
  EXPECT_EQ(s.obstacles[0].motion->pivot, (Vec2{4, 0}));
  EXPECT_EQ(s.obstacles[0].motion->period(), 2.0);
}

TEST(LoadMotion, ALoopMayCloseAfterWholeTurns) {
  const Scenario s =
      parse(with_motion(R"({"keyframes": [[0, 0, 0, 0], [8, 0, 0, 6.283185307179586]], "repeat": "loop"})"));
  EXPECT_TRUE(s.obstacles[0].moves());
  EXPECT_EQ(s.obstacles[0].motion->period(), 8.0);
}

TEST(LoadMotion, AStaticMotionIsBakedIntoThePolygon) {
  const Scenario s = parse(with_motion(R"({"keyframes": [[0, 2, 1, 0], [5, 2, 1, 0]], "repeat": "loop"})"));
  const Obstacle& o = s.obstacles[0];
  EXPECT_FALSE(o.motion.has_value());
  EXPECT_FALSE(s.has_moving_obstacles());
  EXPECT_EQ(bounding_box(o.polygon).min, (Vec2{6, 1}));
  EXPECT_EQ(bounding_box(o.pieces).min, (Vec2{6, 1}));
  // No displacement at all: simply static, the file pose.
  const Scenario z = parse(with_motion(R"({"keyframes": [[3, 0, 0, 0]]})"));
  EXPECT_FALSE(z.obstacles[0].motion.has_value());
  EXPECT_EQ(bounding_box(z.obstacles[0].polygon).min, (Vec2{4, 0}));
}

TEST(LoadMotion, BadMotionsNameTheirPointerAndReason) {
  expect_issue(issues(R"({"keyframes": [[0, 0, 0, 0], [2, 1, 0, 0], [2, 2, 0, 0]]})"),
               "/obstacles/0/motion/keyframes/2/0", "strictly increasing");
  expect_issue(issues(R"({"keyframes": [[3, 0, 0, 0], [1, 1, 0, 0]]})"), "/obstacles/0/motion/keyframes/1/0",
               "strictly increasing");
  expect_issue(issues(R"({"keyframes": [[-1, 0, 0, 0]]})"), "/obstacles/0/motion/keyframes/0/0", "must be >= 0");
  expect_issue(issues(R"({"keyframes": [[0, 0, 0]]})"), "/obstacles/0/motion/keyframes/0",
               "expected a keyframe [t, dx, dy, dtheta]");
  expect_issue(issues(R"({"keyframes": [[0, 0, "x", 0]]})"), "/obstacles/0/motion/keyframes/0/2", "expected a number");
  expect_issue(issues(R"({"keyframes": [[0, 0, 1e400, 0]]})"), "/obstacles/0/motion/keyframes/0/2", "");
  expect_issue(issues(R"({"keyframes": []})"), "/obstacles/0/motion/keyframes", "at least one keyframe");
  expect_issue(issues(R"({"keyframes": {}})"), "/obstacles/0/motion/keyframes", "expected an array");
  expect_issue(issues(R"({"repeat": "once"})"), "/obstacles/0/motion", "missing required key \"keyframes\"");
  expect_issue(issues(R"({"keyframes": [[0, 0, 0, 0]], "repeat": "pingpong"})"), "/obstacles/0/motion/repeat",
               "did you mean \"ping-pong\"?");
  expect_issue(issues(R"({"keyframes": [[0, 0, 0, 0], [1, 1, 0, 0]], "repeat": "loop"})"),
               "/obstacles/0/motion/keyframes", "must end where it starts");
  expect_issue(issues(R"({"keyframes": [[1, 1, 0, 0]], "repeat": "loop"})"), "/obstacles/0/motion/keyframes",
               "must end where it starts");  // the inserted [0, 0, 0, 0] is the first pose
  expect_issue(issues(R"({"keyframes": [[0, 0, 0, 0]], "pivto": [1, 1]})"), "/obstacles/0/motion/pivto",
               "did you mean \"pivot\"?");
  expect_issue(issues(R"({"keyframes": [[0, 0, 0, 0]], "pivot": [1]})"), "/obstacles/0/motion/pivot",
               "expected a point");
  expect_issue(issues(R"([1, 2])"), "/obstacles/0/motion", "expected an object");
}

TEST(LoadMotion, ArrivalTimeExpectation) {
  const Scenario s =
      parse(with_motion(R"({"keyframes": [[1, 1, 0, 0]]})",
                        R"({"arrival_time": 7.5, "tol": 0.01, "methods": {"grid": {"arrival_time": 8}}})"));
  ASSERT_TRUE(s.expect.arrival_time.has_value());
  EXPECT_EQ(*s.expect.arrival_time, 7.5);
  EXPECT_EQ(s.expect.tol, 0.01);
  EXPECT_EQ(s.expect.for_method("grid").arrival_time, 8.0);
  EXPECT_EQ(s.expect.for_method("cso").arrival_time, 7.5);
  expect_issue(issues_of([&] { parse(with_motion(R"({"keyframes": [[1, 1, 0, 0]]})", R"({"arrival_time": -1})")); }),
               "/expect/arrival_time", "must be >= 0");
}

// ---------------------------------------------------------------------------------------
// Timed plans

Plan timed_plan() {
  Plan p;
  p.scenario = "sliding-door";
  p.method = "hand";
  p.status = PlanStatus::found;
  p.waypoints = {{1, 2, 0}, {4.75, 2, 0}, {4.75, 2, 0}, {9, 2, 0}};
  p.motions = {Motion::translate, Motion::translate, Motion::translate};
  p.times = {0, 3.75, 4 + 2.25 / 1.75, 4 + 2.25 / 1.75 + 4.25};
  return p;
}

TEST(PlanTimes, WrittenWhenTimedAndReadBackExactly) {
  const Plan p = timed_plan();
  const json j = plan_to_json(p);
  ASSERT_TRUE(j.contains("times"));
  const Plan back = plan_from_json(json::parse(j.dump()), "plan.json");
  EXPECT_EQ(back.times, p.times);
  EXPECT_TRUE(back.timed());
  Plan untimed = p;
  untimed.times.clear();
  EXPECT_FALSE(plan_to_json(untimed).contains("times"));
  EXPECT_FALSE(plan_from_json(plan_to_json(untimed), "plan.json").timed());
}

std::vector<InputIssue> plan_issues(const json& times) {
  json j = plan_to_json(timed_plan());
  j["times"] = times;
  return issues_of([&] { plan_from_json(j, "plan.json"); });
}

TEST(PlanTimes, BadTimesNameTheirPointerAndReason) {
  expect_issue(plan_issues(json::array({0, 1, 2})), "/times", "expected 4 times (one per waypoint), got 3");
  expect_issue(plan_issues(json::array({0.5, 1, 2, 3})), "/times/0", "starts at time 0");
  expect_issue(plan_issues(json::array({0, 2, 1, 3})), "/times/2", "must not decrease");
  expect_issue(plan_issues(json::array({0, -1, 2, 3})), "/times/1", "must be >= 0");
  expect_issue(plan_issues(json::array({0, "1", 2, 3})), "/times/1", "expected a number");
  expect_issue(plan_issues(json::array({0, 0, 2, 3})), "/times/1", "cannot move in no time");
  expect_issue(plan_issues(json::object()), "/times", "expected an array of times");
  // Equal times at equal poses (waypoints 1 and 2) are allowed: a wait of no length.
  json j = plan_to_json(timed_plan());
  j["times"] = json::array({0, 3.75, 3.75, 8});
  EXPECT_EQ(plan_from_json(j, "plan.json").times.size(), 4u);
}

// ---------------------------------------------------------------------------------------
// The bundled moving scenarios

std::string moving_file(const std::string& name) {
  return std::string(FREEWAY_SCENARIO_DIR) + "/moving/" + name + ".json";
}

TEST(BundledMoving, EveryFileLoadsWithAMovingObstacle) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(FREEWAY_SCENARIO_DIR) + "/moving")) {
    if (e.path().extension() != ".json") continue;
    const Scenario s = load_scenario(e.path().string());
    EXPECT_TRUE(s.has_moving_obstacles()) << e.path();
    EXPECT_TRUE(s.expect.status.has_value()) << e.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(BundledMoving, SlidingDoorJudgesTheAnalyticScheduleAndAnEarlyStart) {
  const Scenario s = load_scenario(moving_file("sliding-door"));
  const Plan p = timed_plan();
  // The file's arrival is the tangent schedule's (its description derives it): waiting at
  // x = 4.75 until t_s = arrival - 4.25 and then going at max_speed, the robot keeps exactly
  // the margin where its upper corner passes the door's rising lower corner.
  const Expectation& e = s.expect.for_method("cso");
  ASSERT_TRUE(e.arrival_time.has_value());
  Plan tangent = p;
  tangent.times = {0, 3.75, *e.arrival_time - 4.25, *e.arrival_time};
  EXPECT_EQ(motion_limits(s.sim, s.robot).max_speed, 1.0);
  EXPECT_TRUE(check_schedule(tangent.waypoints, tangent.times, motion_limits(s.sim, s.robot)).within_limits);
  const TimedMotionCheck c = check_timed_motion(s, tangent.waypoints, tangent.times);
  EXPECT_TRUE(c.collision_free);
  ASSERT_EQ(c.closest.size(), 1u);
  EXPECT_EQ(c.closest[0].obstacle, "door");
  EXPECT_NEAR(c.closest[0].distance, 0.05, 1e-9);  // the planner's margin, kept to the end
  // Leaving a millisecond earlier comes closer than the margin.
  Plan sooner = tangent;
  sooner.times[2] -= 1e-3;
  sooner.times[3] -= 1e-3;
  EXPECT_LT(check_timed_motion(s, sooner.waypoints, sooner.times).closest[0].distance, 0.05 - 1e-5);
  // The schedule of square corners (waiting until the door's bottom is m above the robot's
  // top) is later and keeps more than the margin.
  EXPECT_GT(p.times.back(), *e.arrival_time + 0.02);
  EXPECT_TRUE(check_timed_motion(s, p.waypoints, p.times).collision_free);
  // Leaving at t = 4.5 s instead, the robot's front (4.95 at the wait) meets the door's face
  // x = 5 at t = 4.55 s, when the door's lower edge (1.75 (t - 4) = 0.9625 m) is below the
  // robot's top (2.2 m).
  Plan early = p;
  early.times = {0, 3.75, 4.5, 8.75};
  const TimedMotionCheck h = check_timed_motion(s, early.waypoints, early.times);
  ASSERT_TRUE(h.first_contact.has_value());
  EXPECT_EQ(h.first_contact->obstacle, "door");
  EXPECT_NEAR(h.first_contact->time, 4.55, 1e-9);
  EXPECT_NEAR(h.first_contact->robot.x, 4.8, 1e-9);
  EXPECT_EQ(h.first_contact->segment, 2u);
}

TEST(BundledMoving, CrossingAndRevolvingDoorJudgeHandWrittenPlans) {
  // Crossing: straight on at 1 m/s from t = 0 the robot (rows [2.3, 2.7]) is in the "slow"
  // block's column (x in [3.5, 4.3]) from t = 2.3 s; the block rises at 0.3 m/s from y in
  // [1, 1.6], so its top 1.6 + 0.3 t meets the robot's bottom 2.3 at t = 7/3 s (x = 10/3).
  const Scenario crossing = load_scenario(moving_file("crossing"));
  const TimedMotionCheck rush = check_timed_motion(crossing, {{1, 2.5, 0}, {13, 2.5, 0}}, {0, 12});
  ASSERT_TRUE(rush.first_contact.has_value());
  EXPECT_EQ(rush.first_contact->obstacle, "slow");
  EXPECT_NEAR(rush.first_contact->time, 7.0 / 3.0, 1e-9);
  EXPECT_NEAR(rush.first_contact->robot.x, 10.0 / 3.0, 1e-9);
  // Revolving door: the bar turns at pi / 4 rad/s from 3 pi / 8. Straight on at 1 m/s the
  // robot meets it below the pivot (at about t = 4.9 s); reaching x = 4.3 at t = 3.3 s and
  // waiting there until t = 4 s, it passes behind the bar's lower half.
  const Scenario door = load_scenario(moving_file("revolving-door"));
  const TimedMotionCheck straight = check_timed_motion(door, {{1, 2.2, 0}, {11, 2.2, 0}}, {0, 10});
  ASSERT_TRUE(straight.first_contact.has_value());
  EXPECT_EQ(straight.first_contact->obstacle, "bar");
  EXPECT_NEAR(straight.first_contact->time, 4.88, 0.01);
  const TimedMotionCheck waiting =
      check_timed_motion(door, {{1, 2.2, 0}, {4.3, 2.2, 0}, {4.3, 2.2, 0}, {11, 2.2, 0}}, {0, 3.3, 4.0, 10.7});
  EXPECT_TRUE(waiting.collision_free);
  EXPECT_GT(waiting.closest[0].distance, 0.05);  // the scenario's margin, with room to spare
}

}  // namespace
}  // namespace freeway::scenarios
