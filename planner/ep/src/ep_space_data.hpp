#pragma once
// EpSpaceData: what an EpSpace holds (the EP graph, the clearance references and their
// R-trees), shared by its construction (ep_space.cpp) and its queries (ep_query.cpp).

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/ep/ep.hpp"

namespace freeway::planner {

namespace detail {
// Helpers of the EP space (an inline namespace: their own names at link time).
inline namespace ep_space {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BBox = bg::model::box<BPoint>;
using BSeg = bg::model::segment<BPoint>;
using Item = std::pair<BBox, std::size_t>;
using Tree = bgi::rtree<Item, bgi::rstar<16>>;
using Clock = std::chrono::steady_clock;

constexpr double kInf = std::numeric_limits<double>::infinity();

inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

inline BPoint bp(Vec2 p) {
  return BPoint(p.x, p.y);
}
inline BBox box_of(Vec2 a, Vec2 b, double grow = 0) {
  return BBox(BPoint(std::min(a.x, b.x) - grow, std::min(a.y, b.y) - grow),
              BPoint(std::max(a.x, b.x) + grow, std::max(a.y, b.y) + grow));
}
inline BBox box_of(const Box& b, double grow = 0) {
  return BBox(BPoint(b.min.x - grow, b.min.y - grow), BPoint(b.max.x + grow, b.max.y + grow));
}

inline std::vector<Segment> walls_of(const Box& b) {
  const Vec2 p0 = b.min, p1{b.max.x, b.min.y}, p2 = b.max, p3{b.min.x, b.max.y};
  return {{p0, p1}, {p1, p2}, {p2, p3}, {p3, p0}};
}

/// Convex hull (Andrew's monotone chain), counter-clockwise, no collinear vertices.
inline Polygon convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return Polygon{pts};
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return Polygon{h};
}

/// Distance between a convex shape given as a hull (a point, a segment or a convex
/// counter-clockwise polygon) and a convex counter-clockwise polygon.
inline double hull_distance(const Polygon& hull, const Polygon& q) {
  if (hull.size() >= 3) return convex_distance(hull, q).distance;
  if (hull.size() == 1) return point_polygon_distance(hull[0], q).distance;
  const Vec2 a = hull[0], b = hull[1];
  if (contains(q, a)) return 0.0;
  double best = kInf;
  for (std::size_t j = 0; j < q.size(); ++j)
    best = std::min(best, segment_segment_distance(a, b, q[j], q.at_cyclic(j + 1)).distance);
  return best;
}

/// Distance from a shape inside the box to the box's sides (0 when it reaches outside).
inline double wall_distance(const Polygon& hull, const Box& b) {
  double best = kInf;
  for (const Vec2& v : hull.vertices)
    best = std::min({best, v.x - b.min.x, b.max.x - v.x, v.y - b.min.y, b.max.y - v.y});
  return std::max(0.0, best);
}

}  // namespace ep_space
}  // namespace detail

using detail::BBox;
using detail::BPoint;
using detail::BSeg;
using detail::Item;
using detail::kInf;
using detail::Tree;

namespace detail {

struct EpSpaceData {
  EpGraph graph;
  double extent = 1;  ///< m, larger side of the region box
  double eps = 1e-9;  ///< m, slack on clearance comparisons

  // What clearances are measured against: obstacle (or C-obstacle) edges and the walls.
  Box box;
  std::vector<Segment> truth;
  Tree truth_tree;

  // Free-space test.
  std::vector<Obstacle> obstacles;  // rotate-anywhere (copies: the space outlives its scenario)
  Tree obstacle_tree;
  std::optional<CObstacleRegion> region;  // fixed
  bool fits = true;                       // the robot fits in the world (fixed mode)

  // Graph lookup.
  Tree edge_tree;                        // bounding box of every edge's polyline
  std::vector<std::size_t> sample_edge;  // edge of every sample

  // Robot clearance over translations (always the real world).
  Box bounds;
  std::vector<Polygon> pieces;
  Tree piece_tree;
  Robot robot;

  /// Distance and nearest point on the truth geometry.
  std::pair<double, Vec2> nearest(Vec2 p) const {
    if (truth.empty()) return {kInf, p};
    std::size_t k = 8;
    std::vector<Item> res;
    for (;;) {
      res.clear();
      truth_tree.query(boost::geometry::index::nearest(bp(p), static_cast<unsigned>(k)), std::back_inserter(res));
      double best = kInf, far = 0;
      Vec2 q = p;
      for (const Item& it : res) {
        const Segment& s = truth[it.second];
        const DistanceResult r = point_segment_distance(p, s.a, s.b);
        if (r.distance < best) {
          best = r.distance;
          q = r.b;
        }
        far = std::max(far, boost::geometry::distance(detail::bp(p), it.first));
      }
      if (res.size() < k || far >= best) return {best, q};
      k *= 4;
    }
  }

  double clearance(Vec2 p) const { return nearest(p).first; }

  /// True when every point of [a, b] keeps distance >= tau from the truth geometry (and
  /// > 0), exactly.
  bool segment_keeps(Vec2 a, Vec2 b, double tau) const {
    const double need = std::max(tau - eps, 0.0);
    bool ok = true;
    truth_tree.query(boost::geometry::index::intersects(detail::box_of(a, b, need + eps)),
                     boost::make_function_output_iterator([&](const Item& it) {
                       if (!ok) return;
                       const Segment& s = truth[it.second];
                       const double d = segment_segment_distance(a, b, s.a, s.b).distance;
                       if (d < need || d <= 0) ok = false;
                     }));
    return ok;
  }

  /// Smallest distance from [a, b] to the truth geometry, exactly.
  double segment_clearance(Vec2 a, Vec2 b) const {
    const double bound = std::min(clearance(a), clearance(b));
    if (!std::isfinite(bound)) return bound;
    double best = bound;
    truth_tree.query(boost::geometry::index::intersects(detail::box_of(a, b, bound + eps)),
                     boost::make_function_output_iterator([&](const Item& it) {
                       const Segment& s = truth[it.second];
                       best = std::min(best, segment_segment_distance(a, b, s.a, s.b).distance);
                     }));
    return best;
  }

  /// ∫ ds / R along [a, b] (composite Simpson on the exact clearance, R floored).
  double segment_integral(Vec2 a, Vec2 b) const {
    const double len = distance(a, b);
    if (len == 0) return 0;
    const int n = 16;
    const double floor_r = std::max(1e-9 * extent, 1e-12);
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w / std::max(clearance(a + (b - a) * (double(i) / n)), floor_r);
    }
    return sum * len / (3.0 * n);
  }

  /// Empty when p is free; otherwise why not.
  std::string not_free(Vec2 p) const {
    if (region) {
      if (!fits) return "the robot does not fit in the world bounds";
      if (!region->is_free(p)) return "the robot overlaps an obstacle (inside a C-obstacle) or leaves the world bounds";
      return {};
    }
    if (!bounds.contains(p)) return "it lies outside the world bounds";
    std::string hit;
    obstacle_tree.query(boost::geometry::index::intersects(detail::bp(p)),
                        boost::make_function_output_iterator([&](const Item& it) {
                          if (!hit.empty()) return;
                          if (locate(obstacles[it.second].polygon, p) == PointLocation::inside)
                            hit = "it lies inside obstacle \"" + obstacles[it.second].name + "\"";
                        }));
    return hit;
  }

  double translation_clearance(const std::vector<Pose>& waypoints) const;
};

}  // namespace detail

using detail::EpSpaceData;

}  // namespace freeway::planner
