#pragma once
/// The visibility roadmap's index behind VisibilityRoadmap (roadmap.hpp): the region's
/// vertices and edges, a uniform grid over the free box, the nodes and the graph, and
/// the per-thread query buffers. Private to the roadmap's source files. The member
/// functions are defined by concept, inline where they are hot:
///   roadmap_grid.hpp      the grid index and point location
///   roadmap_segment.hpp   local tests at a vertex and the exact segment test
///   roadmap_sweep.hpp     the visibility sweep and the tests of its candidates
///   roadmap_query.hpp     point-to-point shortest paths and connections
///   roadmap_build.cpp     the build (vertices, grid, slabs, nodes, edges, arcs) and the
///                         on-demand sweep of one node (lazy indexes)
///   roadmap_landmarks.cpp the landmarks of the A* heuristic

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr std::size_t kBins = 1024;  // angular occlusion bins per visibility sweep
/// Bins of the roadmap build's sweeps (unbounded, from nodes), fewer: on 16room_000 512
/// took 6 % fewer instructions than 1024 and 256 3 % fewer; the point-to-point queries'
/// bounded sweeps keep 1024 (AR0011SR: 512 took 20 % more, 2048 4 % fewer but 10 % more
/// on 16room_000).
inline constexpr std::size_t kBuildBins = 512;
/// Bins of least_connection's sweeps (the rotation mode's bound, from every node it
/// reaches): 256 took 4-5 % less time than 1024 on bench_se2_scale's bar and on a 668 m
/// route of 16room_000, 512 3-4 %, 128 1-3 %, 64 2-32 % more.
inline constexpr std::size_t kLeastBins = 256;
inline constexpr std::size_t kLandmarks = 16;  // landmarks of the A* heuristic (RoadmapIndex::build_landmarks)
inline constexpr long kWideBins = 24;          // edges spanning more bins are tested by every candidate
inline constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

/// One pass of the region boundary through a vertex: its neighbours on the ring
/// (the region interior is to the left of prev -> v -> next).
struct Occurrence {
  Vec2 prev, next;
  std::uint32_t ring;
  std::int32_t turn;  // orient2d_inline(prev, v, next): +1 a convex corner, -1 reflex, 0 straight
};

/// Per-query mutable buffers (edge stamps, occlusion bins, the edges a sweep has met).
struct Scratch {
  std::vector<std::uint32_t> stamp;       // per region edge
  std::vector<std::uint32_t> cell_stamp;  // per grid cell (sweeps only)
  std::uint32_t generation = 0;
  std::vector<double> bins;
  std::vector<std::uint32_t> ring_a, ring_b, visible_cells;
  /// Sweeps: the region edges met so far whose angular span (from the sweep's centre)
  /// covers each bin; `wide` those spanning more than kWideBins bins, and those through
  /// the centre, which every segment from the centre is tested against.
  std::vector<std::vector<std::uint32_t>> bin_edges;
  std::vector<std::uint32_t> bin_stamp;  // bin_edges[k] belongs to this sweep when == generation
  std::vector<std::uint32_t> wide;
  std::vector<double> edge_near2;  // per edge met: a lower bound of its squared distance from the centre
  /// Bounded sweeps that may be resumed with a larger bound (for_each_candidate with
  /// kDefer): the cells not entered and the nodes not offered only because they lie
  /// outside the bound's ellipse, cells with their ring, in ring order.
  struct FarCell {
    int ring;
    std::uint32_t cell;
  };
  std::vector<FarCell> far_cells, far_cells_next;
  std::vector<std::uint32_t> far_nodes, far_nodes_next;
  Scratch(std::size_t edges, std::size_t cells)
      : stamp(edges, 0),
        cell_stamp(cells, 0),
        bins(kBins, kInf),
        bin_edges(cells > 0 ? kBins : 0),
        bin_stamp(cells > 0 ? kBins : 0, 0),
        edge_near2(cells > 0 ? edges : 0, 0.0) {}
  void next() {
    if (++generation == 0) {
      std::fill(stamp.begin(), stamp.end(), 0);
      std::fill(cell_stamp.begin(), cell_stamp.end(), 0);
      std::fill(bin_stamp.begin(), bin_stamp.end(), 0);
      generation = 1;
    }
  }
};
class RoadmapIndex {
 public:
  /// lazy: no edges, arcs or landmarks are built; the search sweeps a node when it first
  /// expands it (swept_arcs) and keeps its arcs (LazyVisibilityRoadmap).
  explicit RoadmapIndex(CObstacleRegion r, bool lazy = false);
  ~RoadmapIndex();
  RoadmapIndex(const RoadmapIndex&) = delete;
  RoadmapIndex& operator=(const RoadmapIndex&) = delete;

