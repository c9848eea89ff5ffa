// The geometry kernel: the orientation filter and its exact stages, the inline segment
// contact, the world walls, obstacle pieces and path_clearance.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "freeway/core/clearance.hpp"
#include "freeway/core/decomposition.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/orient_filter.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/core/segment.hpp"
#include "support_geometry.hpp"

namespace freeway {
namespace {

using test::ref_orient;

double ulps(double x, int k) {
  const double dir = k >= 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, dir);
  return x;
}

/// The filter's verdict on (a, b, c), 0 when it cannot tell.
int filter_of(Vec2 a, Vec2 b, Vec2 c) {
  return orient_filter((a.x - c.x) * (b.y - c.y), (a.y - c.y) * (b.x - c.x));
}

/// The filter with the looser bound 2^-51 (a bound once used for the roadmap's copy).
int loose_filter_of(Vec2 a, Vec2 b, Vec2 c) {
  const double l = (a.x - c.x) * (b.y - c.y), r = (a.y - c.y) * (b.x - c.x), det = l - r;
  const double bound = 0x1p-51 * (std::fabs(l) + std::fabs(r)) + 0x1p-1000;
  return det > bound ? 1 : (-det > bound ? -1 : 0);
}

/// Every orientation entry point agrees with the big-integer reference on (a, b, c), and
/// the filter, when it answers, answers right; returns whether the filter answered.
bool check_triple(Vec2 a, Vec2 b, Vec2 c) {
  const int want = ref_orient(a, b, c);
  EXPECT_EQ(orient2d(a, b, c), want) << a.x << "," << a.y << " " << b.x << "," << b.y << " " << c.x << "," << c.y;
  EXPECT_EQ(orient2d_inline(a, b, c), want);
  const double det = (a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x);
  EXPECT_EQ(orient2d_exact(a, b, c, det), want);
  const int f = filter_of(a, b, c);
  if (f != 0) {
    EXPECT_EQ(f, want);
  }
  // The kernel's bound is the tighter one: wherever the looser filter answers, so does it.
  const int loose = loose_filter_of(a, b, c);
  if (loose != 0) {
    EXPECT_EQ(f, loose);
  }
  return f != 0;
}

TEST(OrientFilter, BoundIsShewchuksCcwErrBoundA) {
  EXPECT_EQ(kOrientErrorBound, 3.0 * 0x1p-53 + 16.0 * 0x1p-106);
  EXPECT_LT(kOrientErrorBound, 0x1p-51);
  EXPECT_EQ(kOrientUnderflowGuard, 0x1p-1000);
}

TEST(OrientFilter, RandomInputMatchesExactOrient) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-100.0, 100.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  int answered = 0;
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::ldexp(1.0, exponent(rng));
    const Vec2 a{coord(rng) * scale, coord(rng) * scale}, b{coord(rng) * scale, coord(rng) * scale};
    const Vec2 c{coord(rng) * scale, coord(rng) * scale};
    answered += check_triple(a, b, c);
  }
  EXPECT_GT(answered, 19900);  // random triples are almost never near-degenerate
}

TEST(OrientFilter, NearDegenerateInputMatchesExactOrient) {
  // Shewchuk's grid: ulp perturbations of a point near the line through b and c.
  const Vec2 b{12, 12}, c{24, 24};
  int undecided = 0;
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) undecided += !check_triple({ulps(0.5, i), ulps(0.5, j)}, b, c);
  }
  EXPECT_GT(undecided, 0);  // the exact stages are exercised
  // Points on random lines, perturbed by a few ulps, and exactly collinear midpoints.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-1e3, 1e3), t(0.0, 1.0);
  std::uniform_int_distribution<int> nudge(-3, 3);
  for (int i = 0; i < 5000; ++i) {
    const Vec2 a{coord(rng), coord(rng)}, d{coord(rng), coord(rng)};
    const double u = t(rng);
    const Vec2 p = a + (d - a) * u;
    check_triple(a, d, {ulps(p.x, nudge(rng)), ulps(p.y, nudge(rng))});
    check_triple(d, {ulps(p.x, nudge(rng)), ulps(p.y, nudge(rng))}, a);
    check_triple({a.x, a.y}, {a.x + 1.0, a.y}, {ulps(a.x, nudge(rng)) + 7.0, a.y});  // axis-parallel
  }
  // Subnormal and tiny coordinates: the underflow guard sends them to the exact stages.
  check_triple({0x1p-1074, 0}, {0, 0x1p-1074}, {0x1p-1073, 0x1p-1074});
  check_triple({1e-300, 1e-300}, {2e-300, 2e-300}, {3e-300, 3.0000000000000001e-300});
}

