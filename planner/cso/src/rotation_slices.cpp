#include "freeway/planner/cso/rotation_slices.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/clearance.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/space_cache.hpp"
#include "freeway/planner/cspace/voronoi.hpp"

namespace freeway::planner {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * M_PI;
/// Elementary turns: the circle is split into at least this many equal parts.
constexpr std::size_t kGridParts = 256;

Box box_around(Vec2 p, double r) {
  return {{p.x - r, p.y - r}, {p.x + r, p.y + r}};
}

// ---------------------------------------------------------------------------------------
// The swept region of a rotation in place, bounded by hulls of arcs' tangent triangles.

struct Piece {
  Polygon poly;
  Box box;
};

class Sweeper {
 public:
  explicit Sweeper(const Scenario& s) {
    for (const Obstacle& o : s.obstacles) {
      for (Polygon& p : pieces_of(o.polygon, o.pieces)) {
        const Box b = bounding_box(p);
        pieces_.push_back({std::move(p), b});
      }
    }
    // The outside of the world bounds, as in check_motion.
    const Box& b = s.bounds;
    const double t = std::max(b.width(), b.height()) + 1.0;
    for (Polygon w : {rectangle(b.min.x - t, b.min.y - t, b.width() + 2 * t, t),
                      rectangle(b.min.x - t, b.max.y, b.width() + 2 * t, t),
                      rectangle(b.min.x - t, b.min.y, t, b.height()), rectangle(b.max.x, b.min.y, t, b.height())}) {
      const Box wb = bounding_box(w);
      pieces_.push_back({std::move(w), wb});
    }
    for (const Polygon& p : pieces_of(s.robot.polygon, s.robot.pieces)) robot_.push_back(p.vertices);
    for (const auto& p : robot_) {
      for (const Vec2& v : p) r_max_ = std::max(r_max_, norm(v));
    }
  }

  double r_max() const { return r_max_; }

  /// Distance from the point p to the nearest obstacle piece or wall.
  double point_clearance(Vec2 p) const {
    double best = kInf;
    const Box pb{p, p};
    for (const Piece& o : pieces_) {
      if (box_gap(pb, o.box) >= best) continue;
      best = std::min(best, point_polygon_distance(p, o.poly).distance);
      if (best <= 0) break;
    }
    return best;
  }

  /// Indices of the pieces that may come closer than `reach` to a robot rotating at p.
  std::vector<std::uint32_t> near(Vec2 p, double reach) const {
    std::vector<std::uint32_t> out;
    const Box around = box_around(p, r_max_ * 1.001 + 1e-9);
    for (std::size_t i = 0; i < pieces_.size(); ++i) {
      if (box_gap(around, pieces_[i].box) < reach) out.push_back(static_cast<std::uint32_t>(i));
    }
    return out;
  }

  /// Lower bound of the clearance of the rotation at p from theta0 by `turn` (|turn| <
  /// pi), on sub-turns of at most max_step, against the listed pieces (all when null).
  /// Returns as soon as the bound is below `stop`.
  double rotation(Vec2 p, double theta0, double turn, double max_step, const std::vector<std::uint32_t>* list,
                  double stop) const {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / max_step)));
    double best = kInf;
    std::vector<Vec2> pts;
    for (int j = 0; j < n; ++j) {
      const double ta = theta0 + turn * (static_cast<double>(j) / n);
      const double tb = j + 1 == n ? theta0 + turn : theta0 + turn * (static_cast<double>(j + 1) / n);
      const double half = 0.5 * (tb - ta);
      const double apex = 1.0 / std::cos(half);
      for (const auto& piece : robot_) {
        pts.clear();
        for (const Vec2& v : piece) {
          pts.push_back(p + rotate(v, ta));
          pts.push_back(p + rotate(v, tb));
          if (half != 0.0 && norm2(v) > 0.0) pts.push_back(p + rotate(v, ta + half) * apex);
        }
        const Polygon hull = convex_hull(pts);
        if (hull.size() < 3) return 0.0;  // a degenerate robot piece: no bound, refuse
        const Box hb = bounding_box(hull);
        const std::size_t count = list ? list->size() : pieces_.size();
        for (std::size_t k = 0; k < count; ++k) {
          const Piece& o = pieces_[list ? (*list)[k] : k];
          if (box_gap(hb, o.box) >= best) continue;
          best = std::min(best, convex_distance(hull, o.poly).distance);
          if (best < stop) return best;
        }
      }
    }
    return best;
  }

 private:
  std::vector<Piece> pieces_;
  std::vector<std::vector<Vec2>> robot_;
  double r_max_ = 0.0;
};

// ---------------------------------------------------------------------------------------
// Slices and the grid of elementary turns.

/// The headings at which rotations are split, in increasing angle from the start
/// heading over one turn, and which of them are slices.
struct Circle {
  std::vector<double> theta;       ///< breakpoint headings
  std::vector<std::size_t> slice;  ///< breakpoint index of each slice, increasing
  std::size_t goal_slice = 0;
  std::vector<double> gap_turn;  ///< rad, turn from slice g to slice g + 1 (mod count)

  std::size_t slices() const { return slice.size(); }
  std::size_t points() const { return theta.size(); }
  std::size_t gaps() const { return slices() >= 2 ? slices() : 0; }
  /// Turn of the elementary step from breakpoint j to the next (positive, small).
  double step(std::size_t j) const { return wrap_angle(theta[(j + 1) % points()] - theta[j]); }
  /// Breakpoints of gap g, from slice g to the next slice, inclusive.
  std::vector<std::size_t> gap_points(std::size_t g) const {
    const std::size_t a = slice[g], b = g + 1 < slices() ? slice[g + 1] : points();
    std::vector<std::size_t> out;
    for (std::size_t j = a; j <= b; ++j) out.push_back(j % points());
    return out;
  }
};

