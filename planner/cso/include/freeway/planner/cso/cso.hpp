#pragma once
/// The CSO planner (`--method cso`): at a fixed orientation every obstacle becomes its
/// configuration-space obstacle O ⊕ −R(θ) (plus an optional safety margin), and exact
/// Euclidean shortest paths are searched on the reduced visibility graph of the union
/// (space.hpp); with rotation, slices of such spaces are joined by rotations in place
/// (rotation_slices.hpp). Lengths are metres, angles radians, times milliseconds.

#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/cspace/clearance.hpp"
#include "freeway/planner/planner.hpp"

namespace freeway::planner {

/// The planner behind the registry's "cso" entry. Options: search (astar, dijkstra,
/// bfs, best-first), margin (metres), alternatives (count), geometry (boolean),
/// rotation (boolean, default true: plan in SE(2) with plan_se2, rotation_slices.hpp), theta_slices
/// (K >= 1), rotation_weight (metres per radian; negative: the robot's radius). With
/// rotation off the robot translates at the start orientation, and a goal orientation
/// other than the start's is no_path (invalid_goal when the robot overlaps at the goal's
/// own orientation). Reuses the last preprocessing (process-wide) when world, robot,
/// orientation and margin are unchanged.
class CsoPlanner : public Planner {
 public:
  Plan plan(const Scenario& scenario, const ParamMap& options) override;
};

/// The registry entry for "cso": name, summary, declared parameters and factory.
PlannerInfo cso_planner_info();

}  // namespace freeway::planner
