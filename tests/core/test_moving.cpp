// Keyframed obstacle motions (ObstacleMotion) and the space-time checks against them
// (moving_check.hpp): analytic poses, periods, breakpoints, first contacts and closest
// approaches, and the check against brute force (time sampled finely) on small random cases.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "freeway/core/distance.hpp"
#include "freeway/core/moving.hpp"
#include "freeway/core/moving_check.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway {
namespace {

ObstacleMotion motion(std::vector<Keyframe> k, Repeat r, Vec2 pivot = {}) {
  ObstacleMotion m;
  m.keyframes = std::move(k);
  m.repeat = r;
  m.pivot = pivot;
  return m;
}

void expect_displacement(const Displacement& d, double dx, double dy, double dtheta, const char* what) {
  EXPECT_NEAR(d.dx, dx, 1e-12) << what;
  EXPECT_NEAR(d.dy, dy, 1e-12) << what;
  EXPECT_NEAR(d.dtheta, dtheta, 1e-12) << what;
}

TEST(ObstacleMotion, OnceInterpolatesThenHoldsTheLastPose) {
  const ObstacleMotion m = motion({{0, 0, 0, 0}, {2, 2, 0, 0}, {4, 2, 2, 1}}, Repeat::once);
  EXPECT_TRUE(std::isinf(m.period()));
  expect_displacement(m.at(-1), 0, 0, 0, "before the start");
  expect_displacement(m.at(1), 1, 0, 0, "first interval");
  expect_displacement(m.at(3), 2, 1, 0.5, "second interval");
  expect_displacement(m.at(10), 2, 2, 1, "held");
  expect_displacement(m.rate_at(1), 1, 0, 0, "rate 1");
  expect_displacement(m.rate_at(2), 0, 1, 0.5, "right derivative at a keyframe");
  expect_displacement(m.rate_at(4), 0, 0, 0, "after the end");
  EXPECT_EQ(m.local_time(3), 3.0);
  EXPECT_EQ(m.local_time(9), 4.0);
  EXPECT_EQ(m.breakpoints(0.5, 10), (std::vector<double>{2, 4}));
  EXPECT_EQ(m.breakpoints(2, 4), std::vector<double>{});  // strictly inside only
  EXPECT_FALSE(m.is_static());
}

TEST(ObstacleMotion, LoopJumpsBackToTheFirstKeyframe) {
  const ObstacleMotion m = motion({{0, 0, 0, 0}, {1, 1, 0, 0}, {2, 0, 0, 0}}, Repeat::loop);
  EXPECT_EQ(m.period(), 2.0);
  EXPECT_EQ(m.local_time(3.5), 1.5);
  expect_displacement(m.at(2.5), 0.5, 0, 0, "second lap");
  expect_displacement(m.at(3.5), 0.5, 0, 0, "second lap, way back");
  expect_displacement(m.rate_at(3.5), -1, 0, 0, "second lap, rate back");
  EXPECT_EQ(m.breakpoints(0, 4.5), (std::vector<double>{1, 2, 3, 4}));
}

TEST(ObstacleMotion, PingPongPendulumHasAnExactPeriod) {
  // A 2 m bar hanging from its top end at (0, 0), swinging between -0.5 and 0.5 rad in 1 s.
  const Polygon bar = rectangle(-0.05, -2, 0.1, 2);
  const ObstacleMotion m = motion({{0, 0, 0, -0.5}, {1, 0, 0, 0.5}}, Repeat::ping_pong, {0, 0});
  EXPECT_EQ(m.period(), 2.0);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0, 1.5}) {
    const Displacement a = m.at(t), b = m.at(t + m.period()), c = m.at(t + 5 * m.period());
    EXPECT_EQ(a, b) << t;
    EXPECT_EQ(a, c) << t;
  }
  expect_displacement(m.at(1.5), 0, 0, 0, "half way back");
  expect_displacement(m.rate_at(0.5), 0, 0, 1, "swinging forwards");
  expect_displacement(m.rate_at(1.5), 0, 0, -1, "swinging back");
  expect_displacement(m.rate_at(1.0), 0, 0, -1, "right derivative at the turning point");
  EXPECT_EQ(m.local_time(1.25), 0.75);
  EXPECT_EQ(m.breakpoints(0, 5), (std::vector<double>{1, 2, 3, 4}));
  // About its pivot: the pivot stays, the free end moves on a circle of radius 2.
  const Polygon p = m.polygon_at(bar, 0.5);  // dtheta 0: hanging straight down
  for (std::size_t i = 0; i < bar.size(); ++i) {
    EXPECT_NEAR(p[i].x, bar[i].x, 1e-12);
    EXPECT_NEAR(p[i].y, bar[i].y, 1e-12);
  }
  const Vec2 end = m.apply(m.at(0), {0, -2});
  EXPECT_NEAR(end.x, -2 * std::sin(0.5), 1e-12);  // swung to the left at t = 0
  EXPECT_NEAR(end.y, -2 * std::cos(0.5), 1e-12);
}