Circle make_circle(double theta_start, double theta_goal, std::size_t K) {
  const std::size_t per = K >= kGridParts ? 1 : (kGridParts + K - 1) / K;
  const std::size_t N = K * per;
  auto offset = [&](std::size_t i) { return (kTwoPi * static_cast<double>(i)) / static_cast<double>(N); };
  Circle c;
  c.theta.resize(N);
  for (std::size_t i = 0; i < N; ++i) c.theta[i] = i == 0 ? theta_start : wrap_angle(theta_start + offset(i));
  std::vector<bool> is_slice(N, false);
  for (std::size_t k = 0; k < K; ++k) is_slice[k * per] = true;

  // The goal heading: a slice already, a grid point made a slice, or a new breakpoint.
  double d = wrap_angle(theta_goal - theta_start);
  if (d < 0) d += kTwoPi;
  std::size_t i = std::min(N - 1, static_cast<std::size_t>(std::max(0.0, std::floor(d / offset(1)))));
  while (i > 0 && offset(i) > d) --i;
  while (i + 1 < N && offset(i + 1) <= d) ++i;
  std::optional<std::size_t> same;
  for (std::size_t j : {i, (i + 1) % N, (i + N - 1) % N}) {
    if (!same && wrap_angle(c.theta[j] - theta_goal) == 0.0) same = j;
  }
  std::size_t goal_point = 0;
  if (same) {
    goal_point = *same;
    if (!is_slice[goal_point]) {
      c.theta[goal_point] = theta_goal;
      is_slice[goal_point] = true;
    }
  } else {
    goal_point = i + 1;
    c.theta.insert(c.theta.begin() + static_cast<std::ptrdiff_t>(goal_point), theta_goal);
    is_slice.insert(is_slice.begin() + static_cast<std::ptrdiff_t>(goal_point), true);
  }
  for (std::size_t j = 0; j < c.theta.size(); ++j) {
    if (!is_slice[j]) continue;
    if (j == goal_point) c.goal_slice = c.slice.size();
    c.slice.push_back(j);
  }
  for (std::size_t g = 0; g < c.gaps(); ++g) {
    double t = 0;
    const auto pts = c.gap_points(g);
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) t += c.step(pts[k]);
    c.gap_turn.push_back(t);
  }
  return c;
}

// ---------------------------------------------------------------------------------------
// Process-wide cache: the slices and rotation points of the last world.

struct WorldKey {
  Box bounds;
  Polygon robot;
  std::vector<Polygon> obstacles;
  double margin = 0;
  bool operator==(const WorldKey&) const = default;
};

/// One orientation's configuration space: the C-obstacle region (with the margin),
/// built when the slice is first asked for, and its visibility roadmap, built when a
/// search first reaches the slice.
struct SliceData {
  double theta = 0;
  CObstacleRegion region;
  SpaceCache<bool, const VisibilityRoadmap> roadmap;  ///< one entry (key true) once built
};

/// How many slices and point lists a world keeps before it drops them all.
constexpr std::size_t kMaxCached = 4096;

struct World {
  SpaceCache<double, SliceData, kMaxCached> slices;
  /// Rotation points by source and parameters (see plan_se2).
  SpaceCache<std::string, const std::vector<Vec2>, kMaxCached> points;
  /// Roadmap of the orientation-free lower bound (lower_bound_roadmap), once built (key true).
  SpaceCache<bool, const VisibilityRoadmap> lower_bound;
};

/// The last world planned in (process-wide).
SpaceCache<WorldKey, World> world_cache;

std::shared_ptr<World> world_for(const Scenario& s, double margin) {
  WorldKey key{s.bounds, s.robot.polygon, {}, margin};
  for (const Obstacle& o : s.obstacles) key.obstacles.push_back(o.polygon);
  return world_cache.get(key, [] { return std::make_shared<World>(); });
}

/// The slice at `theta`: cached, or its region built now (the time added to `built_ms`).
std::shared_ptr<SliceData> slice_at(World& w, const Scenario& s, double theta, double margin, double& built_ms) {
  return w.slices.get(theta, [&] {
    const auto t0 = Clock::now();
    auto slice = std::make_shared<SliceData>();
    slice->theta = theta;
    slice->region = c_obstacle_region(s, theta, margin);
    built_ms += ms_since(t0);
    return slice;
  });
}

/// The slice's roadmap, built now if it is not yet (the time added to `built_ms`).
std::shared_ptr<const VisibilityRoadmap> roadmap_of(SliceData& slice, double& built_ms) {
  return slice.roadmap.get(true, [&] {
    const auto t0 = Clock::now();
    auto roadmap = std::make_shared<const VisibilityRoadmap>(slice.region);
    built_ms += ms_since(t0);
    return roadmap;
  });
}

/// Rotation points of one slice: the Voronoi diagram of its free space (computed on the
/// C-obstacles without the margin, whose diagram is the same and has far fewer sites
/// than the margin's rounded corners give) and, optionally, its roadmap corners pushed
/// off the C-obstacle boundary along the outward bisector.
std::vector<Vec2> slice_points(const Scenario& s, const SliceData& slice, double margin, const Se2Options& o,
                               const Se2ExtraPoints& x, double r) {
  std::vector<Vec2> out;
  const CObstacleRegion& region = slice.region;
  for (const Polygon& ring : region.rings) {
    if (x.push_distances.empty()) break;
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = ring[(i + n - 1) % n], v = ring[i], b = ring[(i + 1) % n];
      if (orient2d(a, v, b) <= 0 || !region.free_box.contains(v)) continue;  // not a roadmap corner
      const Vec2 e1 = v - a, e2 = b - v;
      const Vec2 n1 = perp(e1) / norm(e1), n2 = perp(e2) / norm(e2);  // into the region
      Vec2 d = -(n1 + n2);
      const double len = norm(d);
      if (!(len > 0)) continue;
      d = d / len;
      for (double f : x.push_distances) {
        const Vec2 p = v + d * (f * r);
        if (region.free_box.contains(p)) out.push_back(p);
      }
    }
  }
  if (o.cspace_gvd) {
    const CObstacleRegion bare = margin > 0 ? c_obstacle_region(s, slice.theta, 0.0) : CObstacleRegion{};
    const CObstacleRegion& base = margin > 0 ? bare : region;
    const std::vector<Vec2> g = gvd_points({base.free_box, base.rings}, margin, o.sample_min * r, o.sample_max * r);
    out.insert(out.end(), g.begin(), g.end());
  }
  return out;
}

