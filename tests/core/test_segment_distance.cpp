// segment_segment_distance on cases with analytic answers, each posed in all eight
// equivalent forms (either segment first, either one reversed): every case of the
// function (crossing, touching, overlapping, and each of the four endpoint-to-segment
// distances of the disjoint case) must win where it is the unique minimum.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "freeway/core/distance.hpp"

namespace freeway {
namespace {

struct Seg {
  Vec2 p, q;
};

/// Checks one pair in all eight forms: the distance, and witnesses on the right segment
/// (first argument's witness on the first segment) realising it. `wa`/`wb`, when given,
/// are the unique witnesses on A and B.
void expect_distance(const std::string& what, Seg A, Seg B, double expected, std::optional<Vec2> wa = std::nullopt,
                     std::optional<Vec2> wb = std::nullopt, double tol = 0.0) {
  for (int form = 0; form < 8; ++form) {
    const bool swap = form & 1;
    Seg a = swap ? B : A, b = swap ? A : B;
    if (form & 2) std::swap(a.p, a.q);
    if (form & 4) std::swap(b.p, b.q);
    const std::optional<Vec2> want_a = swap ? wb : wa, want_b = swap ? wa : wb;
    const DistanceResult r = segment_segment_distance(a.p, a.q, b.p, b.q);
    SCOPED_TRACE(what + ", form " + std::to_string(form));
    EXPECT_NEAR(r.distance, expected, tol);
    EXPECT_NEAR(distance(r.a, r.b), r.distance, 1e-15);
    EXPECT_NEAR(point_segment_distance(r.a, a.p, a.q).distance, 0.0, 1e-15);
    EXPECT_NEAR(point_segment_distance(r.b, b.p, b.q).distance, 0.0, 1e-15);
    if (want_a) {
      EXPECT_NEAR(r.a.x, want_a->x, tol);
      EXPECT_NEAR(r.a.y, want_a->y, tol);
    }
    if (want_b) {
      EXPECT_NEAR(r.b.x, want_b->x, tol);
      EXPECT_NEAR(r.b.y, want_b->y, tol);
    }
  }
}

TEST(SegmentDistanceCases, ProperCrossingIsZeroAtTheCrossingPoint) {
  expect_distance("crossing", {{0, 0}, {4, 2}}, {{0, 2}, {4, 0}}, 0.0, Vec2{2, 1}, Vec2{2, 1}, 1e-15);
  expect_distance("perpendicular cross", {{-1, 0}, {3, 0}}, {{1, -2}, {1, 5}}, 0.0, Vec2{1, 0}, Vec2{1, 0});
}

TEST(SegmentDistanceCases, TouchingAndCollinearOverlapAreZero) {
  // An endpoint on the other's interior (T), and endpoints meeting (V).
  expect_distance("T", {{0, 0}, {4, 0}}, {{1, 0}, {1, 3}}, 0.0, Vec2{1, 0}, Vec2{1, 0});
  expect_distance("V", {{0, 0}, {2, 1}}, {{2, 1}, {5, -3}}, 0.0, Vec2{2, 1}, Vec2{2, 1});
  // Collinear, overlapping in [3, 4] and one containing the other.
  expect_distance("collinear overlap", {{0, 0}, {4, 0}}, {{3, 0}, {6, 0}}, 0.0);
  expect_distance("collinear containment", {{0, 0}, {6, 6}}, {{2, 2}, {3, 3}}, 0.0);
}

TEST(SegmentDistanceCases, ParallelOverlappingSegmentsAreTheirOffsetApart) {
  // Overlapping in x in [1, 4], 1.5 apart: witnesses anywhere in the overlap, vertically.
  for (int form = 0; form < 4; ++form) {
    Vec2 a0{0, 0}, a1{4, 0}, b0{1, 1.5}, b1{6, 1.5};
    if (form & 1) std::swap(a0, a1);
    if (form & 2) std::swap(b0, b1);
    const DistanceResult r = segment_segment_distance(a0, a1, b0, b1);
    EXPECT_EQ(r.distance, 1.5);
    EXPECT_EQ(r.a.y, 0.0);
    EXPECT_EQ(r.b.y, 1.5);
    EXPECT_EQ(r.a.x, r.b.x);
    EXPECT_GE(r.a.x, 1.0);
    EXPECT_LE(r.a.x, 4.0);
  }
  expect_distance("parallel overlapping", {{0, 0}, {4, 0}}, {{1, 1.5}, {6, 1.5}}, 1.5);
  // Oblique parallels: the offset of y = x and y = x - 2 is sqrt(2).
  expect_distance("oblique parallels", {{0, 0}, {3, 3}}, {{1, -1}, {5, 3}}, std::sqrt(2.0), std::nullopt, std::nullopt,
                  1e-15);
}

TEST(SegmentDistanceCases, CollinearDisjointSegmentsAreTheirGapApart) {
  expect_distance("collinear gap", {{0, 0}, {1, 0}}, {{3, 0}, {5, 0}}, 2.0, Vec2{1, 0}, Vec2{3, 0});
  // Along y = 2x: from (1, 2) to (2, 4) is sqrt(5).
  expect_distance("collinear oblique gap", {{0, 0}, {1, 2}}, {{2, 4}, {3, 6}}, std::sqrt(5.0), Vec2{1, 2}, Vec2{2, 4},
                  1e-15);
}

TEST(SegmentDistanceCases, EachEndpointToInteriorWinsWhereItIsNearest) {
  // The eight forms put the nearest endpoint in each of the four argument slots.
  expect_distance("endpoint above interior", {{2, 1}, {2, 5}}, {{0, 0}, {4, 0}}, 1.0, Vec2{2, 1}, Vec2{2, 0});
  // Oblique: (1, 3) is 3 from the x-axis; the rest of A leans away.
  expect_distance("oblique endpoint", {{1, 3}, {3, 7}}, {{-2, 0}, {5, 0}}, 3.0, Vec2{1, 3}, Vec2{1, 0});
  // Foot on an oblique interior: (0, 4) to the line x + y = 2 is sqrt(2), foot (-1, 3).
  expect_distance("oblique foot", {{0, 4}, {0, 9}}, {{-3, 5}, {3, -1}}, std::sqrt(2.0), Vec2{0, 4}, Vec2{-1, 3}, 1e-15);
  // Endpoint to endpoint, beyond both.
  expect_distance("endpoint to endpoint", {{0, 0}, {1, 0}}, {{4, 4}, {5, 4}}, 5.0, Vec2{1, 0}, Vec2{4, 4});
}

TEST(SegmentDistanceCases, NearParallelSegmentsAreMeasuredAtTheCloserEnd) {
  // B rises by 1e-3 over 6 m above A: nearest at B's lower end, 1 m above A.
  expect_distance("near-parallel", {{0, 0}, {10, 0}}, {{2, 1}, {8, 1.001}}, 1.0, Vec2{2, 0}, Vec2{2, 1});
  // Falling instead: the other end.
  expect_distance("near-parallel falling", {{0, 0}, {10, 0}}, {{2, 1.001}, {8, 1}}, 1.0, Vec2{8, 0}, Vec2{8, 1});
  // Nearly parallel and crossing far from the ends: still zero.
  const DistanceResult x = segment_segment_distance({0, 0}, {10, 0}, {0, -1e-9}, {10, 1e-9});
  EXPECT_EQ(x.distance, 0.0);
  EXPECT_NEAR(x.a.x, 5.0, 1e-6);
  EXPECT_NEAR(x.a.y, 0.0, 1e-15);
  // Nearly parallel, 1e-9 apart at the closer end.
  expect_distance("near-parallel, barely apart", {{0, 0}, {10, 0}}, {{0, 1e-9}, {10, 1e-6}}, 1e-9, Vec2{0, 0},
                  Vec2{0, 1e-9}, 1e-24);
}

TEST(SegmentDistanceCases, DegenerateSegmentsArePoints) {
  expect_distance("point to segment", {{2, 3}, {2, 3}}, {{0, 0}, {4, 0}}, 3.0, Vec2{2, 3}, Vec2{2, 0});
  expect_distance("point to point", {{0, 0}, {0, 0}}, {{3, 4}, {3, 4}}, 5.0, Vec2{0, 0}, Vec2{3, 4});
  expect_distance("point on segment", {{1, 1}, {1, 1}}, {{0, 0}, {2, 2}}, 0.0, Vec2{1, 1}, Vec2{1, 1});
}

}  // namespace
}  // namespace freeway
