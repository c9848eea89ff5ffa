// Grid A* runs over jump points: its lengths must equal plain A* over every cell (the
// search family on the same graph) exactly, in straight and diagonal move counts, on
// random grids of every density, rooms with doors and mazes of one-cell corridors, and
// every path must use allowed moves only.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <utility>
#include <vector>

#include "freeway/planner/grid/grid.hpp"

using namespace freeway::planner;

namespace {

struct Counts {
  std::size_t even = 0, odd = 0;
  bool operator==(const Counts&) const = default;
};

Counts counts_of(const std::string& chain) {
  Counts c;
  for (char ch : chain) ((ch - '0') % 2 == 0 ? c.even : c.odd) += 1;
  return c;
}

/// Straight and diagonal move counts of plain A*'s path (node ids of the search family).
Counts counts_of_nodes(const GridGraph& g, const std::vector<std::size_t>& path) {
  Counts c;
  const auto w = static_cast<std::size_t>(g.width());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const bool diagonal = path[i - 1] % w != path[i] % w && path[i - 1] / w != path[i] / w;
    (diagonal ? c.odd : c.even) += 1;
  }
  return c;
}

void expect_allowed_moves(const GridGraph& g, const GridPath& p) {
  for (std::size_t i = 1; i < p.cells.size(); ++i) {
    const int d = chain_digit(p.cells[i].first - p.cells[i - 1].first, p.cells[i].second - p.cells[i - 1].second);
    ASSERT_GE(d, 0);
    const std::size_t u = static_cast<std::size_t>(p.cells[i - 1].second) * static_cast<std::size_t>(g.width()) +
                          static_cast<std::size_t>(p.cells[i - 1].first);
    ASSERT_TRUE((g.moves(u) >> d) & 1u) << "move " << d << " from (" << p.cells[i - 1].first << ", "
                                        << p.cells[i - 1].second << ")";
    ASSERT_EQ(p.chain_code[i - 1], static_cast<char>('0' + d));
  }
}

/// Runs `queries` random queries between free cells and compares with plain A*.
int compare_on(const OccupancyGrid& grid, std::mt19937& rng, int queries, const std::string& what) {
  const GridGraph g(grid);
  std::vector<std::pair<int, int>> free;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x)
      if (!grid.blocked(x, y)) free.emplace_back(x, y);
  if (free.empty()) return 0;
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  SearchWorkspace ws, plain_ws;
  int found = 0;
  for (int q = 0; q < queries; ++q) {
    const auto s = free[pick(rng)], t = free[pick(rng)];
    const GridPath p = find_grid_path(g, s, t, SearchAlgorithm::astar, ws);
    const std::size_t si = grid.index(s.first, s.second), ti = grid.index(t.first, t.second);
    const SearchResult ref = search(g, si, ti, SearchAlgorithm::astar, plain_ws);
    EXPECT_EQ(!p.cells.empty(), ref.found) << what << " query " << q;
    if (!ref.found || p.cells.empty()) continue;
    ++found;
    EXPECT_EQ(p.cells.front(), s);
    EXPECT_EQ(p.cells.back(), t);
    EXPECT_EQ(counts_of(p.chain_code), counts_of_nodes(g, ref.path)) << what << " query " << q;
    EXPECT_DOUBLE_EQ(p.length, chain_length(p.chain_code, grid.cell()));
    EXPECT_NEAR(p.length, ref.cost, 1e-9 * (1.0 + ref.cost));
    expect_allowed_moves(g, p);
    if (testing::Test::HasFatalFailure()) return found;
  }
  return found;
}

}  // namespace

TEST(GridJumpPoints, MatchPlainAStarOnRandomGrids) {
  std::mt19937 rng(2024);
  int found = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 2 + (trial * 13) % 63, h = 1 + (trial * 29) % 57;
    const double density = 0.05 * (trial % 10);
    OccupancyGrid grid(w, h, trial % 3 == 0 ? 0.5 : 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (u(rng) < density) grid.set_blocked(x, y);
    found += compare_on(grid, rng, 40, "random grid trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(found, 1500);
}

TEST(GridJumpPoints, MatchPlainAStarInRoomsAndMazes) {
  std::mt19937 rng(7);
  int found = 0;
  for (int trial = 0; trial < 12; ++trial) {
    // Rooms: walls every `room` cells with random one-cell doors, some cells knocked out
    // diagonally so walls meet only at corners.
    const int room = 3 + trial % 5, n = room * 6 + 1;
    OccupancyGrid grid(n, n, 1.0);
    std::uniform_int_distribution<int> door(1, room - 1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (x % room == 0 || y % room == 0) grid.set_blocked(x, y);
    for (int by = 0; by + room < n; by += room)
      for (int bx = 0; bx + room < n; bx += room) {
        if (bx + room < n - 1) grid.set_blocked(bx + room, by + door(rng), false);
        if (by + room < n - 1) grid.set_blocked(bx + door(rng), by + room, false);
        if (u(rng) < 0.3) grid.set_blocked(bx + room, by + room, false);
      }
    for (int k = 0; k < n; ++k) grid.set_blocked(rng() % n, rng() % n, u(rng) < 0.5);
    found += compare_on(grid, rng, 60, "rooms trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
  for (int trial = 0; trial < 6; ++trial) {
    // A maze of one-cell corridors (depth-first carving on the odd cells).
    const int m = 5 + 2 * trial, n = 2 * m + 1;
    OccupancyGrid grid(n, n, 1.0);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) grid.set_blocked(x, y);
    std::vector<std::pair<int, int>> stack{{1, 1}};
    grid.set_blocked(1, 1, false);
    while (!stack.empty()) {
      const auto [x, y] = stack.back();
      std::vector<std::pair<int, int>> next;
      for (const auto& [dx, dy] : {std::pair{2, 0}, std::pair{-2, 0}, std::pair{0, 2}, std::pair{0, -2}})
        if (grid.in_bounds(x + dx, y + dy) && grid.blocked(x + dx, y + dy)) next.emplace_back(dx, dy);
      if (next.empty()) {
        stack.pop_back();
        continue;
      }
      const auto [dx, dy] = next[rng() % next.size()];
      grid.set_blocked(x + dx / 2, y + dy / 2, false);
      grid.set_blocked(x + dx, y + dy, false);
      stack.emplace_back(x + dx, y + dy);
    }
    found += compare_on(grid, rng, 40, "maze trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(found, 800);
}

TEST(GridJumpPoints, StartEqualsGoalAndNoPath) {
  OccupancyGrid grid(6, 4, 1.0);
  for (int y = 0; y < 4; ++y) grid.set_blocked(3, y);
  const GridGraph g(grid);
  SearchWorkspace ws;
  GridPath p = find_grid_path(g, {1, 1}, {1, 1}, SearchAlgorithm::astar, ws);
  ASSERT_EQ(p.cells.size(), 1u);
  EXPECT_EQ(p.expanded, 1u);
  p = find_grid_path(g, {0, 0}, {5, 3}, SearchAlgorithm::astar, ws);
  EXPECT_TRUE(p.cells.empty());
  EXPECT_GT(p.expanded, 0u);
  // Goal on the first straight run and on a diagonal run.
  p = find_grid_path(g, {0, 0}, {2, 0}, SearchAlgorithm::astar, ws);
  EXPECT_EQ(p.chain_code, "00");
  p = find_grid_path(g, {0, 0}, {2, 2}, SearchAlgorithm::astar, ws);
  EXPECT_EQ(p.chain_code, "11");
}
