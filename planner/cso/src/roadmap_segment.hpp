#pragma once
/// RoadmapIndex (roadmap_index.hpp): the local tests at a vertex (a line passing it, a
/// direction leaving it, the side of its corners) and the exact segment test. Inline
/// (hot in the build and in queries); included only by the roadmap's source files.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "freeway/core/orient_filter.hpp"
#include "freeway/core/segment.hpp"
#include "roadmap_grid.hpp"
#include "roadmap_index.hpp"

namespace freeway::planner::detail {

/// Sign of dot(w - u, Q - P) for four collinear points, exactly: along a line the
/// coordinate order on the axis of larger extent is the order on the line.
inline int collinear_direction(Vec2 u, Vec2 w, Vec2 P, Vec2 Q) {
  const bool use_x = std::abs(Q.x - P.x) >= std::abs(Q.y - P.y);
  const double a = use_x ? w.x - u.x : w.y - u.y;
  const double b = use_x ? Q.x - P.x : Q.y - P.y;
  const int sa = (a > 0) - (a < 0), sb = (b > 0) - (b < 0);
  return sa * sb;
}

/// The line through vertex v (on the line P-Q, exactly) keeps every region corner at v
/// on one closed side and enters none: a segment may pass straight through v, and a
/// segment ending at v is tangent there.
inline bool RoadmapIndex::passes(std::uint32_t v, Vec2 P, Vec2 Q) const {
  const Vec2 c = verts[v];
  int side = 0;
  for (std::uint32_t k = occ_begin[v]; k < occ_begin[v + 1]; ++k) {
    const Occurrence& o = occs[k];
    const int turn = o.turn;
    if (turn < 0) return false;  // reflex region corner: every line through it enters
    const int s1 = orient2d_inline(P, Q, o.next), s2 = orient2d_inline(P, Q, o.prev);
    int sd;
    if (turn > 0) {
      if (s1 >= 0 && s2 >= 0) {
        sd = 1;
      } else if (s1 <= 0 && s2 <= 0) {
        sd = -1;
      } else {
        return false;  // the corner straddles the line
      }
    } else {
      // Straight pass of the boundary (a touching point split into an edge).
      if (s1 != 0 || s2 != 0) return false;
      if (collinear_direction(o.prev, c, c, o.next) <= 0) return false;  // spike
      // The region lies left of prev -> next.
      sd = collinear_direction(o.prev, o.next, P, Q) > 0 ? 1 : -1;
    }
    if (side == 0) {
      side = sd;
    } else if (side != sd) {
      return false;  // corners on both sides: a pinch
    }
  }
  return true;
}

/// The direction from vertex v towards Q (Q != v) does not point strictly into the
/// region at any corner at v.
inline bool RoadmapIndex::leaves(std::uint32_t v, Vec2 Q) const {
  const Vec2 c = verts[v];
  for (std::uint32_t k = occ_begin[v]; k < occ_begin[v + 1]; ++k) {
    const Occurrence& o = occs[k];
    const int turn = o.turn;
    if (turn > 0) {
      if (orient2d_inline(c, o.next, Q) > 0 && orient2d_inline(c, o.prev, Q) < 0) return false;
    } else if (turn < 0) {
      if (orient2d_inline(c, o.prev, Q) < 0 || orient2d_inline(c, o.next, Q) > 0) return false;
    } else {
      if (orient2d_inline(o.prev, o.next, Q) > 0) return false;
    }
  }
  return true;
}

/// The side of the directed line a -> b (a != b, through vertex v: v is at a or b) on
/// which every region corner at v lies: +1 left, -1 right, 0 when they are not all on
/// one side.
inline int RoadmapIndex::corner_side(std::uint32_t v, Vec2 a, Vec2 b) const {
  int side = 0;
  for (std::uint32_t k = occ_begin[v]; k < occ_begin[v + 1]; ++k) {
    const int s1 = orient2d_inline(a, b, occs[k].next), s2 = orient2d_inline(a, b, occs[k].prev);
    const int sd = s1 != 0 ? s1 : s2;
    if (sd == 0 || (s1 != 0 && s2 != 0 && s1 != s2) || (side != 0 && side != sd)) return 0;
    side = sd;
  }
  return side;
}

/// The closed segment [p, q] against one region edge: false when they prove it blocked.
/// tp / tq: p / q is a node and the segment must be tangent there. checked_p /
/// checked_q: the vertex at p / q whose tangency the caller has already established
/// (passes), not tested again.
inline bool RoadmapIndex::edge_ok(const Edge& e, Vec2 p, Vec2 q, bool tp, bool tq, std::uint32_t checked_p,
                                  std::uint32_t checked_q) const {
  if (e.a == checked_p || e.b == checked_p || e.a == checked_q || e.b == checked_q) {
    // The edge ends at p or q, where the segment is known to be tangent: unless it is
    // collinear with the segment, it meets the segment only there.
    const bool at_a = e.a == checked_p || e.a == checked_q;
    if (orient2d_inline(p, q, verts[at_a ? e.b : e.a]) != 0) return true;
  }
  const Vec2 a = verts[e.a], b = verts[e.b];
  const SegmentContact c = segment_contact_inline(p, q, a, b);
  if (c == SegmentContact::disjoint) return true;
  if (c == SegmentContact::crossing) return false;
  for (int k = 0; k < 2; ++k) {
    const std::uint32_t vid = k == 0 ? e.a : e.b;
    const Vec2 x = verts[vid];
    if (!point_on_segment_inline(x, p, q)) continue;
    bool ok;
    if (x == p) {
      ok = tp ? (vid == checked_p || passes(vid, p, q)) : leaves(vid, q);
    } else if (x == q) {
      ok = tq ? (vid == checked_q || passes(vid, q, p)) : leaves(vid, p);
    } else {
      ok = passes(vid, p, q);
    }
    if (!ok) return false;
  }
  if (!(p == a) && !(p == b) && point_on_segment_inline(p, a, b) && orient2d_inline(a, b, q) > 0) return false;
  if (!(q == a) && !(q == b) && point_on_segment_inline(q, a, b) && orient2d_inline(a, b, p) > 0) return false;
  return true;
}

/// checked_p / checked_q as for edge_ok.
inline bool RoadmapIndex::segment_free(Vec2 p, Vec2 q, bool tp, bool tq, Scratch& sc, std::uint32_t checked_p,
                                       std::uint32_t checked_q) const {
  if (p == q) return true;
  sc.next();
  // The side of the line p -> q a point is on where the orientation filter tells it (0 where
  // it does not): an edge with both ends clearly on one side is passed over, and so is
  // one whose bounding box misses the segment's.
  const double dx = q.x - p.x, dy = q.y - p.y;
  const double x0 = std::min(p.x, q.x), x1 = std::max(p.x, q.x), y0 = std::min(p.y, q.y), y1 = std::max(p.y, q.y);
  auto side = [&](Vec2 x) { return orient_filter(dx * (x.y - p.y), dy * (x.x - p.x)); };
  return for_each_cell(p, q, [&](std::size_t k) {
    for (std::uint32_t i = cell_edge_begin[k]; i < cell_edge_begin[k + 1]; ++i) {
      const std::uint32_t id = cell_edges[i];
      if (sc.stamp[id] == sc.generation) continue;
      sc.stamp[id] = sc.generation;
      const Vec2 a = edge_ends[id].a, b = edge_ends[id].b;
      if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 || std::min(a.y, b.y) > y1)
        continue;
      const int sa = side(a);
      if (sa != 0 && sa == side(b)) continue;
      if (!edge_ok(edges[id], p, q, tp, tq, checked_p, checked_q)) return false;
    }
    return true;
  });
}

inline bool RoadmapIndex::segment_free_naive(Vec2 p, Vec2 q, bool tp, bool tq) const {
  if (p == q) return true;
  for (const Edge& e : edges) {
    if (!edge_ok(e, p, q, tp, tq)) return false;
  }
  return true;
}

}  // namespace freeway::planner::detail
