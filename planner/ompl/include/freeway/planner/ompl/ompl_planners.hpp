#pragma once
/// OMPL's geometric planners as baselines: `ompl-rrtconnect`, `ompl-rrtstar`,
/// `ompl-prmstar` and `ompl-bitstar`, built when CMake finds libompl-dev
/// (option FREEWAY_WITH_OMPL). They plan on an SE(2) state space bounded by the
/// scenario bounds, with a state validity checker and a motion validator on freeway's
/// geometry core, and answer with the same Plan as every other planner.
///
/// Motions. An edge between two states (x0, y0, θ0) and (x1, y1, θ1) is executed as a
/// rotation in place at (x0, y0) by the shortest signed angle from θ0 to θ1 (a turn of
/// exactly π is counter-clockwise, as in check_motion), then a translation at θ1; each
/// becomes its own `rotate` / `translate` motion in the Plan. The motion validator
/// accepts an edge only when that motion is free in both directions (the rotation at
/// either end), so validity is symmetric as OMPL's planners assume, and the motion the
/// Plan carries is always one that was checked. The SE(2) distance is
/// |Δxy| + w·|Δθ| (subspace weights 1 and w = `rotation_weight`), so OMPL's path-length
/// cost is freeway's cost of the plan: translation + w·rotation.
///
/// Collision checks are continuous: a translation sweeps the convex hull of each robot
/// piece at both ends (exact); a rotation is split into sub-turns whose swept pieces are
/// bounded by the hull of the piece at both ends and the arcs' tangent apexes, as in
/// check_motion (arc tolerance 1e-3 m). A pose or motion is valid when every swept
/// piece stays at least `margin` from every obstacle piece and from the outside of the
/// world bounds, without touching. The final plan is checked again with check_motion,
/// whose minimum clearance becomes Plan::min_clearance.
///
/// Determinism. ompl::RNG::setSeed(seed) is called before any OMPL object of a request
/// is made (seed 0, a sweep's first, becomes 4294967295: OMPL reserves 0), so every random
/// generator of the request is seeded from `seed`; requests run one at a time per process. RRT-Connect (it stops at its
/// first solution) gives the same plan for the same seed whenever it finishes within its time limit. RRT*, PRM* and
/// BIT* refine until the time limit, so how far they get depends on the machine's speed: not reproducible. With
/// `iterations` or `node_budget` set (and reached before the time limit), RRT* and BIT* are reproducible; PRM* is not,
/// because it checks for solutions in a second thread. A run stopped by any of these limits answers with the best
/// solution it has, or status timeout when it has none.

#include <vector>

#include "freeway/planner/planner.hpp"

namespace freeway::planner {

/// The registry entries of the OMPL planners. Defined only in builds with
/// FREEWAY_WITH_OMPL (registry.cpp calls it under that definition).
std::vector<PlannerInfo> ompl_planner_infos();

}  // namespace freeway::planner