TEST(ObstacleMotion, StaticWhenEveryKeyframeIsTheSame) {
  EXPECT_TRUE(motion({{0, 1, 2, 0}, {3, 1, 2, 0}}, Repeat::loop).is_static());
  EXPECT_TRUE(motion({{0, 0, 0, 0}}, Repeat::once).is_static());
  EXPECT_FALSE(motion({{0, 0, 0, 0}, {1, 0, 0, 0.1}}, Repeat::once).is_static());
}

// ---------------------------------------------------------------------------------------
// Space-time checks

Scenario world_with(Obstacle o, const Polygon& robot) {
  Scenario s;
  s.name = "test";
  s.bounds = {{-100, -100}, {100, 100}};
  s.robot.polygon = robot;
  s.obstacles.push_back(std::move(o));
  finalize(s);
  return s;
}

Obstacle moving(const std::string& name, const Polygon& p, ObstacleMotion m) {
  Obstacle o;
  o.name = name;
  o.polygon = p;
  o.motion = std::move(m);
  return o;
}

const Polygon kSquare = rectangle(-0.5, -0.5, 1, 1);

TEST(MovingCheck, HeadOnTranslationsMeetAtTheAnalyticTime) {
  // The robot (unit square) goes right at 1 m/s from x = 0; a unit square starting at x = 4
  // comes left at 1 m/s: the faces meet when 0.5 + t = 3.5 - t, at t = 1.5 s.
  const Obstacle o = moving("car", rectangle(3.5, -0.5, 1, 1), motion({{0, 0, 0, 0}, {10, -10, 0, 0}}, Repeat::once));
  const Scenario s = world_with(o, kSquare);
  const TimedMotionCheck c = check_timed_motion(s, {{0, 0, 0}, {10, 0, 0}}, {0, 10});
  EXPECT_FALSE(c.collision_free);
  ASSERT_TRUE(c.first_contact.has_value());
  EXPECT_EQ(c.first_contact->obstacle, "car");
  EXPECT_NEAR(c.first_contact->time, 1.5, 1e-12);
  EXPECT_NEAR(c.first_contact->robot.x, 1.5, 1e-12);
  EXPECT_GT(c.penetration, 0.5);
  ASSERT_EQ(c.closest.size(), 1u);
  EXPECT_EQ(c.closest[0].distance, 0.0);
}

