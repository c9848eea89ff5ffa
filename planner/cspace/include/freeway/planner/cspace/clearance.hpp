#pragma once
/// The rotation weight of a request, shared by the planners. The convex pieces of a
/// polygon and the clearance of a translation path are core's (freeway/core/pieces.hpp,
/// freeway/core/clearance.hpp).

#include "freeway/core/scenario.hpp"

namespace freeway::planner {

/// The rotation weight (m/rad) a request uses: `requested` when >= 0, else the robot's
/// radius about its reference point.
double effective_rotation_weight(const Scenario& scenario, double requested);

}  // namespace freeway::planner
