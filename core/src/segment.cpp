#include "freeway/core/segment.hpp"

#include <algorithm>
#include <cmath>

#include "freeway/core/predicates.hpp"

namespace freeway {

bool point_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  return point_on_segment_inline(p, a, b);
}

SegmentContact detail::point_segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (a == b && c == d) return a == c ? SegmentContact::touching : SegmentContact::disjoint;
  if (a == b) return point_on_segment(a, c, d) ? SegmentContact::touching : SegmentContact::disjoint;
  return point_on_segment(c, a, b) ? SegmentContact::touching : SegmentContact::disjoint;
}

SegmentContact segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return segment_contact_inline(a, b, c, d);
}

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return segment_contact(a, b, c, d) != SegmentContact::disjoint;
}

std::optional<Vec2> line_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (cross_sign(a, b, c, d) == 0) return std::nullopt;
  // p = a + t (b - a) with t = cross(c - a, d - c) / cross(b - a, d - c); both
  // determinants are evaluated exactly and rounded, so t is accurate even when the
  // lines are nearly parallel.
  const double den = cross_exact(a, b, c, d);
  const double num = cross_exact(a, c, c, d);
  double t = num / den;
  if (!std::isfinite(t)) t = cross(c - a, d - c) / cross(b - a, d - c);
  // Interpolate from the nearer end for accuracy.
  if (t <= 0.5) return a + (b - a) * t;
  return b + (a - b) * (1.0 - t);
}

}  // namespace freeway
