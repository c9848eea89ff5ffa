#pragma once
/// Convex decomposition of simple polygons.

#include <vector>

#include "freeway/core/polygon.hpp"

namespace freeway {

/// Triangulates a simple polygon by ear clipping with exact predicates.
/// Returns counter-clockwise triangles of positive area; empty when the input has
/// fewer than 3 vertices after normalisation.
std::vector<Polygon> triangulate(const Polygon& p);

/// Hertel–Mehlhorn convex decomposition over the triangulation, then every piece with
/// more than max_vertices vertices is split. Every piece is convex, counter-clockwise,
/// has 3..max_vertices vertices, positive area and no collinear consecutive vertices
/// (valid for Box2D's b2PolygonShape when max_vertices <= 8). Areas sum to the
/// input's area. A convex input comes back as itself (split only if too large).
std::vector<Polygon> convex_decomposition(const Polygon& p, std::size_t max_vertices = 8);

}  // namespace freeway