using PointsPtr = std::shared_ptr<const std::vector<Vec2>>;

/// A cached list of points, or `make()` now (its time added to `built_ms`).
template <class Make>
PointsPtr cached_points(World& w, const std::string& key, double& built_ms, Make make) {
  return w.points.get(key, [&] {
    const auto t0 = Clock::now();
    auto pts = std::make_shared<const std::vector<Vec2>>(make());
    built_ms += ms_since(t0);
    return pts;
  });
}

/// Exact point location in a C-obstacle region (as CObstacleRegion::is_free) that
/// skips the rings whose bounding box does not contain the point: such a ring adds
/// nothing to the winding number and cannot pass through the point.
class FreeTest {
 public:
  explicit FreeTest(const CObstacleRegion& region) : region_(region) {
    for (const Polygon& ring : region.rings) boxes_.push_back(bounding_box(ring));
  }
  bool operator()(Vec2 p) const {
    if (!region_.free_box.contains(p)) return false;
    long winding = 0;
    for (std::size_t r = 0; r < boxes_.size(); ++r) {
      if (!boxes_[r].contains(p)) continue;
      const auto& v = region_.rings[r].vertices;
      const std::size_t n = v.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = v[i], b = v[(i + 1) % n];
        if (point_on_segment(p, a, b)) return true;
        if (a.y <= p.y) {
          if (b.y > p.y && orient2d(a, b, p) > 0) ++winding;
        } else if (b.y <= p.y && orient2d(a, b, p) < 0) {
          --winding;
        }
      }
    }
    return winding == 0;
  }

 private:
  const CObstacleRegion& region_;
  std::vector<Box> boxes_;
};

/// k nearest points of a fixed set (bucket grid, squared distances, ties by index).
class NearestGrid {
 public:
  explicit NearestGrid(const std::vector<Vec2>& pts) : pts_(pts) {
    if (pts_.empty()) return;
    box_ = {pts_[0], pts_[0]};
    for (const Vec2& p : pts_) {
      box_.min = {std::min(box_.min.x, p.x), std::min(box_.min.y, p.y)};
      box_.max = {std::max(box_.max.x, p.x), std::max(box_.max.y, p.y)};
    }
    const double extent = std::max({box_.width(), box_.height(), 1e-12});
    side_ = std::clamp<long>(static_cast<long>(std::sqrt(static_cast<double>(pts_.size()) / 2.0)), 1, 1024);
    cell_ = extent / static_cast<double>(side_) * (1 + 1e-9);
    bucket_.resize(static_cast<std::size_t>(side_ * side_));
    for (std::size_t i = 0; i < pts_.size(); ++i) bucket_[index(cell_of(pts_[i]))].push_back(i);
  }

  /// Up to k nearest points to p other than `skip`, nearest first, into `out`.
  void nearest(Vec2 p, std::size_t k, std::size_t skip, std::vector<std::size_t>& out) const {
    out.clear();
    if (k == 0 || pts_.empty()) return;
    found_.clear();
    const auto [cx, cy] = cell_of(p);
    // Rings of cells around p's cell; points outside ring m are farther than (m - 1)
    // cells, measured from p, once p's own cell is accounted for.
    for (long ring = 0; ring < 2 * side_ + 2; ++ring) {
      if (found_.size() >= k) {
        std::nth_element(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(k - 1), found_.end());
        const double reach = static_cast<double>(ring - 1) * cell_;
        if (reach > 0 && found_[k - 1].first <= reach * reach) break;
      }
      for (long y = cy - ring; y <= cy + ring; ++y) {
        if (y < 0 || y >= side_) continue;
        for (long x = cx - ring; x <= cx + ring; ++x) {
          if (x < 0 || x >= side_ || (std::abs(x - cx) != ring && std::abs(y - cy) != ring)) continue;
          for (std::size_t b : bucket_[index({x, y})]) {
            if (b != skip) found_.emplace_back(norm2(pts_[b] - p), b);
          }
        }
      }
    }
    const std::size_t m = std::min(k, found_.size());
    std::partial_sort(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(m), found_.end());
    for (std::size_t i = 0; i < m; ++i) out.push_back(found_[i].second);
  }

 private:
  std::pair<long, long> cell_of(Vec2 p) const {
    auto clamp = [&](double v) { return std::clamp<long>(static_cast<long>(std::floor(v / cell_)), 0, side_ - 1); };
    return {clamp(p.x - box_.min.x), clamp(p.y - box_.min.y)};
  }
  std::size_t index(std::pair<long, long> c) const { return static_cast<std::size_t>(c.second * side_ + c.first); }

  const std::vector<Vec2>& pts_;
  Box box_;
  long side_ = 1;
  double cell_ = 1;
  std::vector<std::vector<std::size_t>> bucket_;
  mutable std::vector<std::pair<double, std::size_t>> found_;
};

// ---------------------------------------------------------------------------------------
// An orientation-free lower bound of the translation still to go, for the A* heuristic.

/// Radius of the largest disk about the reference point inside the robot (0 when the
/// reference point is on its boundary; -1 when it is outside it, so that the reference
/// point may even enter an obstacle).
double inner_radius(const Robot& robot) {
  const Polygon& p = robot.polygon;
  if (p.size() < 3) return -1.0;
  const PointLocation where = locate(p, {0, 0});
  if (where == PointLocation::outside) return -1.0;
  if (where == PointLocation::boundary) return 0.0;
  return point_boundary_distance({0, 0}, p).distance;
}

