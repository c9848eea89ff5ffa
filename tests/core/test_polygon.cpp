#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "freeway/core/polygon.hpp"
#include "support_geometry.hpp"

namespace freeway {
namespace {

using L = PointLocation;

Polygon poly(std::vector<Vec2> v) {
  return Polygon{std::move(v)};
}

TEST(Polygon, SignedAreaAndBox) {
  EXPECT_DOUBLE_EQ(signed_area(rectangle(1, 2, 3, 4)), 12.0);
  EXPECT_DOUBLE_EQ(signed_area(poly({{0, 0}, {0, 1}, {1, 1}, {1, 0}})), -1.0);
  EXPECT_DOUBLE_EQ(area(poly({{0, 0}, {0, 1}, {1, 1}, {1, 0}})), 1.0);
  EXPECT_EQ(signed_area(poly({{0, 0}, {1, 1}})), 0.0);
  // Far from the origin the shoelace relative to the first vertex stays exact here.
  EXPECT_EQ(signed_area(rectangle(1e9, 1e9, 0.5, 0.25)), 0.125);
  const Box b = bounding_box(poly({{1, 5}, {-2, 3}, {4, -1}}));
  EXPECT_EQ(b, (Box{{-2, -1}, {4, 5}}));
  const Box bb = bounding_box(std::vector<Polygon>{rectangle(0, 0, 1, 1), Polygon{}, rectangle(5, -3, 1, 1)});
  EXPECT_EQ(bb, (Box{{0, -3}, {6, 1}}));
  EXPECT_EQ(box_polygon(Box{{0, 0}, {2, 1}}), rectangle(0, 0, 2, 1));
  EXPECT_EQ(rectangle(0, 0, 2, 1).vertices, (std::vector<Vec2>{{0, 0}, {2, 0}, {2, 1}, {0, 1}}));
}

TEST(Polygon, ConvexHullPointsAndTheirBox) {
  // Interior, repeated and edge-collinear points drop out; counter-clockwise from the lowest x.
  const std::vector<Vec2> square{{2, 0}, {1, 1}, {0, 0}, {2, 2}, {0, 2}, {1, 0}, {0, 0}, {1, 2}, {0, 1}};
  EXPECT_EQ(convex_hull_points(square), (std::vector<Vec2>{{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
  // Collinear points: the two extremes; a repeated point: itself.
  EXPECT_EQ(convex_hull_points({{3, 3}, {1, 1}, {2, 2}, {0, 0}}), (std::vector<Vec2>{{0, 0}, {3, 3}}));
  EXPECT_EQ(convex_hull_points({{1, 2}, {1, 2}}), (std::vector<Vec2>{{1, 2}}));
  // Exact orientation: (0.1 + 0.2, 0.3) is off the diagonal by one rounding step; the hull keeps it.
  EXPECT_EQ(convex_hull_points({{0, 0}, {0.1 + 0.2, 0.3}, {0.3, 0.3}}).size(), 3u);
  EXPECT_EQ(bounding_box(square), (Box{{0, 0}, {2, 2}}));
  const Box none = bounding_box(std::vector<Vec2>{});
  EXPECT_GT(none.min.x, none.max.x);
  EXPECT_EQ(box_gap(Box{{0, 0}, {1, 1}}, Box{{4, 5}, {6, 6}}), 5.0);
  EXPECT_EQ(box_gap(Box{{0, 0}, {1, 1}}, Box{{1, 0.5}, {2, 2}}), 0.0);
  EXPECT_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_NEAR(wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-15);
}

TEST(Polygon, NormalizeRemovesRepeatsCollinearAndSpikes) {
  // Closing repeat, duplicates, collinear vertices on several edges, clockwise.
  const Polygon p = poly({{0, 0}, {0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}, {2, 2}, {2, 1}, {2, 0}, {1, 0}, {0, 0}});
  const Polygon n = normalize(p);
  EXPECT_EQ(n.vertices, (std::vector<Vec2>{{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
  EXPECT_GT(signed_area(n), 0);

  // A spike (antenna) going out and back along the same line is removed.
  const Polygon spike = poly({{0, 0}, {2, 0}, {2, 1}, {3, 1}, {4, 1}, {2, 1}, {2, 2}, {0, 2}});
  EXPECT_EQ(normalize(spike).vertices, (std::vector<Vec2>{{0, 0}, {2, 0}, {2, 2}, {0, 2}}));

  // Collinearity across the seam (first/last vertices in the middle of an edge).
  const Polygon seam = poly({{1, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}, {0.5, 0}});
  EXPECT_EQ(normalize(seam).vertices, (std::vector<Vec2>{{2, 0}, {2, 2}, {0, 2}, {0, 0}}));

  // Already normalised input is unchanged.
  const Polygon tri = poly({{0, 0}, {1, 0}, {0, 1}});
  EXPECT_EQ(normalize(tri), tri);

  // Degenerate input collapses.
  EXPECT_LT(normalize(poly({{0, 0}, {1, 1}, {2, 2}, {3, 3}})).size(), 3u);
  EXPECT_LT(normalize(poly({{0, 0}, {1, 1}, {0, 0}})).size(), 3u);
  EXPECT_LT(normalize(poly({{5, 5}, {5, 5}, {5, 5}})).size(), 3u);
  EXPECT_EQ(normalize(Polygon{}).size(), 0u);
}

TEST(Polygon, NormalizeUsesExactCollinearity) {
  // Nearly (but not exactly) collinear vertex is kept; exactly collinear is removed.
  const double y = std::nextafter(0.0, 1.0);
  const Polygon p = poly({{0, 0}, {1, y}, {2, 0}, {2, 2}, {0, 2}});
  EXPECT_EQ(normalize(p).size(), 5u);
  const Polygon q = poly({{0, 0}, {0.75, 0.25}, {3, 1}, {0, 1}});  // (0.75,0.25) on (0,0)-(3,1)
  EXPECT_EQ(normalize(q).size(), 3u);
}

TEST(Polygon, NormalizeOnRandomCollinearHeavyPolygons) {
  std::mt19937 rng(17);
  for (int k = 0; k < 50; ++k) {
    Polygon p = test::random_collinear_heavy(rng, 12 + k % 20, 6);
    if (k % 2) std::reverse(p.vertices.begin(), p.vertices.end());
    const Polygon n = normalize(p);
    ASSERT_GE(n.size(), 3u);
    EXPECT_GT(signed_area(n), 0);
    EXPECT_NEAR(area(n), area(p), 1e-9 * area(p));
    for (std::size_t i = 0; i < n.size(); ++i) {
      EXPECT_NE(orient2d(n.at_cyclic(i + n.size() - 1), n[i], n.at_cyclic(i + 1)), 0);
      EXPECT_NE(n[i], n.at_cyclic(i + 1));
    }
    EXPECT_EQ(normalize(n), n);  // idempotent
    EXPECT_TRUE(is_simple(n));
  }
}

TEST(Polygon, IsSimpleCases) {
  EXPECT_TRUE(is_simple(rectangle(0, 0, 1, 1)));
  EXPECT_TRUE(is_simple(poly({{0, 0}, {0, 1}, {1, 1}, {1, 0}})));   // clockwise is fine
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 1}, {1, 0}, {0, 1}})));  // bow-tie
  // Two squares touching at a single vertex (pinch).
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}})));
  // A vertex touching a non-adjacent edge.
  EXPECT_FALSE(is_simple(poly({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}})));
  // Straight collinear vertex is fine; doubling back is not.
  EXPECT_TRUE(is_simple(poly({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}})));
  EXPECT_FALSE(is_simple(poly({{0, 0}, {2, 0}, {1, 0}, {1, 1}})));
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 0}, {2, 0}})));
  EXPECT_FALSE(is_simple(poly({{0, 0}, {0, 0}, {1, 0}, {0, 1}})));  // repeated vertex
  EXPECT_FALSE(is_simple(poly({{0, 0}, {1, 0}})));
  // Crossing decided by one ulp.
  const double e = std::nextafter(1.0, 2.0);
  EXPECT_TRUE(is_simple(poly({{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}})));
  EXPECT_FALSE(is_simple(poly({{0, 0}, {2, 0}, {2, 2}, {1, 1}, {1, 0}, {0, 2}})));
  EXPECT_TRUE(is_simple(poly({{0, 0}, {1, 0}, {1, e}, {0.5, 3}, {1, 1}, {0, 1}})) ==
              test::brute_is_simple({{0, 0}, {1, 0}, {1, e}, {0.5, 3}, {1, 1}, {0, 1}}));
}

