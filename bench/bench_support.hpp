#pragma once
// Shared by the MovingAI benchmark programs: where the maps are, per-thread CPU time,
// percentiles of per-query times, and a map as the grid planner's occupancy grid.
#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <vector>

#include "freeway/planner/grid/grid.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace freeway::bench {

/// $FREEWAY_MOVINGAI_DIR, else the folder configured at build time.
inline std::filesystem::path movingai_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env != nullptr && *env != '\0') return env;
  return FREEWAY_MOVINGAI_DIR;
}

/// This thread's CPU time, microseconds (robust to other load on the machine).
inline double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

/// The p-quantile (0..1) of the values, by the nearest rank below.
inline double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

/// The map's cells as an occupancy grid of unit cells (as `freeway movingai --method grid`).
inline planner::OccupancyGrid to_grid(const scenarios::GridMap& m) {
  planner::OccupancyGrid g(m.width, m.height, 1.0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (!m.is_passable(x, y)) g.set_blocked(x, y);
  return g;
}

}  // namespace freeway::bench
