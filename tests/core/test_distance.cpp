#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "freeway/core/distance.hpp"
#include "freeway/core/segment.hpp"
#include "support_geometry.hpp"

namespace freeway {
namespace {

/// Distance from p to segment [a, b] by dense sampling: an upper bound within
/// |b - a| / samples of the truth.
double sampled_point_segment(Vec2 p, Vec2 a, Vec2 b, int samples = 2000) {
  double best = INFINITY;
  for (int i = 0; i <= samples; ++i) best = std::min(best, distance(p, a + (b - a) * (double(i) / samples)));
  return best;
}

/// Distance between the boundaries of two polygons by sampling both.
double sampled_boundaries(const Polygon& A, const Polygon& B, int per_edge) {
  std::vector<Vec2> pa, pb;
  for (std::size_t i = 0; i < A.size(); ++i)
    for (int k = 0; k < per_edge; ++k) pa.push_back(A[i] + (A.at_cyclic(i + 1) - A[i]) * (double(k) / per_edge));
  for (std::size_t i = 0; i < B.size(); ++i)
    for (int k = 0; k < per_edge; ++k) pb.push_back(B[i] + (B.at_cyclic(i + 1) - B[i]) * (double(k) / per_edge));
  double best = INFINITY;
  for (Vec2 p : pa)
    for (Vec2 q : pb) best = std::min(best, distance(p, q));
  return best;
}

double boundary_gap(Vec2 p, const Polygon& P) {
  return point_boundary_distance(p, P).distance;
}

Polygon random_convex(std::mt19937& rng, std::size_t n, Vec2 c, double r) {
  // Points on an ellipse at sorted random angles: convex.
  std::uniform_real_distribution<double> ang(0, 2 * M_PI), ax(0.3, 1.0);
  const double rx = r * ax(rng), ry = r * ax(rng);
  std::vector<double> a(n);
  for (double& t : a) t = ang(rng);
  std::sort(a.begin(), a.end());
  Polygon p;
  for (double t : a) p.vertices.push_back({c.x + rx * std::cos(t), c.y + ry * std::sin(t)});
  return normalize(p);
}

TEST(PointSegmentDistance, Analytic) {
  auto r = point_segment_distance({1, 2}, {0, 0}, {3, 0});
  EXPECT_DOUBLE_EQ(r.distance, 2.0);
  EXPECT_EQ(r.a, (Vec2{1, 2}));
  EXPECT_EQ(r.b, (Vec2{1, 0}));
  r = point_segment_distance({-3, 4}, {0, 0}, {3, 0});
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.b, (Vec2{0, 0}));
  r = point_segment_distance({7, 0}, {0, 0}, {3, 0});
  EXPECT_DOUBLE_EQ(r.distance, 4.0);
  EXPECT_EQ(r.b, (Vec2{3, 0}));
  r = point_segment_distance({2, 0}, {0, 0}, {3, 0});
  EXPECT_EQ(r.distance, 0.0);
  r = point_segment_distance({1, 1}, {5, 5}, {5, 5});  // degenerate segment
  EXPECT_DOUBLE_EQ(r.distance, std::sqrt(32.0));
  EXPECT_EQ(r.b, (Vec2{5, 5}));
}

TEST(PointSegmentDistance, RandomAgainstSampling) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int k = 0; k < 500; ++k) {
    const Vec2 p{u(rng), u(rng)}, a{u(rng), u(rng)}, b{u(rng), u(rng)};
    const auto r = point_segment_distance(p, a, b);
    const double s = sampled_point_segment(p, a, b);
    EXPECT_LE(r.distance, s + 1e-12);
    EXPECT_GE(r.distance, s - norm(b - a) / 2000 - 1e-12);
    EXPECT_EQ(r.a, p);
    EXPECT_LT(point_segment_distance(r.b, a, b).distance, 1e-12);
    EXPECT_EQ(r.distance, distance(r.a, r.b));
  }
}

TEST(SegmentSegmentDistance, AnalyticAndContact) {
  // Crossing: zero with the crossing point as witness.
  auto r = segment_segment_distance({0, 0}, {2, 2}, {0, 2}, {2, 0});
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_EQ(r.a, (Vec2{1, 1}));
  EXPECT_EQ(r.b, (Vec2{1, 1}));
  // T-junction: the touching endpoint.
  r = segment_segment_distance({0, 0}, {4, 0}, {1, 0}, {1, 3});
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_EQ(r.a, (Vec2{1, 0}));
  // Collinear overlap: a common point.
  r = segment_segment_distance({0, 0}, {4, 0}, {3, 0}, {6, 0});
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_TRUE(point_on_segment(r.a, {0, 0}, {4, 0}) && point_on_segment(r.a, {3, 0}, {6, 0}));
  // Parallel offset.
  r = segment_segment_distance({0, 0}, {4, 0}, {1, 3}, {2, 3});
  EXPECT_DOUBLE_EQ(r.distance, 3.0);
  EXPECT_EQ(r.a.y, 0.0);
  EXPECT_EQ(r.b.y, 3.0);
  // Endpoint to endpoint.
  r = segment_segment_distance({0, 0}, {1, 0}, {4, 4}, {5, 4});
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.a, (Vec2{1, 0}));
  EXPECT_EQ(r.b, (Vec2{4, 4}));
  // Endpoint to interior, witnesses in argument order.
  r = segment_segment_distance({2, 5}, {2, 9}, {0, 0}, {4, 0});
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.a, (Vec2{2, 5}));
  EXPECT_EQ(r.b, (Vec2{2, 0}));
}

