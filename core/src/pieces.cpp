#include "freeway/core/pieces.hpp"

#include <utility>

#include "freeway/core/decomposition.hpp"

namespace freeway {

BoxedPiece boxed(Polygon polygon) {
  const Box box = bounding_box(polygon);
  return {std::move(polygon), box};
}

std::vector<Polygon> pieces_of(const Polygon& polygon, const std::vector<Polygon>& pieces) {
  if (!pieces.empty()) return pieces;
  if (polygon.size() < 3) return {};
  return convex_decomposition(normalize(polygon));
}

std::array<Polygon, 4> world_walls(const Box& b, double t) {
  return {rectangle(b.min.x - t, b.min.y - t, b.width() + 2 * t, t),
          rectangle(b.min.x - t, b.max.y, b.width() + 2 * t, t), rectangle(b.min.x - t, b.min.y, t, b.height()),
          rectangle(b.max.x, b.min.y, t, b.height())};
}

}  // namespace freeway