  /// Tells apart indexes for the per-thread query buffers (addresses may be reused).
  const std::uint64_t instance = next_instance.fetch_add(1) + 1;
  static inline std::atomic<std::uint64_t> next_instance{0};

  CObstacleRegion region;
  std::vector<Vec2> verts;
  std::vector<std::uint32_t> occ_begin;  // CSR: occurrences of vertex v in [occ_begin[v], occ_begin[v+1])
  std::vector<Occurrence> occs;
  struct Edge {
    std::uint32_t a, b;  // vertex ids, in ring direction
  };
  std::vector<Edge> edges;  // only those that can meet the free box
  struct EdgeEnds {
    Vec2 a, b;  // verts[edges[id].a], verts[edges[id].b]
  };
  std::vector<EdgeEnds> edge_ends;  // per edge, for the sweeps and segment tests
  std::vector<std::uint32_t> node_vertex, node_ring;
  AdjacencyGraph graph;  ///< empty in a lazy index
  /// The graph's adjacency as one array (CSR), for the point-to-point search. `side`:
  /// the side (+1 left, -1 right) of the directed line from the arc's node to `to` on
  /// which every region corner at the node lies, 0 when they are not all on one side.
  struct Arc {
    std::uint32_t to;
    std::int32_t side;
    double weight;
    Vec2 at;  // the position of `to`
  };
  std::vector<std::uint32_t> arc_begin;
  std::vector<Arc> arcs;
  /// Per node, the arcs that may continue a path whose region corners at the node lie on
  /// the left (turn_arcs[0]) or right (turn_arcs[1]) of the incoming segment: those with
  /// side 0 or that side, in the order of `arcs`. (An arc with the other side is never
  /// on a shortest path through the node: see shortest_round.)
  std::vector<std::uint32_t> turn_begin[2];
  std::vector<Arc> turn_arcs[2];
  /// A lazy index's arcs: per node, null until a search (or swept_arcs) sweeps it, then
  /// its arcs (sweep_node), published once (a thread that loses the race drops its
  /// copy, which is the same). `swept` counts the nodes published.
  const bool lazy;
  /// A swept arc: as Arc without the position of `to` (half the size; a map's slices hold
  /// millions).
  struct SweptArc {
    std::uint32_t to;
    std::int32_t side;
    double weight;
  };
  std::unique_ptr<std::atomic<const std::vector<SweptArc>*>[]> lazy_arcs;
  mutable std::atomic<std::size_t> swept{0};
  /// Landmarks for the A* heuristic: roadmap distances from up to kLandmarks nodes, one
  /// row of kLandmarks per node (infinity where unreachable, 0 for landmarks beyond
  /// landmark_count).
  std::size_t landmark_count = 0;
  std::vector<double> landmark_dist;
  /// The landmarks are built when the first A* query needs them (or prepare_landmarks).
  mutable std::once_flag landmarks_built;
  void prepare_landmarks() const {
    std::call_once(landmarks_built, [this] { const_cast<RoadmapIndex*>(this)->build_landmarks(); });
  }

  // Uniform grid over the free box.
  Vec2 g0{};
  double cw = 1.0, ch = 1.0, ex = 0.0, ey = 0.0;
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> cell_edge_begin, cell_edges, cell_node_begin, cell_nodes;

  /// Point location: every ring edge (also outside the free box) under each grid row its
  /// y-range meets, each row's edges by decreasing right end.
  struct SlabEdge {
    Vec2 a, b;  // in ring direction
    double max_x;
  };
  std::vector<std::uint32_t> slab_begin;
  std::vector<SlabEdge> slab_edges;

  // ---- build (roadmap_build.cpp, roadmap_landmarks.cpp) -------------------------------
  void index_vertices();
  void build_grid();
  void build_slabs();
  void build_nodes();
  void build_edges();
  void build_arcs();
  void build_landmarks();
  /// The arcs of node u found by a full visibility sweep from it (not only the half-plane
  /// of build_edges), by increasing `to`, into `out`: the same edges in the same order as
  /// the build's graph gives u.
  void sweep_node(std::uint32_t u, Scratch& sweep, Scratch& segment, std::vector<SweptArc>& out) const;
  /// The edge test of the build and of sweep_node for the candidate pair of node vertices
  /// vp at p and vq at q: tangent at both ends, and the segment free.
  bool joins(std::uint32_t vp, Vec2 p, std::uint32_t vq, Vec2 q, Scratch& segment) const;