TEST(SegmentSegmentDistance, RandomAgainstSampling) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3, 3);
  int crossing = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec2 a0{u(rng), u(rng)}, a1{u(rng), u(rng)}, b0{u(rng), u(rng)}, b1{u(rng), u(rng)};
    const auto r = segment_segment_distance(a0, a1, b0, b1);
    if (segments_intersect(a0, a1, b0, b1)) {
      ++crossing;
      EXPECT_EQ(r.distance, 0.0);
      EXPECT_LT(point_segment_distance(r.a, a0, a1).distance, 1e-12);
      EXPECT_LT(point_segment_distance(r.a, b0, b1).distance, 1e-12);
      continue;
    }
    // Brute force: sample A densely, exact point-segment distance to B.
    double s = INFINITY;
    for (int i = 0; i <= 4000; ++i)
      s = std::min(s, point_segment_distance(a0 + (a1 - a0) * (i / 4000.0), b0, b1).distance);
    EXPECT_GT(r.distance, 0.0);
    EXPECT_LE(r.distance, s + 1e-12);
    EXPECT_GE(r.distance, s - norm(a1 - a0) / 4000);
    EXPECT_LT(point_segment_distance(r.a, a0, a1).distance, 1e-12);
    EXPECT_LT(point_segment_distance(r.b, b0, b1).distance, 1e-12);
    EXPECT_EQ(r.distance, distance(r.a, r.b));
  }
  EXPECT_GT(crossing, 20);
}

TEST(ConvexDistance, AnalyticSquares) {
  const Polygon A = rectangle(0, 0, 1, 1);
  auto r = convex_distance(A, rectangle(3, 0, 1, 1));
  EXPECT_DOUBLE_EQ(r.distance, 2.0);
  EXPECT_EQ(r.a.x, 1.0);
  EXPECT_EQ(r.b.x, 3.0);
  r = convex_distance(A, rectangle(4, 5, 1, 1));  // corner to corner: 3-4-5
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.a, (Vec2{1, 1}));
  EXPECT_EQ(r.b, (Vec2{4, 5}));
  // Touching along an edge, at a corner, overlapping, containment.
  for (const Polygon& B : {rectangle(1, 0, 1, 1), rectangle(1, 1, 1, 1), rectangle(0.5, 0.5, 1, 1),
                           rectangle(0.25, 0.25, 0.5, 0.5), rectangle(-1, -1, 3, 3)}) {
    r = convex_distance(A, B);
    EXPECT_EQ(r.distance, 0.0);
    EXPECT_EQ(r.a, r.b);
    EXPECT_TRUE(contains(A, r.a));
    EXPECT_TRUE(contains(B, r.a));
  }
  // Crossing edges with no vertex inside the other (a plus sign).
  r = convex_distance(rectangle(0, 1, 3, 1), rectangle(1, 0, 1, 3));
  EXPECT_EQ(r.distance, 0.0);
  // Rotated diamond near a square's corner.
  const Polygon diamond{{{3, 2}, {4, 3}, {3, 4}, {2, 3}}};
  r = convex_distance(A, diamond);
  EXPECT_NEAR(r.distance, std::sqrt(2.0) * 1.5, 1e-12);  // (1,1) to the edge x + y = 5
  EXPECT_EQ(r.a, (Vec2{1, 1}));
  EXPECT_NEAR(r.b.x, 2.5, 1e-12);
  EXPECT_NEAR(r.b.y, 2.5, 1e-12);
}

