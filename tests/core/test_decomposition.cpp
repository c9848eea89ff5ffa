#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <set>

#include "freeway/core/decomposition.hpp"
#include "support_geometry.hpp"

namespace freeway {
namespace {

bool lex_less(Vec2 a, Vec2 b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

/// Side of edge u -> v that holds every vertex of Q: true when all are on the closed
/// right (outer) side.
bool all_outside_edge(Vec2 u, Vec2 v, const Polygon& Q) {
  for (Vec2 w : Q.vertices) {
    if (orient2d(u, v, w) > 0) return false;
  }
  return true;
}

/// Exact separating-axis test for two counter-clockwise convex polygons: their interiors
/// are disjoint iff the line through some edge of one has the other on its outer side.
bool interiors_disjoint(const Polygon& P, const Polygon& Q) {
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (all_outside_edge(P[i], P.at_cyclic(i + 1), Q)) return true;
  }
  for (std::size_t i = 0; i < Q.size(); ++i) {
    if (all_outside_edge(Q[i], Q.at_cyclic(i + 1), P)) return true;
  }
  return false;
}

/// Checks every property the decomposition promises, plus that the pieces tile the
/// polygon: only original vertices, pairwise disjoint interiors (exact), centroids
/// inside the polygon, areas summing to the polygon's area.
void check_decomposition(const Polygon& input, const std::vector<Polygon>& pieces, std::size_t max_vertices,
                         const std::string& what) {
  SCOPED_TRACE(what);
  const Polygon p = normalize(input);
  ASSERT_GE(p.size(), 3u);
  auto cmp = [](Vec2 a, Vec2 b) { return lex_less(a, b); };
  const std::set<Vec2, decltype(cmp)> vertices(p.vertices.begin(), p.vertices.end(), cmp);
  double total = 0;
  ASSERT_FALSE(pieces.empty());
  for (const Polygon& q : pieces) {
    ASSERT_GE(q.size(), 3u);
    ASSERT_LE(q.size(), max_vertices);
    EXPECT_TRUE(is_convex(q));
    EXPECT_GT(signed_area(q), 0.0);
    for (std::size_t i = 0; i < q.size(); ++i) {
      // Strictly convex: no collinear consecutive vertices, counter-clockwise.
      ASSERT_EQ(orient2d(q.at_cyclic(i + q.size() - 1), q[i], q.at_cyclic(i + 1)), 1);
      ASSERT_TRUE(vertices.count(q[i])) << "piece vertex (" << q[i].x << "," << q[i].y << ") is not a polygon vertex";
    }
    total += area(q);
    // A rounded centroid is only meaningful for pieces that are not slivers.
    const Vec2 c = centroid(q);
    if (locate(q, c) == PointLocation::inside) {
      EXPECT_EQ(locate(p, c), PointLocation::inside);
    }
  }
  EXPECT_NEAR(total, area(p), 1e-12 * area(p));
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (std::size_t j = i + 1; j < pieces.size(); ++j) {
      ASSERT_TRUE(interiors_disjoint(pieces[i], pieces[j])) << "pieces " << i << " and " << j << " overlap";
    }
  }
}

/// Random points: each must lie in at most one piece's interior, and a point inside
/// the polygon must lie in some piece (closed).
void check_coverage(const Polygon& p, const std::vector<Polygon>& pieces, std::mt19937& rng, int samples) {
  const Box b = bounding_box(p);
  std::uniform_real_distribution<double> ux(b.min.x, b.max.x), uy(b.min.y, b.max.y);
  for (int s = 0; s < samples; ++s) {
    const Vec2 q{ux(rng), uy(rng)};
    int inside = 0, closed = 0;
    for (const Polygon& piece : pieces) {
      const PointLocation l = locate(piece, q);
      inside += l == PointLocation::inside;
      closed += l != PointLocation::outside;
    }
    ASSERT_LE(inside, 1);
    const PointLocation l = locate(p, q);
    if (l == PointLocation::inside) {
      ASSERT_GE(closed, 1);
    }
    if (l == PointLocation::outside) {
      ASSERT_EQ(closed, 0);
    }
  }
}

TEST(Triangulate, SimpleShapes) {
  const auto t = triangulate(rectangle(0, 0, 2, 1));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(area(t[0]) + area(t[1]), 2.0);
  for (const Polygon& tri : t) EXPECT_GT(signed_area(tri), 0);
  // Clockwise input and collinear vertices: still n - 2 triangles of the normalised polygon.
  const Polygon l{{{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {3, 1}, {3, 0}, {1.5, 0}}};
  const auto tl = triangulate(l);
  EXPECT_EQ(tl.size(), normalize(l).size() - 2);
  double sum = 0;
  for (const Polygon& tri : tl) {
    EXPECT_EQ(orient2d(tri[0], tri[1], tri[2]), 1);
    sum += area(tri);
  }
  EXPECT_DOUBLE_EQ(sum, area(l));
  EXPECT_TRUE(triangulate(Polygon{{{0, 0}, {1, 1}, {2, 2}}}).empty());
  EXPECT_TRUE(triangulate(Polygon{}).empty());
}

TEST(Triangulate, CollinearHeavyKeepsEveryVertexUsable) {
  // A triangle whose long side carries many exactly collinear points.
  Polygon p;
  for (int i = 0; i <= 50; ++i) p.vertices.push_back({double(i), 0});
  p.vertices.push_back({25, 10});
  const auto t = triangulate(p);  // normalises to a triangle
  ASSERT_EQ(t.size(), 1u);
  EXPECT_DOUBLE_EQ(area(t[0]), 250.0);

  std::mt19937 rng(41);
  for (int k = 0; k < 40; ++k) {
    const Polygon q = normalize(test::random_collinear_heavy(rng, 10 + k, 8));
    const auto tris = triangulate(q);
    ASSERT_EQ(tris.size(), q.size() - 2) << k;
    double sum = 0;
    for (const Polygon& tri : tris) {
      ASSERT_EQ(orient2d(tri[0], tri[1], tri[2]), 1);
      sum += area(tri);
    }
    EXPECT_NEAR(sum, area(q), 1e-12 * area(q));
  }
}

TEST(ConvexDecomposition, ConvexInputComesBackAsItself) {
  const Polygon r = rectangle(0, 0, 3, 1);
  const auto d = convex_decomposition(r);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0], r);
  // Clockwise with collinear vertices: the normalised polygon.
  const Polygon cw{{{0, 0}, {0, 1}, {1, 1}, {2, 1}, {2, 0}}};
  const auto d2 = convex_decomposition(cw);
  ASSERT_EQ(d2.size(), 1u);
  EXPECT_EQ(d2[0], normalize(cw));
}