/// Whatever its orientation, a free robot keeps its reference point at least
/// inner_radius + margin from every obstacle: the obstacles grown by a regular polygon
/// inscribed in that disk (inside the set the reference point can never enter) bound
/// the length of every plan's translations from below. Null when the reference point
/// lies outside the robot.
std::shared_ptr<const VisibilityRoadmap> lower_bound_roadmap(const Scenario& s, double margin) {
  const double r_in = inner_radius(s.robot);
  if (r_in < 0) return nullptr;
  const double rho = r_in + margin;
  Polygon disk;
  constexpr int kSides = 16;
  for (int j = 0; j < kSides; ++j) disk.vertices.push_back(rotate({rho, 0.0}, kTwoPi * j / kSides));
  std::vector<Polygon> grown;
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& piece : pieces_of(o.polygon, o.pieces))
      grown.push_back(rho > 0 ? minkowski_sum_convex(piece, disk) : piece);
  }
  return std::make_shared<const VisibilityRoadmap>(union_region(grown, s.bounds));
}

/// Shortest distances to the goal on a lower-bound roadmap, and the bound at any point.
class GoalDistance {
 public:
  GoalDistance(std::shared_ptr<const VisibilityRoadmap> roadmap, Vec2 goal)
      : roadmap_(std::move(roadmap)), goal_(goal) {
    if (!roadmap_ || !roadmap_->region().is_free(goal)) {
      roadmap_ = nullptr;
      return;
    }
    const AdjacencyGraph& g = roadmap_->graph();
    dist_.assign(g.node_count(), kInf);
    using Entry = std::pair<double, std::size_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    for (const auto& [u, len] : roadmap_->connections(goal)) {
      if (len < dist_[u]) {
        dist_[u] = len;
        open.emplace(len, u);
      }
    }
    while (!open.empty()) {
      // Not a structured binding: the lambda below uses d, and clang before 16 cannot
      // capture structured bindings.
      const double d = open.top().first;
      const std::size_t u = open.top().second;
      open.pop();
      if (d > dist_[u]) continue;
      g.for_each_neighbor(u, [&](std::size_t v, double w) {
        if (d + w < dist_[v]) {
          dist_[v] = d + w;
          open.emplace(d + w, v);
        }
      });
    }
  }

  /// A lower bound of the length of any free path from p to the goal: the straight line,
  /// or the way round the grown obstacles; +infinity when they separate p from the goal.
  double operator()(Vec2 p) const {
    const double straight = distance(p, goal_);
    if (!roadmap_ || !roadmap_->region().is_free(p)) return straight;
    if (roadmap_->segment_free(p, goal_)) return straight;
    const auto links = roadmap_->connections(p);
    if (links.empty()) return straight;  // on the boundary at a pinch, say: no bound
    double best = kInf;
    for (const auto& [u, len] : links) best = std::min(best, len + dist_[u]);
    return std::max(best, straight);
  }

 private:
  std::shared_ptr<const VisibilityRoadmap> roadmap_;
  Vec2 goal_;
  std::vector<double> dist_;
};

// ---------------------------------------------------------------------------------------
// The combined graph: per slice its roadmap nodes, then every rotation point in every
// slice. Slices are connected on first use.

class Se2Graph {
 public:
  Se2Graph(const Sweeper& sweeper, const Circle& circle, std::vector<std::shared_ptr<SliceData>> slices,
           std::vector<Vec2> points, std::size_t goal_point, double need, double weight, std::size_t neighbours,
           std::size_t node_neighbours, const GoalDistance& to_go)
      : sweeper_(sweeper),
        circle_(circle),
        slices_(std::move(slices)),
        points_(std::move(points)),
        goal_point_(goal_point),
        need_(need),
        w_(weight),
        neighbours_(neighbours),
        node_neighbours_(node_neighbours),
        to_go_(to_go) {
    // Each slice reserves as many ids as its region has vertices, more than its roadmap
    // can have nodes, so that roadmaps need not exist before the search reaches them.
    const std::size_t S = slices_.size();
    roadmaps_.resize(S);
    for (std::size_t s = 0; s < S; ++s) {
      rbase_.push_back(total_);
      total_ += slices_[s]->region.vertex_count();
    }
    cbase_ = total_;
    total_ += S * points_.size();
    ready_.assign(S, 0);
    extra_.resize(total_);
    gap_.assign(points_.size() * std::max<std::size_t>(circle_.gaps(), 1), -1);
    local_.resize(points_.size());
    goal_theta_ = circle_.theta[circle_.slice[circle_.goal_slice]];
    node_h_.assign(cbase_, std::numeric_limits<double>::quiet_NaN());
    point_h_.assign(points_.size(), std::numeric_limits<double>::quiet_NaN());
    // Candidate neighbours of every rotation point (the start and goal excepted, they
    // are joined to all): its nearest points, of which each slice takes the nearest
    // `neighbours` active there.
    near_.resize(points_.size());
    const std::size_t first = goal_point_ + 1;
    if (points_.size() > first) {
      const std::vector<Vec2> rest(points_.begin() + static_cast<std::ptrdiff_t>(first), points_.end());
      const NearestGrid grid(rest);
      std::vector<std::size_t> found;
      for (std::size_t i = first; i < points_.size(); ++i) {
        grid.nearest(points_[i], 3 * neighbours_, i - first, found);
        for (std::size_t j : found) near_[i].push_back(j + first);
      }
    }
  }

