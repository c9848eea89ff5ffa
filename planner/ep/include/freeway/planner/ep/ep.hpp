#pragma once
/// The EP planner (`--method ep`, "freeways"): routes along the equidistant paths of the
/// free space, i.e. the generalised Voronoi diagram (GVD) of the obstacle boundaries and
/// the world walls, the locus of free points equidistant from two or more boundary
/// features. Such routes keep the robot as far from the obstacles as the free space
/// allows.
///
/// Conventions: lengths and clearances are metres, angles radians, times milliseconds.
/// The clearance R of a point is its distance to the nearest obstacle or wall. An edge of
/// the GVD is of one of three kinds, by the pair of features it is equidistant from:
/// edge–edge (a straight piece of an angle bisector, R linear along it), vertex–vertex
/// (a straight piece of a perpendicular bisector, R = d / (2 cos α)) and vertex–edge (a
/// parabolic arc with the vertex as focus and the edge's line as directrix, R = (d² + (λ −
/// l1)²) / (2d)); arcs are sampled with a bounded deviation from the true curve.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner {

/// The pair of boundary features an EP edge is equidistant from.
enum class EpType { edge_edge, vertex_vertex, vertex_edge };
/// "edge-edge", "vertex-vertex" or "vertex-edge".
std::string_view to_string(EpType t);

/// The free region an EP graph is built for: the box minus the union (non-zero fill) of
/// the polygons. Polygons may overlap, touch each other and the box, and reach outside it.
struct EpRegion {
  Box box;                         ///< m; its four sides are walls
  std::vector<Polygon> obstacles;  ///< m; any orientation, union by non-zero winding
};

/// How an EP graph is built.
struct EpBuildOptions {
  /// m, >= 0: parts of the GVD where the clearance is below this are pruned (the robot
  /// radius plus the margin for a robot that may rotate anywhere on the graph).
  double threshold = 0.0;
  /// m, > 0: largest distance between a sampled arc (its chords) and the true parabola.
  double arc_tolerance = 1e-3;
};

/// The equidistant-path graph of a free region: junctions (GVD vertices and the ends of
/// pruned edges) and edges (polylines with the clearance at every sample).
///
/// Guarantees: every sample lies on the true GVD of the region (as rounded to the
/// integer grid below) and carries its exact clearance; straight edges are exact; the
/// chords of an arc are within `arc_tolerance` of the parabola; every sample has
/// clearance >= threshold, and arcs are cut where their clearance falls to threshold +
/// arc_tolerance so that their chords also keep clearance >= threshold. Edges running
/// into a concave corner (clearance 0 there) are cut where the clearance falls to
/// max(threshold, 1e-9 * extent) instead of being dropped, so that a retraction towards
/// them still finds the graph.
///
/// Input is rounded to an integer grid (a power-of-two scale so that the region's box
/// fits in ±2^30): coordinates move by at most 2^-31 of the box's larger side.
class EpGraph {
 public:
  struct Node {
    Vec2 position;     ///< m
    double clearance;  ///< m
  };
  struct Sample {
    Vec2 point;        ///< m
    double clearance;  ///< m, exact distance to the nearest feature of the edge's pair
    double s;          ///< m, polyline length from the edge's first sample
    double integral;   ///< ∫ ds / R (dimensionless) along the true curve from the first sample
  };
  struct Edge {
    std::size_t u = 0, v = 0;  ///< end nodes: samples[first] is at u, the last sample at v
    EpType type = EpType::edge_edge;
    std::size_t first = 0;     ///< index of the first sample
    std::size_t count = 0;     ///< number of samples (>= 2)
    double length = 0;         ///< m, polyline length
    double integral = 0;       ///< ∫ ds / R over the edge (dimensionless)
    double min_clearance = 0;  ///< m, smallest clearance of the true curve (= of the samples)
  };

  EpGraph() = default;
  /// Builds the GVD of the region's boundary (obstacle union inside the box, and the box
  /// sides), keeps the parts in free space and samples them. Throws std::invalid_argument
  /// when the box is empty or options are out of range.
  EpGraph(const EpRegion& region, const EpBuildOptions& options);

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const std::vector<Sample>& samples() const { return samples_; }
  /// Ids of the edges incident to node u.
  std::pair<const std::size_t*, const std::size_t*> incident(std::size_t u) const {
    return {adjacency_.data() + offsets_[u], adjacency_.data() + offsets_[u + 1]};
  }
  /// The samples of edge e, first to last.
  std::pair<const Sample*, const Sample*> samples_of(std::size_t e) const {
    const Sample* b = samples_.data() + edges_[e].first;
    return {b, b + edges_[e].count};
  }
  /// The boundary segments the GVD was built from (m, free space to the left), after
  /// union, clipping and rounding.
  const std::vector<std::pair<Vec2, Vec2>>& sites() const { return sites_; }
  /// The edges as drawable polylines (Plan geometry).
  std::vector<EpEdge> drawable() const;
  double threshold() const { return threshold_; }
  double arc_tolerance() const { return arc_tolerance_; }
  /// m per grid unit of the integer input (a power of two).
  double unit() const { return unit_; }

 private:
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::vector<Sample> samples_;
  std::vector<std::size_t> offsets_{0};
  std::vector<std::size_t> adjacency_;
  std::vector<std::pair<Vec2, Vec2>> sites_;
  double threshold_ = 0, arc_tolerance_ = 1e-3, unit_ = 1;
  friend struct EpGraphBuilder;
};

