#pragma once
// Exact tests and distances between convex point sets that check_motion() (motion_check.cpp)
// and the space-time checks (moving_check.cpp) share. Internal to core; inline, as the
// checks' inner loops call them once per robot piece and obstacle piece.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/predicates.hpp"

namespace freeway::detail {

/// True when some edge line of the counter-clockwise convex polygon `a` has every point
/// of `pts` on its closed outer side (exact).
inline bool edge_separates(const std::vector<Vec2>& a, const std::vector<Vec2>& pts) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec2 p = a[i], q = a[(i + 1) % a.size()];
    if (std::all_of(pts.begin(), pts.end(), [&](Vec2 v) { return orient2d(p, q, v) <= 0; })) {
      return true;
    }
  }
  return false;
}

/// Exact: does the convex set hull(`s`) (1, 2 or >= 3 counter-clockwise points) meet the
/// interior of the convex counter-clockwise polygon `o`? Two convex sets with disjoint
/// interiors are weakly separated by a line through an edge of one of them (or through
/// a segment's own line).
inline bool enters_interior(const std::vector<Vec2>& s, const std::vector<Vec2>& o) {
  if (edge_separates(o, s)) return false;
  if (s.size() >= 3) return !edge_separates(s, o);
  if (s.size() == 2) {
    const bool left = std::all_of(o.begin(), o.end(), [&](Vec2 v) { return orient2d(s[0], s[1], v) >= 0; });
    const bool right = std::all_of(o.begin(), o.end(), [&](Vec2 v) { return orient2d(s[0], s[1], v) <= 0; });
    return !(left || right);
  }
  return true;  // a point not weakly outside any edge is inside
}

/// Penetration depth of two overlapping convex sets: the smallest overlap of their
/// projections over the edge normals of both (for a segment, its normal), which is the
/// shortest separating translation for convex polygons. Floating point, >= 0.
inline double overlap_depth(const std::vector<Vec2>& s, const std::vector<Vec2>& o) {
  double depth = std::numeric_limits<double>::infinity();
  auto along = [&](Vec2 n) {
    const double len = norm(n);
    if (!(len > 0.0)) return;
    n = n / len;
    double smin = std::numeric_limits<double>::infinity(), smax = -std::numeric_limits<double>::infinity(),
           omin = std::numeric_limits<double>::infinity(), omax = -std::numeric_limits<double>::infinity();
    for (const Vec2& v : s) {
      smin = std::min(smin, dot(n, v));
      smax = std::max(smax, dot(n, v));
    }
    for (const Vec2& v : o) {
      omin = std::min(omin, dot(n, v));
      omax = std::max(omax, dot(n, v));
    }
    depth = std::min(depth, std::min(smax - omin, omax - smin));
  };
  for (const auto* poly : {&s, &o}) {
    if (poly->size() < 2) continue;
    const std::size_t edges = poly->size() == 2 ? 1 : poly->size();
    for (std::size_t i = 0; i < edges; ++i) along(perp((*poly)[(i + 1) % poly->size()] - (*poly)[i]));
  }
  return std::isfinite(depth) ? std::max(0.0, depth) : 0.0;
}

/// Distance between hull(`s`) and the convex polygon `o`.
inline DistanceResult set_distance(const std::vector<Vec2>& s, const Polygon& o) {
  if (s.size() >= 3) return convex_distance(Polygon{s}, o);
  if (s.size() == 1) return point_polygon_distance(s[0], o);
  if (contains(o, s[0])) return {0.0, s[0], s[0]};
  DistanceResult best{std::numeric_limits<double>::infinity(), {}, {}};
  for (std::size_t i = 0; i < o.size(); ++i) {
    DistanceResult d = segment_segment_distance(s[0], s[1], o[i], o.at_cyclic(i + 1));
    if (d.distance < best.distance) best = d;
  }
  return best;
}

}  // namespace freeway::detail
