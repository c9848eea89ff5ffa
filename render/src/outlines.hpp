#pragma once
// The outlines of the union of a scenario's obstacles, for drawing: map cells and
// touching obstacles merge, so walls are drawn as walls and not as the pieces they are
// stored in.

#include <cstdint>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::render::detail {

/// Outer boundaries and holes of the union of every obstacle polygon that does not move
/// (moving ones are drawn per frame at their pose), world coordinates
/// (rounded to 1e-6 m). Empty when there are no obstacles.
std::vector<std::vector<Vec2>> obstacle_outlines(const Scenario& s);

/// A hash of the obstacles' vertices: equal hashes mean (almost surely) equal outlines.
std::uint64_t obstacles_fingerprint(const Scenario& s);

}  // namespace freeway::render::detail