TEST(OrientFilter, GridAlignedInputMatchesExactOrient) {
  // Map worlds: integer coordinates with many exactly collinear triples (axis-parallel
  // and diagonal), including magnitudes at and beyond the 2^25 limit of the integer stage.
  std::mt19937_64 rng(3);
  for (const double span : {16.0, 1024.0, 0x1p25, 0x1p26, 0x1p40}) {
    std::uniform_int_distribution<long long> cell(-static_cast<long long>(span), static_cast<long long>(span));
    std::uniform_int_distribution<int> step(-3, 3);
    int collinear = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec2 a{static_cast<double>(cell(rng)), static_cast<double>(cell(rng))};
      const Vec2 d{static_cast<double>(step(rng)), static_cast<double>(step(rng))};
      const double k = step(rng), m = step(rng);
      // a, a + k d, a + m d (+ a unit nudge now and then): collinear or nearly so.
      Vec2 c = a + d * m;
      if (i % 3 == 0) c.x += 1.0;
      check_triple(a, a + d * k, c);
      collinear += ref_orient(a, a + d * k, c) == 0;
      check_triple(a, {a.x + k, a.y}, {a.x + m, a.y});
      check_triple(a, {a.x, a.y + k}, {a.x + m, a.y + k});
    }
    EXPECT_GT(collinear, 1000) << span;
  }
  // Grid coordinates scaled by a cell size that is a power of two stay grid-like.
  for (int i = 0; i < 2000; ++i) {
    std::uniform_int_distribution<int> cell(0, 512);
    const Vec2 a{cell(rng) * 0.25, cell(rng) * 0.25}, b{cell(rng) * 0.25, cell(rng) * 0.25};
    check_triple(a, b, a + (b - a) * 2.0);
    check_triple(a, b, {b.x, a.y});
  }
}

TEST(OrientFilter, NonFiniteInputIsZero) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(orient2d_inline({0, 0}, {inf, 0}, {0, 1}), 0);
  EXPECT_EQ(orient2d_inline({0, 0}, {1, 0}, {nan, 1}), 0);
  EXPECT_EQ(orient2d_inline({0, 0}, {0, inf}, {0, 1}), 0);
  EXPECT_EQ(orient_filter(inf, 1.0), 0);
  EXPECT_EQ(orient_filter(nan, 0.0), 0);
}

/// Segment contact from orientation signs and lexicographic overlap, independent of the
/// kernel's code.
SegmentContact ref_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (!test::brute_intersect(a, b, c, d)) return SegmentContact::disjoint;
  const int o1 = ref_orient(a, b, c), o2 = ref_orient(a, b, d), o3 = ref_orient(c, d, a), o4 = ref_orient(c, d, b);
  if (!(a == b) && !(c == d) && o1 == 0 && o2 == 0) {
    auto lt = [](Vec2 p, Vec2 q) { return p.x < q.x || (p.x == q.x && p.y < q.y); };
    auto mn = [&](Vec2 p, Vec2 q) { return lt(q, p) ? q : p; };
    auto mx = [&](Vec2 p, Vec2 q) { return lt(p, q) ? q : p; };
    return lt(mx(mn(a, b), mn(c, d)), mn(mx(a, b), mx(c, d))) ? SegmentContact::overlapping : SegmentContact::touching;
  }
  if (o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return SegmentContact::crossing;
  return SegmentContact::touching;
}