TEST(MovingCheck, ClosestApproachOfATranslationIsExact) {
  // A point robot crosses below a unit square sinking at 0.1 m/s: relative to the square it
  // moves along (1, 0.1) and passes its lower-right corner at 0.95 / sqrt(1.01) m, at
  // t = 5.5 + 0.19 / 2.02 s.
  const Obstacle o = moving("sinker", rectangle(-0.5, 1.5, 1, 1), motion({{0, 0, 0, 0}, {10, 0, -1, 0}}, Repeat::once));
  const Scenario s = world_with(o, Polygon{});
  const TimedMotionCheck c = check_timed_motion(s, {{-5, 0, 0}, {5, 0, 0}}, {0, 10});
  EXPECT_TRUE(c.collision_free);
  ASSERT_EQ(c.closest.size(), 1u);
  EXPECT_NEAR(c.closest[0].distance, 0.95 / std::sqrt(1.01), 1e-12);
  EXPECT_NEAR(c.closest[0].time, 5.5 + 0.19 / 2.02, 1e-9);
  EXPECT_TRUE(c.closest[0].exact);
  EXPECT_NEAR(distance(c.closest[0].robot_point, c.closest[0].obstacle_point), c.closest[0].distance, 1e-9);
}

TEST(MovingCheck, WaitingLetsTheObstaclePass) {
  // A unit square crosses the robot's line (y = 0) going up at 1 m/s from y in [-3.5, -2.5]:
  // it overlaps the robot's rows [-0.5, 0.5] for t in (2, 4). Going on at 2 m/s from x = -5,
  // the robot overlaps its columns for t in (2, 3): the corners meet at t = 2 s. Waiting at
  // x = -2 until t = 4 s, then going at 2 m/s, it passes the square's lower-left corner at
  // sqrt((1 - 2u)^2 + u^2), smallest at u = 0.4 s: sqrt(0.2) m at t = 4.4 s.
  const Obstacle o =
      moving("crosser", rectangle(-0.5, -3.5, 1, 1), motion({{0, 0, 0, 0}, {10, 0, 10, 0}}, Repeat::once));
  const Scenario s = world_with(o, kSquare);
  const TimedMotionCheck rush = check_timed_motion(s, {{-5, 0, 0}, {5, 0, 0}}, {0, 5});
  ASSERT_TRUE(rush.first_contact.has_value());
  EXPECT_NEAR(rush.first_contact->time, 2.0, 1e-12);
  EXPECT_NEAR(rush.first_contact->robot.x, -1.0, 1e-12);
  const TimedMotionCheck wait =
      check_timed_motion(s, {{-5, 0, 0}, {-2, 0, 0}, {-2, 0, 0}, {5, 0, 0}}, {0, 1.5, 4, 7.5});
  EXPECT_TRUE(wait.collision_free) << wait.first_contact->time;
  ASSERT_EQ(wait.closest.size(), 1u);
  EXPECT_NEAR(wait.closest[0].distance, std::sqrt(0.2), 1e-12);
  EXPECT_NEAR(wait.closest[0].time, 4.4, 1e-9);
  EXPECT_EQ(wait.closest[0].segment, 2u);
  EXPECT_NEAR(wait.closest[0].robot.x, -1.2, 1e-9);
}

TEST(MovingCheck, ARotatingBarIsBoundedFromBelowAndItsContactFound) {
  // A 4 m x 0.1 m bar turning counter-clockwise about its middle at the origin at 1 rad/s.
  const Obstacle bar =
      moving("bar", rectangle(-2, -0.05, 4, 0.1), motion({{0, 0, 0, 0}, {10, 0, 0, 10}}, Repeat::once, {0, 0}));
  const Scenario s = world_with(bar, Polygon{});
  // A point robot waiting at (0, 2.5) for 3 s: the bar's end face passes 0.5 m below it
  // (upright, at t = pi / 2); the clearance is a lower bound within the arc tolerance.
  const TimedMotionCheck far = check_timed_motion(s, {{0, 2.5, 0}, {0, 2.5, 0}}, {0, 3});
  EXPECT_TRUE(far.collision_free);
  EXPECT_FALSE(far.closest[0].exact);
  EXPECT_LE(far.closest[0].distance, 0.5 + 1e-12);
  EXPECT_GE(far.closest[0].distance, 0.5 - 2e-3);
  // Waiting at (0, 1.5), the robot is in the bar's frame at 1.5 (sin t, cos t): inside once
  // 1.5 cos t < 0.05, from t = pi / 2 - asin(1 / 30) s (found no later, within the tolerance).
  const TimedMotionCheck hit = check_timed_motion(s, {{0, 1.5, 0}, {0, 1.5, 0}}, {0, 3});
  ASSERT_TRUE(hit.first_contact.has_value());
  const double t_hit = M_PI / 2 - std::asin(1.0 / 30.0);
  EXPECT_LE(hit.first_contact->time, t_hit + 1e-9);
  EXPECT_GE(hit.first_contact->time, t_hit - 2e-3);
}