TEST(ConvexDecomposition, LargeConvexPolygonIsSplit) {
  Polygon circle;
  for (int i = 0; i < 40; ++i) circle.vertices.push_back({std::cos(i * 2 * M_PI / 40), std::sin(i * 2 * M_PI / 40)});
  for (std::size_t m : {3u, 4u, 8u, 20u}) {
    const auto d = convex_decomposition(circle, m);
    check_decomposition(circle, d, m, "circle max " + std::to_string(m));
    // The fewest pieces possible: each piece of j vertices covers j - 2 fan triangles.
    EXPECT_EQ(d.size(), (38 + m - 3) / (m - 2));
  }
}

TEST(ConvexDecomposition, LShapeAndComb) {
  const Polygon l{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}};
  const auto d = convex_decomposition(l);
  check_decomposition(l, d, 8, "L");
  EXPECT_EQ(d.size(), 2u);  // one reflex vertex: two pieces
  Polygon comb;
  for (int i = 0; i < 10; ++i) {
    comb.vertices.push_back({1, 2.0 * i});
    comb.vertices.push_back({5, 2.0 * i});
    comb.vertices.push_back({5, 2.0 * i + 1});
    comb.vertices.push_back({1, 2.0 * i + 1});
  }
  comb.vertices.push_back({0, 19});
  comb.vertices.push_back({0, 0});
  const auto dc = convex_decomposition(comb);
  check_decomposition(comb, dc, 8, "comb");
  // Hertel-Mehlhorn is within 4x of optimal; 19 reflex vertices need >= 10 pieces.
  EXPECT_LE(dc.size(), 40u);
}

