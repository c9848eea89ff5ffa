#include "freeway/planner/cso/space.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include "freeway/core/distance.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/space_cache.hpp"

namespace freeway::planner {
namespace detail {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The roadmap graph plus a start and a goal node (ids n and n + 1) and their edges,
/// presented through the search family's graph interface without copying the roadmap
/// and without per-node arrays: a roadmap node finds its edge to the start or goal by
/// binary search in their connection lists (sorted by node, as connections() returns).
class QueryGraph {
 public:
  using Connections = std::vector<std::pair<std::size_t, double>>;
  QueryGraph(const AdjacencyGraph& base, Vec2 start, Vec2 goal, const Connections& from_start,
             const Connections& from_goal)
      : base_(base),
        n_(base.node_count()),
        start_(start),
        goal_(goal),
        from_start_(from_start),
        from_goal_(from_goal) {}
  void connect_direct(double w) { direct_ = w; }

  std::size_t node_count() const { return n_ + 2; }
  Vec2 position(std::size_t u) const { return u < n_ ? base_.position(u) : (u == n_ ? start_ : goal_); }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    if (u < n_) {
      base_.for_each_neighbor(u, f);
      if (const double w = find(from_start_, u); w >= 0) f(n_, w);
      if (const double w = find(from_goal_, u); w >= 0) f(n_ + 1, w);
      return;
    }
    const auto& list = u == n_ ? from_start_ : from_goal_;
    for (const auto& [v, w] : list) f(v, w);
    if (direct_ >= 0) f(u == n_ ? n_ + 1 : n_, direct_);
  }
  double heuristic(std::size_t u, std::size_t goal) const { return distance(position(u), position(goal)); }

  /// An explicit copy (for Yen's k shortest paths, which needs an AdjacencyGraph).
  AdjacencyGraph materialise() const {
    AdjacencyGraph g = base_;
    g.add_node(start_);
    g.add_node(goal_);
    for (const auto& [v, w] : from_start_) g.add_edge(n_, v, w);
    for (const auto& [v, w] : from_goal_) g.add_edge(n_ + 1, v, w);
    if (direct_ >= 0) g.add_edge(n_, n_ + 1, direct_);
    return g;
  }

 private:
  /// The length of u's entry in a connection list, or -1.
  static double find(const Connections& list, std::size_t u) {
    const auto it =
        std::lower_bound(list.begin(), list.end(), u,
                         [](const std::pair<std::size_t, double>& e, std::size_t v) { return e.first < v; });
    return it != list.end() && it->first == u ? it->second : -1.0;
  }

  const AdjacencyGraph& base_;
  std::size_t n_;
  Vec2 start_, goal_;
  const Connections& from_start_;
  const Connections& from_goal_;
  double direct_ = -1.0;
};

double polyline_length(const std::vector<Vec2>& p) {
  double L = 0;
  for (std::size_t i = 1; i < p.size(); ++i) L += distance(p[i - 1], p[i]);
  return L;
}

double point_polyline_distance(Vec2 q, const std::vector<Vec2>& p) {
  if (p.size() == 1) return distance(q, p[0]);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < p.size(); ++i) best = std::min(best, point_segment_distance(q, p[i - 1], p[i]).distance);
  return best;
}

/// Hausdorff distance between two polylines, from their vertices and 8 samples per segment.
double hausdorff(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  auto directed = [](const std::vector<Vec2>& x, const std::vector<Vec2>& y) {
    double h = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      h = std::max(h, point_polyline_distance(x[i], y));
      if (i + 1 < x.size()) {
        for (int k = 1; k < 8; ++k) h = std::max(h, point_polyline_distance(x[i] + (x[i + 1] - x[i]) * (k / 8.0), y));
      }
    }
    return h;
  };
  return std::max(directed(a, b), directed(b, a));
}

/// Node path -> points, dropping repeats from zero-length connections.
std::vector<Vec2> points_of(const QueryGraph& g, const std::vector<std::size_t>& nodes) {
  std::vector<Vec2> pts;
  for (std::size_t u : nodes) {
    const Vec2 p = g.position(u);
    if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
  }
  if (pts.size() == 1) pts.push_back(pts[0]);
  return pts;
}

/// The region and roadmap, with the time both took (milliseconds) written to `ms`.
VisibilityRoadmap timed_roadmap(const Scenario& s, double theta, double margin, double& ms) {
  const auto t0 = Clock::now();
  VisibilityRoadmap r(c_obstacle_region(s, theta, margin));
  r.prepare_shortest_paths();  // part of a space's preprocessing: its queries use them
  ms = ms_since(t0);
  return r;
}

}  // namespace detail

CsoSpace::CsoSpace(const Scenario& scenario, double theta, double margin)
    : theta_(theta), margin_(margin), roadmap_(detail::timed_roadmap(scenario, theta, margin, preprocess_ms_)) {}

CsoQueryResult CsoSpace::query(Vec2 start, Vec2 goal, SearchAlgorithm algorithm, std::size_t alternatives) const {
  return run_query(start, goal, algorithm, alternatives, true);
}

CsoQueryResult query_all_connections(const CsoSpace& space, Vec2 start, Vec2 goal, SearchAlgorithm algorithm) {
  return detail::CsoSpaceTesting::query_all_connections(space, start, goal, algorithm);
}

