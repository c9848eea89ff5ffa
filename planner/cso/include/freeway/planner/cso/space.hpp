#pragma once
/// One CSO space: the C-obstacle region of a robot translating at a fixed orientation and
/// its visibility roadmap, built once and queried many times. Lengths are metres, angles
/// radians, times milliseconds.

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner {

namespace detail {
struct CsoSpaceTesting;
}

/// The answer of one CsoSpace query.
struct CsoQueryResult {
  PlanStatus status = PlanStatus::no_path;
  std::vector<Vec2> path;                       ///< start, bend points, goal (found only)
  double length = 0.0;                          ///< Euclidean length of `path`, metres
  std::vector<std::vector<Vec2>> alternatives;  ///< further distinct routes, best first
  std::size_t expanded = 0;                     ///< nodes expanded by the search
  double query_ms = 0.0;                        ///< connecting start and goal and searching
  /// Start/goal edges of the query: for shortest paths (A*, Dijkstra, no alternatives)
  /// those the search took and found free (the direct segment alone when the start sees
  /// the goal), otherwise every connection of the start and of the goal.
  std::vector<std::pair<Vec2, Vec2>> connections;
};

/// Preprocessing for one (world, robot, orientation, margin): the C-obstacle region and
/// its visibility roadmap, built once and queried many times. Queries are const and may
/// run concurrently.
class CsoSpace {
 public:
  /// Builds the C-obstacles of `scenario`'s obstacles and bounds for its robot at
  /// `theta` (radians) grown by `margin` (metres, >= 0), and the roadmap.
  CsoSpace(const Scenario& scenario, double theta, double margin);

  /// Shortest (Dijkstra, A*) or algorithm-specific (BFS: fewest bends, best-first:
  /// greedy) path between two reference positions. Status invalid_start / invalid_goal
  /// when the position is strictly inside the C-obstacle region or outside the free
  /// box (on the boundary is allowed), no_path when they are not connected.
  /// `alternatives` > 0 asks for up to that many further routes (Yen's k shortest paths
  /// with near-duplicates dropped: a candidate is kept only when its Hausdorff distance
  /// to every kept route is at least 5% of the shortest length, or 1% when it wraps a
  /// different sequence of region rings). Shortest paths without alternatives use
  /// VisibilityRoadmap::shortest_path (bounded sweeps, connections tested when taken,
  /// landmark heuristic); the rest searches the roadmap with every connection of the
  /// start and goal. Thread-safe: per-thread buffers.
  CsoQueryResult query(Vec2 start, Vec2 goal, SearchAlgorithm algorithm, std::size_t alternatives = 0) const;

  const CObstacleRegion& region() const { return roadmap_.region(); }
  const VisibilityRoadmap& roadmap() const { return roadmap_; }
  double theta() const { return theta_; }
  double margin() const { return margin_; }
  double preprocess_ms() const { return preprocess_ms_; }

 private:
  friend struct detail::CsoSpaceTesting;  // cso/testing/baselines.hpp
  CsoQueryResult run_query(Vec2 start, Vec2 goal, SearchAlgorithm algorithm, std::size_t alternatives,
                           bool point_to_point) const;

  double theta_, margin_;
  double preprocess_ms_ = 0.0;
  VisibilityRoadmap roadmap_;
};

/// The space of (scenario, theta, margin): the last one built (process-wide, shared by
/// the translation planner and the rotation mode's guide), or built now.
std::shared_ptr<const CsoSpace> shared_space(const Scenario& scenario, double theta, double margin);

}  // namespace freeway::planner
