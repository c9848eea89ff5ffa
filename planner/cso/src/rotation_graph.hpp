#pragma once
// The rotation mode's search graph: per slice its roadmap nodes and rotation points,
// joined by free segments and checked rotations, with an orientation-free lower bound.
// Private to cso/src/rotation_slices.cpp, the one file that includes it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/space_cache.hpp"
#include "freeway/planner/cspace/voronoi.hpp"
#include "rotation_world.hpp"

namespace freeway::planner {
namespace {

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

/// Points of a fixed set in square cells of a given side (at most 2048 a side): the
/// points of the cell of p and of the eight round it, so every point within `side` of p
/// and possibly others.
class NearCells {
 public:
  NearCells(const std::vector<Vec2>& pts, double side) {
    if (pts.empty()) return;
    box_ = {pts[0], pts[0]};
    for (const Vec2& p : pts) {
      box_.min = {std::min(box_.min.x, p.x), std::min(box_.min.y, p.y)};
      box_.max = {std::max(box_.max.x, p.x), std::max(box_.max.y, p.y)};
    }
    side_ = std::max({side, box_.width() / 2048.0, box_.height() / 2048.0, 1e-9});
    nx_ = static_cast<long>(box_.width() / side_) + 1;
    ny_ = static_cast<long>(box_.height() / side_) + 1;
    begin_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    for (const Vec2& p : pts) ++begin_[cell(p) + 1];
    for (std::size_t k = 1; k < begin_.size(); ++k) begin_[k] += begin_[k - 1];
    points_.resize(pts.size());
    std::vector<std::uint32_t> next(begin_.begin(), begin_.end() - 1);
    for (std::size_t i = 0; i < pts.size(); ++i) points_[next[cell(pts[i])]++] = static_cast<std::uint32_t>(i);
  }

  /// Calls f(i) for the points of the 3 x 3 cells round p's, by cell and index.
  template <class F>
  void around(Vec2 p, F&& f) const {
    if (points_.empty()) return;
    const long cx = coord(p.x - box_.min.x, nx_), cy = coord(p.y - box_.min.y, ny_);
    for (long y = std::max(cy - 1, 0L); y <= std::min(cy + 1, ny_ - 1); ++y) {
      for (long x = std::max(cx - 1, 0L); x <= std::min(cx + 1, nx_ - 1); ++x) {
        const std::size_t c = static_cast<std::size_t>(y * nx_ + x);
        for (std::uint32_t k = begin_[c]; k < begin_[c + 1]; ++k) f(points_[k]);
      }
    }
  }

 private:
  long coord(double v, long n) const { return std::clamp<long>(static_cast<long>(std::floor(v / side_)), 0, n - 1); }
  std::size_t cell(Vec2 p) const {
    return static_cast<std::size_t>(coord(p.y - box_.min.y, ny_) * nx_ + coord(p.x - box_.min.x, nx_));
  }

  Box box_;
  double side_ = 1;
  long nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> begin_, points_;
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
///
/// Two bounds: operator() (the way round, from the point's own sweep) and near_node(),
/// a cheaper and looser one for the slices' roadmap nodes. A slice's node sits at a
/// corner of its C-obstacles, which contain the lower-bound roadmap's grown obstacles,
/// so the bound's own nodes at the same corner lie a few centimetres away. When the
/// segment from p to such a node q is free, the way from q runs through p at worst:
/// bound(q) <= |q p| + bound(p), so bound(q) - |p q| bounds p's way from below. bound(q)
/// is q's own operator() (not the roadmap distance d(q), which is that of paths
/// reaching q tangent to its corner, and may be longer from q itself), made once per
/// node of the lower-bound roadmap and kept, where the slices' nodes at that corner,
/// one per slice, each needed a sweep of their own. The bound is admissible, not
/// consistent (the nodes it uses change from point to point); the search reopens a
/// node reached again more cheaply, so plans stay shortest. One plan's, in one thread
/// (near_node() keeps what it made).
class GoalDistance {
 public:
  /// The lower-bound nodes near_node() tries: the nearest within the cells round the
  /// point (NearCells), each by a segment test. 1, 2 and 8 gave the same times within
  /// 3 % on the 16room_000 route of docs/performance.md.
  static constexpr std::size_t kNearNodes = 4;