  // The search family's graph interface.
  std::size_t node_count() const { return total_; }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    const std::size_t s = slice_of(u);
    ensure(s);
    // Nodes the lower bound separates from the goal lead nowhere and are left out.
    auto g = [&](std::size_t v, double w) {
      if (to_go(v) < kInf) f(v, w);
    };
    if (u < cbase_) {
      const std::size_t base = rbase_[s];
      roadmaps_[s]->graph().for_each_neighbor(u - base, [&](std::size_t v, double w) { g(v + base, w); });
    }
    for (const auto& [v, w] : extra_[u]) g(v, w);
    if (u >= cbase_ && circle_.gaps() > 0) {
      const std::size_t i = point_of(u), S = slices_.size();
      const std::size_t back = (s + S - 1) % S;
      if (gap_free(i, back)) g(node(i, back), w_ * circle_.gap_turn[back]);
      if (gap_free(i, s)) g(node(i, (s + 1) % S), w_ * circle_.gap_turn[s]);
    }
  }
  double heuristic(std::size_t u, std::size_t) const {
    return to_go(u) + w_ * std::abs(wrap_angle(theta_of(u) - goal_theta_));
  }
  /// Lower bound of the translation from node u to the goal (GoalDistance), cached per
  /// rotation point (the same in every slice) and per roadmap node.
  double to_go(std::size_t u) const {
    double& h = u >= cbase_ ? point_h_[point_of(u)] : node_h_[u];
    if (std::isnan(h)) h = to_go_(position(u));
    return h;
  }

  std::size_t node(std::size_t point, std::size_t slice) const { return cbase_ + slice * points_.size() + point; }
  std::size_t slice_of(std::size_t u) const {
    if (u >= cbase_) return (u - cbase_) / points_.size();
    return static_cast<std::size_t>(std::upper_bound(rbase_.begin(), rbase_.end(), u) - rbase_.begin()) - 1;
  }
  std::size_t point_of(std::size_t u) const { return (u - cbase_) % points_.size(); }
  Vec2 position(std::size_t u) const {
    if (u >= cbase_) return points_[point_of(u)];
    const std::size_t s = slice_of(u);
    return roadmaps_[s]->graph().position(u - rbase_[s]);
  }
  double theta_of(std::size_t u) const { return circle_.theta[circle_.slice[slice_of(u)]]; }

  /// Whether the robot may rotate at point i over gap g (slice g to the next).
  bool gap_free(std::size_t i, std::size_t g) const {
    std::int8_t& state = gap_[i * circle_.gaps() + g];
    if (state < 0) {
      const auto pts = circle_.gap_points(g);
      state = turns_free(i, pts, 0, pts.size() - 1) ? 1 : 0;
      if (state) ++rotation_edges_;
    }
    return state != 0;
  }

  std::size_t edges_built() const {
    std::size_t e = added_edges_ + rotation_edges_;
    for (std::size_t s = 0; s < slices_.size(); ++s) {
      if (ready_[s]) e += roadmaps_[s]->edge_count();
    }
    return e;
  }
  /// Nodes of the slices reached and rotation points in every slice.
  std::size_t nodes_built() const {
    std::size_t n = (total_ - cbase_);
    for (std::size_t s = 0; s < slices_.size(); ++s) {
      if (ready_[s]) n += roadmaps_[s]->node_count();
    }
    return n;
  }
  double roadmap_ms() const { return roadmap_ms_; }

 private:
  struct Local {
    bool prepared = false;
    bool all_free = false;  ///< the disc the robot sweeps keeps the clearance
    std::vector<std::uint32_t> near;
  };

  /// Whether every elementary turn from breakpoint pts[lo] to pts[hi] at point i keeps
  /// the clearance. One hull over the whole range contains the hulls of its elementary
  /// turns, so when it keeps the clearance they all do; otherwise the range is halved.
  bool turns_free(std::size_t i, const std::vector<std::size_t>& pts, std::size_t lo, std::size_t hi) const {
    Local& L = local_[i];
    if (!L.prepared) {
      L.prepared = true;
      L.all_free = sweeper_.point_clearance(points_[i]) >= sweeper_.r_max() + need_;
      if (!L.all_free) L.near = sweeper_.near(points_[i], need_);
    }
    if (L.all_free) return true;
    double turn = 0;
    for (std::size_t k = lo; k < hi; ++k) turn += circle_.step(pts[k]);
    if (turn <= M_PI / 2) {
      if (sweeper_.rotation(points_[i], circle_.theta[pts[lo]], turn, turn, &L.near, need_) >= need_) return true;
      if (hi - lo == 1) return false;
    }
    const std::size_t mid = lo + (hi - lo) / 2;
    return turns_free(i, pts, lo, mid) && turns_free(i, pts, mid, hi);
  }

  bool home(std::size_t i, std::size_t s) const {
    return (i == 0 && s == 0) || (i == goal_point_ && s == circle_.goal_slice);
  }

  void add_edge(std::size_t a, std::size_t b, double w) const {
    extra_[a].emplace_back(b, w);
    extra_[b].emplace_back(a, w);
    ++added_edges_;
  }

  /// Joins the rotation points of slice s that are free there and can rotate to a
  /// neighbouring slice (and the start and goal in their own slices) to the roadmap and
  /// to each other.
  void ensure(std::size_t s) const {
    if (ready_[s]) return;
    ready_[s] = 1;
    roadmaps_[s] = roadmap_of(*slices_[s], roadmap_ms_);
    if (roadmaps_[s]->node_count() > slices_[s]->region.vertex_count()) {
      throw std::logic_error("SE(2) planner: a roadmap has more nodes than its region has vertices");
    }
    const VisibilityRoadmap& roadmap = *roadmaps_[s];
    const CObstacleRegion& region = slices_[s]->region;
    const std::size_t S = slices_.size();
    std::vector<std::size_t> active;
    const FreeTest is_free(region);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      check_budget();  // a node of the combined graph examined
      if (!is_free(points_[i])) continue;
      const bool rotates = circle_.gaps() > 0 && (gap_free(i, (s + S - 1) % S) || gap_free(i, s));
      if (rotates || home(i, s)) active.push_back(i);
    }
    // The start and goal join the roadmap as in a translation query (tangent nodes).
    auto special = [&](std::size_t i) { return i == 0 || i == goal_point_; };
    for (std::size_t i : active) {
      if (!special(i)) continue;
      for (const auto& [u, len] : roadmap.connections(points_[i])) add_edge(node(i, s), rbase_[s] + u, len);
    }
    // Straight segments, where free: the start and goal to every active point; every
    // other point to its nearest active points and its nearest roadmap nodes.
    std::vector<std::pair<std::size_t, std::size_t>> pairs;  // node ids
    std::vector<std::size_t> plain;
    for (std::size_t a = 0; a < active.size(); ++a) {
      const std::size_t i = active[a];
      if (special(i)) {
        for (std::size_t b = 0; b < active.size(); ++b) {
          if (b != a)
            pairs.emplace_back(std::min(node(i, s), node(active[b], s)), std::max(node(i, s), node(active[b], s)));
        }
      } else {
        plain.push_back(i);
      }
    }
    std::vector<char> is_active(points_.size(), 0);
    for (std::size_t i : active) is_active[i] = 1;
    const AdjacencyGraph& rg = roadmap.graph();
    std::vector<Vec2> node_pos(rg.node_count());
    for (std::size_t u = 0; u < rg.node_count(); ++u) node_pos[u] = rg.position(u);
    const NearestGrid near_nodes(node_pos);
    std::vector<std::size_t> found;
    for (std::size_t i : plain) {
      const std::size_t me = node(i, s);
      std::size_t taken = 0;
      for (std::size_t j : near_[i]) {
        if (taken == neighbours_) break;
        if (!is_active[j]) continue;
        ++taken;
        pairs.emplace_back(std::min(me, node(j, s)), std::max(me, node(j, s)));
      }
      near_nodes.nearest(points_[i], node_neighbours_, static_cast<std::size_t>(-1), found);
      for (std::size_t u : found) pairs.emplace_back(rbase_[s] + u, me);
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& [a, b] : pairs) {
      const Vec2 p = position(a), q = position(b);
      if (roadmap.segment_free(p, q)) add_edge(a, b, distance(p, q));
    }
  }

  const Sweeper& sweeper_;
  const Circle& circle_;
  std::vector<std::shared_ptr<SliceData>> slices_;
  mutable std::vector<std::shared_ptr<const VisibilityRoadmap>> roadmaps_;
  mutable double roadmap_ms_ = 0;
  std::vector<Vec2> points_;
  std::size_t goal_point_;
  double need_, w_;
  std::size_t neighbours_, node_neighbours_;
  std::vector<std::size_t> rbase_;
  std::size_t cbase_ = 0, total_ = 0;
  const GoalDistance& to_go_;
  double goal_theta_ = 0;
  mutable std::vector<double> node_h_, point_h_;
  std::vector<std::vector<std::size_t>> near_;
  mutable std::vector<char> ready_;
  mutable std::vector<std::vector<std::pair<std::size_t, double>>> extra_;
  mutable std::vector<std::int8_t> gap_;
  mutable std::vector<Local> local_;
  mutable std::size_t added_edges_ = 0, rotation_edges_ = 0;
};