TEST(SegmentContactInline, MatchesSegmentContactAndReference) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> cell(0, 3);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  int kinds[4] = {0, 0, 0, 0};
  for (int i = 0; i < 20000; ++i) {
    Vec2 p[4];
    for (Vec2& q : p) q = i % 2 ? Vec2{double(cell(rng)), double(cell(rng))} : Vec2{coord(rng), coord(rng)};
    const SegmentContact want = ref_contact(p[0], p[1], p[2], p[3]);
    EXPECT_EQ(segment_contact_inline(p[0], p[1], p[2], p[3]), want);
    EXPECT_EQ(segment_contact(p[0], p[1], p[2], p[3]), want);
    EXPECT_EQ(point_on_segment_inline(p[2], p[0], p[1]), test::brute_on_segment(p[2], p[0], p[1]));
    EXPECT_EQ(point_on_segment(p[2], p[0], p[1]), test::brute_on_segment(p[2], p[0], p[1]));
    ++kinds[static_cast<int>(want)];
  }
  for (int k : kinds) EXPECT_GT(k, 100);  // every classification is exercised
}

TEST(WorldWalls, FourSlabsFramingTheBounds) {
  const Box b{{-2, 1}, {8, 5}};
  const double t = 3.0;
  const std::array<Polygon, 4> walls = world_walls(b, t);
  EXPECT_EQ(kWallNames[0], "wall-south");
  EXPECT_EQ(kWallNames[1], "wall-north");
  EXPECT_EQ(kWallNames[2], "wall-west");
  EXPECT_EQ(kWallNames[3], "wall-east");
  EXPECT_EQ(bounding_box(walls[0]), (Box{{-5, -2}, {11, 1}}));
  EXPECT_EQ(bounding_box(walls[1]), (Box{{-5, 5}, {11, 8}}));
  EXPECT_EQ(bounding_box(walls[2]), (Box{{-5, 1}, {-2, 5}}));
  EXPECT_EQ(bounding_box(walls[3]), (Box{{8, 1}, {11, 5}}));
  for (const Polygon& w : walls) {
    ASSERT_EQ(w.size(), 4u);
    EXPECT_GT(signed_area(w), 0.0);  // counter-clockwise
    EXPECT_TRUE(is_convex(w));
  }
  // Every point of the frame is in some wall; no point strictly inside the bounds is.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> x(-5, 11), y(-2, 8);
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p{x(rng), y(rng)};
    int in = 0;
    for (const Polygon& w : walls) in += contains(w, p);
    const bool inside = p.x > b.min.x && p.x < b.max.x && p.y > b.min.y && p.y < b.max.y;
    if (inside) {
      EXPECT_EQ(in, 0);
    } else {
      EXPECT_GE(in, 1);
    }
  }
  // As check_motion and the simulator build them.
  const Polygon south = rectangle(b.min.x - t, b.min.y - t, b.width() + 2 * t, t);
  EXPECT_EQ(walls[0], south);
}

TEST(Pieces, PiecesOfUsesGivenPiecesElseDecomposes) {
  std::mt19937 rng(4);
  for (int i = 0; i < 50; ++i) {
    const Polygon p = test::random_star(rng, 5 + i % 20);
    const std::vector<Polygon> dec = convex_decomposition(normalize(p));
    EXPECT_EQ(pieces_of(p, {}), dec);
    const std::vector<Polygon> given = {rectangle(0, 0, 1, 1)};
    EXPECT_EQ(pieces_of(p, given), given);
    double sum = 0.0;
    for (const Polygon& q : pieces_of(p, {})) {
      EXPECT_TRUE(is_convex(q));
      sum += area(q);
    }
    EXPECT_NEAR(sum, area(p), 1e-9);
  }
  EXPECT_TRUE(pieces_of(Polygon{{{0, 0}, {1, 1}}}, {}).empty());
  EXPECT_TRUE(pieces_of(Polygon{}, {}).empty());
}

TEST(Pieces, BoxedCarriesTheBoundingBox) {
  const Polygon p{{{0, 0}, {3, 1}, {1, 4}}};
  const BoxedPiece b = boxed(p);
  EXPECT_EQ(b.polygon, p);
  EXPECT_EQ(b.box, bounding_box(p));
}