TEST(Polygon, IsSimpleMatchesBruteForceOnRandomPolygons) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0, 10);
  std::uniform_int_distribution<int> g(0, 5);
  int simple = 0, non_simple = 0;
  for (int k = 0; k < 3000; ++k) {
    const std::size_t n = 3 + k % 6;
    std::vector<Vec2> v;
    for (std::size_t i = 0; i < n; ++i) {
      // Small grids make touching and collinear configurations common.
      if (k % 2)
        v.push_back({double(g(rng)), double(g(rng))});
      else
        v.push_back({u(rng), u(rng)});
    }
    const bool expect = test::brute_is_simple(v);
    ASSERT_EQ(is_simple(Polygon{v}), expect) << k;
    (expect ? simple : non_simple)++;
  }
  EXPECT_GT(simple, 300);
  EXPECT_GT(non_simple, 300);
}

TEST(Polygon, IsSimpleIsFastOnLargePolygons) {
  std::mt19937 rng(29);
  const Polygon star = test::random_star(rng, 5000);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(is_simple(star));
  // A comb: long parallel teeth make the sweep axis matter.
  Polygon comb;
  for (int i = 0; i < 1250; ++i) {
    comb.vertices.push_back({1, 2.0 * i});
    comb.vertices.push_back({1000, 2.0 * i});
    comb.vertices.push_back({1000, 2.0 * i + 1});
    comb.vertices.push_back({1, 2.0 * i + 1});
  }
  comb.vertices.push_back({0, 2499});
  comb.vertices.push_back({0, 0});
  EXPECT_TRUE(is_simple(comb));
  Polygon comb_touch = comb;
  comb_touch.vertices[6] = {1000, 1};  // tooth 1's far corner moved onto tooth 0's corner
  EXPECT_FALSE(is_simple(comb_touch));
  Polygon broken = star;
  std::swap(broken.vertices[100], broken.vertices[2600]);
  EXPECT_FALSE(is_simple(broken));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 2000.0);
}

