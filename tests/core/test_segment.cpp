#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "freeway/core/segment.hpp"
#include "support_geometry.hpp"

namespace freeway {
namespace {

using C = SegmentContact;

C contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return segment_contact(a, b, c, d);
}

/// Every argument permutation that describes the same pair of segments.
void expect_contact_all_orders(Vec2 a, Vec2 b, Vec2 c, Vec2 d, C expected) {
  for (auto [p, q, r, s] : {std::array<Vec2, 4>{a, b, c, d},
                            {b, a, c, d},
                            {a, b, d, c},
                            {b, a, d, c},
                            {c, d, a, b},
                            {d, c, a, b},
                            {c, d, b, a},
                            {d, c, b, a}}) {
    EXPECT_EQ(contact(p, q, r, s), expected) << "(" << p.x << "," << p.y << ")-(" << q.x << "," << q.y << ") vs ("
                                             << r.x << "," << r.y << ")-(" << s.x << "," << s.y << ")";
  }
}

TEST(SegmentContact, Classification) {
  expect_contact_all_orders({0, 0}, {2, 2}, {0, 2}, {2, 0}, C::crossing);
  expect_contact_all_orders({0, 0}, {1, 0}, {0, 1}, {1, 1}, C::disjoint);     // parallel
  expect_contact_all_orders({0, 0}, {1, 1}, {3, 0}, {2, 1}, C::disjoint);     // lines cross outside
  expect_contact_all_orders({0, 0}, {2, 0}, {1, 0}, {1, 5}, C::touching);     // T-junction
  expect_contact_all_orders({0, 0}, {2, 0}, {1, -1}, {1, 0}, C::touching);    // T from below
  expect_contact_all_orders({0, 0}, {1, 0}, {1, 0}, {1, 1}, C::touching);     // shared endpoint
  expect_contact_all_orders({0, 0}, {1, 0}, {1, 0}, {2, 0}, C::touching);     // collinear, end to end
  expect_contact_all_orders({0, 0}, {2, 0}, {1, 0}, {3, 0}, C::overlapping);  // collinear overlap
  expect_contact_all_orders({0, 0}, {3, 0}, {1, 0}, {2, 0}, C::overlapping);  // containment
  expect_contact_all_orders({0, 0}, {1, 1}, {0, 0}, {1, 1}, C::overlapping);  // identical
  expect_contact_all_orders({0, 0}, {1, 0}, {2, 0}, {3, 0}, C::disjoint);     // collinear gap
  expect_contact_all_orders({0, 0}, {0, 2}, {0, 1}, {0, 3}, C::overlapping);  // vertical
  expect_contact_all_orders({0, 0}, {0, 1}, {0, 2}, {0, 3}, C::disjoint);
  expect_contact_all_orders({0, 0}, {4, 2}, {2, 1}, {6, 3}, C::overlapping);  // sloped collinear
  expect_contact_all_orders({0, 0}, {4, 2}, {4, 2}, {6, 3}, C::touching);
}

TEST(SegmentContact, DegenerateSegments) {
  EXPECT_EQ(contact({1, 1}, {1, 1}, {1, 1}, {1, 1}), C::touching);
  EXPECT_EQ(contact({1, 1}, {1, 1}, {2, 1}, {2, 1}), C::disjoint);
  EXPECT_EQ(contact({1, 0}, {1, 0}, {0, 0}, {2, 0}), C::touching);
  EXPECT_EQ(contact({0, 0}, {2, 0}, {3, 0}, {3, 0}), C::disjoint);
  EXPECT_EQ(contact({0, 0}, {2, 2}, {1, 1}, {1, 1}), C::touching);
  EXPECT_EQ(contact({0, 0}, {2, 2}, {1, std::nextafter(1.0, 2.0)}, {1, std::nextafter(1.0, 2.0)}), C::disjoint);
}

TEST(SegmentContact, NearDegenerateDecidedExactly) {
  // c is exactly on segment [a, b] (the coordinates are exactly representable); moving it
  // by one ulp either way separates them.
  const Vec2 a{0.125, 0.375}, b{0.875, 1.875};
  const Vec2 on{0.375, 0.875};
  ASSERT_EQ(test::ref_orient(a, b, on), 0);
  EXPECT_TRUE(point_on_segment(on, a, b));
  EXPECT_EQ(contact(a, b, on, {5, -5}), C::touching);
  const Vec2 above{on.x, std::nextafter(on.y, 10.0)};
  const Vec2 below{on.x, std::nextafter(on.y, -10.0)};
  EXPECT_FALSE(point_on_segment(above, a, b));
  EXPECT_FALSE(point_on_segment(below, a, b));
  EXPECT_EQ(contact(a, b, above, {on.x, 5}), C::disjoint);
  EXPECT_EQ(contact(a, b, above, {on.x, -5}), C::crossing);
  EXPECT_EQ(contact(a, b, below, {on.x, 5}), C::crossing);
}

TEST(SegmentContact, RandomAgainstSampledReference) {
  // Segments with endpoints on a small integer grid: every contact type occurs and the
  // exact answer can be computed from rational parameters.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> g(0, 4);
  int counts[4] = {};
  for (int k = 0; k < 4000; ++k) {
    const Vec2 a{double(g(rng)), double(g(rng))}, b{double(g(rng)), double(g(rng))};
    const Vec2 c{double(g(rng)), double(g(rng))}, d{double(g(rng)), double(g(rng))};
    if (a == b || c == d) continue;
    // Reference: the textbook closed-segment test, plus the defining properties of
    // each contact type.
    const C got = contact(a, b, c, d);
    ++counts[static_cast<int>(got)];
    const bool inter = test::brute_intersect(a, b, c, d);
    EXPECT_EQ(got != C::disjoint, inter);
    EXPECT_EQ(segments_intersect(a, b, c, d), inter);
    const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
    if (got == C::overlapping) {
      EXPECT_TRUE(o1 == 0 && o2 == 0);
    }
    if (got == C::crossing) {
      EXPECT_TRUE(o1 * o2 < 0);
      EXPECT_FALSE(point_on_segment(a, c, d) || point_on_segment(b, c, d) || point_on_segment(c, a, b) ||
                   point_on_segment(d, a, b));
    }
    if (got == C::touching) {
      EXPECT_TRUE(point_on_segment(a, c, d) || point_on_segment(b, c, d) || point_on_segment(c, a, b) ||
                  point_on_segment(d, a, b));
      if (o1 == 0 && o2 == 0) {
        // Collinear touching: exactly one common endpoint.
        EXPECT_TRUE(a == c || a == d || b == c || b == d);
      }
    }
  }
  for (int t = 0; t < 4; ++t) EXPECT_GT(counts[t], 50) << t;
}

TEST(PointOnSegment, Cases) {
  EXPECT_TRUE(point_on_segment({0, 0}, {0, 0}, {2, 2}));
  EXPECT_TRUE(point_on_segment({2, 2}, {0, 0}, {2, 2}));
  EXPECT_TRUE(point_on_segment({1, 1}, {0, 0}, {2, 2}));
  EXPECT_FALSE(point_on_segment({3, 3}, {0, 0}, {2, 2}));  // on the line, beyond
  EXPECT_FALSE(point_on_segment({-1, -1}, {0, 0}, {2, 2}));
  EXPECT_FALSE(point_on_segment({1, 1.5}, {0, 0}, {2, 2}));
  EXPECT_TRUE(point_on_segment({1, 1}, {1, 1}, {1, 1}));
  EXPECT_FALSE(point_on_segment({1, 2}, {1, 1}, {1, 1}));
  EXPECT_TRUE(point_on_segment({0, 5}, {0, 0}, {0, 10}));
}

TEST(LineIntersection, ValuesAndParallel) {
  auto p = line_intersection({0, 0}, {2, 2}, {0, 2}, {2, 0});
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x, 1.0);
  EXPECT_DOUBLE_EQ(p->y, 1.0);
  // Supporting lines, not segments.
  p = line_intersection({0, 0}, {1, 0}, {5, 1}, {5, 2});
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x, 5.0);
  EXPECT_DOUBLE_EQ(p->y, 0.0);
  EXPECT_FALSE(line_intersection({0, 0}, {1, 1}, {0, 1}, {1, 2}));
  EXPECT_FALSE(line_intersection({0, 0}, {1, 1}, {2, 2}, {3, 3}));
  // Huge coordinates: parallel exactly, or not parallel by a margin far below the
  // rounding of the direction vectors.
  EXPECT_FALSE(line_intersection({0, 0}, {1e300, 1e300}, {1, 1}, {1e300, 1e300}));
  EXPECT_TRUE(line_intersection({0, 0}, {1e300, 1e300}, {1, 0}, {1e300, 1e300}));
}

