// translate_rotate motions: check_motion's swept bound is sound (never above the exact
// clearance of the robot at any pose along the motion) and close to it, on random worlds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/plan.hpp"

using namespace freeway;

namespace {

Polygon random_convex(std::mt19937_64& rng, Vec2 c, double r) {
  std::uniform_real_distribution<double> u(-r, r);
  std::vector<Vec2> pts;
  for (int i = 0; i < 6; ++i) pts.push_back(c + Vec2{u(rng), u(rng)});
  return Polygon{convex_hull_points(pts)};
}

/// Exact clearance of the robot at `pose`: the smallest distance from each robot piece to
/// each obstacle piece and to the outside of the bounds; 0 when they touch or overlap.
double pose_clearance(const Scenario& s, const Pose& pose) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polygon& piece : s.robot.pieces) {
    Polygon placed;
    for (const Vec2& v : piece.vertices) placed.vertices.push_back(pose.apply(v));
    for (const Obstacle& o : s.obstacles) {
      for (const Polygon& q : o.pieces) best = std::min(best, convex_distance(placed, q).distance);
    }
    for (const Vec2& v : placed.vertices) {
      const double in =
          std::min({v.x - s.bounds.min.x, s.bounds.max.x - v.x, v.y - s.bounds.min.y, s.bounds.max.y - v.y});
      best = std::min(best, std::max(0.0, in));
    }
  }
  return best;
}

Pose along(const Pose& a, const Pose& b, double u) {
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.theta + u * wrap_angle(b.theta - a.theta)};
}

}  // namespace

TEST(MotionCheckCombined, NamesCostAndParse) {
  EXPECT_EQ(to_string(Motion::translate_rotate), "translate-rotate");
  EXPECT_EQ(parse_motion("translate-rotate"), Motion::translate_rotate);
  EXPECT_EQ(motion_names(), "\"translate\", \"rotate\", \"translate-rotate\"");
  // Its cost is its translation plus the weighted shortest turn.
  const std::vector<Pose> w{{0, 0, 3.0}, {3, 4, -3.0}};
  EXPECT_NEAR(motion_cost(w, {Motion::translate_rotate}, 2.0), 5.0 + 2.0 * (2 * M_PI - 6.0), 1e-12);
  EXPECT_NEAR(motion_cost(w, {Motion::translate}, 2.0), 5.0, 1e-12);
  EXPECT_NEAR(motion_cost(w, {Motion::rotate}, 2.0), 2.0 * (2 * M_PI - 6.0), 1e-12);
}

TEST(MotionCheckCombined, BoundIsSoundAndCloseOnRandomWorlds) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> x(0.5, 9.5), turn(-3.0, 3.0), size(0.3, 1.2);
  int free = 0, hit = 0;
  for (int trial = 0; trial < 80; ++trial) {
    Scenario s;
    s.name = "combined";
    s.bounds = {{0, 0}, {10, 10}};
    // A convex or an L-shaped (two-piece) robot about its reference point.
    s.robot.polygon = trial % 3 == 0
                          ? Polygon{{{-0.6, -0.2}, {0.6, -0.2}, {0.6, 0.6}, {0.2, 0.6}, {0.2, 0.2}, {-0.6, 0.2}}}
                          : random_convex(rng, {0, 0}, size(rng));
    for (int k = 0; k < 4; ++k) {
      std::string name = "o";  // appended, not concatenated: GCC 12 warns (-Wrestrict) on "o" + string
      name += std::to_string(k);
      s.obstacles.push_back({name, random_convex(rng, {x(rng), x(rng)}, size(rng)), {}});
    }
    finalize(s);
    const Pose a{x(rng), x(rng), turn(rng)};
    const Pose b{x(rng), x(rng), a.theta + turn(rng)};
    const MotionCheck m = check_motion(s, {a, b}, {Motion::translate_rotate});
    ASSERT_EQ(m.segment_clearance.size(), 1u);
    EXPECT_FALSE(m.exact && m.min_clearance < std::numeric_limits<double>::infinity());
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 1000; ++k) {
      const double c = pose_clearance(s, along(a, b, k / 1000.0));
      sampled = std::min(sampled, c);
      ASSERT_GE(c, m.min_clearance - 1e-9) << "trial " << trial << " at u = " << k / 1000.0;
      ASSERT_GE(c, m.segment_clearance[0] - 1e-9) << "trial " << trial;
    }
    if (sampled > 0.0) {
      // Close: within the arc tolerance (1e-3) of the true minimum, which the samples
      // overestimate by at most their spacing's worth.
      EXPECT_GE(m.min_clearance, sampled - 1e-3 - 5e-3) << "trial " << trial;
    }
    if (sampled > 2e-3) {
      EXPECT_TRUE(m.collision_free) << "trial " << trial << ": sampled clearance " << sampled;
      ++free;
    }
    if (!m.collision_free) ++hit;
    if (sampled == 0.0) {
      EXPECT_EQ(m.min_clearance, 0.0) << "trial " << trial;
    }
  }
  EXPECT_GE(free, 10);
  EXPECT_GE(hit, 10);
}

TEST(MotionCheckCombined, TranslateAndRotateLabelsKeepTheirBounds) {
  // A rotation in place labelled translate_rotate is bounded at least as tightly as a
  // rotate; on a segment that moves and turns the refinement only ever raises the bound.
  Scenario s;
  s.name = "combined";
  s.bounds = {{0, 0}, {10, 10}};
  s.robot.polygon = rectangle(-1.0, -0.1, 2.0, 0.2);
  s.obstacles.push_back({"post", rectangle(4.9, 6.3, 0.2, 0.2), {}});
  finalize(s);
  const std::vector<Pose> w{{5, 5, 0.0}, {5.5, 5.2, 1.2}};
  const MotionCheck fixed = check_motion(s, w, {Motion::translate});
  const MotionCheck refined = check_motion(s, w, {Motion::translate_rotate});
  EXPECT_TRUE(refined.collision_free);
  EXPECT_GE(refined.min_clearance, fixed.min_clearance - 1e-12);
  EXPECT_FALSE(refined.exact);
}

TEST(MotionCheckCombined, FineToleranceAlongAWallEndsWithALowerBound) {
  // A 16-gon sliding along a wall while it turns keeps nearly one clearance all along: a
  // 1e-6 tolerance would halve it nearly everywhere; the interval budget stops that, the
  // bound still sound.
  Scenario s;
  s.name = "combined";
  s.bounds = {{0, 0}, {10, 10}};
  for (int k = 0; k < 16; ++k) {
    s.robot.polygon.vertices.push_back(0.5 * Vec2{std::cos(2 * M_PI * k / 16), std::sin(2 * M_PI * k / 16)});
  }
  s.obstacles.push_back({"wall", rectangle(0.5, 0, 9, 0.4), {}});
  finalize(s);
  const std::vector<Pose> w{{1, 1, 0.0}, {9, 1, 3.0}};
  const MotionCheck m = check_motion(s, w, {Motion::translate_rotate}, 1e-6);
  EXPECT_TRUE(m.collision_free);
  EXPECT_LE(m.min_clearance, pose_clearance(s, w[0]) + 1e-12);
  EXPECT_GE(m.min_clearance, 0.1 - 0.01);
}
