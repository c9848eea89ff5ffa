#pragma once
/// What clearance and collision tests measure against: convex pieces with their bounding
/// boxes, and the outside of the world bounds as four wall slabs.

#include <array>
#include <string_view>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"

namespace freeway {

/// A convex piece and its bounding box (for cheap culling with box_gap()).
struct BoxedPiece {
  Polygon polygon;
  Box box;
};

/// `polygon` with its bounding box.
BoxedPiece boxed(Polygon polygon);

/// The convex pieces of a robot or obstacle: `pieces` when there are any (a finalized
/// scenario has them), else the convex decomposition of the normalised `polygon`, and none
/// for a polygon of fewer than 3 vertices.
std::vector<Polygon> pieces_of(const Polygon& polygon, const std::vector<Polygon>& pieces);

/// The four wall slabs of world_walls(), in that order, as the simulator names them.
inline constexpr std::array<std::string_view, 4> kWallNames = {"wall-south", "wall-north", "wall-west", "wall-east"};

/// The outside of `bounds` as four rectangles `thickness` thick (counter-clockwise):
/// south and north span the bounds' width plus `thickness` on either side, west and
/// east exactly the bounds' height; together they cover a frame `thickness` wide around
/// the bounds. Order and names as kWallNames.
std::array<Polygon, 4> world_walls(const Box& bounds, double thickness);

}  // namespace freeway
