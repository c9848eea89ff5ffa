#include "freeway/planner/cso.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/planner/minkowski.hpp"
#include "freeway/planner/se2.hpp"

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

std::vector<Polygon> pieces_of(const Polygon& polygon, const std::vector<Polygon>& pieces) {
  if (!pieces.empty()) return pieces;
  if (polygon.size() < 3) return {};
  return convex_decomposition(normalize(polygon));
}

struct CacheKey {
  Box bounds;
  Polygon robot;
  std::vector<Polygon> obstacles;
  double theta = 0, margin = 0;
  bool operator==(const CacheKey&) const = default;
};

CacheKey key_of(const Scenario& s, double theta, double margin) {
  CacheKey k{s.bounds, s.robot.polygon, {}, theta, margin};
  k.obstacles.reserve(s.obstacles.size());
  for (const Obstacle& o : s.obstacles) k.obstacles.push_back(o.polygon);
  return k;
}

std::mutex cache_mutex;
std::shared_ptr<const CsoSpace> cached_space;
CacheKey cached_key;

std::shared_ptr<const CsoSpace> space_for(const Scenario& s, double theta, double margin) {
  CacheKey key = key_of(s, theta, margin);
  {
    std::lock_guard<std::mutex> lock(cache_mutex);
    if (cached_space && cached_key == key) return cached_space;
  }
  auto space = std::make_shared<const CsoSpace>(s, theta, margin);
  std::lock_guard<std::mutex> lock(cache_mutex);
  cached_space = space;
  cached_key = std::move(key);
  return space;
}

/// The region and roadmap, with the time both took (milliseconds) written to `ms`.
VisibilityRoadmap timed_roadmap(const Scenario& s, double theta, double margin, double& ms) {
  const auto t0 = Clock::now();
  VisibilityRoadmap r(c_obstacle_region(s, theta, margin));
  ms = ms_since(t0);
  return r;
}

}  // namespace detail

CsoSpace::CsoSpace(const Scenario& scenario, double theta, double margin)
    : theta_(theta), margin_(margin), roadmap_(detail::timed_roadmap(scenario, theta, margin, preprocess_ms_)) {}

CsoQueryResult CsoSpace::query(Vec2 start, Vec2 goal, SearchAlgorithm algorithm, std::size_t alternatives) const {
  return run_query(start, goal, algorithm, alternatives, true);
}