  // ---- grid and point location (roadmap_grid.hpp) -------------------------------------
  int col(double x) const {
    // floor(t) < 0 exactly when t < 0, floor(t) >= nx when t >= nx; truncation is floor
    // in between (and NaN gives column 0).
    const double t = (x - g0.x) / cw;
    return !(t >= 0) ? 0 : (t >= nx ? nx - 1 : static_cast<int>(t));
  }
  int row(double y) const {
    const double t = (y - g0.y) / ch;
    return !(t >= 0) ? 0 : (t >= ny ? ny - 1 : static_cast<int>(t));
  }
  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::size_t cell_of(Vec2 p) const {
    return static_cast<std::size_t>(row(p.y)) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(col(p.x));
  }
  template <class F>
  bool for_each_cell(Vec2 p, Vec2 q, F&& f) const;
  PointLocation locate(Vec2 p) const;
  bool is_free(Vec2 p) const { return region.free_box.contains(p) && locate(p) != PointLocation::inside; }

  // ---- local tests at a vertex, exact segment test (roadmap_segment.hpp) --------------
  bool passes(std::uint32_t v, Vec2 P, Vec2 Q) const;
  bool leaves(std::uint32_t v, Vec2 Q) const;
  int corner_side(std::uint32_t v, Vec2 a, Vec2 b) const;
  bool edge_ok(const Edge& e, Vec2 p, Vec2 q, bool tp, bool tq, std::uint32_t checked_p = kNoVertex,
               std::uint32_t checked_q = kNoVertex) const;
  bool segment_free(Vec2 p, Vec2 q, bool tp, bool tq, Scratch& sc, std::uint32_t checked_p = kNoVertex,
                    std::uint32_t checked_q = kNoVertex) const;
  bool segment_free_naive(Vec2 p, Vec2 q, bool tp, bool tq) const;

  // ---- visibility sweep (roadmap_sweep.hpp) -------------------------------------------
  /// Pseudo-angle of the direction (dx, dy) in [0, 4): monotone in atan2 over the full turn.
  static double pseudo(double dx, double dy) {
    const double t = dy / (std::abs(dx) + std::abs(dy));
    return dx >= 0 ? (dy >= 0 ? t : 4.0 + t) : 2.0 - t;
  }
  static constexpr double kPer = static_cast<double>(kBins) / 4.0;  // bins per pseudo-angle unit
  template <bool kFile = true, std::size_t kN = kBins, bool kDefer = false, class F>
  void for_each_candidate(Vec2 s, Scratch& sc, F&& f, std::uint32_t tangent_at = kNoVertex, Vec2 focus = {},
                          double bound = kInf, bool right_half = false, bool resume = false) const;
  bool sweep_free(const Scratch& sc, Vec2 s, Vec2 q, bool ts, bool tq, std::uint32_t checked_s = kNoVertex,
                  std::uint32_t checked_q = kNoVertex) const;

  // ---- queries (roadmap_query.hpp) ----------------------------------------------------
  /// Per-thread query buffers for this index, kept by the thread for its next query on
  /// the same index: sweep scratches for a start and a goal, a segment scratch, the
  /// search workspace and per-node candidate lengths (valid where stamped).
  struct QueryBuffers {
    Scratch sweep, goal_sweep, segment;
    SearchWorkspace search;
    std::vector<double> start_len, goal_len;
    std::vector<std::uint32_t> start_stamp, goal_stamp;
    std::uint32_t stamp = 0;
    std::vector<std::uint32_t> start_nodes, goal_nodes;
    std::vector<double> h;  // per node: the heuristic, valid where h_stamp == stamp
    std::vector<std::uint32_t> h_stamp;
    bool paths_ready = false;  // goal_sweep and the per-node arrays sized (shortest_round)
  };
  QueryBuffers& buffers() const;
  /// A lazy index's arcs of node u, swept now with this thread's buffers unless done.
  const std::vector<SweptArc>& swept_arcs(std::uint32_t u, QueryBuffers& b) const;
  void shortest_round(Vec2 s, Vec2 g, bool astar, double bound, bool resume, RoadmapPath& out) const;
  /// resume: later rounds carry the earlier round's sweeps on (shortest_round); without
  /// it every round sweeps from nothing (the baseline shortest_path_fresh_rounds).
  void shortest_path(Vec2 s, Vec2 g, bool astar, RoadmapPath& out, bool resume = true) const;
  void connections(Vec2 p, std::vector<std::pair<std::size_t, double>>& out) const;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::pair<std::size_t, double> least_connection(Vec2 p, Vec2 focus, double bound,
                                                  const std::vector<double>& cost) const;
};

}  // namespace freeway::planner::detail
