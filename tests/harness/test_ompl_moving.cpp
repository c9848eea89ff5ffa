// A plan made in the static world, at t = 0 (the OMPL planners ignore motion), fails in
// Box2D against a door that closes on it: a contact with the door, named, at the time the
// geometry predicts from the reference trajectory and the door's polygon at each time.
#include <gtest/gtest.h>

#include <limits>

#include "freeway/core/distance.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/sim/execute.hpp"

using namespace freeway;

namespace {

/// A 10 m x 4 m corridor, the robot a 0.4 m square from (1, 1.5) to (9, 1.5), and a door
/// above it at t = 0 that slides down between t = 3 s and t = 5 s and closes it.
Scenario closing_door() {
  Scenario s;
  s.name = "closing-door";
  s.bounds = {{0, 0}, {10, 4}};
  s.robot.polygon = rectangle(-0.2, -0.2, 0.4, 0.4);
  Obstacle door;
  door.name = "door";
  door.polygon = rectangle(5, 3.9, 0.4, 4);
  ObstacleMotion m;
  m.keyframes = {{0, 0, 0, 0}, {3, 0, 0, 0}, {5, 0, -3.9, 0}};
  m.pivot = centroid(door.polygon);
  door.motion = m;
  s.obstacles.push_back(door);
  s.start = {1, 1.5, 0};
  s.goal = {9, 1.5, 0};
  finalize(s);
  return s;
}

double distance_at(const Scenario& s, const Pose& pose, double t) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& rp : s.robot.pieces) {
    Polygon placed = rp;
    for (Vec2& v : placed.vertices) v = pose.apply(v);
    for (const Polygon& op : s.obstacles[0].pieces_at(t)) best = std::min(best, convex_distance(placed, op).distance);
  }
  return best;
}

}  // namespace

TEST(OmplMoving, AStaticWorldPlanRunsIntoTheClosingDoorWhenPredicted) {
  const Scenario s = closing_door();
  const planner::PlannerInfo* info = planner::find_planner("ompl-rrtconnect");
  ASSERT_NE(info, nullptr);
  const ParamMap options = planner::resolve_options(*info, s.planner, {{"seed", 1.0}, {"margin", 0.05}});
  const Plan plan = planner::run_planner(*info, s, options);
  ASSERT_EQ(plan.status, PlanStatus::found) << plan.message;
  EXPECT_FALSE(plan.timed());

  const sim::SimOptions o = sim::SimOptions::from_params(s.sim, s);
  const sim::Execution ex = sim::execute(s, plan, o);
  EXPECT_EQ(ex.verdict, "fail");
  ASSERT_TRUE(ex.first_contact.has_value());
  EXPECT_EQ(ex.first_contact->obstacle, "door");
  ASSERT_FALSE(ex.reasons.empty());
  EXPECT_NE(ex.reasons[0].find("with \"door\""), std::string::npos) << ex.reasons[0];

  // The prediction: the plan's reference against the door at each time, sampled finely.
  const sim::Reference ref(plan.waypoints, plan.motions, o.limits, s.start.theta);
  double overlap = -1.0;
  for (double t = 0.0; t <= ref.duration(); t += 1e-4) {
    if (distance_at(s, ref.pose_at(t), t) == 0.0) {
      overlap = t;
      break;
    }
  }
  ASSERT_GT(overlap, 3.0) << "the door is open before t = 3 s";
  // Box2D touches at two skins (0.02 m), a step or two before the shapes would overlap.
  EXPECT_NEAR(ex.first_contact->t, overlap, 4 * o.dt) << "predicted " << overlap;
  ASSERT_EQ(ex.closest_approach.size(), 1u);
  EXPECT_EQ(ex.closest_approach[0].obstacle, "door");
  EXPECT_LT(ex.closest_approach[0].distance, 2 * ex.skin);
}
