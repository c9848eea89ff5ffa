#include "freeway/planner/cspace/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/planner/cspace/minkowski.hpp"

namespace freeway::planner {

std::vector<Polygon> pieces_of(const Polygon& polygon, const std::vector<Polygon>& pieces) {
  if (!pieces.empty()) return pieces;
  if (polygon.size() < 3) return {};
  return convex_decomposition(normalize(polygon));
}

std::optional<double> path_clearance(const Scenario& s, const std::vector<Pose>& wps) {
  if (wps.empty()) return std::nullopt;
  struct Piece {
    Polygon poly;
    Box box;
  };
  std::vector<Piece> obstacles;
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& p : pieces_of(o.polygon, o.pieces)) obstacles.push_back({p, bounding_box(p)});
  }
  // The outside of the world bounds counts like an obstacle, as in the simulator and the
  // exact motion check: four slabs as thick as the world is large.
  const Box& b = s.bounds;
  const double t = std::max(b.width(), b.height());
  for (const Polygon& wall :
       {rectangle(b.min.x - t, b.min.y - t, b.width() + 2 * t, t),
        rectangle(b.min.x - t, b.max.y, b.width() + 2 * t, t), rectangle(b.min.x - t, b.min.y, t, b.height()),
        rectangle(b.max.x, b.min.y, t, b.height())}) {
    obstacles.push_back({wall, bounding_box(wall)});
  }
  const std::vector<Polygon> robot =
      s.robot.is_point() ? std::vector<Polygon>{Polygon{{Vec2{0, 0}}}} : pieces_of(s.robot.polygon, s.robot.pieces);
  auto box_gap = [](const Box& a, const Box& b) {
    const double dx = std::max({0.0, a.min.x - b.max.x, b.min.x - a.max.x});
    const double dy = std::max({0.0, a.min.y - b.max.y, b.min.y - a.max.y});
    return std::hypot(dx, dy);
  };
  double best = std::numeric_limits<double>::infinity();
  const std::size_t segments = wps.size() == 1 ? 1 : wps.size() - 1;
  for (std::size_t i = 0; i < segments && best > 0; ++i) {
    const Pose& p0 = wps[i];
    Pose p1 = wps.size() == 1 ? wps[0] : wps[i + 1];
    p1.theta = p0.theta;  // translation at the segment's start heading
    for (const Polygon& piece : robot) {
      std::vector<Vec2> pts;
      for (const Vec2& v : piece.vertices) {
        pts.push_back(p0.apply(v));
        pts.push_back(p1.apply(v));
      }
      const Polygon swept = convex_hull(std::move(pts));
      const Box sb = bounding_box(swept);
      for (const Piece& o : obstacles) {
        if (box_gap(sb, o.box) >= best) continue;
        best = std::min(best, convex_distance(swept, o.poly).distance);
        if (best <= 0) break;
      }
    }
  }
  return best;
}

double effective_rotation_weight(const Scenario& s, double requested) {
  return requested >= 0 ? requested : s.robot.radius();
}

}  // namespace freeway::planner
