// Minkowski sums: convex merge against a brute-force hull, non-convex sums against
// dense sampling of the overlap predicate.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/testing/baselines.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

fw::Polygon random_convex(std::mt19937& rng, int points, double r, fw::Vec2 c) {
  std::uniform_real_distribution<double> u(-r, r);
  std::vector<fw::Vec2> pts;
  for (int i = 0; i < points; ++i) pts.push_back({c.x + u(rng), c.y + u(rng)});
  return fp::convex_hull(pts);
}

/// A star-shaped polygon around c: n vertices at increasing angles, radii in [r/2, r].
fw::Polygon random_star(std::mt19937& rng, int n, double r, fw::Vec2 c) {
  std::uniform_real_distribution<double> jitter(0.1, 0.9), rad(0.5 * r, r);
  fw::Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + jitter(rng)) / n;
    const double q = rad(rng);
    p.vertices.push_back({c.x + q * std::cos(a), c.y + q * std::sin(a)});
  }
  return p;
}

/// Closed polygons overlap: an edge pair meets, or one contains a vertex of the other.
bool overlap(const fw::Polygon& a, const fw::Polygon& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (fw::segments_intersect(a[i], a.at_cyclic(i + 1), b[j], b.at_cyclic(j + 1))) return true;
  return fw::contains(a, b[0]) || fw::contains(b, a[0]);
}

fw::Polygon translated(const fw::Polygon& p, fw::Vec2 t) {
  fw::Polygon q = p;
  for (auto& v : q.vertices) v += t;
  return q;
}

double ring_distance(const std::vector<fw::Polygon>& rings, fw::Vec2 p) {
  double d = 1e300;
  for (const auto& r : rings) d = std::min(d, fw::point_boundary_distance(p, r).distance);
  return d;
}

}  // namespace

TEST(MinkowskiConvex, SquarePlusSquare) {
  const fw::Polygon a = fw::rectangle(0, 0, 2, 1), b = fw::rectangle(-0.5, -0.5, 1, 1);
  const fw::Polygon s = fp::minkowski_sum_convex(a, b);
  ASSERT_EQ(s.size(), 4u);  // parallel edges merge: no collinear vertices
  EXPECT_DOUBLE_EQ(fw::area(s), 3.0 * 2.0);
  EXPECT_EQ(fw::bounding_box(s), (fw::Box{{-0.5, -0.5}, {2.5, 1.5}}));
}

TEST(MinkowskiConvex, RandomPairsMatchHullOfPairwiseSums) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> count(3, 30);
  for (int trial = 0; trial < 500; ++trial) {
    const fw::Polygon a = random_convex(rng, count(rng), 1.0 + trial % 5, {0.3, -2});
    const fw::Polygon b = random_convex(rng, count(rng), 0.5, {-1, 4});
    ASSERT_GE(a.size(), 3u);
    ASSERT_GE(b.size(), 3u);
    const fw::Polygon s = fp::minkowski_sum_convex(a, b);
    EXPECT_LE(s.size(), a.size() + b.size());
    EXPECT_TRUE(fw::is_convex(s));
    EXPECT_GT(fw::signed_area(s), 0);
    std::vector<fw::Vec2> sums;
    for (const auto& p : a.vertices)
      for (const auto& q : b.vertices) sums.push_back(p + q);
    const fw::Polygon hull = fp::convex_hull(sums);
    EXPECT_NEAR(fw::area(s), fw::area(hull), 1e-9 * fw::area(hull)) << "trial " << trial;
    EXPECT_EQ(s.size(), hull.size()) << "trial " << trial;
  }
}

TEST(MinkowskiConvex, DegenerateOperands) {
  const fw::Polygon sq = fw::rectangle(0, 0, 1, 1);
  const fw::Polygon pt{{{2, 3}}};
  const fw::Polygon s1 = fp::minkowski_sum_convex(sq, pt);
  EXPECT_DOUBLE_EQ(fw::area(s1), 1.0);
  EXPECT_EQ(fw::bounding_box(s1), (fw::Box{{2, 3}, {3, 4}}));
  const fw::Polygon seg{{{0, 0}, {2, 0}}};
  const fw::Polygon s2 = fp::minkowski_sum_convex(sq, seg);
  EXPECT_DOUBLE_EQ(fw::area(s2), 3.0);
  EXPECT_TRUE(fp::minkowski_sum_convex(sq, fw::Polygon{}).vertices.empty());
}

