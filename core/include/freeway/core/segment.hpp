#pragma once
/// Closed segments and their exact intersection classification.

#include <algorithm>
#include <optional>

#include "freeway/core/geometry.hpp"
#include "freeway/core/orient_filter.hpp"

namespace freeway {

struct Segment {
  Vec2 a;
  Vec2 b;
};

/// How two closed segments meet. Decided with exact predicates.
enum class SegmentContact {
  disjoint,    ///< no common point
  crossing,    ///< interiors cross at a single point (a proper intersection)
  touching,    ///< a single common point that is an endpoint of at least one segment
  overlapping  ///< collinear with a common sub-segment of positive length
};

SegmentContact segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// True when the closed segments [a,b] and [c,d] share at least one point.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// True when p lies on the closed segment [a,b] (exact).
bool point_on_segment(Vec2 p, Vec2 a, Vec2 b);

/// Intersection point of the supporting lines of two non-parallel segments
/// (rounded to double); nullopt when the lines are parallel.
std::optional<Vec2> line_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

namespace detail {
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
/// segment_contact() when a == b or c == d (a point segment), out of line.
SegmentContact point_segment_contact(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
}  // namespace detail

/// point_on_segment(), inline for hot loops (orient2d_inline): the same answer.
[[gnu::always_inline]] inline bool point_on_segment_inline(Vec2 p, Vec2 a, Vec2 b) {
  if (p.x < std::min(a.x, b.x) || p.x > std::max(a.x, b.x)) return false;
  if (p.y < std::min(a.y, b.y) || p.y > std::max(a.y, b.y)) return false;
  return orient2d_inline(a, b, p) == 0;
}

/// segment_contact(), inline for hot loops (orient2d_inline): the same classification.
[[gnu::always_inline]] inline SegmentContact segment_contact_inline(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (a == b || c == d) return detail::point_segment_contact(a, b, c, d);
  // Cheap rejection on bounding boxes (exact: plain comparisons).
  if (std::max(a.x, b.x) < std::min(c.x, d.x) || std::max(c.x, d.x) < std::min(a.x, b.x) ||
      std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y)) {
    return SegmentContact::disjoint;
  }
  const int o1 = orient2d_inline(a, b, c);
  const int o2 = orient2d_inline(a, b, d);
  if (o1 == 0 && o2 == 0) {
    // Collinear: lexicographic order is the order along the line.
    const Vec2 lo = detail::lex_max(detail::lex_min(a, b), detail::lex_min(c, d));
    const Vec2 hi = detail::lex_min(detail::lex_max(a, b), detail::lex_max(c, d));
    if (detail::lex_less(lo, hi)) return SegmentContact::overlapping;
    return lo == hi ? SegmentContact::touching : SegmentContact::disjoint;
  }
  if (o1 * o2 > 0) return SegmentContact::disjoint;
  const int o3 = orient2d_inline(c, d, a);
  const int o4 = orient2d_inline(c, d, b);
  if (o3 * o4 > 0) return SegmentContact::disjoint;
  // o3 == o4 == 0 would make a and b lie on line cd, hence c and d on line ab,
  // which was handled above.
  if (o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return SegmentContact::crossing;
  // One endpoint lies on the other segment's line and, by the opposite-sides test,
  // within that segment.
  return SegmentContact::touching;
}

}  // namespace freeway