  /// The bounds of operator()'s sweeps before the unbounded one, times the straight-line
  /// distance. On the 4 m bar's map case of bench_se2_scale, 89 % of the points need only
  /// the first; 1.1 took 40 % longer, 1.5 alone or 2 alone 5-15 % longer.
  static constexpr double kFirstBound = 1.25, kSecondBound = 1.6;

  /// every_connection: one unbounded sweep per point (the baseline of the bounded ones).
  /// near_nodes: at_node() is near_node(), else operator() (its baseline). reach: the
  /// side of near_node()'s cells, about as far as the slices' nodes lie from the
  /// lower-bound nodes at their corner (the robot's radius and the margin).
  GoalDistance(std::shared_ptr<const VisibilityRoadmap> roadmap, Vec2 goal, double reach, bool every_connection = false,
               bool near_nodes = true)
      : roadmap_(std::move(roadmap)), goal_(goal), every_connection_(every_connection), near_nodes_(near_nodes) {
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
    node_pos_.reserve(g.node_count());
    for (std::size_t u = 0; u < g.node_count(); ++u) node_pos_.push_back(g.position(u));
    near_ = std::make_unique<NearCells>(node_pos_, reach);
    node_bound_.assign(g.node_count(), std::numeric_limits<double>::quiet_NaN());
  }

  /// A lower bound of the length of any free path from p to the goal: the straight line,
  /// or the way round the grown obstacles; +infinity when they separate p from the goal.
  ///
  /// The way round is the least |p u| + d(u) over p's connections u, d(u) >= |u goal|
  /// being u's roadmap distance to the goal. It is looked for first among the
  /// connections with |p u| + |u goal| <= B = kFirstBound |p goal| (a small sweep, the
  /// ellipse round p and the goal); when the least there is below B it is the least of
  /// all, as every other connection gives more than B. Otherwise with kSecondBound, then
  /// among every connection. Either way the value is that of all connections. The
  /// sweep's candidates are tested exactly by increasing |p u| + d(u) until one passes
  /// (VisibilityRoadmap::least_connection), not each of them.
  double operator()(Vec2 p) const {
    const double straight = distance(p, goal_);
    if (!roadmap_ || !roadmap_->is_free(p)) return straight;
    return way_round(p, straight);
  }

  /// A lower bound of the same, no more than operator(): the largest bound(q) - |p q|
  /// over the kNearNodes lower-bound nodes q nearest to p that p sees and that are not
  /// separated from the goal (see the class), and at least the straight line;
  /// operator() when there is no such node.
  double near_node(Vec2 p) const {
    const double straight = distance(p, goal_);
    if (!roadmap_ || !roadmap_->is_free(p)) return straight;
    if (roadmap_->segment_free(p, goal_)) return straight;
    nearest_.clear();
    near_->around(p, [&](std::uint32_t q) { nearest_.emplace_back(norm2(node_pos_[q] - p), q); });
    const std::size_t m = std::min(kNearNodes, nearest_.size());
    std::partial_sort(nearest_.begin(), nearest_.begin() + static_cast<std::ptrdiff_t>(m), nearest_.end());
    double best = -kInf;
    for (std::size_t i = 0; i < m; ++i) {
      const std::uint32_t q = nearest_[i].second;
      const Vec2 at = node_pos_[q];
      double& bound_q = node_bound_[q];
      if (std::isnan(bound_q)) bound_q = way_round(at, distance(at, goal_));
      // A node separated from the goal is left out: operator() does not call every
      // point it sees separated (one with no connection gets the straight line).
      const double value = bound_q - distance(p, at);
      if (value > best && value < kInf && roadmap_->segment_free(p, at)) best = value;
    }
    return best > -kInf ? std::max(best, straight) : way_round(p, straight);
  }

  /// The bound at a slice's roadmap node.
  double at_node(Vec2 p) const { return near_nodes_ ? near_node(p) : (*this)(p); }

