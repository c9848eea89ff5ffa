#pragma once
// Clipper helpers shared by the cspace sources (not installed).

#include <clipper.hpp>

namespace freeway::planner::detail {

/// Non-zero union of many paths, as a balanced tree of Clipper unions over spatially
/// coherent batches (cspace.cpp).
ClipperLib::Paths tree_union(ClipperLib::Paths in);

}  // namespace freeway::planner::detail
