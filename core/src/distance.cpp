#include "freeway/core/distance.hpp"

#include <limits>

#include "freeway/core/segment.hpp"

namespace freeway {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Result for witnesses a (first shape) and b (second shape); the distance is the
/// distance between the witnesses, so the two always agree.
inline DistanceResult make(Vec2 a, Vec2 b) {
  return {distance(a, b), a, b};
}

inline DistanceResult swapped(DistanceResult r) {
  return {r.distance, r.b, r.a};
}

inline void keep_min(DistanceResult& best, const DistanceResult& r) {
  if (r.distance < best.distance) best = r;
}

}  // namespace

DistanceResult point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = norm2(d);
  if (!(len2 > 0)) return make(p, a);
  const double t = dot(p - a, d) / len2;
  if (t <= 0) return make(p, a);
  if (t >= 1) return make(p, b);
  return make(p, a + d * t);
}

DistanceResult segment_segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  switch (segment_contact(a0, a1, b0, b1)) {
    case SegmentContact::disjoint:
      break;
    case SegmentContact::crossing: {
      // A proper crossing: the lines are not parallel.
      const Vec2 x = line_intersection(a0, a1, b0, b1).value_or(a0);
      return {0.0, x, x};
    }
    case SegmentContact::touching:
    case SegmentContact::overlapping: {
      // Some endpoint lies on the other segment: an exact common point.
      for (Vec2 e : {a0, a1}) {
        if (point_on_segment(e, b0, b1)) return {0.0, e, e};
      }
      for (Vec2 e : {b0, b1}) {
        if (point_on_segment(e, a0, a1)) return {0.0, e, e};
      }
      break;
    }
  }
  // Disjoint: the minimum is attained at an endpoint of one of the segments.
  DistanceResult best = point_segment_distance(a0, b0, b1);
  keep_min(best, point_segment_distance(a1, b0, b1));
  keep_min(best, swapped(point_segment_distance(b0, a0, a1)));
  keep_min(best, swapped(point_segment_distance(b1, a0, a1)));
  return best;
}

DistanceResult convex_distance(const Polygon& A, const Polygon& B) {
  if (A.size() == 0 || B.size() == 0) return {kInf, {}, {}};
  // Overlap or contact, decided exactly: a vertex of one in the other, or crossing edges.
  for (const Vec2& v : A.vertices) {
    if (contains(B, v)) return {0.0, v, v};
  }
  for (const Vec2& v : B.vertices) {
    if (contains(A, v)) return {0.0, v, v};
  }
  DistanceResult best{kInf, {}, {}};
  for (std::size_t i = 0; i < A.size(); ++i) {
    const Vec2 a0 = A[i], a1 = A.at_cyclic(i + 1);
    for (std::size_t j = 0; j < B.size(); ++j) {
      const DistanceResult r = segment_segment_distance(a0, a1, B[j], B.at_cyclic(j + 1));
      if (r.distance == 0.0) return r;
      keep_min(best, r);
    }
  }
  return best;
}

DistanceResult point_polygon_distance(Vec2 p, const Polygon& poly) {
  if (poly.size() == 0) return {kInf, p, {}};
  if (contains(poly, p)) return {0.0, p, p};
  return point_boundary_distance(p, poly);
}

DistanceResult point_boundary_distance(Vec2 p, const Polygon& poly) {
  if (poly.size() == 0) return {kInf, p, {}};
  DistanceResult best{kInf, p, poly[0]};
  for (std::size_t i = 0; i < poly.size(); ++i)
    keep_min(best, point_segment_distance(p, poly[i], poly.at_cyclic(i + 1)));
  return best;
}

}  // namespace freeway