TEST(Polygon, IsConvexCases) {
  EXPECT_TRUE(is_convex(rectangle(0, 0, 2, 1)));
  EXPECT_TRUE(is_convex(poly({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}})));           // collinear allowed
  EXPECT_FALSE(is_convex(poly({{0, 0}, {0, 1}, {1, 1}, {1, 0}})));                  // clockwise
  EXPECT_FALSE(is_convex(poly({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})));  // L
  EXPECT_FALSE(is_convex(poly({{0, 0}, {2, 0}, {1, 0}, {1, 1}})));                  // spike
  EXPECT_FALSE(is_convex(poly({{0, 0}, {1, 0}, {2, 0}})));                          // no area
  // Pentagram: all left turns, but winds twice.
  Polygon star;
  for (int i = 0; i < 5; ++i) star.vertices.push_back({std::cos(i * 4 * M_PI / 5), std::sin(i * 4 * M_PI / 5)});
  EXPECT_FALSE(is_convex(star));
  Polygon pentagon;
  for (int i = 0; i < 5; ++i) pentagon.vertices.push_back({std::cos(i * 2 * M_PI / 5), std::sin(i * 2 * M_PI / 5)});
  EXPECT_TRUE(is_convex(pentagon));
  // A reflex vertex by one ulp.
  EXPECT_FALSE(is_convex(poly({{0, 0}, {1, std::nextafter(0.0, 1.0)}, {2, 0}, {2, 1}, {0, 1}})));
  EXPECT_TRUE(is_convex(poly({{0, 0}, {1, std::nextafter(0.0, -1.0)}, {2, 0}, {2, 1}, {0, 1}})));
}