Scenario random_world(std::mt19937& rng, bool point_robot) {
  Scenario s;
  s.name = "kernel";
  s.bounds = {{0, 0}, {20, 12}};
  if (!point_robot) s.robot.polygon = test::random_star(rng, 5 + rng() % 6, {0, 0}, 0.2, 0.6);
  std::uniform_real_distribution<double> x(2, 18), y(2, 10);
  for (int k = 0; k < 6; ++k) {
    s.obstacles.push_back(
        {"o" + std::to_string(k), test::random_star(rng, 4 + rng() % 9, {x(rng), y(rng)}, 0.3, 1.5), {}});
  }
  finalize(s);
  return s;
}

TEST(PathClearance, MatchesCheckMotionOnTranslations) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> x(0.5, 19.5), y(0.5, 11.5), heading(-M_PI, M_PI);
  int exact = 0, total = 0;
  for (int i = 0; i < 120; ++i) {
    const Scenario s = random_world(rng, i % 3 == 0);
    const double theta = heading(rng);
    std::vector<Pose> wps;
    for (int k = 0; k < 1 + i % 4; ++k) wps.push_back({x(rng), y(rng), theta});
    const std::vector<Motion> motions(wps.size() - 1, Motion::translate);
    const MotionCheck m = check_motion(s, wps, motions);
    const std::optional<double> c = path_clearance(s, wps);
    ASSERT_TRUE(c.has_value());
    ASSERT_TRUE(m.exact);
    // The same swept hulls against the same pieces: the same clearance up to the last
    // bits of the distance routine on degenerate (point-robot) hulls.
    EXPECT_NEAR(*c, m.min_clearance, 1e-12 * std::max(1.0, m.min_clearance)) << i;
    EXPECT_EQ(*c == 0.0, !m.collision_free || m.min_clearance == 0.0) << i;
    exact += *c == m.min_clearance;
    ++total;
  }
  EXPECT_GT(exact, total * 9 / 10);
}

TEST(PathClearance, TranslatesAtEachSegmentsStartHeading) {
  Scenario s;
  s.bounds = {{0, 0}, {10, 10}};
  s.robot.polygon = rectangle(-1, -0.1, 2, 0.2);  // a bar along x
  s.obstacles.push_back({"block", rectangle(4, 6, 2, 1), {}});
  finalize(s);
  // Along y=5 at heading 0, then up at heading pi/2: the second segment is measured
  // at heading pi/2 from (5, 5) to (5, 5.5), reaching y 6.5 > 6: a collision.
  const std::vector<Pose> wps = {{2, 5, 0}, {5, 5, M_PI / 2}, {5, 5.5, 0}};
  const std::optional<double> c = path_clearance(s, wps);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(*c, 0.0);
  // The first segment alone, at heading 0: 0.9 below the block.
  EXPECT_NEAR(*path_clearance(s, {{2, 5, 0}, {5, 5, M_PI / 2}}), 0.9, 1e-12);
  // One waypoint: the pose itself, against the walls too.
  EXPECT_NEAR(*path_clearance(s, {{1.5, 2, 0}}), 0.5, 1e-12);
  EXPECT_FALSE(path_clearance(s, {}).has_value());
}

TEST(PathClearance, AppendTranslationPointsArePosesApplied) {
  const std::vector<Vec2> piece = {{0.3, -0.2}, {0.7, 0.1}, {-0.4, 0.5}};
  const double theta = 1.234;
  const Vec2 from{1.5, -2.25}, to{7.125, 3.0};
  std::vector<Vec2> out = {{9, 9}};
  append_translation_points(piece, theta, from, to, out);
  ASSERT_EQ(out.size(), 1 + 2 * piece.size());
  for (std::size_t k = 0; k < piece.size(); ++k) {
    EXPECT_EQ(out[1 + 2 * k], (Pose{from.x, from.y, theta}.apply(piece[k])));
    EXPECT_EQ(out[2 + 2 * k], (Pose{to.x, to.y, theta}.apply(piece[k])));
  }
}

}  // namespace
}  // namespace freeway
