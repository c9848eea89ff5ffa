#pragma once
/// RoadmapIndex (roadmap_index.hpp): the grid index (the cells a segment may touch) and
/// point location. Inline; included only by the roadmap's source files.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "freeway/core/orient_filter.hpp"
#include "freeway/core/segment.hpp"
#include "roadmap_index.hpp"

namespace freeway::planner::detail {

/// Calls f(cell index) for every cell the closed segment [p, q] may touch
/// (conservative: slabs widened by a small fraction of a cell against rounding);
/// stops when f returns false and then returns false.
template <class F>
inline bool RoadmapIndex::for_each_cell(Vec2 p, Vec2 q, F&& f) const {
  const double x0 = std::min(p.x, q.x), x1 = std::max(p.x, q.x);
  const double y0 = std::min(p.y, q.y), y1 = std::max(p.y, q.y);
  const int c0 = col(x0 - ex), c1 = col(x1 + ex);
  const double dx = q.x - p.x, dy = q.y - p.y;
  for (int c = c0; c <= c1; ++c) {
    double lo = y0, hi = y1;
    const double slope = dy / dx;
    if (c0 != c1 && std::isfinite(slope)) {
      // The segment's y-range over this column's (widened) x-range; a vertical or
      // nearly vertical segment keeps its whole y-range.
      const double xa = std::max(x0, g0.x + c * cw - ex), xb = std::min(x1, g0.x + (c + 1) * cw + ex);
      const double ya = p.y + (xa - p.x) * slope, yb = p.y + (xb - p.x) * slope;
      if (std::isfinite(ya) && std::isfinite(yb)) {
        lo = std::max(y0, std::min(ya, yb));
        hi = std::min(y1, std::max(ya, yb));
        if (lo > hi) std::swap(lo, hi);
      }
    }
    const int r0 = row(lo - ey), r1 = row(hi + ey);
    for (int r = r0; r <= r1; ++r) {
      if (!f(static_cast<std::size_t>(r) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(c))) return false;
    }
  }
  return true;
}

/// CObstacleRegion::locate(p) for p inside the free box, from p's row alone: an edge
/// that p lies on, or whose crossing with p's horizontal line counts for the winding
/// number (the crossing lies right of p), has p.y in its y-range and reaches p.x.
inline PointLocation RoadmapIndex::locate(Vec2 p) const {
  const auto r = static_cast<std::size_t>(row(p.y));
  long winding = 0;
  for (std::uint32_t i = slab_begin[r]; i < slab_begin[r + 1]; ++i) {
    const SlabEdge& e = slab_edges[i];
    if (e.max_x < p.x) break;
    const Vec2 a = e.a, b = e.b;
    if (point_on_segment_inline(p, a, b)) return PointLocation::boundary;
    if (a.y <= p.y) {
      if (b.y > p.y && orient2d_inline(a, b, p) > 0) ++winding;
    } else if (b.y <= p.y && orient2d_inline(a, b, p) < 0) {
      --winding;
    }
  }
  return winding != 0 ? PointLocation::inside : PointLocation::outside;
}

}  // namespace freeway::planner::detail