/// How the robot is treated: `rotate_anywhere` builds the GVD of the obstacles for the
/// reference point and prunes below robot radius + margin, so the robot may turn anywhere
/// on the graph; `fixed` builds the GVD of the C-obstacles at the start orientation
/// (cspace.hpp, grown by the reflected robot only) and prunes below the margin: a
/// reference position at distance >= margin from the C-obstacles is exactly a robot pose
/// at distance >= margin from the obstacles (less conservative for long robots; the robot
/// never turns).
enum class EpMode { rotate_anywhere, fixed };
std::string_view to_string(EpMode m);  ///< "rotate-anywhere", "fixed"

/// What a route minimises.
enum class EpObjective {
  shortest,       ///< length along the EP
  max_clearance,  ///< largest bottleneck clearance first, then length
  weighted        ///< length + clearance_weight * ∫ ds / R
};
std::string_view to_string(EpObjective o);  ///< "shortest", "max-clearance", "weighted"

struct EpQueryOptions {
  EpObjective objective = EpObjective::shortest;
  SearchAlgorithm search = SearchAlgorithm::astar;
  double clearance_weight = 1.0;  ///< λ (m) for the weighted objective, >= 0
};

/// The answer of one EpSpace query.
struct EpQueryResult {
  PlanStatus status = PlanStatus::no_path;
  std::string message;            ///< detail for a status other than found
  std::vector<Vec2> path;         ///< start, retraction point, EP samples, ..., goal (m)
  std::vector<double> clearance;  ///< m, reference-point clearance at every path point
  double bottleneck = 0;          ///< m, smallest clearance of the route's pieces
  double cost = 0;                ///< objective value of the route
  std::size_t expanded = 0;       ///< nodes expanded by the searches
  double query_ms = 0;
  std::vector<std::pair<Vec2, Vec2>> connections;  ///< start and goal connectors (m)
  /// True when the start (goal) joined the graph by the retraction straight away from its
  /// nearest obstacle point, false when by the nearest visible EP sample.
  bool start_retracted = false, goal_retracted = false;
};

namespace detail {
struct EpSpaceData;
}

/// Preprocessing for one (world, robot, mode, margin, arc tolerance[, orientation]): the
/// EP graph and the indexes its queries need, built once and queried many times. Queries
/// are const and may run concurrently.
class EpSpace {
 public:
  /// `theta` (radians) is the orientation of the C-obstacles in `fixed` mode (ignored
  /// otherwise); `margin` (m, >= 0); `arc_tolerance` (m, > 0).
  EpSpace(const Scenario& scenario, EpMode mode, double margin, double arc_tolerance, double theta = 0.0);
  ~EpSpace();
  EpSpace(const EpSpace&) = delete;
  EpSpace& operator=(const EpSpace&) = delete;

  /// Route between two reference positions. invalid_start / invalid_goal when the point
  /// is outside the free space (inside an obstacle or C-obstacle, outside the bounds) or
  /// its clearance is below threshold(); no_path when it cannot be connected to the
  /// graph or the graph does not connect them.
  ///
  /// Connection: from the point, straight away from its nearest obstacle point to the
  /// first crossing of the EP graph, accepted when that segment keeps clearance >=
  /// threshold() (checked exactly against every obstacle edge); otherwise the nearest EP
  /// sample whose connecting segment keeps that clearance.
  EpQueryResult query(Vec2 start, Vec2 goal, const EpQueryOptions& options) const;

  const EpGraph& graph() const;
  EpMode mode() const { return mode_; }
  /// m: robot radius + margin (rotate-anywhere) or margin (fixed).
  double threshold() const { return threshold_; }
  double margin() const { return margin_; }
  double theta() const { return theta_; }
  double preprocess_ms() const { return preprocess_ms_; }
  /// m, distance from p to the nearest obstacle (C-obstacle in fixed mode) or wall.
  double clearance(Vec2 p) const;
  /// Smallest distance (m) between the scenario's robot and its obstacles or the world
  /// walls over a translation path: each convex robot piece is swept along each segment
  /// (the convex hull of the piece at both ends, exact for a translation) and measured
  /// with convex_distance; every waypoint's heading is the heading of the segment that
  /// starts there. A single waypoint is measured as a static pose.
  double translation_clearance(const std::vector<Pose>& waypoints) const;

 private:
  std::unique_ptr<detail::EpSpaceData> impl_;
  EpMode mode_;
  double margin_, threshold_, theta_;
  double preprocess_ms_ = 0;
};

/// The planner behind the registry's "ep" entry. Options: objective (shortest,
/// max-clearance, weighted), search (astar, dijkstra, bfs, best-first), margin (m),
/// clearance_weight (m), arc_tolerance (m), mode (rotate-anywhere, fixed), geometry
/// (boolean). Reuses the last preprocessing (process-wide) when world, robot, mode,
/// margin, arc tolerance (and, in fixed mode, orientation) are unchanged.
class EpPlanner : public Planner {
 public:
  Plan plan(const Scenario& scenario, const ParamMap& options) override;
};

/// The registry entry for "ep": name, summary, declared parameters and factory.
PlannerInfo ep_planner_info();

namespace detail {

/// The integer input of the Voronoi construction for a region: boundary segments of
/// (box minus obstacle union), free space to the left, pairwise meeting only at shared
/// endpoints. A point p (m) maps to round((p - origin) / unit).
struct EpSites {
  double unit = 1.0;                                  ///< m per grid unit (a power of two)
  Vec2 origin;                                        ///< m
  std::vector<std::array<std::int32_t, 4>> segments;  ///< x0, y0, x1, y1
};
EpSites ep_sites(const EpRegion& region);

}  // namespace detail

}  // namespace freeway::planner
