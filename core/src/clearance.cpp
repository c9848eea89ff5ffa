#include "freeway/core/clearance.hpp"

#include <algorithm>
#include <limits>

#include "freeway/core/distance.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/core/polygon.hpp"

namespace freeway {

void append_translation_points(const std::vector<Vec2>& piece, double theta, Vec2 from, Vec2 to,
                               std::vector<Vec2>& out) {
  for (const Vec2& v : piece) {
    const Vec2 r = rotate(v, theta);
    out.push_back(r + from);
    out.push_back(r + to);
  }
}

std::optional<double> path_clearance(const Scenario& s, const std::vector<Pose>& wps) {
  if (wps.empty()) return std::nullopt;
  std::vector<BoxedPiece> obstacles;
  for (const Obstacle& o : s.obstacles) {
    for (Polygon& p : pieces_of(o.polygon, o.pieces)) obstacles.push_back(boxed(std::move(p)));
  }
  // The outside of the world bounds counts like an obstacle, as in the simulator and the
  // exact motion check.
  for (Polygon& wall : world_walls(s.bounds, std::max(s.bounds.width(), s.bounds.height()))) {
    obstacles.push_back(boxed(std::move(wall)));
  }
  std::vector<std::vector<Vec2>> robot;
  if (s.robot.is_point()) {
    robot.push_back({Vec2{0, 0}});
  } else {
    for (Polygon& p : pieces_of(s.robot.polygon, s.robot.pieces)) robot.push_back(std::move(p.vertices));
  }
  double best = std::numeric_limits<double>::infinity();
  const std::size_t segments = wps.size() == 1 ? 1 : wps.size() - 1;
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < segments && best > 0; ++i) {
    const Pose& p0 = wps[i];
    const Pose& p1 = wps.size() == 1 ? wps[0] : wps[i + 1];
    for (const auto& piece : robot) {
      pts.clear();
      append_translation_points(piece, p0.theta, p0.position(), p1.position(), pts);
      // convex_distance's value does not depend on which vertex the hull starts at.
      const Polygon swept{convex_hull_points(pts)};
      const Box sb = bounding_box(swept);
      for (const BoxedPiece& o : obstacles) {
        if (box_gap(sb, o.box) >= best) continue;
        best = std::min(best, convex_distance(swept, o.polygon).distance);
        if (best <= 0) break;
      }
    }
  }
  return best;
}

}  // namespace freeway
