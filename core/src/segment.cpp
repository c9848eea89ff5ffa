#include "freeway/core/segment.hpp"

#include <algorithm>
#include <cmath>

#include "freeway/core/predicates.hpp"

namespace freeway {
namespace {

/// Lexicographic (x, then y) order: along any line it is a total order consistent with
/// the position on the line, which makes collinear overlap tests exact.
inline bool lex_less(Vec2 p, Vec2 q) {
  return p.x < q.x || (p.x == q.x && p.y < q.y);
}

inline Vec2 lex_min(Vec2 p, Vec2 q) {
  return lex_less(q, p) ? q : p;
}
inline Vec2 lex_max(Vec2 p, Vec2 q) {
  return lex_less(p, q) ? q : p;
}

/// Contact of two collinear segments (all four points on one line), a != b or c != d.
SegmentContact collinear_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const Vec2 lo = lex_max(lex_min(a, b), lex_min(c, d));
  const Vec2 hi = lex_min(lex_max(a, b), lex_max(c, d));
  if (lex_less(lo, hi)) return SegmentContact::overlapping;
  if (lo == hi) return SegmentContact::touching;
  return SegmentContact::disjoint;
}

}  // namespace

bool point_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  if (p.x < std::min(a.x, b.x) || p.x > std::max(a.x, b.x)) return false;
  if (p.y < std::min(a.y, b.y) || p.y > std::max(a.y, b.y)) return false;
  return orient2d(a, b, p) == 0;
}

SegmentContact segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  // Degenerate (point) segments first.
  if (a == b && c == d) return a == c ? SegmentContact::touching : SegmentContact::disjoint;
  if (a == b) return point_on_segment(a, c, d) ? SegmentContact::touching : SegmentContact::disjoint;
  if (c == d) return point_on_segment(c, a, b) ? SegmentContact::touching : SegmentContact::disjoint;

  // Cheap rejection on bounding boxes (exact: plain comparisons).
  if (std::max(a.x, b.x) < std::min(c.x, d.x) || std::max(c.x, d.x) < std::min(a.x, b.x) ||
      std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y)) {
    return SegmentContact::disjoint;
  }

  const int o1 = orient2d(a, b, c);
  const int o2 = orient2d(a, b, d);
  if (o1 == 0 && o2 == 0) return collinear_contact(a, b, c, d);
  if (o1 * o2 > 0) return SegmentContact::disjoint;
  const int o3 = orient2d(c, d, a);
  const int o4 = orient2d(c, d, b);
  if (o3 * o4 > 0) return SegmentContact::disjoint;
  // o3 == o4 == 0 would make a and b lie on line cd, hence c and d on line ab,
  // which was handled above.
  if (o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return SegmentContact::crossing;
  // One endpoint lies on the other segment's line and, by the opposite-sides test,
  // within that segment.
  return SegmentContact::touching;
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
