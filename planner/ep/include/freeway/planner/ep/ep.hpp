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
#include "freeway/planner/cspace/voronoi.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner {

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

}  // namespace freeway::planner