 private:
  /// operator() at the free point p, `straight` from the goal.
  double way_round(Vec2 p, double straight) const {
    if (roadmap_->segment_free(p, goal_)) return straight;
    if (every_connection_) {
      const auto links = roadmap_->connections(p);
      double best = kInf;
      for (const auto& [u, len] : links) best = std::min(best, len + dist_[u]);
      return links.empty() ? straight : std::max(best, straight);  // empty: at a pinch, say: no bound
    }
    for (const double bound : {kFirstBound * straight, kSecondBound * straight, kInf}) {
      const auto [u, best] = roadmap_->least_connection(p, goal_, bound, dist_);
      if (bound == kInf) return u == static_cast<std::size_t>(-1) ? straight : std::max(best, straight);
      // 1e-9: the sweep's slack and the rounding of d(u) against |u goal|.
      if (best < bound * (1 - 1e-9)) return std::max(best, straight);
    }
    return straight;  // not reached
  }

  std::shared_ptr<const VisibilityRoadmap> roadmap_;
  Vec2 goal_;
  bool every_connection_, near_nodes_;
  std::vector<double> dist_;
  std::vector<Vec2> node_pos_;
  std::unique_ptr<NearCells> near_;  ///< over node_pos_
  mutable std::vector<std::pair<double, std::uint32_t>> nearest_;
  mutable std::vector<double> node_bound_;  ///< operator() at each node, NaN until made
};

// ---------------------------------------------------------------------------------------
// The combined graph: per slice its roadmap nodes, then every rotation point in every
// slice. Slices are connected on first use.

class Se2Graph {
 public:
  Se2Graph(const Sweeper& sweeper, const Circle& circle, std::vector<std::shared_ptr<SliceData>> slices,
           std::vector<Vec2> points, std::size_t goal_point, double need, double weight, std::size_t neighbours,
           std::size_t node_neighbours, const GoalDistance& to_go, bool lazy = true,
           std::function<std::shared_ptr<SliceData>(std::size_t)> make_slice = {})
      : lazy_(lazy),
        make_slice_(std::move(make_slice)),
        sweeper_(sweeper),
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
    // A slice not built yet (made by make_slice when the search reaches it) reserves
    // twice as many ids as the largest region built, plus 64.
    const std::size_t S = slices_.size();
    roadmaps_.resize(S);
    std::size_t most = 0;
    for (const auto& slice : slices_) {
      if (slice) most = std::max(most, slice->region.vertex_count());
    }
    reserved_.resize(S);
    for (std::size_t s = 0; s < S; ++s) {
      rbase_.push_back(total_);
      reserved_[s] = slices_[s] ? slices_[s]->region.vertex_count() : 2 * most + 64;
      total_ += reserved_[s];
    }
    cbase_ = total_;
    expanded_.assign(cbase_, 0);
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
    if (lazy_) {
      rev_near_.resize(points_.size());
      for (std::size_t i = 0; i < points_.size(); ++i) {
        for (std::size_t j : near_[i]) rev_near_[j].push_back(static_cast<std::uint32_t>(i));
      }
      lazy_slices_.resize(S);
      done_.assign(total_, 0);
    }
  }