// ---------------------------------------------------------------------------------------
// Plans.

const char* kInvalidStart = "the robot at the start overlaps an obstacle or leaves the world bounds";
const char* kInvalidGoal = "the robot at the goal overlaps an obstacle or leaves the world bounds";

/// Appends a waypoint, merging a translation collinear with the previous one.
void append(std::vector<Pose>& wps, std::vector<Motion>& motions, Pose next, Motion m) {
  const Pose& last = wps.back();
  if (m == Motion::translate && last.position() == next.position()) return;
  if (m == Motion::rotate && wrap_angle(next.theta - last.theta) == 0.0) return;
  if (m == Motion::translate && !motions.empty() && motions.back() == m) {
    const Pose& prev = wps[wps.size() - 2];
    if (orient2d(prev.position(), last.position(), next.position()) == 0 &&
        dot(last.position() - prev.position(), next.position() - last.position()) > 0) {
      wps.back() = next;
      return;
    }
  }
  wps.push_back(next);
  motions.push_back(m);
}

/// True when check_motion accepts the rotation from a to b with clearance >= margin.
bool rotation_accepted(const Scenario& s, const Pose& a, const Pose& b, double margin) {
  const MotionCheck mc = check_motion(s, {a, b}, {Motion::rotate});
  return mc.collision_free && mc.min_clearance >= margin;
}

/// Merges each run of rotations at one point into as few rotate motions as check_motion
/// accepts with clearance >= margin, each turning one way by less than half a turn. The
/// planner checks elementary turns with a finer bound than check_motion's sub-turns, so
/// a merge is only kept when check_motion agrees.
void merge_rotations(const Scenario& s, double margin, std::vector<Pose>& wps, std::vector<Motion>& motions) {
  std::vector<Pose> out{wps[0]};
  std::vector<Motion> om;
  std::size_t i = 0;
  while (i < motions.size()) {
    if (motions[i] != Motion::rotate) {
      out.push_back(wps[i + 1]);
      om.push_back(motions[i]);
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < motions.size() && motions[j] == Motion::rotate) ++j;
    for (std::size_t a = i; a < j;) {
      std::size_t best = a + 1;
      double turn = wrap_angle(wps[a + 1].theta - wps[a].theta);
      for (std::size_t b = a + 2; b <= j; ++b) {
        const double step = wrap_angle(wps[b].theta - wps[b - 1].theta);
        if ((step > 0) != (turn > 0) || std::abs(turn + step) >= M_PI - 1e-9) break;
        turn += step;
        if (!rotation_accepted(s, wps[a], wps[b], margin)) break;
        best = b;
      }
      out.push_back(wps[best]);
      om.push_back(Motion::rotate);
      a = best;
    }
    i = j;
  }
  wps = std::move(out);
  motions = std::move(om);
}

/// Clearance lower bound: exact on translations, check_motion's bound on rotations.
std::optional<double> motion_clearance(const Scenario& s, const std::vector<Pose>& wps,
                                       const std::vector<Motion>& motions) {
  std::optional<double> c = path_clearance(s, wps);
  if (std::find(motions.begin(), motions.end(), Motion::rotate) == motions.end()) return c;
  const MotionCheck mc = check_motion(s, wps, motions);
  for (std::size_t i = 0; i < motions.size(); ++i) {
    if (motions[i] == Motion::rotate) c = std::min(c.value_or(kInf), mc.segment_clearance[i]);
  }
  return c;
}