TEST(LineIntersection, NearlyParallelIsAccurate) {
  // Lines y = 0 and y = eps * (x - 1): intersection at x = 1 exactly, although the
  // direction cross product is tiny.
  const double e = 0x1p-40;
  auto p = line_intersection({-3, 0}, {7, 0}, {1 - 0x1p10, -e * 0x1p10}, {1 + 0x1p10, e * 0x1p10});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.0, 1e-12);
  EXPECT_EQ(p->y, 0.0);
  // Random lines: the point lies on both lines to a small relative residual.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int k = 0; k < 1000; ++k) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, c{u(rng), u(rng)}, d{u(rng), u(rng)};
    auto q = line_intersection(a, b, c, d);
    ASSERT_TRUE(q);
    // Distances of q from both lines, against a tolerance that grows as the lines get
    // closer to parallel.
    const double s1 = std::fabs(cross(b - a, *q - a)) / norm(b - a);
    const double s2 = std::fabs(cross(d - c, *q - c)) / norm(d - c);
    const double sin_angle = std::fabs(cross(b - a, d - c)) / (norm(b - a) * norm(d - c));
    const double tol = 1e-14 * (10.0 + norm(*q)) / sin_angle;
    EXPECT_LT(s1, tol) << k;
    EXPECT_LT(s2, tol) << k;
  }
}

}  // namespace
}  // namespace freeway
