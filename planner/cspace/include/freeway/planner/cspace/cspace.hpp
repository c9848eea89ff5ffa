#pragma once
/// Configuration space of a robot translating at a fixed orientation: the convex
/// C-obstacle pieces (obstacles and world walls grown by the reflected robot and a
/// safety margin) and the region they form after union.
///
/// Conventions: a reference position p is in collision when it lies strictly inside the
/// union of the pieces; positions on the boundary (the robot touching an obstacle) are
/// free. Lengths are metres, angles radians.

#include <cstddef>
#include <functional>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::planner {

/// The regular polygon with `vertex_count` (>= 3) vertices that circumscribes the disk of
/// `radius` metres centred at the origin, counter-clockwise. It contains the disk (its
/// vertices are pushed out by a relative 1e-12 against rounding).
Polygon circumscribed_disk(double radius, std::size_t vertex_count);

/// Vertex count of the circumscribed polygon used for a margin of `radius` metres: the
/// smallest count whose outward error radius * (1 / cos(pi / k) - 1) is at most
/// 1e-3 * radius (k = 71), never fewer than 8. 0 for radius <= 0 (no growth).
std::size_t margin_polygon_vertices(double radius);

/// Convex C-obstacle pieces for the scenario's robot at orientation `theta` (radians)
/// with safety margin `margin` (metres, >= 0): every obstacle piece ⊕ −R(θ) piece ⊕
/// disk(margin), the disk replaced by circumscribed_disk(margin,
/// margin_polygon_vertices(margin)) so the pieces contain the exact grown set; then the
/// four walls outside the world bounds (thick rectangles) grown the same way. A point
/// robot contributes no growth. Every piece is convex and counter-clockwise.
std::vector<Polygon> c_obstacle_pieces(const Scenario& s, double theta, double margin);

/// Reference positions at which the robot (at `theta`, grown by `margin`) is not in the
/// world walls: the inner boundary of the grown walls, an axis-aligned box. Empty
/// (min > max on an axis) when the robot does not fit in the bounds.
Box free_box(const Scenario& s, double theta, double margin);

/// The union of the C-obstacle pieces as boundary rings. Interior is to the left of
/// every directed ring edge: outer boundaries are counter-clockwise, holes clockwise.
/// Rings have no repeated and no collinear consecutive vertices, except that where a
/// vertex of one ring lies on an edge of another (or of itself) the edge is split there
/// so that such touching points are vertices of every ring through them.
struct CObstacleRegion {
  std::vector<Polygon> rings;  ///< oriented rings, see above (Polygon::vertices in order)
  Box free_box;                ///< see free_box(); positions outside it are not free
  double theta = 0.0;          ///< robot orientation the region was built for, radians
  double margin = 0.0;         ///< safety margin it was built with, metres

  /// Exact location of p relative to the union: inside (strictly), boundary, outside.
  /// Ignores free_box.
  PointLocation locate(Vec2 p) const;
  /// True when the robot may stand at p: inside the closed free_box and not strictly
  /// inside the union (touching is allowed).
  bool is_free(Vec2 p) const;
  std::size_t vertex_count() const;
};

/// Builds the region of c_obstacle_pieces(s, theta, margin) with free_box(s, theta, margin).
CObstacleRegion c_obstacle_region(const Scenario& s, double theta, double margin);

/// The region formed by arbitrary convex or simple counter-clockwise pieces.
CObstacleRegion union_region(const std::vector<Polygon>& pieces, const Box& free_box);

/// Union of simple polygons (any orientation, non-zero fill) as oriented rings (outer
/// counter-clockwise, holes clockwise), cleaned as described for CObstacleRegion.
/// Computed with Clipper on integer coordinates: every coordinate is scaled by a power
/// of two chosen so that the largest magnitude fits in 2^52 (relative rounding below
/// 1e-15 of the extent); output vertices that are input vertices come back bit-exact.
std::vector<Polygon> polygon_union(const std::vector<Polygon>& polygons);

namespace detail {
/// polygon_union whose holes are offered to `keep_hole` (a null function keeps all):
/// a hole refused is filled, together with everything nested inside it. Holes are
/// passed as simple clockwise rings.
std::vector<Polygon> polygon_union_filtered(const std::vector<Polygon>& polygons,
                                            const std::function<bool(const Polygon&)>& keep_hole);
}  // namespace detail

}  // namespace freeway::planner