TEST(MinkowskiConvex, HullIsExactAndCanonical) {
  const fw::Polygon h = fp::convex_hull({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}, {1, 2}});
  ASSERT_EQ(h.size(), 4u);
  EXPECT_EQ(h[0], (fw::Vec2{0, 0}));
  EXPECT_EQ(h[1], (fw::Vec2{2, 0}));
}

TEST(MinkowskiNonConvex, PointRobotGivesTheObstacle) {
  const fw::Polygon o{{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
  const auto rings = fp::cso(o, fw::Polygon{}, 0.3);
  ASSERT_EQ(rings.size(), 1u);
  EXPECT_EQ(rings[0].size(), 8u);
  EXPECT_DOUBLE_EQ(fw::area(rings[0]), 7.0);
}

TEST(MinkowskiNonConvex, UShapeWithSquareRobotFillsTheSlot) {
  // The U's slot is 1 wide; a robot of side 1.2 reflected fills it entirely.
  const fw::Polygon u{{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
  const fw::Polygon robot = fw::rectangle(-0.6, -0.6, 1.2, 1.2);
  const auto rings = fp::cso(u, robot, 0.0);
  ASSERT_EQ(rings.size(), 1u);
  EXPECT_EQ(rings[0].size(), 4u);
  EXPECT_NEAR(fw::area(rings[0]), 4.2 * 4.2, 1e-12);
}

TEST(MinkowskiNonConvex, HolesComeBackClockwise) {
  // A ring-shaped obstacle (a C closed but for a thin cut) grown by a small square:
  // the cut closes and the middle stays free as a clockwise hole.
  const fw::Polygon c{
      {{0, 0}, {4, 0}, {4, 4}, {2.05, 4}, {2.05, 3}, {3, 3}, {3, 1}, {1, 1}, {1, 3}, {1.95, 3}, {1.95, 4}, {0, 4}}};
  const auto rings = fp::cso(c, fw::rectangle(-0.1, -0.1, 0.2, 0.2), 0.0);
  ASSERT_EQ(rings.size(), 2u);
  int holes = 0;
  for (const auto& r : rings) holes += fw::signed_area(r) < 0;
  EXPECT_EQ(holes, 1);
}

TEST(MinkowskiNonConvex, RandomStarsAgreeWithSampledOverlap) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    const fw::Polygon obstacle = random_star(rng, 12 + trial, 2.0, {0, 0});
    const fw::Polygon robot = random_star(rng, 5 + trial % 6, 0.8, {0.2, -0.1});
    ASSERT_TRUE(fw::polygon_problem(obstacle).empty());
    ASSERT_TRUE(fw::polygon_problem(robot).empty());
    const double theta = 0.37 * trial;
    const auto rings = fp::cso(obstacle, robot, theta);
    fp::CObstacleRegion region;
    region.rings = rings;
    const fw::Polygon placed = fw::transformed(robot, fw::Pose{0, 0, theta});
    std::uniform_real_distribution<double> u(-3.5, 3.5);
    int checked = 0;
    for (int k = 0; k < 2500; ++k) {
      const fw::Vec2 x{u(rng), u(rng)};
      if (ring_distance(rings, x) < 1e-6) continue;
      ++checked;
      const bool in_sum = region.locate(x) == fw::PointLocation::inside;
      const bool collides = overlap(obstacle, translated(placed, x));
      ASSERT_EQ(in_sum, collides) << "trial " << trial << " at (" << x.x << ", " << x.y << ")";
    }
    EXPECT_GT(checked, 2400);
  }
}

TEST(MinkowskiNonConvex, PiecewiseSumMatchesPolygonSum) {
  std::mt19937 rng(5);
  const fw::Polygon a = random_star(rng, 40, 3.0, {1, 1});
  const fw::Polygon b = random_star(rng, 9, 1.0, {0, 0});
  const auto s1 = fp::minkowski_sum(a, b);
  const auto s2 =
      fp::minkowski_sum_pieces(fw::convex_decomposition(fw::normalize(a)), fw::convex_decomposition(fw::normalize(b)));
  double a1 = 0, a2 = 0;
  for (const auto& r : s1) a1 += fw::signed_area(r);
  for (const auto& r : s2) a2 += fw::signed_area(r);
  EXPECT_NEAR(a1, a2, 1e-9 * a1);
  EXPECT_GT(a1, fw::area(fw::normalize(a)));
}

TEST(CSpace, CircumscribedDiskContainsTheCircle) {
  const std::size_t k = fp::margin_polygon_vertices(0.5);
  EXPECT_EQ(k, 71u);
  const fw::Polygon d = fp::circumscribed_disk(0.5, k);
  ASSERT_EQ(d.size(), k);
  EXPECT_TRUE(fw::is_convex(d));
  for (int i = 0; i < 1000; ++i) {
    const double a = 2 * std::numbers::pi * i / 1000.0;
    const fw::Vec2 p{0.5 * std::cos(a), 0.5 * std::sin(a)};
    EXPECT_EQ(fw::locate(d, p), fw::PointLocation::inside);
    // Outward error within the bound.
    EXPECT_LT(fw::point_boundary_distance(p, d).distance, 1e-3 * 0.5 + 1e-12);
  }
  EXPECT_EQ(fp::margin_polygon_vertices(0.0), 0u);
}

TEST(MinkowskiNonConvex, ReducedConvolutionFillsAHolePinchedToTheOuterBoundary) {
  // The union of the parallelograms has a hole touching its outer boundary at one vertex;
  // it comes back as a pinched loop of the outer ring and must be offered to the hole test
  // like any other (fuzz/regressions/fuzz_minkowski/reduced-convolution-pinched-hole).
  const fw::Polygon a{{{-7, -7}, {10, -12}, {10, -7}, {8, 8}}};
  const fw::Polygon b{{{8, 8}, {-7, 8}, {-12, 7}, {-7, -12}, {-7, -7}, {10, -12}, {10, -7}}};
  double area_r = 0, area_p = 0;
  for (const auto& r : fp::minkowski_sum_reduced(a, b)) area_r += fw::signed_area(r);
  for (const auto& r : fp::minkowski_sum(a, b)) area_p += fw::signed_area(r);
  EXPECT_NEAR(area_p, 1212.5, 1e-9);
  EXPECT_NEAR(area_r, area_p, 1e-9);
}

TEST(MinkowskiNonConvex, ReducedConvolutionAgreesWithSampledOverlap) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 10; ++trial) {
    const fw::Polygon a = random_star(rng, 10 + 3 * trial, 2.0, {0.5, 0});
    const fw::Polygon b = random_star(rng, 6 + trial, 1.0, {0, 0.3});
    const auto rings = fp::minkowski_sum_reduced(a, b);
    fp::CObstacleRegion region;
    region.rings = rings;
    const fw::Polygon rb = fw::reflected(b);  // x in A + B iff A meets x - B
    std::uniform_real_distribution<double> u(-3.8, 3.8);
    for (int k = 0; k < 2500; ++k) {
      const fw::Vec2 x{u(rng), u(rng)};
      if (ring_distance(rings, x) < 1e-6) continue;
      const bool in_sum = region.locate(x) == fw::PointLocation::inside;
      ASSERT_EQ(in_sum, overlap(a, translated(rb, x))) << "trial " << trial << " at (" << x.x << ", " << x.y << ")";
    }
    // Same set as the union of piecewise sums.
    double area_r = 0, area_p = 0;
    for (const auto& r : rings) area_r += fw::signed_area(r);
    for (const auto& r : fp::minkowski_sum_pieces(fw::convex_decomposition(fw::normalize(a)),
                                                  fw::convex_decomposition(fw::normalize(b))))
      area_p += fw::signed_area(r);
    EXPECT_NEAR(area_r, area_p, 1e-9 * area_p);
  }
}

TEST(MinkowskiNonConvex, ClipperBaselineAgrees) {
  std::mt19937 rng(29);
  const fw::Polygon a = random_star(rng, 30, 2.0, {0, 0}), b = random_star(rng, 8, 0.7, {0, 0});
  double a1 = 0, a2 = 0;
  for (const auto& r : fp::minkowski_sum(a, b)) a1 += fw::signed_area(r);
  for (const auto& r : fp::minkowski_sum_clipper(a, b)) a2 += fw::signed_area(r);
  EXPECT_NEAR(a1, a2, 1e-9 * a1);
}