CsoQueryResult CsoSpace::query_all_connections(Vec2 start, Vec2 goal, SearchAlgorithm algorithm) const {
  return run_query(start, goal, algorithm, 0, false);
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

std::optional<double> path_clearance(const Scenario& s, const std::vector<Pose>& wps) {
  if (wps.empty()) return std::nullopt;
  struct Piece {
    Polygon poly;
    Box box;
  };
  std::vector<Piece> obstacles;
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& p : detail::pieces_of(o.polygon, o.pieces)) obstacles.push_back({p, bounding_box(p)});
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
  const std::vector<Polygon> robot = s.robot.is_point() ? std::vector<Polygon>{Polygon{{Vec2{0, 0}}}}
                                                        : detail::pieces_of(s.robot.polygon, s.robot.pieces);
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

Plan CsoPlanner::plan(const Scenario& s, const ParamMap& options) {
  Plan plan;
  plan.scenario = s.name;
  plan.method = "cso";
  const std::string search_name = param_string(options, "search", "astar");
  const SearchAlgorithm algorithm = parse_search(search_name).value_or(SearchAlgorithm::astar);
  plan.search = std::string(to_string(algorithm));
  const double margin = std::max(0.0, param_number(options, "margin", 0.0));
  const double alt = param_number(options, "alternatives", 0.0);
  const std::size_t alternatives = alt > 0 ? static_cast<std::size_t>(alt) : 0;
  const bool geometry = param_bool(options, "geometry", false);
  plan.margin = margin;
  const double theta = s.start.theta;
  if (param_bool(options, "rotation", true)) {
    Se2Options o;
    o.margin = margin;
    o.theta_slices = static_cast<std::size_t>(std::max(1.0, param_number(options, "theta_slices", 32.0)));
    o.rotation_weight = param_number(options, "rotation_weight", -1.0);
    o.search = algorithm;
    o.alternatives = alternatives;
    o.geometry = geometry;
    return plan_se2(s, o);
  }

  // Translation only: the goal orientation must be the start's.
  if (std::remainder(s.goal.theta - theta, 2.0 * M_PI) != 0.0) {
    const auto t0 = detail::Clock::now();
    const std::shared_ptr<const CsoSpace> space = detail::space_for(s, theta, margin);
    plan.stats.preprocess_ms = space->preprocess_ms();
    if (!space->region().is_free(s.start.position())) {
      plan.status = PlanStatus::invalid_start;
      plan.message = "the robot at the start overlaps an obstacle or leaves the world bounds";
    } else if (!c_obstacle_region(s, s.goal.theta, margin).is_free(s.goal.position())) {
      plan.status = PlanStatus::invalid_goal;
      plan.message = "the robot at the goal overlaps an obstacle or leaves the world bounds";
    } else {
      plan.status = PlanStatus::no_path;
      plan.message =
          "the goal orientation differs from the start's and translation alone cannot turn the robot "
          "(rotation is off)";
    }
    plan.stats.query_ms = detail::ms_since(t0);
    return plan;
  }

  const std::shared_ptr<const CsoSpace> space = detail::space_for(s, theta, margin);
  const CsoQueryResult q = space->query(s.start.position(), s.goal.position(), algorithm, alternatives);
  plan.status = q.status;
  plan.stats.preprocess_ms = space->preprocess_ms();
  plan.stats.query_ms = q.query_ms;
  plan.stats.nodes = space->roadmap().node_count();
  plan.stats.edges = space->roadmap().edge_count();
  plan.stats.expanded = q.expanded;
  switch (q.status) {
    case PlanStatus::invalid_start:
      plan.message = "the robot at the start overlaps an obstacle or leaves the world bounds";
      break;
    case PlanStatus::invalid_goal:
      plan.message = "the robot at the goal overlaps an obstacle or leaves the world bounds";
      break;
    case PlanStatus::no_path:
      plan.message = "the goal cannot be reached from the start at this orientation";
      break;
    default:
      break;
  }
  if (q.status == PlanStatus::found) {
    for (const Vec2& p : q.path) plan.waypoints.push_back({p.x, p.y, theta});
    plan.motions.assign(plan.waypoints.size() - 1, Motion::translate);
    plan.length = path_length(plan.waypoints);
    plan.min_clearance = path_clearance(s, plan.waypoints);
    for (const auto& route : q.alternatives) {
      std::vector<Pose> poses;
      for (const Vec2& p : route) poses.push_back({p.x, p.y, theta});
      plan.alternatives.push_back(std::move(poses));
    }
    plan.waypoints.back().theta = s.goal.theta;  // the same heading, as the goal writes it
  }
  if (geometry) {
    PlanGeometry g;
    g.cso = space->region().rings;
    g.roadmap = space->roadmap().edge_segments();
    g.roadmap.insert(g.roadmap.end(), q.connections.begin(), q.connections.end());
    plan.geometry = std::move(g);
  }
  return plan;
}

PlannerInfo cso_planner_info() {
  PlannerInfo info;
  info.name = "cso";
  info.summary =
      "C-obstacles (Minkowski sums with the reflected robot) and exact shortest paths on the "
      "reduced visibility graph; with rotation, K orientation slices joined by checked rotations in place";
  info.params = declared_params(
      info.name, {"search", "margin", "alternatives", "geometry", "rotation", "theta_slices", "rotation_weight"});
  info.make = [] { return std::make_unique<CsoPlanner>(); };
  return info;
}

}  // namespace freeway::planner