TEST(Polygon, LocateInsideOutsideBoundary) {
  const Polygon sq = rectangle(0, 0, 2, 2);
  EXPECT_EQ(locate(sq, {1, 1}), L::inside);
  EXPECT_EQ(locate(sq, {3, 1}), L::outside);
  EXPECT_EQ(locate(sq, {-1, 1}), L::outside);
  EXPECT_EQ(locate(sq, {0, 0}), L::boundary);
  EXPECT_EQ(locate(sq, {2, 1}), L::boundary);
  EXPECT_EQ(locate(sq, {1, 2}), L::boundary);
  EXPECT_EQ(locate(sq, {3, 2}), L::outside);  // on the extension of the top edge
  EXPECT_EQ(locate(sq, {-1, 0}), L::outside);
  EXPECT_EQ(locate(sq, {1, std::nextafter(2.0, 3.0)}), L::outside);
  EXPECT_EQ(locate(sq, {1, std::nextafter(2.0, 0.0)}), L::inside);
  EXPECT_TRUE(contains(sq, {2, 2}));
  EXPECT_FALSE(contains(sq, {2.5, 2}));

  // The ray from q passes through vertices (a zig-zag top boundary).
  const Polygon zig = poly({{0, 0}, {6, 0}, {6, 2}, {5, 1}, {4, 2}, {3, 1}, {2, 2}, {1, 1}, {0, 2}});
  EXPECT_EQ(locate(zig, {0.5, 1}), L::inside);
  EXPECT_EQ(locate(zig, {1.5, 1}), L::inside);
  EXPECT_EQ(locate(zig, {2, 1.5}), L::inside);
  EXPECT_EQ(locate(zig, {1, 1.5}), L::outside);
  EXPECT_EQ(locate(zig, {3, 1}), L::boundary);
  EXPECT_EQ(locate(zig, {-1, 1}), L::outside);
  EXPECT_EQ(locate(zig, {-1, 2}), L::outside);
  EXPECT_EQ(locate(zig, {3, 2}), L::outside);
  EXPECT_EQ(locate(zig, {5.5, 1.5}), L::boundary);
  // Clockwise order gives the same answers.
  Polygon cw = zig;
  std::reverse(cw.vertices.begin(), cw.vertices.end());
  for (Vec2 q : {Vec2{0.5, 1}, Vec2{1, 1.5}, Vec2{3, 1}, Vec2{2, 1.5}, Vec2{-1, 2}})
    EXPECT_EQ(locate(cw, q), locate(zig, q));

  // Point near a sloped edge decided exactly.
  const Polygon tri = poly({{0, 0}, {3, 1}, {0, 1}});
  EXPECT_EQ(locate(tri, {0.75, 0.25}), L::boundary);
  EXPECT_EQ(locate(tri, {0.75, std::nextafter(0.25, 1.0)}), L::inside);
  EXPECT_EQ(locate(tri, {0.75, std::nextafter(0.25, 0.0)}), L::outside);
  EXPECT_EQ(locate(Polygon{}, {0, 0}), L::outside);
}

TEST(Polygon, LocateMatchesWindingOnRandomStars) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int k = 0; k < 40; ++k) {
    const Polygon p = test::random_star(rng, 20 + k);
    for (int s = 0; s < 200; ++s) {
      const Vec2 q{u(rng), u(rng)};
      // Reference: winding number from summed angles.
      double w = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec2 a = p[i] - q, b = p.at_cyclic(i + 1) - q;
        w += std::atan2(cross(a, b), dot(a, b));
      }
      const bool inside = std::fabs(w) > M_PI;
      const L got = locate(p, q);
      if (got != L::boundary) {
        EXPECT_EQ(got == L::inside, inside);
      }
    }
  }
}

