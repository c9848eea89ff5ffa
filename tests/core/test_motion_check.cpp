#include <gtest/gtest.h>

#include <cmath>

#include "freeway/core/motion_check.hpp"

using namespace freeway;

namespace {

Scenario world_with(const Polygon& robot, std::vector<Obstacle> obstacles) {
  Scenario s;
  s.name = "motion-check";
  s.bounds = {{0, 0}, {10, 10}};
  s.robot.polygon = robot;
  s.obstacles = std::move(obstacles);
  finalize(s);
  return s;
}

Polygon square(double half) {
  return rectangle(-half, -half, 2 * half, 2 * half);
}

double deg(double d) {
  return d * M_PI / 180.0;
}

}  // namespace

TEST(MotionCheck, TranslationPastAWallHasTheExactClearance) {
  Scenario s = world_with(square(0.5), {{"wall", rectangle(4, 3, 2, 1), {}}});
  MotionCheck m = check_motion(s, {{2, 2, 0}, {8, 2, 0}}, {Motion::translate});
  EXPECT_TRUE(m.collision_free);
  EXPECT_TRUE(m.exact);
  EXPECT_NEAR(m.min_clearance, 0.5, 1e-12);
  EXPECT_EQ(m.obstacle, "wall");
  EXPECT_EQ(m.segment, 0u);
  EXPECT_NEAR(m.robot_point.y, 2.5, 1e-12);
  EXPECT_NEAR(m.obstacle_point.y, 3.0, 1e-12);
  ASSERT_EQ(m.segment_clearance.size(), 1u);
  EXPECT_NEAR(m.segment_clearance[0], 0.5, 1e-12);
}