TEST(MovingCheck, SweptRegionOfASlidingDoorIsItsHull) {
  const Obstacle door =
      moving("door", rectangle(5, 0, 0.4, 4), motion({{0, 0, 0, 0}, {4, 0, 0, 0}, {6, 0, 3.5, 0}}, Repeat::once));
  Scenario s = world_with(door, kSquare);
  const std::vector<Polygon> swept = swept_region(s.obstacles[0], 0, 10);
  double total = 0;
  for (const Polygon& p : swept) total += area(p);
  // At rest on [0, 4] (the piece itself), rising on [4, 6] (x in [5, 5.4], y in [0, 7.5]), held.
  EXPECT_NEAR(total, 1.6 + 3.0 + 1.6, 1e-12);
  const Box b = bounding_box(swept);
  EXPECT_NEAR(b.max.y, 7.5, 1e-12);
  EXPECT_NEAR(b.min.x, 5.0, 1e-12);
}

// ---------------------------------------------------------------------------------------
// Against brute force: time sampled finely, the robot placed by the timed plan and the
// obstacle by its motion.

struct Sampled {
  double min_distance = std::numeric_limits<double>::infinity();
  double min_time = 0;
  std::optional<double> first_overlap;
};

Sampled sample(const Scenario& s, const std::vector<TimedSegment>& segs, int per_segment) {
  Sampled out;
  const Obstacle& o = s.obstacles[0];
  for (const TimedSegment& seg : segs) {
    for (int k = 0; k <= per_segment; ++k) {
      const double t = seg.t0 + (seg.t1 - seg.t0) * k / per_segment;
      const Pose p = seg.at(t);
      for (const Polygon& rp : s.robot.pieces) {
        const Polygon placed = transformed(rp, p);
        for (const Polygon& q : o.pieces_at(t)) {
          const double d = convex_distance(placed, q).distance;
          if (d < out.min_distance) {
            out.min_distance = d;
            out.min_time = t;
          }
          if (d == 0.0 && !out.first_overlap) out.first_overlap = t;
        }
      }
    }
  }
  return out;
}