TEST(Polygon, TransformsKeepOrientation) {
  const Polygon r = rectangle(1, 0, 2, 1);
  const Polygon m = reflected(r);
  EXPECT_EQ(m.vertices, (std::vector<Vec2>{{-1, 0}, {-3, 0}, {-3, -1}, {-1, -1}}));
  EXPECT_DOUBLE_EQ(signed_area(m), signed_area(r));
  const Polygon t = transformed(r, Pose{10, 20, M_PI / 2});
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[0].x, 10, 1e-12);
  EXPECT_NEAR(t[0].y, 21, 1e-12);
  EXPECT_NEAR(t[1].x, 10, 1e-12);
  EXPECT_NEAR(t[1].y, 23, 1e-12);
  EXPECT_NEAR(signed_area(t), 2.0, 1e-12);
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec2 q = Pose{10, 20, M_PI / 2}.apply(r[i]);
    EXPECT_NEAR(t[i].x, q.x, 1e-12);
    EXPECT_NEAR(t[i].y, q.y, 1e-12);
  }
}

TEST(Polygon, ProblemMessages) {
  EXPECT_EQ(polygon_problem(rectangle(0, 0, 1, 1)), "");
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {0, 1}, {1, 1}, {1, 0}})), "");          // clockwise is valid input
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}})), "");  // closed ring
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {1, 0}, {2, 0}, {2, 1}})), "");          // collinear vertex
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {1, 0}})), "polygon has fewer than 3 distinct vertices (2 of 2 given)");
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {1, 0}, {1, 0}, {0, 0}})),
            "polygon has fewer than 3 distinct vertices (2 of 4 given)");
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {1, 1}, {3, 3}})), "polygon has zero area (all its vertices are collinear)");
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {1, 1}, {1, 0}, {0, 1}})),
            "polygon is self-intersecting: edge 0 ((0,0)-(1,1)) crosses edge 2 ((1,0)-(0,1))");
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {2, 0}, {1, 0}, {1, 1}})),
            "polygon is self-intersecting: edge 0 ((0,0)-(2,0)) overlaps edge 1 ((2,0)-(1,0)) (the boundary doubles "
            "back on itself)");
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}})),
            "polygon is self-intersecting: edge 0 ((0,0)-(4,0)) touches edge 3 ((2,0)-(0,4))");
  // Input indices survive dropped duplicates.
  EXPECT_EQ(polygon_problem(poly({{0, 0}, {1, 1}, {1, 1}, {1, 0}, {0.25, 1.5}})),
            "polygon is self-intersecting: edge 0 ((0,0)-(1,1)) crosses edge 3 ((1,0)-(0.25,1.5))");
  EXPECT_NE(polygon_problem(poly({{0, 0}, {NAN, 0}, {1, 1}})).find("not finite"), std::string::npos);
}

TEST(Polygon, ClipToBoxKeepsTheRegionInsideTheBox) {
  // A 10 x 10 square around a 2 x 2 box: the box itself, its points exactly on the sides.
  const std::vector<Vec2> big{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}};
  const Box box{{0, 0}, {2, 2}};
  const std::vector<Vec2> all = clip_to_box(big, box);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(poly(all)), 4.0);
  for (const Vec2& p : all) {
    EXPECT_TRUE(p.x == 0.0 || p.x == 2.0) << p.x;
    EXPECT_TRUE(p.y == 0.0 || p.y == 2.0) << p.y;
  }
  // A triangle over the box's right half (its edges y = x - 2 and x + y = 4 leave all of
  // it): that half, area 2.
  const std::vector<Vec2> half = clip_to_box({{1, -1}, {3, 1}, {1, 3}}, box);
  EXPECT_DOUBLE_EQ(signed_area(poly(half)), 2.0);
  // A triangle whose edge x + y = 3 cuts the corner (2, 2) off: the box less 0.5.
  const std::vector<Vec2> corner = clip_to_box({{-1, -1}, {4, -1}, {-1, 4}}, box);
  EXPECT_DOUBLE_EQ(signed_area(poly(corner)), 4.0 - 0.5);
  // Wholly inside: unchanged; wholly outside: empty.
  const std::vector<Vec2> inside{{0.5, 0.5}, {1.5, 0.5}, {1.0, 1.5}};
  EXPECT_EQ(clip_to_box(inside, box), inside);
  EXPECT_TRUE(clip_to_box({{3, 3}, {4, 3}, {4, 4}}, box).empty());
}

}  // namespace
}  // namespace freeway
