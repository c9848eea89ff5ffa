#pragma once
/// Robot-against-obstacle measures shared by the planners: the convex pieces of a
/// polygon, the clearance of a translation path and the rotation weight of a request.
/// Lengths are metres, angles radians.

#include <optional>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::planner {

/// The convex pieces of a polygon: `pieces` when given (a finalised obstacle or robot
/// carries them), else the convex decomposition of the normalised polygon; none for
/// fewer than 3 vertices.
std::vector<Polygon> pieces_of(const Polygon& polygon, const std::vector<Polygon>& pieces);

/// Smallest distance (metres) between the robot and any obstacle of the scenario over a
/// translation path: for every segment each convex robot piece is swept (the convex hull
/// of the piece at both ends, exact for a translation) and measured against every
/// obstacle piece with convex_distance. Every waypoint's heading is taken as the robot's
/// orientation on the segment that starts there. The outside of the world bounds counts
/// as an obstacle (as in the simulator and check_motion). nullopt when there are no
/// waypoints.
std::optional<double> path_clearance(const Scenario& scenario, const std::vector<Pose>& waypoints);

/// The rotation weight (m/rad) a request uses: `requested` when >= 0, else the robot's
/// radius about its reference point.
double effective_rotation_weight(const Scenario& scenario, double requested);

}  // namespace freeway::planner
