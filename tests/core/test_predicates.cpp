#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "freeway/core/predicates.hpp"
#include "support_geometry.hpp"

namespace freeway {
namespace {

using test::ref_cross_scaled;
using test::ref_dot;
using test::ref_orient;

double ulps(double x, int k) {
  const double dir = k >= 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, dir);
  return x;
}

int naive_sign(Vec2 a, Vec2 b, Vec2 c) {
  const double v = orient2d_value(a, b, c);
  return (v > 0) - (v < 0);
}

TEST(Orient2d, SimpleTurns) {
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, -1}), -1);
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {2, 0}), 0);
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {-5, 0}), 0);
  EXPECT_EQ(orient2d({1, 1}, {1, 1}, {3, 7}), 0);  // repeated point
}

// Shewchuk's classic example: a grid of ULP perturbations of a point near the line
// through (12, 12) and (24, 24). Plain double evaluation gets many signs wrong.
TEST(Orient2d, ShewchukGridMatchesExactReference) {
  const Vec2 b{12, 12}, c{24, 24};
  int naive_wrong = 0, zeros = 0;
  for (int i = 0; i < 128; ++i) {
    for (int j = 0; j < 128; ++j) {
      const Vec2 a{ulps(0.5, i), ulps(0.5, j)};
      const int ref = ref_orient(a, b, c);
      ASSERT_EQ(orient2d(a, b, c), ref) << "i=" << i << " j=" << j;
      naive_wrong += naive_sign(a, b, c) != ref;
      zeros += ref == 0;
    }
  }
  EXPECT_GT(naive_wrong, 100);  // the test would catch a plain double evaluation
  EXPECT_EQ(zeros, 128);        // exactly the diagonal i == j is collinear
}

TEST(Orient2d, PerturbedFarPointGridMatchesReference) {
  const Vec2 a{0.5, 0.5}, b{12, 12};
  int naive_wrong = 0;
  for (int i = -40; i <= 40; ++i) {
    for (int j = -40; j <= 40; ++j) {
      const Vec2 c{ulps(24, i), ulps(24, j)};
      const int ref = ref_orient(a, b, c);
      ASSERT_EQ(orient2d(a, b, c), ref) << "i=" << i << " j=" << j;
      naive_wrong += naive_sign(a, b, c) != ref;
    }
  }
  EXPECT_GT(naive_wrong, 0);
}

TEST(Orient2d, HugeCoordinatesCollinearAndNot) {
  // The naive products overflow to infinity here.
  const double big = 1e300;
  EXPECT_EQ(orient2d({big, big}, {-big, -big}, {0, 0}), 0);
  EXPECT_EQ(orient2d({big, 0}, {0, big}, {-big, -big}), 1);
  EXPECT_EQ(orient2d({0, big}, {big, 0}, {-big, -big}), -1);
  const double m = std::numeric_limits<double>::max();
  EXPECT_EQ(orient2d({-m, -m}, {m, m}, {0, 0}), 0);
  EXPECT_EQ(orient2d({-m, -m}, {m, m}, {0, ulps(0, 1)}), 1);
  EXPECT_EQ(orient2d({-m, -m}, {m, m}, {ulps(0, 1), 0}), -1);
  EXPECT_EQ(orient2d({-m, -m}, {m, m}, {ulps(m, -1), m}), 1);
}

TEST(Orient2d, TinyAndSubnormalCoordinates) {
  const double t = 0x1p-1000;
  EXPECT_EQ(orient2d({t, t}, {2 * t, 2 * t}, {3 * t, 3 * t}), 0);
  EXPECT_EQ(orient2d({t, t}, {2 * t, 2 * t}, {3 * t, ulps(3 * t, 1)}), 1);
  // The determinant is 2^-2148 here: far below the smallest double.
  const double d = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(naive_sign({d, 0}, {0, d}, {0, 0}), 0);
  EXPECT_EQ(orient2d({d, 0}, {0, d}, {0, 0}), 1);
  EXPECT_EQ(orient2d({0, d}, {d, 0}, {0, 0}), -1);
  EXPECT_EQ(orient2d({d, d}, {2 * d, 2 * d}, {5 * d, 5 * d}), 0);
}

TEST(Orient2d, MixedMagnitudesNeedWideArithmetic) {
  // Factors whose exponents span ~2000 binades.
  const double big = 0x1p+900, tiny = 0x1p-1000;
  EXPECT_EQ(orient2d({0, 0}, {big, tiny}, {2 * big, 2 * tiny}), 0);
  EXPECT_EQ(orient2d({0, 0}, {big, tiny}, {2 * big, ulps(2 * tiny, 1)}), 1);
  EXPECT_EQ(orient2d({0, 0}, {big, tiny}, {2 * big, ulps(2 * tiny, -1)}), -1);
  EXPECT_EQ(orient2d({tiny, big}, {0, 0}, {ulps(-tiny, 1), -big}),
            ref_orient({tiny, big}, {0, 0}, {ulps(-tiny, 1), -big}));
}