CsoQueryResult detail::CsoSpaceTesting::query_all_connections(const CsoSpace& space, Vec2 start, Vec2 goal,
                                                              SearchAlgorithm algorithm) {
  return space.run_query(start, goal, algorithm, 0, false);
}

CsoQueryResult CsoSpace::run_query(Vec2 start, Vec2 goal, SearchAlgorithm algorithm, std::size_t alternatives,
                                   bool point_to_point) const {
  const auto t0 = detail::Clock::now();
  CsoQueryResult out;
  if (!roadmap_.is_free(start)) {
    out.status = PlanStatus::invalid_start;
    out.query_ms = detail::ms_since(t0);
    return out;
  }
  if (!roadmap_.is_free(goal)) {
    out.status = PlanStatus::invalid_goal;
    out.query_ms = detail::ms_since(t0);
    return out;
  }
  if (start == goal) {
    out.status = PlanStatus::found;
    out.path = {start, goal};
    out.query_ms = detail::ms_since(t0);
    return out;
  }
  if (point_to_point && alternatives == 0 &&
      (algorithm == SearchAlgorithm::astar || algorithm == SearchAlgorithm::dijkstra)) {
    // Shortest paths: the roadmap's point-to-point search (bounded sweeps, connections
    // checked when taken).
    RoadmapPath p = roadmap_.shortest_path(start, goal, algorithm == SearchAlgorithm::astar);
    out.expanded = p.expanded;
    out.connections = std::move(p.connections);
    if (p.found) {
      out.status = PlanStatus::found;
      out.path = std::move(p.points);
      out.length = detail::polyline_length(out.path);
    } else {
      out.status = PlanStatus::no_path;
    }
    out.query_ms = detail::ms_since(t0);
    return out;
  }
  const AdjacencyGraph& base = roadmap_.graph();
  const std::size_t s = base.node_count(), t = s + 1;
  detail::QueryGraph::Connections from_start = roadmap_.connections(start), from_goal = roadmap_.connections(goal);
  detail::QueryGraph g(base, start, goal, from_start, from_goal);
  for (const auto& [u, w] : from_start) out.connections.emplace_back(start, base.position(u));
  for (const auto& [u, w] : from_goal) out.connections.emplace_back(goal, base.position(u));
  if (roadmap_.segment_free(start, goal)) {
    g.connect_direct(distance(start, goal));
    out.connections.emplace_back(start, goal);
  }
  thread_local SearchWorkspace workspace;
  const SearchResult r = search(g, s, t, algorithm, workspace);
  out.expanded = r.expanded;
  if (!r.found) {
    out.status = PlanStatus::no_path;
    out.query_ms = detail::ms_since(t0);
    return out;
  }
  out.status = PlanStatus::found;
  out.path = detail::points_of(g, r.path);
  out.length = detail::polyline_length(out.path);
  if (alternatives > 0) {
    const AdjacencyGraph full = g.materialise();
    const std::size_t k = std::min<std::size_t>(4 * (alternatives + 1) + 8, 64);
    const std::vector<SearchResult> routes = k_shortest_paths(full, s, t, k);
    auto rings_of = [&](const std::vector<std::size_t>& nodes) {
      std::vector<std::size_t> seq;
      for (std::size_t u : nodes) {
        if (u >= s) continue;
        const std::size_t ring = roadmap_.node_ring(u);
        if (seq.empty() || seq.back() != ring) seq.push_back(ring);
      }
      return seq;
    };
    // The kept routes: the main path first (whatever algorithm found it).
    std::vector<std::vector<Vec2>> kept{out.path};
    std::vector<std::vector<std::size_t>> kept_rings{rings_of(r.path)};
    const double L = std::max(out.length, 1e-12);
    for (const SearchResult& route : routes) {
      if (out.alternatives.size() >= alternatives) break;
      std::vector<Vec2> pts = detail::points_of(g, route.path);
      const std::vector<std::size_t> rs = rings_of(route.path);
      bool duplicate = false;
      for (std::size_t i = 0; i < kept.size() && !duplicate; ++i) {
        const double h = detail::hausdorff(pts, kept[i]);
        duplicate = h < (rs == kept_rings[i] ? 0.05 : 0.01) * L;
      }
      if (duplicate) continue;
      kept.push_back(pts);
      kept_rings.push_back(rs);
      out.alternatives.push_back(std::move(pts));
    }
  }
  out.query_ms = detail::ms_since(t0);
  return out;
}

namespace {

struct SpaceKey {
  Box bounds;
  Polygon robot;
  std::vector<Polygon> obstacles;
  double theta = 0, margin = 0;
  bool operator==(const SpaceKey&) const = default;
};

SpaceCache<SpaceKey, const CsoSpace> space_cache;

}  // namespace

std::shared_ptr<const CsoSpace> shared_space(const Scenario& s, double theta, double margin) {
  SpaceKey k{s.bounds, s.robot.polygon, {}, theta, margin};
  k.obstacles.reserve(s.obstacles.size());
  for (const Obstacle& o : s.obstacles) k.obstacles.push_back(o.polygon);
  return space_cache.get(k, [&] { return std::make_shared<const CsoSpace>(s, theta, margin); });
}

}  // namespace freeway::planner