  // The search family's graph interface.
  std::size_t node_count() const { return total_; }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    const std::size_t s = slice_of(u);
    if (lazy_) {
      prepare(s);
      edges_of(u, s);
    } else {
      ensure(s);
    }
    // Nodes the lower bound separates from the goal lead nowhere and are left out.
    auto g = [&](std::size_t v, double w) {
      if (to_go(v) < kInf) f(v, w);
    };
    if (u < cbase_) {
      const std::size_t base = rbase_[s];
      thread_local std::vector<std::pair<std::size_t, double>> arcs;
      roadmaps_[s]->edges(u - base, arcs);
      if (!expanded_[u]) {
        // Each roadmap edge the search met once, whatever earlier plans swept.
        expanded_[u] = 1;
        for (const auto& [v, w] : arcs) roadmap_edges_ += !expanded_[v + base];
      }
      for (const auto& [v, w] : arcs) g(v + base, w);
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
  /// rotation point (the same in every slice, from its own sweep) and per roadmap node
  /// (GoalDistance::at_node). The rotation points keep the tighter bound: the search
  /// reaches another slice through them, and on AR0011SR's map case the looser one there
  /// had it reach twice as many slices' nodes (51.7 k against 110.6 k) in twice the time.
  double to_go(std::size_t u) const {
    if (u >= cbase_) {
      double& h = point_h_[point_of(u)];
      if (std::isnan(h)) h = to_go_(position(u));
      return h;
    }
    double& h = node_h_[u];
    if (std::isnan(h)) h = to_go_.at_node(position(u));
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
    return roadmaps_[s]->position(u - rbase_[s]);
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

  /// Edges met: the roadmap edges of the roadmap nodes expanded, those joining rotation
  /// points and rotations.
  std::size_t edges_built() const { return roadmap_edges_ + added_edges_ + rotation_edges_; }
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

  /// The first time slice s is reached: its region (if not built yet) and roadmap. False
  /// when it was reached before.
  bool reach(std::size_t s) const {
    if (ready_[s]) return false;
    ready_[s] = 1;
    if (!slices_[s]) slices_[s] = make_slice_(s);
    roadmaps_[s] = roadmap_of(*slices_[s], roadmap_ms_);
    if (roadmaps_[s]->node_count() > reserved_[s]) {
      throw std::logic_error("SE(2) planner: a roadmap has more nodes than its slice reserved ids");
    }
    return true;
  }

  /// Joins the rotation points of slice s that are free there and can rotate to a
  /// neighbouring slice (and the start and goal in their own slices) to the roadmap and
  /// to each other.
  void ensure(std::size_t s) const {
    if (!reach(s)) return;
    const LazyVisibilityRoadmap& roadmap = *roadmaps_[s];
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
    std::vector<Vec2> node_pos(roadmap.node_count());
    for (std::size_t u = 0; u < node_pos.size(); ++u) node_pos[u] = roadmap.position(u);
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

  // ---- Built on demand: the same graph as ensure() builds, one node's edges at a time. ----

  struct LazySlice {
    std::vector<std::int8_t> active;                        ///< per point: -1 not yet known, 0, 1
    std::vector<std::vector<std::uint32_t>> chosen;         ///< per roadmap node: points choosing it
    std::vector<std::vector<std::uint32_t>> nearest_nodes;  ///< per point: its nearest roadmap nodes
    /// Per roadmap node: the start's and goal's tangent connections to it (point, length).
    std::vector<std::vector<std::pair<std::size_t, double>>> tangent;
    std::vector<std::vector<std::pair<std::size_t, double>>> special_links;  ///< per special: its connections
  };

  bool special(std::size_t i) const { return i == 0 || i == goal_point_; }

  /// The roadmap of slice s, its free test, every point's nearest roadmap nodes and the
  /// start's and goal's tangent connections.
  void prepare(std::size_t s) const {
    if (!reach(s)) return;
    LazySlice& L = lazy_slices_[s];
    L.active.assign(points_.size(), -1);
    const std::size_t n = roadmaps_[s]->node_count();
    std::vector<Vec2> node_pos(n);
    for (std::size_t u = 0; u < n; ++u) node_pos[u] = roadmaps_[s]->position(u);
    const NearestGrid near_nodes(node_pos);
    L.chosen.assign(n, {});
    L.nearest_nodes.assign(points_.size(), {});
    std::vector<std::size_t> found;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (special(i)) continue;
      near_nodes.nearest(points_[i], node_neighbours_, static_cast<std::size_t>(-1), found);
      for (std::size_t u : found) {
        L.nearest_nodes[i].push_back(static_cast<std::uint32_t>(u));
        L.chosen[u].push_back(static_cast<std::uint32_t>(i));
      }
    }
    L.tangent.assign(n, {});
    L.special_links.assign(2, {});
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t i = k == 0 ? 0 : goal_point_;
      if ((k == 1 && goal_point_ == 0) || !active(i, s)) continue;
      L.special_links[k] = roadmaps_[s]->connections(points_[i]);
      for (const auto& [u, len] : L.special_links[k]) L.tangent[u].emplace_back(i, len);
    }
  }

  /// Whether point i is a node of slice s: free there and able to rotate to a
  /// neighbouring slice, or the start or goal in its own slice (as ensure()).
  bool active(std::size_t i, std::size_t s) const {
    std::int8_t& a = lazy_slices_[s].active[i];
    if (a < 0) {
      check_budget();  // a node of the combined graph examined
      const std::size_t S = slices_.size();
      a = 0;
      if (roadmaps_[s]->is_free(points_[i])) {
        const bool rotates = circle_.gaps() > 0 && (gap_free(i, (s + S - 1) % S) || gap_free(i, s));
        a = rotates || home(i, s) ? 1 : 0;
      }
    }
    return a != 0;
  }

  /// Whether plain point j takes point i among its first `neighbours` active candidates.
  bool takes(std::size_t j, std::size_t i, std::size_t s) const {
    std::size_t taken = 0;
    for (std::size_t c : near_[j]) {
      if (taken == neighbours_) return false;
      if (!active(c, s)) continue;
      if (c == i) return true;
      ++taken;
    }
    return false;
  }

  /// Fills extra_[u] with u's edges other than the roadmap's, in the order ensure() adds
  /// them: the start's and goal's tangent connections, then the other nodes by id.
  void edges_of(std::size_t u, std::size_t s) const {
    if (done_[u]) return;
    done_[u] = 1;
    const LazySlice& L = lazy_slices_[s];
    std::vector<std::size_t> others;  // node ids joined to u by a straight segment where free
    auto& out = extra_[u];
    if (u < cbase_) {
      const std::size_t ru = u - rbase_[s];
      for (const auto& [i, len] : L.tangent[ru]) out.emplace_back(node(i, s), len);
      for (std::uint32_t i : L.chosen[ru]) {
        if (active(i, s)) others.push_back(node(i, s));
      }
    } else {
      const std::size_t i = point_of(u);
      if (special(i)) {
        const auto& links = L.special_links[i == 0 ? 0 : 1];
        for (const auto& [ru, len] : links) out.emplace_back(rbase_[s] + ru, len);
        for (std::size_t b = 0; b < points_.size(); ++b) {
          if (b != i && active(b, s)) others.push_back(node(b, s));
        }
      } else {
        for (std::size_t k = 0; k < 2; ++k) {
          const std::size_t sp = k == 0 ? 0 : goal_point_;
          if ((k == 0 || goal_point_ != 0) && active(sp, s)) others.push_back(node(sp, s));
        }
        std::size_t taken = 0;
        for (std::size_t j : near_[i]) {
          if (taken == neighbours_) break;
          if (!active(j, s)) continue;
          ++taken;
          others.push_back(node(j, s));
        }
        for (std::uint32_t j : rev_near_[i]) {
          if (active(j, s) && takes(j, i, s)) others.push_back(node(j, s));
        }
        for (std::uint32_t ru : L.nearest_nodes[i]) others.push_back(rbase_[s] + ru);
      }
    }
    std::sort(others.begin(), others.end());
    others.erase(std::unique(others.begin(), others.end()), others.end());
    const LazyVisibilityRoadmap& roadmap = *roadmaps_[s];
    for (std::size_t v : others) {
      const std::size_t a = std::min(u, v), b = std::max(u, v);
      const Vec2 p = position(a), q = position(b);
      if (roadmap.segment_free(p, q)) {
        out.emplace_back(v, distance(p, q));
        ++added_edges_;
      }
    }
  }

  bool lazy_ = true;
  std::function<std::shared_ptr<SliceData>(std::size_t)> make_slice_;
  std::vector<std::size_t> reserved_;
  mutable std::vector<LazySlice> lazy_slices_;
  std::vector<std::vector<std::uint32_t>> rev_near_;
  mutable std::vector<char> done_;
  const Sweeper& sweeper_;
  const Circle& circle_;
  mutable std::vector<std::shared_ptr<SliceData>> slices_;
  mutable std::vector<std::shared_ptr<const LazyVisibilityRoadmap>> roadmaps_;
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
  mutable std::size_t added_edges_ = 0, rotation_edges_ = 0, roadmap_edges_ = 0;
  mutable std::vector<char> expanded_;  ///< per roadmap node id
};

}  // namespace
}  // namespace freeway::planner
