#pragma once
/// Minkowski sums of polygons and the configuration-space obstacle of one obstacle for a
/// translating robot. Coordinates in metres, angles in radians.

#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"

namespace freeway::planner {

/// Convex hull of a point set (exact predicates, Andrew's monotone chain):
/// counter-clockwise, starting at the lowest (then leftmost) point, without collinear
/// or repeated vertices. Fewer than 3 vertices when the points are collinear or fewer
/// than 3 distinct.
Polygon convex_hull(std::vector<Vec2> points);

/// A ⊕ B = {a + b} of two convex counter-clockwise polygons by the O(n + m) merge of
/// their edges by direction (exact direction comparisons). The result is convex,
/// counter-clockwise, starts at its lowest (then leftmost) vertex and has at most n + m
/// vertices, none collinear. Degenerate inputs (1 or 2 vertices: a point or a segment)
/// are accepted; an empty input gives an empty result.
Polygon minkowski_sum_convex(const Polygon& a, const Polygon& b);

/// A ⊕ B of two sets each given by convex counter-clockwise pieces (for instance the
/// pieces of convex_decomposition): the union of all pairwise convex sums, as oriented
/// rings (outer counter-clockwise, holes clockwise; see polygon_union in cspace.hpp).
std::vector<Polygon> minkowski_sum_pieces(const std::vector<Polygon>& a_pieces, const std::vector<Polygon>& b_pieces);

/// A ⊕ B of two simple polygons (any orientation, convex or not), as oriented rings.
/// Two convex operands use minkowski_sum_convex; otherwise both are decomposed into
/// convex pieces and the pairwise sums united (minkowski_sum_pieces), chosen over the
/// reduced convolution by measurement (docs/decisions.md).
std::vector<Polygon> minkowski_sum(const Polygon& a, const Polygon& b);

/// A ⊕ B of two simple polygons by the reduced convolution: the edge-at-convex-vertex
/// pairs whose directions fit (a superset of the sum's boundary), each covered by a
/// parallelogram inside the sum, united with both operands placed at a vertex of the
/// other; every hole of that union is then kept or filled by one exact overlap test of
/// an interior point. Oriented rings as minkowski_sum.
std::vector<Polygon> minkowski_sum_reduced(const Polygon& a, const Polygon& b);

/// The robot at orientation theta reflected through its reference point, −R(θ):
/// every vertex v becomes −rotate(v, theta). Keeps counter-clockwise order.
Polygon reflected_robot(const Polygon& robot, double theta);

/// Configuration-space obstacle of a simple obstacle polygon for a robot polygon
/// translating at orientation theta: O ⊕ −R(θ), the set of reference positions at which
/// the robot overlaps the obstacle (interior overlap: strictly inside the result; touching:
/// on its boundary). An empty robot polygon (a point robot) gives the obstacle itself.
std::vector<Polygon> cso(const Polygon& obstacle, const Polygon& robot, double theta);

}  // namespace freeway::planner