TEST(ConvexDecomposition, RandomStarPolygons) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> size(3, 500);
  for (int k = 0; k < 250; ++k) {
    const std::size_t n = k < 50 ? 3 + k % 12 : size(rng);
    const double scale = k % 5 == 0 ? 1e-3 : (k % 5 == 1 ? 1e3 : 1.0);
    const Vec2 offset = k % 7 == 0 ? Vec2{1e4, -3e4} : Vec2{0, 0};
    const Polygon p = test::random_star(rng, n, offset, 0.05 * scale, scale);
    if (!test::brute_is_simple(p.vertices)) continue;  // rounding can (rarely) break simplicity
    const auto d = convex_decomposition(p);
    check_decomposition(p, d, 8, "star " + std::to_string(k) + " n=" + std::to_string(n));
    if (k % 10 == 0) check_coverage(p, d, rng, 200);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(ConvexDecomposition, RandomRectilinearPolygons) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> cols(1, 120);
  for (int k = 0; k < 150; ++k) {
    const Polygon p = test::random_rectilinear(rng, cols(rng), 2 + k % 5);
    const auto d = convex_decomposition(p);
    check_decomposition(p, d, 8, "rectilinear " + std::to_string(k));
    if (k % 10 == 0) check_coverage(p, d, rng, 200);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(ConvexDecomposition, RotatedRectilinearPolygons) {
  // Rotation rounds the coordinates: formerly collinear vertices become nearly collinear
  // with tiny turns either way, which only exact predicates get right.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> cols(1, 80);
  std::uniform_real_distribution<double> ang(0, 2 * M_PI);
  int done = 0;
  for (int k = 0; k < 80; ++k) {
    const Polygon p = test::map_polygon(test::random_rectilinear(rng, cols(rng), 3), 0.37, ang(rng), {3.5, -1.25});
    if (!test::brute_is_simple(p.vertices)) continue;
    const auto d = convex_decomposition(p);
    check_decomposition(p, d, 8, "rotated " + std::to_string(k));
    ++done;
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(done, 60);
}

TEST(ConvexDecomposition, CollinearHeavyPolygons) {
  std::mt19937 rng(77);
  for (int k = 0; k < 100; ++k) {
    const Polygon p = test::random_collinear_heavy(rng, 5 + k % 40, 1 + k % 10);
    for (std::size_t m : {8u, 3u}) {
      const auto d = convex_decomposition(p, m);
      check_decomposition(p, d, m, "collinear " + std::to_string(k));
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(ConvexDecomposition, NearDegenerateSlivers) {
  // A very thin dented strip, and polygons with a vertex one ulp off a diagonal.
  const Polygon thin{{{0, 0}, {10, 0}, {10, 3e-300}, {5, 1e-300}, {0, 3e-300}}};
  check_decomposition(thin, convex_decomposition(thin), 8, "thin");
  const Polygon dent{{{0, 0}, {2, 0}, {2, 2}, {1, std::nextafter(1.0, 2.0)}, {0, 2}}};
  const auto dd = convex_decomposition(dent);
  check_decomposition(dent, dd, 8, "dent");
  EXPECT_EQ(dd.size(), 2u);
  const Polygon flat{{{0, 0}, {2, 0}, {2, 2}, {1, std::nextafter(1.0, 0.0)}, {0, 2}}};
  check_decomposition(flat, convex_decomposition(flat), 8, "flat dent");
}

TEST(ConvexDecomposition, FiveThousandVerticesIsFast) {
  std::mt19937 rng(8);
  const Polygon p = test::random_star(rng, 5000);
  const auto t0 = std::chrono::steady_clock::now();
  const auto tris = triangulate(p);
  const auto d = convex_decomposition(p);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(tris.size(), 4998u);
  EXPECT_LT(ms, 3000.0);
  double total = 0;
  for (const Polygon& q : d) {
    ASSERT_TRUE(is_convex(q));
    ASSERT_LE(q.size(), 8u);
    total += area(q);
  }
  EXPECT_NEAR(total, area(p), 1e-12 * area(p));
}

/// Lighter checks for big inputs: piece validity and the area sum.
void check_pieces_and_area(const Polygon& p, const std::vector<Polygon>& pieces, const std::string& what) {
  SCOPED_TRACE(what);
  double total = 0;
  for (const Polygon& q : pieces) {
    ASSERT_GE(q.size(), 3u);
    ASSERT_LE(q.size(), 8u);
    for (std::size_t i = 0; i < q.size(); ++i) {
      ASSERT_EQ(orient2d(q.at_cyclic(i + q.size() - 1), q[i], q.at_cyclic(i + 1)), 1);
    }
    ASSERT_TRUE(is_convex(q));
    total += area(q);
  }
  EXPECT_NEAR(total, area(p), 1e-11 * area(p));
}

TEST(ConvexDecomposition, AdversarialLargePolygons) {
  // Long teeth (huge ear triangles), and a strip whose side is 4000 formerly collinear
  // vertices after rotation (nearly collinear chains): both stress the ear tests.
  Polygon comb;
  for (int i = 0; i < 1250; ++i) {
    comb.vertices.push_back({1, 2.0 * i});
    comb.vertices.push_back({1000, 2.0 * i});
    comb.vertices.push_back({1000, 2.0 * i + 1});
    comb.vertices.push_back({1, 2.0 * i + 1});
  }
  comb.vertices.push_back({0, 2499});
  comb.vertices.push_back({0, 0});
  Polygon strip;
  for (int i = 0; i <= 4000; ++i) strip.vertices.push_back({double(i), 0});
  strip.vertices.push_back({4000, 1});
  strip.vertices.push_back({0, 1});
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [name, p] :
       {std::pair{"comb", comb}, std::pair{"rotated comb", test::map_polygon(comb, 1.0, 0.7, {0, 0})},
        std::pair{"rotated strip", test::map_polygon(strip, 1.0, 0.3, {0, 0})}}) {
    ASSERT_TRUE(is_simple(p)) << name;
    check_pieces_and_area(p, convex_decomposition(p), name);
    EXPECT_EQ(triangulate(p).size(), normalize(p).size() - 2) << name;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 5000.0);
}

TEST(ConvexDecomposition, NonSimpleInputStillGivesValidPieces) {
  // Garbage in: coverage is meaningless, but it terminates and every piece is still a
  // valid convex polygon.
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 200; ++k) {
    Polygon p;
    for (int i = 0; i < 4 + k % 30; ++i) p.vertices.push_back({u(rng), u(rng)});
    for (const Polygon& q : convex_decomposition(p)) {
      ASSERT_GE(q.size(), 3u);
      ASSERT_LE(q.size(), 8u);
      ASSERT_TRUE(is_convex(q));
      ASSERT_GT(signed_area(q), 0.0);
    }
  }
}

}  // namespace
}  // namespace freeway