Plan point_robot_plan(const Scenario& s, const Se2Options& o, Plan plan, double w) {
  const auto t0 = Clock::now();
  const CsoSpace space(s, s.start.theta, o.margin);
  const CsoQueryResult q = space.query(s.start.position(), s.goal.position(), o.search, o.alternatives);
  plan.status = q.status;
  plan.stats.preprocess_ms = space.preprocess_ms();
  plan.stats.query_ms = q.query_ms;
  plan.stats.nodes = space.roadmap().node_count();
  plan.stats.edges = space.roadmap().edge_count();
  plan.stats.expanded = q.expanded;
  if (q.status == PlanStatus::invalid_start) plan.message = kInvalidStart;
  if (q.status == PlanStatus::invalid_goal) plan.message = kInvalidGoal;
  if (q.status == PlanStatus::no_path) plan.message = "the goal cannot be reached from the start";
  if (q.status == PlanStatus::found) {
    plan.waypoints.push_back(s.start);
    for (std::size_t i = 1; i < q.path.size(); ++i)
      append(plan.waypoints, plan.motions, {q.path[i].x, q.path[i].y, s.start.theta}, Motion::translate);
    if (plan.motions.empty()) {  // start and goal at one position
      plan.waypoints.push_back(plan.waypoints.back());
      plan.motions.push_back(Motion::translate);
    }
    // A point turns anywhere: at the goal, by the shortest angle.
    if (wrap_angle(s.goal.theta - s.start.theta) != 0.0) {
      plan.waypoints.push_back(s.goal);
      plan.motions.push_back(Motion::rotate);
    }
    plan.waypoints.back() = s.goal;
    plan.length = motion_cost(plan.waypoints, plan.motions, w);
    plan.min_clearance = path_clearance(s, plan.waypoints);
    if (plan.motions.back() == Motion::translate) {
      for (const auto& route : q.alternatives) {
        std::vector<Pose> poses;
        for (const Vec2& p : route) poses.push_back({p.x, p.y, s.start.theta});
        plan.alternatives.push_back(std::move(poses));
      }
    }
  }
  if (o.geometry) {
    PlanGeometry g;
    g.cso = space.region().rings;
    g.roadmap = space.roadmap().edge_segments();
    g.roadmap.insert(g.roadmap.end(), q.connections.begin(), q.connections.end());
    plan.geometry = std::move(g);
  }
  plan.stats.query_ms = ms_since(t0) - plan.stats.preprocess_ms;
  return plan;
}

}  // namespace

double rotation_clearance(const Scenario& s, Vec2 p, double theta0, double turn, double max_step) {
  if (!(std::abs(turn) < M_PI)) throw std::invalid_argument("rotation_clearance: |turn| must be below pi");
  if (!(max_step > 0)) throw std::invalid_argument("rotation_clearance: max_step must be > 0");
  const Sweeper sweeper(s);
  if (s.robot.is_point()) return sweeper.point_clearance(p);
  return sweeper.rotation(p, theta0, turn, max_step, nullptr, -kInf);
}

Plan plan_se2(const Scenario& s, const Se2Options& o) {
  return plan_se2(s, o, Se2ExtraPoints{});
}

