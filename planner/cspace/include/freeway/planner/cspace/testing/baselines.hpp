#pragma once
/// Baselines for tests and benchmarks, not part of the planner's interface.

#include <vector>

#include "freeway/core/polygon.hpp"

namespace freeway::planner {

/// Clipper's MinkowskiSum (the union of every edge-pair quadrilateral, n·m of them)
/// united with both operands placed at a vertex of the other, so that the interior is
/// filled. Same ring conventions as minkowski_sum; coordinates are rounded to Clipper's
/// integer grid (about 2^-52 of the extent).
std::vector<Polygon> minkowski_sum_clipper(const Polygon& a, const Polygon& b);

}  // namespace freeway::planner