TEST(MotionCheck, DiagonalPastACornerHasTheExactClearance) {
  // The square's upper-right corner runs along x + y = 7.5, past the block's corner (4, 4).
  Scenario s = world_with(square(0.5), {{"block", rectangle(4, 4, 2, 2), {}}});
  MotionCheck m = check_motion(s, {{2, 4.5, 0}, {4.5, 2, 0}}, {Motion::translate});
  EXPECT_TRUE(m.collision_free);
  EXPECT_TRUE(m.exact);
  EXPECT_NEAR(m.min_clearance, 0.5 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(m.obstacle, "block");
  EXPECT_NEAR(m.obstacle_point.x, 4.0, 1e-12);
  EXPECT_NEAR(m.obstacle_point.y, 4.0, 1e-12);
}

TEST(MotionCheck, SegmentThatClipsACornerIsNotFree) {
  Scenario s = world_with(square(0.5), {{"block", rectangle(4, 4, 2, 2), {}}});
  // Both ends are clear of the block; the sweep cuts its corner.
  MotionCheck ends = check_motion(s, {{2, 5.5, 0}}, {});
  EXPECT_TRUE(ends.collision_free);
  MotionCheck ends2 = check_motion(s, {{5.5, 2, 0}}, {});
  EXPECT_TRUE(ends2.collision_free);
  MotionCheck m = check_motion(s, {{2, 5.5, 0}, {5.5, 2, 0}}, {Motion::translate});
  EXPECT_FALSE(m.collision_free);
  EXPECT_EQ(m.min_clearance, 0.0);
  ASSERT_TRUE(m.collision_segment.has_value());
  EXPECT_EQ(*m.collision_segment, 0u);
  EXPECT_EQ(m.collision_obstacle, "block");
  // The sweep's corner line x + y = 8.5 is 0.5 / sqrt(2) deep past the corner (4, 4).
  EXPECT_NEAR(m.penetration, 0.5 / std::sqrt(2.0), 1e-12);
}

TEST(MotionCheck, GrazingACornerExactlyIsTouchingNotColliding) {
  // The sweep's edge x + y = 8 passes exactly through the block's corner (4, 4).
  Scenario s = world_with(square(0.5), {{"block", rectangle(4, 4, 2, 2), {}}});
  MotionCheck m = check_motion(s, {{2, 5, 0}, {5, 2, 0}}, {Motion::translate});
  EXPECT_TRUE(m.collision_free);
  EXPECT_EQ(m.min_clearance, 0.0);
  EXPECT_FALSE(m.collision_segment.has_value());
  EXPECT_EQ(m.penetration, 0.0);
}

TEST(MotionCheck, MultiSegmentPathReportsTheWorstSegment) {
  Scenario s = world_with(square(0.25), {{"a", rectangle(3, 6, 1, 1), {}}, {"b", rectangle(7, 2, 1, 1), {}}});
  // Right along y = 5 (0.75 below "a"), then down along x = 6 (0.75 left of "b"'s face x=7).
  MotionCheck m = check_motion(s, {{1, 5, 0}, {6, 5, 0}, {6, 2.5, 0}}, {Motion::translate, Motion::translate});
  EXPECT_TRUE(m.collision_free);
  ASSERT_EQ(m.segment_clearance.size(), 2u);
  EXPECT_NEAR(m.segment_clearance[0], 0.75, 1e-12);
  EXPECT_NEAR(m.segment_clearance[1], 0.75, 1e-12);
  EXPECT_NEAR(m.min_clearance, 0.75, 1e-12);
}

TEST(MotionCheck, LeavingTheBoundsCollidesWithBounds) {
  Scenario s = world_with(square(0.5), {});
  MotionCheck inside = check_motion(s, {{2, 2, 0}, {8, 2, 0}}, {Motion::translate});
  EXPECT_TRUE(inside.collision_free);
  EXPECT_NEAR(inside.min_clearance, 1.5, 1e-12);
  EXPECT_EQ(inside.obstacle, "bounds");
  MotionCheck out = check_motion(s, {{2, 2, 0}, {9.8, 2, 0}}, {Motion::translate});
  EXPECT_FALSE(out.collision_free);
  EXPECT_EQ(out.collision_obstacle, "bounds");
}

TEST(MotionCheck, RotatingBarHitsAWallItsEndPosesClear) {
  // A 2 m bar turning from 30 to 150 degrees about its centre passes upright: its far
  // corner reaches sqrt(1 + 0.05^2) = 1.00125 m above the centre.
  const Polygon bar = rectangle(-1, -0.05, 2, 0.1);
  const double reach = std::hypot(1.0, 0.05);
  Scenario near = world_with(bar, {{"wall", rectangle(3, 5.9, 4, 0.6), {}}});
  EXPECT_TRUE(check_motion(near, {{5, 5, deg(30)}}, {}).collision_free);
  EXPECT_TRUE(check_motion(near, {{5, 5, deg(150)}}, {}).collision_free);
  MotionCheck hit = check_motion(near, {{5, 5, deg(30)}, {5, 5, deg(150)}}, {Motion::rotate});
  EXPECT_FALSE(hit.collision_free);
  EXPECT_EQ(hit.collision_obstacle, "wall");

  // The same turn with the wall 6.1: clear by 0.1 - (reach - 1) m, reported as a lower
  // bound within the arc tolerance.
  Scenario far = world_with(bar, {{"wall", rectangle(3, 6.1, 4, 0.6), {}}});
  MotionCheck ok = check_motion(far, {{5, 5, deg(30)}, {5, 5, deg(150)}}, {Motion::rotate});
  EXPECT_TRUE(ok.collision_free);
  EXPECT_FALSE(ok.exact);
  const double truth = 1.1 - reach;
  EXPECT_LE(ok.min_clearance, truth + 1e-12);
  EXPECT_GE(ok.min_clearance, truth - 1e-3 - 1e-12);
  EXPECT_EQ(ok.obstacle, "wall");
  // A finer tolerance tightens the bound.
  MotionCheck fine = check_motion(far, {{5, 5, deg(30)}, {5, 5, deg(150)}}, {Motion::rotate}, 1e-6);
  EXPECT_NEAR(fine.min_clearance, truth, 1e-6);
}

TEST(MotionCheck, RotationTakesTheShortestWay) {
  // A 1 m arm turning about its end at (5, 5), under a wall at y = 5.9.
  const Polygon arm = rectangle(0, -0.05, 1, 0.1);
  Scenario s = world_with(arm, {{"wall", rectangle(3, 5.9, 4, 0.6), {}}});
  // 30 to 150 degrees turns through 90: the arm points up into the wall.
  EXPECT_FALSE(check_motion(s, {{5, 5, deg(30)}, {5, 5, deg(150)}}, {Motion::rotate}).collision_free);
  // -30 to -150 degrees turns through -90, away from the wall; the nearest point is a
  // corner at the pivot, 0.05 cos 30 above it at either end.
  MotionCheck away = check_motion(s, {{5, 5, deg(-30)}, {5, 5, deg(-150)}}, {Motion::rotate});
  EXPECT_TRUE(away.collision_free);
  EXPECT_NEAR(away.min_clearance, 0.9 - 0.05 * std::cos(deg(30)), 1e-3);
  EXPECT_LE(away.min_clearance, 0.9 - 0.05 * std::cos(deg(30)) + 1e-12);
  // 150 to 390 degrees is -120 degrees the short way round: through 90, into the wall.
  MotionCheck into = check_motion(s, {{5, 5, deg(150)}, {5, 5, deg(390)}}, {Motion::rotate});
  EXPECT_FALSE(into.collision_free);
  // -30 to 210 degrees is the same -120 degree turn (not +240 through 90): clear.
  EXPECT_TRUE(check_motion(s, {{5, 5, deg(-30)}, {5, 5, deg(210)}}, {Motion::rotate}).collision_free);
}

TEST(MotionCheck, PointRobotSweepsASegment) {
  Scenario s = world_with(Polygon{}, {{"block", rectangle(4, 3, 2, 2), {}}});
  MotionCheck m = check_motion(s, {{1, 2.25, 0}, {9, 2.25, 0}}, {Motion::translate});
  EXPECT_TRUE(m.collision_free);
  EXPECT_NEAR(m.min_clearance, 0.75, 1e-12);
  EXPECT_EQ(m.obstacle, "block");
  MotionCheck through = check_motion(s, {{1, 4, 0}, {9, 4, 0}}, {Motion::translate});
  EXPECT_FALSE(through.collision_free);
  EXPECT_NEAR(through.penetration, 1.0, 1e-12);
  // Sliding along the block's face touches without entering.
  MotionCheck along = check_motion(s, {{1, 3, 0}, {9, 3, 0}}, {Motion::translate});
  EXPECT_TRUE(along.collision_free);
  EXPECT_EQ(along.min_clearance, 0.0);
}

TEST(MotionCheck, RejectsMismatchedMotions) {
  Scenario s = world_with(square(0.5), {});
  EXPECT_THROW(check_motion(s, {}, {}), std::invalid_argument);
  EXPECT_THROW(check_motion(s, {{1, 1, 0}}, {Motion::translate}), std::invalid_argument);
}