Plan plan_se2(const Scenario& s, const Se2Options& o, const Se2ExtraPoints& x) {
  const auto t0 = Clock::now();
  Plan plan;
  plan.scenario = s.name;
  plan.method = "cso";
  plan.search = std::string(to_string(o.search));
  plan.margin = o.margin;
  if (o.theta_slices < 1) throw std::invalid_argument("cso: theta_slices must be >= 1");
  const double w = effective_rotation_weight(s, o.rotation_weight);
  if (s.robot.is_point()) return point_robot_plan(s, o, std::move(plan), w);

  // Slices (their C-obstacle regions; roadmaps come when the search reaches them).
  const Circle circle = make_circle(s.start.theta, s.goal.theta, o.theta_slices);
  const std::shared_ptr<World> world = world_for(s, o.margin);
  double built_ms = 0;
  // The start's and the goal's slices first: a pose overlapping at its own orientation
  // needs no others.
  std::vector<std::shared_ptr<SliceData>> slices(circle.slices());
  for (std::size_t k : {std::size_t{0}, circle.goal_slice}) {
    if (!slices[k]) slices[k] = slice_at(*world, s, circle.theta[circle.slice[k]], o.margin, built_ms);
  }
  const CObstacleRegion& first = slices[0]->region;
  const CObstacleRegion& last = slices[circle.goal_slice]->region;
  double roadmap_ms = 0;
  auto finish = [&](Plan p) {
    if (o.geometry) {
      PlanGeometry g;
      g.cso = first.rings;
      g.roadmap = roadmap_of(*slices[0], roadmap_ms)->edge_segments();
      p.geometry = std::move(g);
    }
    p.stats.preprocess_ms = built_ms + roadmap_ms;
    p.stats.query_ms = std::max(0.0, ms_since(t0) - p.stats.preprocess_ms);
    return p;
  };
  if (!first.is_free(s.start.position())) {
    plan.status = PlanStatus::invalid_start;
    plan.message = kInvalidStart;
    return finish(std::move(plan));
  }
  if (!last.is_free(s.goal.position())) {
    plan.status = PlanStatus::invalid_goal;
    plan.message = kInvalidGoal;
    return finish(std::move(plan));
  }
  if (s.start.position() == s.goal.position() && circle.goal_slice == 0) {
    plan.status = PlanStatus::found;
    plan.waypoints = {s.start, s.goal};
    plan.motions = {Motion::translate};
    plan.min_clearance = path_clearance(s, plan.waypoints);
    return finish(std::move(plan));
  }

  for (std::size_t k = 0; k < circle.slices(); ++k) {
    check_budget();
    if (!slices[k]) slices[k] = slice_at(*world, s, circle.theta[circle.slice[k]], o.margin, built_ms);
  }

  // Rotation points: start, goal, then per slice and for the workspace (see the header),
  // rounded to a lattice so that nearly equal points are one: a fine lattice where the
  // robot cannot turn freely, coarser ones (never coarser than the room to spare) where
  // it can.
  const double r = s.robot.radius();
  const Sweeper sweeper(s);
  const double need = o.margin + kRotationSlack;
  auto snapped = [&](std::vector<Vec2> pts) {
    if (!(o.snap > 0)) return pts;
    const double fine = o.snap * r, coarse = std::max(fine, o.snap_max * r);
    for (Vec2& p : pts) {
      const double spare = sweeper.point_clearance(p) - (sweeper.r_max() + need);
      double h = fine;
      while (2 * h <= spare && 2 * h <= coarse) h *= 2;
      p = {std::round(p.x / h) * h, std::round(p.y / h) * h};
    }
    return pts;
  };
  std::vector<Vec2> extra;
  auto params = [&] {
    std::string k;
    for (double f : x.push_distances) k += std::to_string(f) + ",";
    return k + "|" + std::to_string(o.sample_min) + "," + std::to_string(o.sample_max) + "," +
           std::to_string(o.cspace_gvd) + "|" + std::to_string(o.snap) + "," + std::to_string(o.snap_max);
  }();
  for (std::size_t k = 0; k < slices.size(); ++k) {
    char key[64];
    std::snprintf(key, sizeof key, "slice %a ", slices[k]->theta);
    const auto pts = cached_points(*world, key + params, built_ms,
                                   [&] { return snapped(slice_points(s, *slices[k], o.margin, o, x, r)); });
    extra.insert(extra.end(), pts->begin(), pts->end());
  }
  if (x.workspace_gvd) {
    const auto pts = cached_points(*world, "workspace " + params, built_ms, [&] {
      EpRegion region{s.bounds, {}};
      for (const Obstacle& ob : s.obstacles) region.obstacles.push_back(ob.polygon);
      return snapped(gvd_points(region, o.margin, o.sample_min * r, o.sample_max * r));
    });
    extra.insert(extra.end(), pts->begin(), pts->end());
  }
  std::sort(extra.begin(), extra.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  std::vector<Vec2> points{s.start.position()};
  std::size_t goal_point = 0;
  if (!(s.goal.position() == s.start.position())) {
    goal_point = 1;
    points.push_back(s.goal.position());
  }
  for (const Vec2& p : extra) {
    if (!(p == s.start.position()) && !(p == s.goal.position())) points.push_back(p);
  }

  std::shared_ptr<const VisibilityRoadmap> bound;
  if (inner_radius(s.robot) >= 0) {
    bound = world->lower_bound.get(true, [&] {
      const auto tb = Clock::now();
      auto made = lower_bound_roadmap(s, o.margin);
      built_ms += ms_since(tb);
      return made;
    });
  }
  const GoalDistance to_go(bound, s.goal.position());
  const Se2Graph graph(sweeper, circle, slices, points, goal_point, need, w, o.neighbours, o.node_neighbours, to_go);
  const std::size_t start_node = graph.node(0, 0), goal_node = graph.node(goal_point, circle.goal_slice);
  // Separated from the goal whatever the orientation: no search needed.
  const SearchResult res =
      graph.to_go(start_node) < kInf ? search(graph, start_node, goal_node, o.search) : SearchResult{};
  roadmap_ms += graph.roadmap_ms();
  plan.stats.nodes = graph.nodes_built();
  plan.stats.edges = graph.edges_built();
  plan.stats.expanded = res.expanded;
  if (!res.found) {
    plan.status = PlanStatus::no_path;
    plan.message = "no sequence of translations and in-place rotations over " + std::to_string(o.theta_slices) +
                   " orientations joins the start to the goal";
    return finish(std::move(plan));
  }

  // The node path as waypoints: translations within a slice, rotations between slices
  // through every elementary turn (merged afterwards).
  std::vector<Pose> wps{s.start};
  std::vector<Motion> motions;
  const std::size_t S = circle.slices();
  for (std::size_t k = 1; k < res.path.size(); ++k) {
    const std::size_t a = res.path[k - 1], b = res.path[k];
    const std::size_t sa = graph.slice_of(a), sb = graph.slice_of(b);
    const Vec2 pb = graph.position(b);
    if (sa == sb) {
      append(wps, motions, {pb.x, pb.y, graph.theta_of(b)}, Motion::translate);
      continue;
    }
    // A rotation at a point: forward over gap sa or backward over gap sb (the cheaper
    // free one when both lead there, as with two slices).
    const std::size_t i = graph.point_of(a);
    const bool fwd_ok = (sa + 1) % S == sb && graph.gap_free(i, sa);
    const bool back_ok = (sb + 1) % S == sa && graph.gap_free(i, sb);
    const bool forward = fwd_ok && (!back_ok || circle.gap_turn[sa] <= circle.gap_turn[sb]);
    std::vector<std::size_t> bp = circle.gap_points(forward ? sa : sb);
    if (!forward) std::reverse(bp.begin(), bp.end());
    for (std::size_t m = 1; m < bp.size(); ++m) append(wps, motions, {pb.x, pb.y, circle.theta[bp[m]]}, Motion::rotate);
  }
  merge_rotations(s, o.margin, wps, motions);
  if (motions.empty()) {
    wps.push_back(wps.back());
    motions.push_back(Motion::translate);
  }
  wps.back().theta = s.goal.theta;  // the same heading as the goal slice's, exactly the goal's value

  plan.status = PlanStatus::found;
  plan.waypoints = std::move(wps);
  plan.motions = std::move(motions);
  plan.length = motion_cost(plan.waypoints, plan.motions, w);
  plan.min_clearance = motion_clearance(s, plan.waypoints, plan.motions);
  const bool single_slice = std::find(plan.motions.begin(), plan.motions.end(), Motion::rotate) == plan.motions.end();
  if (o.alternatives > 0 && single_slice && circle.goal_slice == 0) {
    const CsoSpace space(s, s.start.theta, o.margin);
    const CsoQueryResult q = space.query(s.start.position(), s.goal.position(), o.search, o.alternatives);
    for (const auto& route : q.alternatives) {
      std::vector<Pose> poses;
      for (const Vec2& p : route) poses.push_back({p.x, p.y, s.start.theta});
      plan.alternatives.push_back(std::move(poses));
    }
  }
  return finish(std::move(plan));
}

}  // namespace freeway::planner
