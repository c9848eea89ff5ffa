#pragma once
/// The reduced visibility graph of a C-obstacle region: the roadmap on which exact
/// Euclidean shortest paths of a translating (point-reduced) robot lie.
///
/// Semantics, decided with exact predicates on the region's double coordinates:
///  - free space is closed: a segment may touch and run along region boundaries;
///  - a segment is blocked when any part of it is strictly inside the region, and when
///    it passes through a pinch, a boundary point where two parts of the region meet
///    (two blocked grid cells touching diagonally, say): going straight through it would
///    move between two free wedges that only share that point.
///
/// Nodes are the region vertices inside free_box where the free space turns by more than
/// 180 degrees (every region corner meeting there is convex), the only places a shortest
/// path bends. Edges join mutually visible nodes whose segment is tangent at both ends
/// (its supporting line leaves the region locally outside at each endpoint). Visibility
/// is found with a uniform grid over the region edges and an angular occlusion sweep per
/// node, so a node only examines what is near enough to be unobstructed.

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner {

namespace detail {
class RoadmapIndex;
struct RoadmapTesting;
}  // namespace detail

/// A shortest path between two free points found by VisibilityRoadmap::shortest_path.
struct RoadmapPath {
  bool found = false;
  std::vector<Vec2> points;  ///< start, bend points (roadmap nodes), goal; repeats dropped
  double length = 0.0;       ///< the search's sum of segment lengths, metres
  std::size_t expanded = 0;  ///< nodes expanded, over every round
  /// The start and goal connections the search took and found free (the direct segment
  /// when the start sees the goal).
  std::vector<std::pair<Vec2, Vec2>> connections;
};

class VisibilityRoadmap {
 public:
  /// Builds the roadmap of `region` (nodes, tangent visibility edges weighted by their
  /// Euclidean length in metres). Expected time is about linear in the number of visible
  /// pairs for cluttered scenes; worst case quadratic in the vertex count per node.
  explicit VisibilityRoadmap(CObstacleRegion region);
  ~VisibilityRoadmap();
  VisibilityRoadmap(VisibilityRoadmap&&) noexcept;
  VisibilityRoadmap& operator=(VisibilityRoadmap&&) noexcept;

  const CObstacleRegion& region() const;
  /// The roadmap graph; node u sits at graph().position(u).
  const AdjacencyGraph& graph() const;
  std::size_t node_count() const;
  std::size_t edge_count() const;
  /// Index (into region().rings) of a ring through node u.
  std::size_t node_ring(std::size_t u) const;

  /// True when the closed segment [p, q] lies in the free space and passes through no
  /// pinch (see above). Preconditions: p and q are free (region().is_free).
  bool segment_free(Vec2 p, Vec2 q) const;

  /// region().is_free(p), answered from the grid row of p instead of every ring edge.
  bool is_free(Vec2 p) const;

  /// The nodes a path starting (or ending) at the free point p may go to directly:
  /// the segment is free and tangent at the node. Pairs of node and length (metres); a
  /// node at p itself comes with length 0.
  std::vector<std::pair<std::size_t, double>> connections(Vec2 p) const;
  /// Of p's connections u to nodes with |p u| + |u focus| <= bound metres (every one of
  /// them, and none beyond by more than a relative 1e-9: the sweep keeps to that
  /// ellipse), the one with the least |p u| + cost[u] (cost: a value per node, possibly
  /// infinite), and that value; (SIZE_MAX, infinity) when there is none. The sweep's
  /// candidates are tested exactly by increasing value until one passes, so the rest are
  /// not tested at all.
  std::pair<std::size_t, double> least_connection(Vec2 p, Vec2 focus, double bound,
                                                  const std::vector<double>& cost) const;

  /// A shortest path (A*, or Dijkstra when `heuristic` is false) between the free
  /// points `start` and `goal`: the straight segment when it is free; otherwise over the
  /// roadmap, in rounds with a bound U, first 1.25 times the straight-line distance:
  /// only the start's and goal's connections to nodes w with |start w| + |w goal| <= U
  /// (a path through another is longer than U; the visibility sweeps keep to that
  /// ellipse), the result accepted when it is no longer than U, else searched again with
  /// U = its length (or unbounded when there was none). The connections come from the
  /// sweeps without their exact test, made only for those the search takes. The A*
  /// heuristic is the larger of the straight-line distance and a landmark bound (roadmap
  /// distances from up to 16 nodes chosen farthest first, computed with the roadmap),
  /// and turns that do not wrap the corner at their node are not followed (a shortest
  /// path could cut them). Per-thread buffers; concurrent calls are fine.
  RoadmapPath shortest_path(Vec2 start, Vec2 goal, bool heuristic = true) const;

  /// Builds the landmarks of shortest_path's A* heuristic now (otherwise its first call
  /// with the heuristic builds them; searches over graph() never need them).
  void prepare_shortest_paths() const;

  /// Every roadmap edge as its two end points.
  std::vector<std::pair<Vec2, Vec2>> edge_segments() const;

 private:
  friend struct detail::RoadmapTesting;  // cso/testing/baselines.hpp
  std::unique_ptr<detail::RoadmapIndex> index_;
};

/// The same roadmap for one or a few shortest paths in a large world: the index (grid,
/// nodes) is built, but a node's edges are found only when a search first expands it, by
/// a visibility sweep all round the node, and kept for later searches. A search then
/// sweeps only the nodes whose straight-line bound is below the path's length (on the
/// MovingAI maps a fifth to a half of them) and needs no landmarks, where the eager build
/// sweeps every node and prepares the landmarks.
///
/// A node's edges are those of VisibilityRoadmap's node on the same region, and
/// shortest_path returns paths of the same length as VisibilityRoadmap::shortest_path (A*
/// with the straight-line bound only; among paths of equal length it may take another).
/// Its paths do not depend on what earlier searches swept. Thread-safe: concurrent
/// searches share the swept edges.
class LazyVisibilityRoadmap {
 public:
  explicit LazyVisibilityRoadmap(CObstacleRegion region);
  ~LazyVisibilityRoadmap();
  LazyVisibilityRoadmap(LazyVisibilityRoadmap&&) noexcept;
  LazyVisibilityRoadmap& operator=(LazyVisibilityRoadmap&&) noexcept;

  const CObstacleRegion& region() const;
  /// region().is_free(p), answered from the grid.
  bool is_free(Vec2 p) const;
  std::size_t node_count() const;
  /// Node u's position.
  Vec2 position(std::size_t u) const;
  /// The nodes swept so far (each once).
  std::size_t swept_count() const;
  /// Node u's edges as pairs of node and length (metres), by increasing node (the order
  /// of VisibilityRoadmap::graph()'s), swept now unless done.
  std::vector<std::pair<std::size_t, double>> edges(std::size_t u) const;
  /// The same into `out`.
  void edges(std::size_t u, std::vector<std::pair<std::size_t, double>>& out) const;
  /// Every edge as its two end points (sweeps every node not swept yet).
  std::vector<std::pair<Vec2, Vec2>> edge_segments() const;

  /// As VisibilityRoadmap::segment_free and connections(p).
  bool segment_free(Vec2 p, Vec2 q) const;
  std::vector<std::pair<std::size_t, double>> connections(Vec2 p) const;

  /// A shortest path between the free points start and goal, as
  /// VisibilityRoadmap::shortest_path with the heuristic (see above).
  RoadmapPath shortest_path(Vec2 start, Vec2 goal) const;

 private:
  std::unique_ptr<detail::RoadmapIndex> index_;
};

}  // namespace freeway::planner
