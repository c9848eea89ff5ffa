#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "freeway/sim/reference.hpp"

using namespace freeway;
using namespace freeway::sim;

TEST(Trapezoid, ReachesCruiseSpeedOnALongSegment) {
  Trapezoid p = Trapezoid::make(10.0, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(p.t_ramp, 0.5);
  EXPECT_DOUBLE_EQ(p.t_cruise, 9.5);
  EXPECT_DOUBLE_EQ(p.duration(), 10.5);
  EXPECT_DOUBLE_EQ(p.position(0.5), 0.25);
  EXPECT_DOUBLE_EQ(p.position(5.0), 4.75);
  EXPECT_DOUBLE_EQ(p.position(10.5), 10.0);
  EXPECT_DOUBLE_EQ(p.rate(3.0), 1.0);
  EXPECT_DOUBLE_EQ(p.time_at(4.75), 5.0);
  EXPECT_NEAR(p.time_at(p.position(10.2)), 10.2, 1e-12);
}

TEST(Trapezoid, IsTriangularOnAShortSegment) {
  Trapezoid p = Trapezoid::make(0.18, 1.0, 2.0);
  EXPECT_NEAR(p.peak_rate, 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(p.t_cruise, 0.0);
  EXPECT_NEAR(p.duration(), 0.6, 1e-12);
  EXPECT_NEAR(p.position(0.3), 0.09, 1e-12);
  EXPECT_EQ(Trapezoid::make(0.0, 1.0, 2.0).duration(), 0.0);
}

TEST(Reference, StopsAtEveryWaypointAndTurnsTheShortWay) {
  const std::vector<Pose> w = {{0, 0, 0}, {2, 0, 0}, {2, 0, 1.5 * M_PI}, {2, 3, 1.5 * M_PI}};
  Reference ref(w, {Motion::translate, Motion::rotate, Motion::translate}, {1.0, 2.0, 1.0, 2.0}, 0.0);
  ASSERT_EQ(ref.segments().size(), 3u);
  // 3/2 pi is a -pi/2 turn the short way.
  EXPECT_NEAR(ref.segments()[1].to.theta, -0.5 * M_PI, 1e-12);
  EXPECT_TRUE(ref.segments()[1].turn_profile);
  EXPECT_NEAR(ref.final_pose().theta, -0.5 * M_PI, 1e-12);
  const double t1 = ref.segments()[1].t0;
  EXPECT_EQ(ref.pose_at(t1), (Pose{2, 0, 0}));
  // Halfway through the turn, position fixed.
  const double tm = t1 + 0.5 * ref.segments()[1].duration();
  EXPECT_NEAR(ref.pose_at(tm).theta, -0.25 * M_PI, 1e-12);
  EXPECT_EQ(ref.pose_at(tm).position(), (Vec2{2, 0}));
  EXPECT_NEAR(ref.duration(),
              Trapezoid::make(2, 1, 2).duration() + Trapezoid::make(0.5 * M_PI, 1, 2).duration() +
                  Trapezoid::make(3, 1, 2).duration(),
              1e-12);
  EXPECT_EQ(ref.pose_at(1e9).position(), (Vec2{2, 3}));
}

TEST(Reference, RejectsMismatchedMotions) {
  EXPECT_THROW(Reference({{0, 0, 0}}, {Motion::translate}, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(Reference({}, {}, {}, 0.0), std::invalid_argument);
}

TEST(Reference, WrapAngle) {
  EXPECT_NEAR(wrap_angle(1.5 * M_PI), -0.5 * M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-15);
}

TEST(TimedReference, IsLinearInTimeBetweenWaypointsAndWaitsWhereThePoseRepeats) {
  const std::vector<Pose> w = {{0, 0, 0}, {2, 0, 0}, {2, 0, 0}, {2, 3, 3.0}};
  const std::vector<Motion> m(3, Motion::translate);
  const MotionLimits limits{1.0, 2.0, 1.5, 3.0};
  const Reference ref(w, m, {0, 4, 5.5, 8}, limits, 0.0);
  EXPECT_DOUBLE_EQ(ref.duration(), 8.0);
  EXPECT_DOUBLE_EQ(ref.pose_at(1.0).x, 0.5);
  EXPECT_DOUBLE_EQ(ref.pose_at(3.0).x, 1.5);
  EXPECT_EQ(ref.pose_at(5.0), (Pose{2, 0, 0}));
  const Pose p = ref.pose_at(6.75);
  EXPECT_DOUBLE_EQ(p.y, 1.5);
  EXPECT_DOUBLE_EQ(p.theta, 1.5);  // the heading at a constant rate, the shortest turn
  EXPECT_EQ(ref.pose_at(9.0), ref.final_pose());
  EXPECT_DOUBLE_EQ(ref.waiting_time(), 1.5);
  // Without times: the rest-to-rest reference, which never waits.
  const Reference untimed(w, m, {}, limits, 0.0);
  const Reference plain(w, m, limits, 0.0);
  EXPECT_EQ(untimed.duration(), plain.duration());
  EXPECT_EQ(untimed.pose_at(1.234), plain.pose_at(1.234));
  EXPECT_EQ(untimed.waiting_time(), 0.0);
}

TEST(TimedReference, TurnsByTheShortestSignedAngle) {
  const Reference ref({{0, 0, 3.0}, {0, 0, -3.0}}, {Motion::rotate}, {0, 2}, {1.0, 2.0, 1.5, 3.0}, 3.0);
  // From 3 rad to -3 rad the short way: through pi, +0.283 rad.
  EXPECT_NEAR(ref.pose_at(1.0).theta, 3.0 + 0.5 * (2 * M_PI - 6.0), 1e-12);
}

TEST(TimedReference, AWaitAtTheGoalIsNotWaiting) {
  const Reference ref({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}, {Motion::translate, Motion::translate}, {0, 1, 3},
                      {1.0, 2.0, 1.5, 3.0}, 0.0);
  EXPECT_DOUBLE_EQ(ref.duration(), 3.0);
  EXPECT_DOUBLE_EQ(ref.waiting_time(), 0.0);
}

TEST(TimedReference, RejectsTimesThatAreNotASchedule) {
  const std::vector<Pose> w = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Motion> m = {Motion::translate};
  const MotionLimits l;
  EXPECT_THROW(Reference(w, m, {0}, l, 0.0), std::invalid_argument);
  EXPECT_THROW(Reference(w, m, {1, 2}, l, 0.0), std::invalid_argument);
  EXPECT_THROW(Reference(w, m, {0, -1}, l, 0.0), std::invalid_argument);
  EXPECT_THROW(Reference(w, m, {0, 0}, l, 0.0), std::invalid_argument);
  EXPECT_THROW(Reference(w, m, {0, std::nan("")}, l, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(Reference({{0, 0, 0}, {0, 0, 0}}, m, {0, 0}, l, 0.0));
}

TEST(Reference, TranslateRotateMovesAndTurnsTogetherWithinBothLimits) {
  // 2 m and a quarter turn at once: the distance's profile is the longer (limits 1 m/s,
  // 2 m/s^2, 1 rad/s, 2 rad/s^2), so the turn follows it in proportion.
  const Reference ref({{0, 0, 0}, {2, 0, 0.5 * M_PI}}, {Motion::translate_rotate}, {1.0, 2.0, 1.0, 2.0}, 0.0);
  ASSERT_EQ(ref.segments().size(), 1u);
  EXPECT_EQ(ref.segments()[0].motion, Motion::translate_rotate);
  EXPECT_FALSE(ref.segments()[0].turn_profile);
  const double T = ref.duration();
  EXPECT_NEAR(T, std::max(Trapezoid::make(2, 1, 2).duration(), Trapezoid::make(0.5 * M_PI, 1, 2).duration()), 1e-12);
  const Pose mid = ref.pose_at(0.5 * T);
  EXPECT_NEAR(mid.x, 1.0, 1e-12);
  EXPECT_NEAR(mid.y, 0.0, 1e-12);
  EXPECT_NEAR(mid.theta, 0.25 * M_PI, 1e-12);
  // Neither rate exceeds its limit anywhere.
  for (int k = 0; k < 100; ++k) {
    const double t = T * k / 100.0, dt = T / 1000.0;
    const Pose a = ref.pose_at(t), b = ref.pose_at(t + dt);
    EXPECT_LE(distance(a.position(), b.position()) / dt, 1.0 + 1e-9);
    EXPECT_LE(std::abs(b.theta - a.theta) / dt, 1.0 + 1e-9);
  }
  // A turn longer than the distance sets the pace instead.
  const Reference turning({{0, 0, 0}, {0.1, 0, 3.0}}, {Motion::translate_rotate}, {1.0, 2.0, 1.0, 2.0}, 0.0);
  EXPECT_TRUE(turning.segments()[0].turn_profile);
  EXPECT_NEAR(turning.duration(), Trapezoid::make(3.0, 1, 2).duration(), 1e-12);
}