TEST(ConvexDistance, RandomAgainstSampling) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  std::uniform_int_distribution<int> nv(3, 8);
  int apart = 0, overlap = 0;
  for (int k = 0; k < 300; ++k) {
    const Polygon A = random_convex(rng, nv(rng), {0, 0}, 1.0);
    const Polygon B = random_convex(rng, k % 10 == 0 ? 30 : nv(rng), {u(rng), u(rng)}, 1.5);
    if (A.size() < 3 || B.size() < 3) continue;
    const auto r = convex_distance(A, B);
    EXPECT_EQ(r.distance, distance(r.a, r.b));
    // Witnesses on the shapes.
    EXPECT_LT(point_polygon_distance(r.a, A).distance, 1e-12);
    EXPECT_LT(point_polygon_distance(r.b, B).distance, 1e-12);
    bool any_inside = false;
    for (Vec2 v : A.vertices) any_inside |= contains(B, v);
    for (Vec2 v : B.vertices) any_inside |= contains(A, v);
    if (r.distance == 0) {
      ++overlap;
      continue;
    }
    ++apart;
    EXPECT_FALSE(any_inside);
    EXPECT_LT(boundary_gap(r.a, A), 1e-12);
    EXPECT_LT(boundary_gap(r.b, B), 1e-12);
    const double s = sampled_boundaries(A, B, 60);
    EXPECT_LE(r.distance, s + 1e-12);
    double longest = 0;
    for (const Polygon* P : {&A, &B})
      for (std::size_t i = 0; i < P->size(); ++i) longest = std::max(longest, distance((*P)[i], P->at_cyclic(i + 1)));
    EXPECT_GE(r.distance, s - longest / 60);
  }
  EXPECT_GT(apart, 40);
  EXPECT_GT(overlap, 40);
}

TEST(ConvexDistance, DegeneratePolygons) {
  // A one-vertex "polygon" (a point) and a two-vertex one (a segment).
  const Polygon sq = rectangle(0, 0, 1, 1);
  auto r = convex_distance(Polygon{{{3, 0.5}}}, sq);
  EXPECT_DOUBLE_EQ(r.distance, 2.0);
  EXPECT_EQ(r.a, (Vec2{3, 0.5}));
  EXPECT_EQ(r.b, (Vec2{1, 0.5}));
  r = convex_distance(Polygon{{{0.5, 0.5}}}, sq);
  EXPECT_EQ(r.distance, 0.0);
  r = convex_distance(Polygon{{{-1, 3}, {2, 3}}}, sq);
  EXPECT_DOUBLE_EQ(r.distance, 2.0);
  r = convex_distance(Polygon{{{-1, 0.5}, {2, 0.5}}}, sq);  // segment through the square
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_TRUE(contains(sq, r.a));
  EXPECT_TRUE(std::isinf(convex_distance(Polygon{}, sq).distance));
}

TEST(ConvexDistance, ConsistentWithSymmetry) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const Polygon A = random_convex(rng, 6, {0, 0}, 1.0), B = random_convex(rng, 5, {u(rng), u(rng)}, 1.0);
    if (A.size() < 3 || B.size() < 3) continue;
    const auto r1 = convex_distance(A, B), r2 = convex_distance(B, A);
    EXPECT_NEAR(r1.distance, r2.distance, 1e-12);
    EXPECT_EQ(r1.distance == 0, r2.distance == 0);
  }
}

TEST(PointPolygonDistance, InsideOutsideBoundary) {
  const Polygon L{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}};
  auto r = point_polygon_distance({0.5, 0.5}, L);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_EQ(r.a, (Vec2{0.5, 0.5}));
  EXPECT_EQ(r.b, (Vec2{0.5, 0.5}));
  r = point_polygon_distance({1.75, 1.5}, L);  // in the notch
  EXPECT_DOUBLE_EQ(r.distance, 0.5);
  EXPECT_EQ(r.b, (Vec2{1.75, 1}));
  r = point_polygon_distance({3, 2}, L);  // nearest to the corner (2, 1)
  EXPECT_DOUBLE_EQ(r.distance, std::sqrt(2.0));
  EXPECT_EQ(r.b, (Vec2{2, 1}));
  r = point_polygon_distance({3, 0.5}, L);
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
  EXPECT_EQ(r.b, (Vec2{2, 0.5}));
  r = point_polygon_distance({2, 0.5}, L);
  EXPECT_EQ(r.distance, 0.0);

  // Boundary distance is positive inside too.
  r = point_boundary_distance({0.5, 0.25}, L);
  EXPECT_DOUBLE_EQ(r.distance, 0.25);
  EXPECT_EQ(r.b, (Vec2{0.5, 0}));
  r = point_boundary_distance({1.75, 1.5}, L);
  EXPECT_DOUBLE_EQ(r.distance, 0.5);

  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 20; ++k) {
    const Polygon p = test::random_star(rng, 30);
    for (int s = 0; s < 50; ++s) {
      const Vec2 q{u(rng), u(rng)};
      const auto rb = point_boundary_distance(q, p);
      double ref = INFINITY;
      for (std::size_t i = 0; i < p.size(); ++i)
        ref = std::min(ref, sampled_point_segment(q, p[i], p.at_cyclic(i + 1), 400));
      EXPECT_LE(rb.distance, ref + 1e-12);
      EXPECT_GE(rb.distance, ref - 2.0 / 400);
      EXPECT_EQ(rb.distance, distance(rb.a, rb.b));
      const auto rp = point_polygon_distance(q, p);
      if (contains(p, q)) {
        EXPECT_EQ(rp.distance, 0.0);
      } else {
        EXPECT_EQ(rp.distance, rb.distance);
        EXPECT_GT(rp.distance, 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace freeway
