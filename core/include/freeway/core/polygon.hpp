#pragma once
/// Simple polygons: normalisation, validation, containment.

#include <string>
#include <vector>

#include "freeway/core/geometry.hpp"

namespace freeway {

/// A simple polygon given by its vertices in order, without repeating the first.
/// After normalize() the order is counter-clockwise, with no repeated and no
/// collinear consecutive vertices.
struct Polygon {
  std::vector<Vec2> vertices;

  std::size_t size() const { return vertices.size(); }
  const Vec2& operator[](std::size_t i) const { return vertices[i]; }
  /// Vertex i modulo size (i may be any index >= 0).
  const Vec2& at_cyclic(std::size_t i) const { return vertices[i % vertices.size()]; }
  bool operator==(const Polygon&) const = default;
};

/// Signed area, m^2: positive when counter-clockwise.
double signed_area(const Polygon& p);
inline double area(const Polygon& p) {
  double a = signed_area(p);
  return a < 0 ? -a : a;
}
/// Area centroid of a simple polygon (the vertex mean when its area is zero).
Vec2 centroid(const Polygon& p);
Box bounding_box(const Polygon& p);
Box bounding_box(const std::vector<Polygon>& ps);
/// Bounding box of a point set (an inverted infinite box when it is empty).
Box bounding_box(const std::vector<Vec2>& points);

/// Convex hull by Andrew's monotone chain with exact orientation: counter-clockwise,
/// starting at the lowest-x (then lowest-y) point, without repeated or collinear points.
/// 1 or 2 points for degenerate input (all points equal or collinear: the two extremes).
std::vector<Vec2> convex_hull_points(std::vector<Vec2> points);

/// The ring `points` clipped to `box` (Sutherland–Hodgman, against x >= min.x, x <= max.x,
/// y >= min.y, y <= max.y in turn; the points it adds lie exactly on the box's sides).
/// Inside the box its region is the ring's; empty when nothing of it is left.
std::vector<Vec2> clip_to_box(const std::vector<Vec2>& points, const Box& box);

/// The closed ring without repeated and collinear (straight or spike) vertices, seam
/// included, in its own orientation; fewer than 3 vertices for a degenerate ring.
std::vector<Vec2> clean_ring(const std::vector<Vec2>& ring);

/// Removes repeated vertices and vertices collinear with their neighbours (exact test),
/// then orders counter-clockwise. The result may have fewer than 3 vertices when the
/// input is degenerate.
Polygon normalize(const Polygon& p);

/// True when no two non-adjacent edges share a point and adjacent edges share only
/// their common vertex (exact). Expects at least 3 vertices.
bool is_simple(const Polygon& p);

/// True when the polygon is convex (counter-clockwise turns only, exact; collinear
/// consecutive vertices allowed).
bool is_convex(const Polygon& p);

enum class PointLocation { outside, boundary, inside };
/// Exact location of a point relative to a simple polygon.
PointLocation locate(const Polygon& p, Vec2 q);
/// Closed containment: inside or on the boundary.
inline bool contains(const Polygon& p, Vec2 q) {
  return locate(p, q) != PointLocation::outside;
}

/// The polygon with every vertex mapped by the pose (rotate by theta, then translate).
Polygon transformed(const Polygon& p, const Pose& pose);
/// The polygon reflected through the origin (v -> -v); keeps counter-clockwise order.
Polygon reflected(const Polygon& p);
/// Axis-aligned rectangle [x, x+w] x [y, y+h], counter-clockwise from (x, y).
Polygon rectangle(double x, double y, double w, double h);
Polygon box_polygon(const Box& b);

/// What is wrong with a polygon as user input, or empty when it is a valid simple
/// polygon: fewer than 3 distinct vertices, zero area, self-intersection.
std::string polygon_problem(const Polygon& p);

}  // namespace freeway