/// Random doubles with exponents over the whole range, and near-collinear triples
/// built from them, against the big-integer reference.
TEST(Orient2d, RandomWideRangeMatchesReference) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> expo(-1070, 1000), small_expo(-30, 30), pert(-3, 3), coin(0, 3);
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  auto rnd = [&](bool wide) {
    const double x = std::ldexp(mant(rng), wide ? expo(rng) : small_expo(rng));
    return coin(rng) < 2 ? x : -x;
  };
  for (int k = 0; k < 4000; ++k) {
    const bool wide = k % 2 == 0;
    Vec2 a{rnd(wide), rnd(wide)}, b{rnd(wide), rnd(wide)};
    Vec2 c;
    switch (coin(rng)) {
      case 0:
        c = {rnd(wide), rnd(wide)};
        break;
      case 1:
        c = {ulps(2 * b.x - a.x, pert(rng)), ulps(2 * b.y - a.y, pert(rng))};
        break;
      case 2:
        c = {ulps(0.5 * (a.x + b.x), pert(rng)), ulps(0.5 * (a.y + b.y), pert(rng))};
        break;
      default:
        c = {ulps(b.x * 3, pert(rng)), ulps(b.y * 3, pert(rng))};
        a = {0, 0};
        break;
    }
    if (!std::isfinite(c.x) || !std::isfinite(c.y)) continue;
    ASSERT_EQ(orient2d(a, b, c), ref_orient(a, b, c)) << k;
    ASSERT_EQ(dot_sign(a, b, c), ref_dot(a, b, c)) << k;
    const Vec2 d{ulps(c.x + b.x - a.x, pert(rng)), ulps(c.y + b.y - a.y, pert(rng))};  // d - c ~ b - a
    if (std::isfinite(d.x) && std::isfinite(d.y)) {
      ASSERT_EQ(cross_sign(a, b, c, d), test::sign(ref_cross_scaled(a, b, c, d))) << k;
      const double v = cross_exact(a, b, c, d);
      ASSERT_EQ((v > 0) - (v < 0), test::sign(ref_cross_scaled(a, b, c, d))) << k;
    }
  }
}

TEST(Orient2d, SymmetriesOnNearDegenerateTriples) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-100, 100);
  std::uniform_int_distribution<int> pert(-2, 2);
  int zero = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    const double t = std::uniform_real_distribution<double>(-2, 3)(rng);
    const Vec2 c{ulps(a.x + t * (b.x - a.x), pert(rng)), ulps(a.y + t * (b.y - a.y), pert(rng))};
    const int o = orient2d(a, b, c);
    ASSERT_EQ(o, -orient2d(b, a, c));
    ASSERT_EQ(o, orient2d(b, c, a));
    ASSERT_EQ(o, orient2d(c, a, b));
    ASSERT_EQ(o, -orient2d(a, c, b));
    // Scaling by a power of two is exact and keeps the sign.
    ASSERT_EQ(o, orient2d(a * 4.0, b * 4.0, c * 4.0));
    zero += o == 0;
  }
  // Exactly collinear integer triples, perturbed by at most one ulp.
  std::uniform_int_distribution<int> gi(-1000000, 1000000), gk(-5, 5), p1(-1, 1);
  for (int k = 0; k < 3000; ++k) {
    const Vec2 a{double(gi(rng)), double(gi(rng))}, b{double(gi(rng)), double(gi(rng))};
    const double t = gk(rng);
    const Vec2 c{ulps(a.x + t * (b.x - a.x), p1(rng)), ulps(a.y + t * (b.y - a.y), p1(rng))};
    const int o = orient2d(a, b, c);
    ASSERT_EQ(o, ref_orient(a, b, c));
    ASSERT_EQ(o, -orient2d(b, a, c));
    ASSERT_EQ(o, orient2d(b, c, a));
    ASSERT_EQ(o, orient2d(c, a, b));
    zero += o == 0;
  }
  EXPECT_GT(zero, 200);
}

TEST(DotSign, ExactZerosAndNearZeros) {
  EXPECT_EQ(dot_sign({0, 0}, {1, 1}, {1, -1}), 0);
  EXPECT_EQ(dot_sign({0, 0}, {1, 0}, {2, 0}), 1);
  EXPECT_EQ(dot_sign({0, 0}, {1, 0}, {-2, 0}), -1);
  const double big = 1e300;
  EXPECT_EQ(dot_sign({0, 0}, {big, big}, {big, -big}), 0);
  EXPECT_EQ(dot_sign({0, 0}, {big, big}, {big, ulps(-big, 1)}), 1);
  const double d = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(dot_sign({0, 0}, {d, 0}, {d, 0}), 1);
  EXPECT_EQ(dot_sign({0, 0}, {d, d}, {d, -d}), 0);

  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-10, 10);
  std::uniform_int_distribution<int> pert(-3, 3);
  for (int k = 0; k < 3000; ++k) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    const Vec2 d0 = b - a;
    // c - a nearly perpendicular to b - a.
    const double s = u(rng);
    const Vec2 c{ulps(a.x - s * d0.y, pert(rng)), ulps(a.y + s * d0.x, pert(rng))};
    ASSERT_EQ(dot_sign(a, b, c), ref_dot(a, b, c)) << k;
  }
}

TEST(CrossSign, MatchesReferenceAndAgreesWithOrient) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-50, 50);
  std::uniform_int_distribution<int> pert(-2, 2);
  for (int k = 0; k < 3000; ++k) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, c{u(rng), u(rng)};
    const double s = u(rng);
    // d - c nearly parallel to b - a.
    const Vec2 d{ulps(c.x + s * (b.x - a.x), pert(rng)), ulps(c.y + s * (b.y - a.y), pert(rng))};
    const auto ref = ref_cross_scaled(a, b, c, d);
    ASSERT_EQ(cross_sign(a, b, c, d), test::sign(ref)) << k;
    const double value = cross_exact(a, b, c, d);
    const double expect = test::to_double(ref, 2252);
    ASSERT_EQ((value > 0) - (value < 0), test::sign(ref));
    ASSERT_LE(std::fabs(value - expect), 4 * std::numeric_limits<double>::epsilon() * std::fabs(expect)) << k;
    ASSERT_EQ(cross_sign(a, b, a, d), orient2d(a, b, d));
  }
  EXPECT_EQ(cross_sign({0, 0}, {1e300, 1e300}, {5, 5}, {-1e300 + 5, -1e300 + 5}), 0);
}

}  // namespace
}  // namespace freeway
