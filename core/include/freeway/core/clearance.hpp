#pragma once
/// Clearance of translations: the region a convex robot piece sweeps moving along a
/// segment at a fixed heading is exactly the convex hull of the piece at both ends. The
/// translation half of check_motion() (motion_check.hpp) and path_clearance() share it.

#include <optional>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway {

/// Appends to `out` the piece's vertices (robot frame) placed at heading `theta` at
/// `from` and at `to`, vertex by vertex: their convex hull is the region the convex
/// piece sweeps translating from `from` to `to`. Each point is rotate(v, theta) + p,
/// bit for bit Pose{p.x, p.y, theta}.apply(v).
void append_translation_points(const std::vector<Vec2>& piece, double theta, Vec2 from, Vec2 to,
                               std::vector<Vec2>& out);

/// m, the smallest distance from the robot swept along the waypoints (each segment a
/// translation at the heading of the waypoint it starts at; one waypoint: that pose)
/// to any obstacle piece (pieces_of() each obstacle) or the outside of the world bounds
/// (world_walls() as thick as the world is large); 0 when it touches or overlaps one,
/// +infinity when there is nothing to measure against. A point robot sweeps segments.
/// Rotations in place are not measured (check_motion() bounds them). nullopt when there
/// are no waypoints.
std::optional<double> path_clearance(const Scenario& scenario, const std::vector<Pose>& waypoints);

}  // namespace freeway