TEST(MovingCheck, AgreesWithBruteForceOnSmallRandomWorlds) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(-1, 1);
  int exact_cases = 0, contacts = 0;
  for (int trial = 0; trial < 45; ++trial) {
    const bool rotating = trial % 3 == 2;
    const Polygon robot = trial % 2 ? rectangle(-0.3, -0.2, 0.6, 0.4) : Polygon{{{-0.3, -0.2}, {0.3, -0.2}, {0, 0.3}}};
    const Polygon box =
        rectangle(u(rng) * 2 - 0.5, u(rng) * 2 - 0.5, 0.6 + 0.5 * (u(rng) + 1), 0.4 + 0.5 * (u(rng) + 1));
    const ObstacleMotion m = motion({{0, 0, 0, 0},
                                     {1 + u(rng) * 0.5, 2 * u(rng), 2 * u(rng), rotating ? u(rng) : 0.0},
                                     {3, 2 * u(rng), 2 * u(rng), rotating ? 2 * u(rng) : 0.0}},
                                    trial % 4 == 0 ? Repeat::ping_pong : Repeat::once, centroid(box));
    const Scenario s = world_with(moving("o", box, m), robot);
    const std::vector<Pose> wp = {{-3 + u(rng), u(rng), 0},
                                  {u(rng), u(rng), rotating ? u(rng) : 0.0},
                                  {3 + u(rng), u(rng), rotating ? u(rng) : 0.0}};
    const std::vector<double> times = {0, 1.5 + u(rng), 4 + u(rng)};
    const TimedMotionCheck c = check_timed_motion(s, wp, times);
    const Sampled b = sample(s, timed_segments(wp, times), 2000);
    ASSERT_EQ(c.closest.size(), 1u);
    // Every point moves at most ~8 m/s here; 2000 samples per segment of <= 4 s: 16 mm apart.
    const double sampling = 8.0 * 4.0 / 2000;
    EXPECT_LE(c.closest[0].distance, b.min_distance + 1e-9) << "trial " << trial;
    if (b.first_overlap) {
      ASSERT_TRUE(c.first_contact.has_value()) << "trial " << trial;
      EXPECT_LE(c.first_contact->time, *b.first_overlap + 1e-9) << "trial " << trial;
      ++contacts;
    }
    if (!rotating) {
      ++exact_cases;
      EXPECT_TRUE(c.closest[0].exact);
      EXPECT_GE(c.closest[0].distance, b.min_distance - sampling) << "trial " << trial;
      if (c.first_contact) {
        EXPECT_LE(b.min_distance, sampling) << "trial " << trial;
        if (b.first_overlap) {
          EXPECT_GE(c.first_contact->time, *b.first_overlap - 4.0 / 2000 - 1e-9);
        }
      }
    } else {
      EXPECT_GE(c.closest[0].distance, b.min_distance - sampling - 2e-3) << "trial " << trial;
      if (c.first_contact && !b.first_overlap) {
        EXPECT_LE(b.min_distance, sampling + 2e-3) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(exact_cases, 25);
  EXPECT_GT(contacts, 5);  // the cases cover collisions too
}

TEST(MovingCheck, ScheduleWithinTheRobotsLimits) {
  const MotionLimits l{1.0, 2.0, 1.5, 3.0};
  const std::vector<Pose> wp = {{0, 0, 0}, {2, 0, 0}, {2, 0, 0}, {2, 0, 1.5}};
  EXPECT_TRUE(check_schedule(wp, {0, 2, 3, 4}, l).within_limits);
  const ScheduleCheck fast = check_schedule(wp, {0, 1.9, 3, 4}, l);
  EXPECT_FALSE(fast.within_limits);
  EXPECT_EQ(fast.first_violation, 0u);
  EXPECT_NEAR(fast.max_speed, 2 / 1.9, 1e-12);
  const ScheduleCheck turn = check_schedule(wp, {0, 2, 3, 3.5}, l);
  EXPECT_EQ(turn.first_violation, 2u);
  EXPECT_NEAR(turn.max_turn_rate, 3.0, 1e-12);
  EXPECT_THROW(check_schedule(wp, {0, 1}, l), std::invalid_argument);
}

TEST(MovingCheck, FrozenAndStaticParts) {
  const Obstacle door = moving("door", rectangle(5, 0, 0.4, 4), motion({{0, 0, 0, 0}, {2, 0, 2, 0}}, Repeat::once));
  Scenario s = world_with(door, kSquare);
  Obstacle wall;
  wall.name = "wall";
  wall.polygon = rectangle(0, 5, 1, 1);
  s.obstacles.push_back(wall);
  finalize(s);
  EXPECT_EQ(without_moving_obstacles(s).obstacles.size(), 1u);
  EXPECT_EQ(without_moving_obstacles(s).obstacles[0].name, "wall");
  const Scenario f = frozen_at(s, 1.0);
  EXPECT_FALSE(f.has_moving_obstacles());
  EXPECT_NEAR(bounding_box(f.obstacles[0].polygon).min.y, 1.0, 1e-12);
  EXPECT_NEAR(bounding_box(f.obstacles[0].pieces).min.y, 1.0, 1e-12);
}

}  // namespace
}  // namespace freeway
