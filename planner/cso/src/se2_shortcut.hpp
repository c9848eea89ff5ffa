#pragma once
// The shortcut pass of the cso planner's SE(2) plans (rotation_slices.cpp's plan_se2):
// runs of slice translations and in-place rotations replaced by translate_rotate motions.

#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::planner {

/// Shortens a plan that turns (has a rotate motion) by replacing stretches of it with
/// single translate_rotate motions: straight from one pose of the path to a later one
/// while turning by the shortest signed angle, where that costs less (translation +
/// rotation_weight·|turn|) and check_motion() finds the new motion collision free with a
/// clearance of at least `clearance`. Poses are the waypoints and points along each
/// motion (translations every quarter robot radius, rotations every π/16); the greatest
/// saving that passes is taken, then the pass repeats on the new path, within a fixed
/// number of checks (deterministic). Returns false, and leaves the plan as it is, when
/// it does not turn or nothing shorter passes; true when it was shortened (the whole
/// new plan then passes check_motion with a clearance of at least `clearance`, and costs
/// less).
bool shortcut_se2(const Scenario& scenario, double clearance, double rotation_weight, std::vector<Pose>& waypoints,
                  std::vector<Motion>& motions);

}  // namespace freeway::planner
