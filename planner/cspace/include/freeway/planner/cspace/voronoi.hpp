#pragma once
/// The generalised Voronoi diagram (GVD) of a free region, the box minus polygonal
/// obstacles: the locus of free points equidistant from two or more boundary features,
/// built with Boost.Polygon's exact construction and sampled with exact clearances. The
/// EP planner (ep/ep.hpp) routes along it; the CSO planner's rotation mode takes its
/// rotation points from it (gvd_points).
///
/// Conventions: lengths and clearances are metres. The clearance R of a point is its
/// distance to the nearest obstacle or wall. An edge of the GVD is of one of three kinds,
/// by the pair of features it is equidistant from: edge–edge (a straight piece of an angle
/// bisector, R linear along it), vertex–vertex (a straight piece of a perpendicular
/// bisector, R = d / (2 cos α)) and vertex–edge (a parabolic arc with the vertex as focus
/// and the edge's line as directrix, R = (d² + (λ − l1)²) / (2d)); arcs are sampled with a
/// bounded deviation from the true curve.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/polygon.hpp"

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

/// Points along the GVD of a free region: its junctions and ends, and points along its
/// edges spaced by the local clearance clamped to [lo, hi], or a quarter of the clearance
/// where that is more than hi (dense where the free space is narrow, sparse where it is
/// wide). Clearance is counted beyond `margin`: the region's obstacles grown by the margin
/// have the same diagram, less the parts with clearance below the margin, which are left
/// out. When that gives more than kMaxDiagramPoints, lo and hi are doubled until it does
/// not. Empty when the box is empty or the diagram cannot be built.
std::vector<Vec2> gvd_points(const EpRegion& region, double margin, double lo, double hi);

/// Largest number of points gvd_points returns before it samples more sparsely.
inline constexpr std::size_t kMaxDiagramPoints = 4096;

namespace detail {

/// The integer input of the Voronoi construction for a region: boundary segments of
/// (box minus obstacle union), free space to the left, pairwise meeting only at shared
/// endpoints. A point p (m) maps to round((p - origin) / unit).
struct EpSites {
  double unit = 1.0;                                  ///< m per grid unit (a power of two)
  Vec2 origin;                                        ///< m
  std::vector<std::array<std::int32_t, 4>> segments;  ///< x0, y0, x1, y1
};
/// via_polytree: the rings' nesting from Clipper's PolyTree (the same sites; its
/// containment tests at every join made it quadratic in the rings), the baseline.
EpSites ep_sites(const EpRegion& region, bool via_polytree = false);

}  // namespace detail

}  // namespace freeway::planner
