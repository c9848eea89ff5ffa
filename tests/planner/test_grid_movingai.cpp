// Conformance of the grid search with the MovingAI benchmark optima (8-connected, no
// corner cutting, straight 1 and diagonal sqrt(2)).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "freeway/planner/grid/grid.hpp"
#include "freeway/scenarios/movingai.hpp"

using namespace freeway;
using namespace freeway::planner;

namespace {

std::filesystem::path movingai_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env != nullptr && *env != '\0') return env;
  return FREEWAY_MOVINGAI_DIR;
}

OccupancyGrid to_grid(const scenarios::GridMap& m) {
  OccupancyGrid g(m.width, m.height, 1.0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (!m.is_passable(x, y)) g.set_blocked(x, y);
  return g;
}

class MovingAI : public ::testing::TestWithParam<std::string> {};

TEST_P(MovingAI, GridAStarMatchesEveryOptimum) {
  const std::filesystem::path dir = movingai_dir();
  const std::filesystem::path map_path = dir / (GetParam() + ".map");
  const std::filesystem::path scen_path = dir / (GetParam() + ".map.scen");
  if (!std::filesystem::is_regular_file(map_path) || !std::filesystem::is_regular_file(scen_path))
    GTEST_SKIP() << "MovingAI data not found in " << dir << " (set FREEWAY_MOVINGAI_DIR to the folder with "
                 << GetParam() << ".map)";

  const scenarios::GridMap map = scenarios::read_movingai_map(map_path.string());
  const std::vector<scenarios::MovingAIQuery> queries = scenarios::read_movingai_scen(scen_path.string());
  ASSERT_FALSE(queries.empty());
  const OccupancyGrid grid = to_grid(map);
  const GridGraph graph(grid);
  SearchWorkspace ws;

  std::size_t matched = 0, matched_strictly = 0, dijkstra_checked = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const scenarios::MovingAIQuery& q = queries[i];
    ASSERT_EQ(q.map_width, map.width) << "line " << q.line;
    ASSERT_EQ(q.map_height, map.height) << "line " << q.line;
    const GridPath p = find_grid_path(graph, {q.sx, q.sy}, {q.gx, q.gy}, SearchAlgorithm::astar, ws);
    const double error = std::abs(p.length - q.optimal_length);
    // Half a unit of the last printed digit.
    const bool strict = !p.cells.empty() && error <= q.optimal_tolerance + 1e-9;
    // The files hold single-precision values: 16room_000 prints 286.764 for
    // 151 + 96·√2 = 286.76450198..., whose nearest float is 286.76449585. So the printed
    // value may also be off by the rounding to float, at most one float step at that
    // magnitude (3e-5 at 300); two different grid lengths of these sizes differ by
    // orders of magnitude more.
    const double float_step =
        std::nextafter(static_cast<float>(q.optimal_length), 1e30f) - static_cast<float>(q.optimal_length);
    const bool ok = !p.cells.empty() && error <= q.optimal_tolerance + float_step + 1e-9;
    EXPECT_TRUE(ok) << scen_path.filename().string() << ":" << q.line << ": (" << q.sx << "," << q.sy << ") -> ("
                    << q.gx << "," << q.gy << ") length " << p.length << ", optimal " << q.optimal_length << " +- "
                    << q.optimal_tolerance;
    if (ok) ++matched;
    if (strict) ++matched_strictly;
    if (!p.cells.empty()) {
      EXPECT_EQ(p.cells.front(), (std::pair<int, int>{q.sx, q.sy}));
      EXPECT_EQ(p.cells.back(), (std::pair<int, int>{q.gx, q.gy}));
      EXPECT_EQ(p.chain_code.size() + 1, p.cells.size());
    }
    // Dijkstra on every 8th query must agree with A*.
    if (i % 8 == 0) {
      const GridPath d = find_grid_path(graph, {q.sx, q.sy}, {q.gx, q.gy}, SearchAlgorithm::dijkstra, ws);
      EXPECT_NEAR(d.length, p.length, 1e-9) << "line " << q.line;
      EXPECT_GE(d.expanded, p.expanded) << "line " << q.line;
      ++dijkstra_checked;
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ MovingAI ] " << GetParam() << ": " << matched << "/" << queries.size() << " optima matched ("
            << matched_strictly << " within the printed precision alone); Dijkstra agreed on " << dijkstra_checked
            << " checked; " << ms << " ms\n";
  RecordProperty("matched", std::to_string(matched) + "/" + std::to_string(queries.size()));
  RecordProperty("matched_printed_precision", std::to_string(matched_strictly) + "/" + std::to_string(queries.size()));
  EXPECT_EQ(matched, queries.size());
}

INSTANTIATE_TEST_SUITE_P(Maps, MovingAI, ::testing::Values("arena", "AR0011SR", "16room_000"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
