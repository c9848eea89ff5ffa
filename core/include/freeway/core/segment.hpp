#pragma once
/// Closed segments and their exact intersection classification.

#include <optional>

#include "freeway/core/geometry.hpp"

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

}  // namespace freeway
