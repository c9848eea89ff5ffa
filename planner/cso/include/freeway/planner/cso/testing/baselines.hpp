#pragma once
/// Baselines and reference queries for tests and benchmarks, not part of the planner's
/// interface.

#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner {

/// The roadmap's nodes and edge rule, with every node pair tested against every region
/// edge (O(n^3)); the result has the same edges as roadmap.graph().
AdjacencyGraph naive_graph(const VisibilityRoadmap& roadmap);

/// roadmap.shortest_path() as it was before a later round carried the earlier round's
/// bounded sweeps on: every round sweeps the start's and the goal's visibility from
/// nothing. The same paths and expansion counts; the baseline of the resumed rounds.
RoadmapPath shortest_path_fresh_rounds(const VisibilityRoadmap& roadmap, Vec2 start, Vec2 goal, bool heuristic = true);

/// space.query() without the point-to-point search, for every algorithm: the roadmap
/// with every connection of the start and goal (unbounded sweeps, each tested exactly)
/// and the direct segment. The reference and baseline of the shortest-path queries.
CsoQueryResult query_all_connections(const CsoSpace& space, Vec2 start, Vec2 goal, SearchAlgorithm algorithm);

/// The rotation mode's A* bound of the translation still to go from each of `points` to
/// `goal` (the way round the obstacles grown by the disk inside the robot, or the straight
/// line): as the search computes it (sweeps bounded by ellipses first), or with
/// `every_connection` from one unbounded sweep per point, its baseline. With `near_node`,
/// the looser bound the search gives its slices' roadmap nodes: the best of the bounds
/// at the lower-bound roadmap's nodes nearest the point, less their distance, where the
/// point sees them. Empty when the robot has no inner disk.
std::vector<double> rotation_bound_to_goal(const Scenario& scenario, double margin, Vec2 goal,
                                           const std::vector<Vec2>& points, bool every_connection,
                                           bool near_node = false);

/// Rotation points besides Se2Options' (measured to add nothing on the bundled scenarios
/// and the narrowed piano movers, docs/decisions.md, bench/bench_se2_points.cpp).
struct Se2ExtraPoints {
  /// Every slice's roadmap nodes pushed off the C-obstacle boundary along the outward
  /// bisector by these fractions of the robot radius.
  std::vector<double> push_distances{};
  /// The Voronoi diagram of the workspace (the obstacles themselves).
  bool workspace_gvd = false;
  /// Build all the edges of a slice when the search first reaches it (the graph as it
  /// was built before edges came one node at a time; the same graph), for comparison.
  bool eager_graph = false;
  /// Give the slices' roadmap nodes the bound of a sweep of their own, as the rotation
  /// points have, not the one derived from the lower-bound roadmap's nearest nodes (the
  /// bound as it was before; the same plans), for comparison.
  bool exact_node_bound = false;
};

/// plan_se2 with the extra rotation points.
Plan plan_se2(const Scenario& scenario, const Se2Options& options, const Se2ExtraPoints& extra);

/// plan_se2(scenario, options), window and all, with Se2ExtraPoints::exact_node_bound:
/// the baseline of the slices' node bounds.
Plan plan_se2_own_node_bounds(const Scenario& scenario, const Se2Options& options);

namespace detail {
struct RoadmapTesting {
  static AdjacencyGraph naive_graph(const VisibilityRoadmap& roadmap);
  static RoadmapPath shortest_path_fresh_rounds(const VisibilityRoadmap& roadmap, Vec2 start, Vec2 goal,
                                                bool heuristic);
};
struct CsoSpaceTesting {
  static CsoQueryResult query_all_connections(const CsoSpace& space, Vec2 start, Vec2 goal, SearchAlgorithm algorithm);
};
}  // namespace detail

}  // namespace freeway::planner
