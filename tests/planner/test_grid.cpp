#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/planner/grid/grid.hpp"

using namespace freeway;
using namespace freeway::planner;

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

OccupancyGrid random_grid(std::mt19937& rng, int w, int h, double density, double cell = 1.0) {
  OccupancyGrid g(w, h, cell);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (u(rng) < density) g.set_blocked(x, y);
  return g;
}

/// Independent reference: O(N^2) Dijkstra over the grid with the moves written out.
std::vector<double> reference_distances(const OccupancyGrid& g, int sx, int sy) {
  const std::size_t n = g.cell_count();
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  d[g.index(sx, sy)] = 0.0;
  for (;;) {
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && d[i] < std::numeric_limits<double>::infinity() && (best == n || d[i] < d[best])) best = i;
    if (best == n) break;
    done[best] = 1;
    const int x = static_cast<int>(best % g.width()), y = static_cast<int>(best / g.width());
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        if (g.blocked(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && (g.blocked(x + dx, y) || g.blocked(x, y + dy))) continue;
        const double w = (dx != 0 && dy != 0 ? kSqrt2 : 1.0) * g.cell();
        const std::size_t v = g.index(x + dx, y + dy);
        if (d[best] + w < d[v]) d[v] = d[best] + w;
      }
  }
  return d;
}

/// Checks the path's cells against the grid and the chain code against the cells.
void check_path(const OccupancyGrid& g, const GridPath& p, std::pair<int, int> s, std::pair<int, int> t) {
  ASSERT_FALSE(p.cells.empty());
  EXPECT_EQ(p.cells.front(), s);
  EXPECT_EQ(p.cells.back(), t);
  ASSERT_EQ(p.chain_code.size() + 1, p.cells.size());
  std::size_t even = 0, odd = 0;
  for (std::size_t i = 0; i < p.cells.size(); ++i) {
    const auto [x, y] = p.cells[i];
    EXPECT_FALSE(g.blocked(x, y)) << "cell " << x << "," << y;
    if (i == 0) continue;
    const int d = p.chain_code[i - 1] - '0';
    ASSERT_GE(d, 0);
    ASSERT_LT(d, 8);
    const auto [dx, dy] = GridGraph::kSteps[d];
    const auto [px, py] = p.cells[i - 1];
    EXPECT_EQ(x - px, dx);
    EXPECT_EQ(y - py, dy);
    if (d % 2 == 1) {
      ++odd;
      EXPECT_FALSE(g.blocked(px + dx, py)) << "corner cut at step " << i;
      EXPECT_FALSE(g.blocked(px, py + dy)) << "corner cut at step " << i;
    } else {
      ++even;
    }
  }
  EXPECT_NEAR(p.length, g.cell() * (double(even) + kSqrt2 * double(odd)), 1e-12);
  std::set<std::pair<int, int>> distinct(p.cells.begin(), p.cells.end());
  EXPECT_EQ(distinct.size(), p.cells.size());
}

/// Area of the convex polygon clipped to the box (Sutherland–Hodgman), m^2.
double clipped_area(const Polygon& poly, const Box& b) {
  std::vector<Vec2> pts = poly.vertices;
  auto clip = [&](auto inside, auto cut) {
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec2 a = pts[i], c = pts[(i + 1) % pts.size()];
      const bool ia = inside(a), ic = inside(c);
      if (ia) out.push_back(a);
      if (ia != ic) out.push_back(cut(a, c));
    }
    pts = out;
  };
  auto lerp_x = [](Vec2 a, Vec2 c, double x) { return Vec2{x, a.y + (c.y - a.y) * (x - a.x) / (c.x - a.x)}; };
  auto lerp_y = [](Vec2 a, Vec2 c, double y) { return Vec2{a.x + (c.x - a.x) * (y - a.y) / (c.y - a.y), y}; };
  clip([&](Vec2 p) { return p.x >= b.min.x; }, [&](Vec2 a, Vec2 c) { return lerp_x(a, c, b.min.x); });
  clip([&](Vec2 p) { return p.x <= b.max.x; }, [&](Vec2 a, Vec2 c) { return lerp_x(a, c, b.max.x); });
  clip([&](Vec2 p) { return p.y >= b.min.y; }, [&](Vec2 a, Vec2 c) { return lerp_y(a, c, b.min.y); });
  clip([&](Vec2 p) { return p.y <= b.max.y; }, [&](Vec2 a, Vec2 c) { return lerp_y(a, c, b.max.y); });
  double a2 = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) a2 += cross(pts[i], pts[(i + 1) % pts.size()]);
  return std::abs(a2) / 2.0;
}

Polygon random_convex(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> c(lo, hi), r(0.2, 2.5), a(0.0, 6.283185307179586);
  std::uniform_int_distribution<int> k(3, 7);
  const Vec2 centre{c(rng), c(rng)};
  const double radius = r(rng);
  std::vector<double> angles(static_cast<std::size_t>(k(rng)));
  for (double& t : angles) t = a(rng);
  std::sort(angles.begin(), angles.end());
  Polygon p;
  for (double t : angles) p.vertices.push_back(centre + Vec2{std::cos(t), std::sin(t)} * radius);
  return p;  // counter-clockwise, convex (points on a circle by angle)
}

}  // namespace

TEST(OccupancyGrid, CellsAndCoordinates) {
  OccupancyGrid g(4, 3, 0.5, {1.0, -1.0});
  EXPECT_EQ(g.cell_count(), 12u);
  EXPECT_EQ(g.index(3, 2), 11u);
  EXPECT_EQ(g.cell_of_index(7), (std::pair<int, int>{3, 1}));
  EXPECT_EQ(g.cell_box(1, 2), (Box{{1.5, 0.0}, {2.0, 0.5}}));
  EXPECT_EQ(g.cell_center(0, 0), (Vec2{1.25, -0.75}));
  EXPECT_EQ(g.cell_of({1.0, -1.0}), (std::pair<int, int>{0, 0}));
  EXPECT_EQ(g.cell_of({1.5, -0.5}), (std::pair<int, int>{1, 1}));  // lower-left corner belongs
  EXPECT_EQ(g.cell_of({3.0, 0.5}), (std::pair<int, int>{3, 2}));   // far corner: last cell
  EXPECT_FALSE(g.cell_of({0.99, 0.0}).has_value());
  EXPECT_FALSE(g.cell_of({2.0, 0.51}).has_value());
  EXPECT_FALSE(g.cell_of({std::nan(""), 0.0}).has_value());
  EXPECT_FALSE(g.blocked(0, 0));
  EXPECT_TRUE(g.blocked(-1, 0));
  EXPECT_TRUE(g.blocked(4, 0));
  EXPECT_TRUE(g.blocked(0, 3));
  g.set_blocked(2, 1);
  EXPECT_TRUE(g.blocked(2, 1));
  EXPECT_EQ(g.blocked_count(), 1u);
  g.set_blocked(2, 1, false);
  EXPECT_EQ(g.blocked_count(), 0u);
  EXPECT_THROW(OccupancyGrid(0, 3, 1.0), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(3, 3, 0.0), std::invalid_argument);
}

TEST(OccupancyGrid, CellOfAgreesWithCellBoxes) {
  // An awkward cell size and origin where divisions round.
  OccupancyGrid g(50, 40, 0.1, {-0.3, 0.7});
  std::mt19937 rng(3);
  for (int i = 0; i < 20000; ++i) {
    std::uniform_int_distribution<int> xi(0, 49), yi(0, 39);
    const int x = xi(rng), y = yi(rng);
    const Box b = g.cell_box(x, y);
    // The lower-left corner, the centre and points just below the upper sides.
    for (Vec2 p : {b.min, g.cell_center(x, y), Vec2{std::nextafter(b.max.x, -1e9), b.min.y},
                   Vec2{b.min.x, std::nextafter(b.max.y, -1e9)}}) {
      const auto c = g.cell_of(p);
      ASSERT_TRUE(c.has_value());
      EXPECT_EQ(*c, (std::pair<int, int>{x, y})) << p.x << " " << p.y;
    }
  }
}

TEST(ChainCode, DigitsAndLength) {
  EXPECT_EQ(chain_digit(1, 0), 0);
  EXPECT_EQ(chain_digit(1, 1), 1);
  EXPECT_EQ(chain_digit(0, 1), 2);
  EXPECT_EQ(chain_digit(-1, 1), 3);
  EXPECT_EQ(chain_digit(-1, 0), 4);
  EXPECT_EQ(chain_digit(-1, -1), 5);
  EXPECT_EQ(chain_digit(0, -1), 6);
  EXPECT_EQ(chain_digit(1, -1), 7);
  EXPECT_EQ(chain_digit(0, 0), -1);
  EXPECT_EQ(chain_digit(2, 0), -1);
  for (int d = 0; d < 8; ++d) {
    // Counter-clockwise in 45 degree steps.
    const auto [dx, dy] = GridGraph::kSteps[d];
    const double angle = std::atan2(double(dy), double(dx));
    EXPECT_NEAR(std::remainder(angle - d * 0.7853981633974483, 6.283185307179586), 0.0, 1e-12) << d;
  }
  EXPECT_DOUBLE_EQ(chain_length("", 1.0), 0.0);
  EXPECT_DOUBLE_EQ(chain_length("0246", 0.5), 2.0);
  EXPECT_DOUBLE_EQ(chain_length("1357", 1.0), 4 * kSqrt2);
  EXPECT_DOUBLE_EQ(chain_length("001", 2.0), 2.0 * (2.0 + kSqrt2));
}

TEST(GridGraph, MovesWithoutCornerCutting) {
  // . # .
  // . . .
  // . . .      (row 2 printed on top: y up)
  OccupancyGrid g(3, 3, 2.0);
  g.set_blocked(1, 2);
  GridGraph graph(g);
  auto moves = [&](int x, int y) {
    std::vector<std::pair<std::size_t, double>> out;
    graph.for_each_neighbor(g.index(x, y), [&](std::size_t v, double w) { out.emplace_back(v, w); });
    return out;
  };
  // From the centre (1,1): every move except up (blocked) and the two upper diagonals
  // (they cut the blocked cell's corner).
  auto m = moves(1, 1);
  std::set<std::size_t> to;
  for (auto [v, w] : m) {
    to.insert(v);
    const auto [x, y] = g.cell_of_index(v);
    const bool diagonal = x != 1 && y != 1;
    EXPECT_DOUBLE_EQ(w, diagonal ? 2.0 * kSqrt2 : 2.0);
  }
  EXPECT_EQ(to, (std::set<std::size_t>{g.index(0, 0), g.index(1, 0), g.index(2, 0), g.index(0, 1), g.index(2, 1)}));
  // From the corner (0,0): right, up, diagonal.
  EXPECT_EQ(moves(0, 0).size(), 3u);
  // (0,2) next to the blocked cell: only down; the diagonal to (1,1) cuts (1,2).
  auto c = moves(0, 2);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].first, g.index(0, 1));
  // A blocked cell has no moves.
  EXPECT_TRUE(moves(1, 2).empty());
  EXPECT_EQ(graph.node_count(), 9u);
  // Edges: count allowed moves once.
  std::size_t directed = 0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) directed += moves(x, y).size();
  EXPECT_EQ(graph.edge_count() * 2, directed);
  EXPECT_DOUBLE_EQ(graph.heuristic(g.index(0, 0), g.index(2, 1)), 2.0 * (1.0 + kSqrt2));
}

TEST(GridSearch, MatchesReferenceOnRandomGrids) {
  std::mt19937 rng(77);
  SearchWorkspace ws;
  int found = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 3 + trial % 17, h = 2 + (trial * 7) % 13;
    const double cell = trial % 2 ? 1.0 : 0.25;
    OccupancyGrid g = random_grid(rng, w, h, 0.1 + 0.03 * (trial % 10), cell);
    GridGraph graph(g);
    std::uniform_int_distribution<int> xs(0, w - 1), ys(0, h - 1);
    for (int q = 0; q < 10; ++q) {
      const std::pair<int, int> s{xs(rng), ys(rng)}, t{xs(rng), ys(rng)};
      const auto ref = reference_distances(g, s.first, s.second);
      const double want =
          g.blocked(s.first, s.second) ? std::numeric_limits<double>::infinity() : ref[g.index(t.first, t.second)];
      for (SearchAlgorithm a :
           {SearchAlgorithm::astar, SearchAlgorithm::dijkstra, SearchAlgorithm::bfs, SearchAlgorithm::best_first}) {
        GridPath p = find_grid_path(graph, s, t, a, ws);
        if (want == std::numeric_limits<double>::infinity()) {
          EXPECT_TRUE(p.cells.empty()) << to_string(a);
          continue;
        }
        check_path(g, p, s, t);
        if (a == SearchAlgorithm::astar || a == SearchAlgorithm::dijkstra) {
          EXPECT_NEAR(p.length, want, 1e-9) << to_string(a) << " trial " << trial;
          ++found;
        } else {
          EXPECT_GE(p.length, want - 1e-9);
        }
      }
    }
  }
  EXPECT_GT(found, 200);
}

TEST(GridSearch, OctileHeuristicIsExactOnAnEmptyGridAndAdmissible) {
  OccupancyGrid empty(12, 9, 0.5);
  GridGraph e(empty);
  const auto d = reference_distances(empty, 3, 4);
  for (std::size_t v = 0; v < empty.cell_count(); ++v) EXPECT_NEAR(e.heuristic(empty.index(3, 4), v), d[v], 1e-12);
  std::mt19937 rng(8);
  OccupancyGrid g = random_grid(rng, 20, 20, 0.3);
  g.set_blocked(5, 5, false);
  GridGraph graph(g);
  const auto dg = reference_distances(g, 5, 5);
  for (std::size_t v = 0; v < g.cell_count(); ++v)
    if (dg[v] < std::numeric_limits<double>::infinity()) {
      EXPECT_LE(graph.heuristic(g.index(5, 5), v), dg[v] + 1e-12);
    }
}

TEST(GridGraph, HeuristicDecodesCellsOfAnyWidth) {
  std::mt19937 rng(12);
  for (int w : {1, 2, 3, 7, 512, 1000, 65537, 3000000}) {
    const int h = std::max(1, 6000000 / w);
    OccupancyGrid g(w, std::min(h, 8), 1.0);
    GridGraph graph(g);
    std::uniform_int_distribution<std::size_t> pick(0, g.cell_count() - 1);
    for (int i = 0; i < 2000; ++i) {
      const std::size_t a = i == 0 ? g.cell_count() - 1 : pick(rng), b = i < 2 ? 0 : pick(rng);
      const auto [ax, ay] = g.cell_of_index(a);
      const auto [bx, by] = g.cell_of_index(b);
      const int dx = std::abs(ax - bx), dy = std::abs(ay - by);
      const double want = std::abs(dx - dy) + kSqrt2 * std::min(dx, dy);
      ASSERT_DOUBLE_EQ(graph.heuristic(a, b), want) << "width " << w << " ids " << a << ", " << b;
    }
  }
}

TEST(GridSearch, EdgeCases) {
  OccupancyGrid g(5, 5, 1.0);
  for (int y = 0; y < 5; ++y) g.set_blocked(2, y);  // a wall splitting the grid
  GridGraph graph(g);
  // Unreachable.
  GridPath p = find_grid_path(graph, {0, 0}, {4, 4});
  EXPECT_TRUE(p.cells.empty());
  EXPECT_GT(p.expanded, 0u);
  // Blocked start or goal, outside cells.
  EXPECT_TRUE(find_grid_path(graph, {2, 0}, {0, 0}).cells.empty());
  EXPECT_TRUE(find_grid_path(graph, {0, 0}, {2, 0}).cells.empty());
  EXPECT_TRUE(find_grid_path(graph, {-1, 0}, {0, 0}).cells.empty());
  EXPECT_TRUE(find_grid_path(graph, {0, 0}, {5, 0}).cells.empty());
  // Start == goal.
  p = find_grid_path(graph, {1, 3}, {1, 3});
  ASSERT_EQ(p.cells.size(), 1u);
  EXPECT_EQ(p.chain_code, "");
  EXPECT_EQ(p.length, 0.0);
  // A single free cell without neighbours.
  OccupancyGrid one(1, 1, 1.0);
  GridGraph og(one);
  EXPECT_EQ(find_grid_path(og, {0, 0}, {0, 0}).cells.size(), 1u);
  // A straight run: chain code of zeros.
  p = find_grid_path(graph, {3, 0}, {3, 4});
  EXPECT_EQ(p.chain_code, "2222");
  EXPECT_DOUBLE_EQ(p.length, 4.0);
}

TEST(GridSearch, DiagonalSqueezeIsRefused) {
  // Two blocked cells touching at a corner: the diagonal between the free ones is not
  // allowed, so the path must go around.
  OccupancyGrid g(2, 2, 1.0);
  g.set_blocked(1, 0);
  g.set_blocked(0, 1);
  GridGraph graph(g);
  EXPECT_TRUE(find_grid_path(graph, {0, 0}, {1, 1}).cells.empty());
}

TEST(GridSearch, DeterministicAcrossRuns) {
  std::mt19937 rng(1);
  OccupancyGrid g = random_grid(rng, 60, 60, 0.2);
  g.set_blocked(0, 0, false);
  g.set_blocked(59, 59, false);
  GridGraph graph(g);
  SearchWorkspace ws;
  const GridPath ref = find_grid_path(graph, {0, 0}, {59, 59});
  for (int i = 0; i < 3; ++i) {
    find_grid_path(graph, {10, 3}, {40, 50}, SearchAlgorithm::astar, ws);
    const GridPath again = find_grid_path(graph, {0, 0}, {59, 59}, SearchAlgorithm::astar, ws);
    EXPECT_EQ(again.chain_code, ref.chain_code);
    EXPECT_EQ(again.expanded, ref.expanded);
  }
}

TEST(Rasterize, TouchingIsNotOverlapping) {
  const Box cell{{0, 0}, {1, 1}};
  // Sharing a side, a corner, or lying inside.
  EXPECT_FALSE(convex_overlaps_open_box(rectangle(1, 0, 1, 1), cell));
  EXPECT_FALSE(convex_overlaps_open_box(rectangle(1, 1, 1, 1), cell));
  EXPECT_FALSE(convex_overlaps_open_box(rectangle(-1, -1, 1, 1), cell));
  EXPECT_TRUE(convex_overlaps_open_box(rectangle(0.25, 0.25, 0.5, 0.5), cell));
  EXPECT_TRUE(convex_overlaps_open_box(rectangle(-5, -5, 10, 10), cell));  // contains the cell
  EXPECT_TRUE(convex_overlaps_open_box(rectangle(0.999, 0.5, 1, 1), cell));
  // A triangle whose hypotenuse passes exactly through the cell's corner (1, 1) from
  // outside: x + y >= 2 touches the corner only.
  EXPECT_FALSE(convex_overlaps_open_box(Polygon{{{2, 0}, {3, 0}, {0, 3}, {0, 2}}}, cell));
  // The same line shifted inwards by a tiny amount enters the cell.
  const double e = std::nextafter(2.0, 0.0);
  EXPECT_TRUE(convex_overlaps_open_box(Polygon{{{e, 0}, {3, 0}, {0, 3}, {0, e}}}, cell));
  // Bounding boxes overlap but a slanted edge separates (the corner-only SAT axis).
  EXPECT_FALSE(convex_overlaps_open_box(Polygon{{{2.1, 0.5}, {2, 2}, {0.5, 2.1}}}, cell));
  // Clockwise input is handled as well.
  EXPECT_TRUE(convex_overlaps_open_box(Polygon{{{0.2, 0.2}, {0.2, 0.8}, {0.8, 0.2}}}, cell));
  EXPECT_FALSE(convex_overlaps_open_box(Polygon{{{2.1, 0.5}, {0.5, 2.1}, {2, 2}}}, cell));
  // A degenerate segment: across the interior, along a side.
  EXPECT_TRUE(convex_overlaps_open_box(Polygon{{{-1, 0.5}, {2, 0.5}}}, cell));
  EXPECT_FALSE(convex_overlaps_open_box(Polygon{{{-1, 1}, {2, 1}}}, cell));
}

TEST(Rasterize, AgreesWithClippedAreaOnRandomPolygons) {
  std::mt19937 rng(2718);
  int overlapping = 0, separate = 0;
  for (int trial = 0; trial < 300; ++trial) {
    OccupancyGrid g(16, 16, 0.5, {-1.0, -1.0});
    const Polygon p = random_convex(rng, -2.0, 8.0);
    const std::size_t added = rasterize_convex(g, p);
    EXPECT_EQ(added, g.blocked_count());
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const double a = clipped_area(p, g.cell_box(x, y));
        if (a > 1e-9) {
          EXPECT_TRUE(g.blocked(x, y)) << "trial " << trial << " cell " << x << "," << y << " area " << a;
          ++overlapping;
        }
        if (!g.blocked(x, y)) {
          EXPECT_LT(a, 1e-9);
          ++separate;
        }
        EXPECT_EQ(g.blocked(x, y), convex_overlaps_open_box(p, g.cell_box(x, y)));
      }
  }
  EXPECT_GT(overlapping, 1000);
  EXPECT_GT(separate, 1000);
}

TEST(Rasterize, GridLineAlignedRectangleBlocksExactlyItsCells) {
  OccupancyGrid g(10, 10, 1.0);
  EXPECT_EQ(rasterize_convex(g, rectangle(2, 3, 4, 2)), 8u);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) EXPECT_EQ(g.blocked(x, y), x >= 2 && x < 6 && y >= 3 && y < 5) << x << "," << y;
  // Far outside the grid: nothing, and no overflow on huge coordinates.
  EXPECT_EQ(rasterize_convex(g, rectangle(1e300, 1e300, 1e300, 1e300)), 0u);
  EXPECT_EQ(rasterize_convex(g, rectangle(-50, -50, 10, 10)), 0u);
  // Again: already blocked cells are not counted twice.
  EXPECT_EQ(rasterize_convex(g, rectangle(2, 3, 4, 2)), 0u);
}

TEST(Rasterize, GridPathsBetweenCentresAvoidObstacleInteriors) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 25; ++trial) {
    OccupancyGrid g(40, 40, 0.25);
    std::vector<Polygon> obstacles;
    for (int k = 0; k < 6; ++k) {
      obstacles.push_back(random_convex(rng, 0.0, 10.0));
      rasterize_convex(g, obstacles.back());
    }
    GridGraph graph(g);
    std::vector<std::pair<int, int>> free;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x)
        if (!g.blocked(x, y)) free.emplace_back(x, y);
    if (free.size() < 2) continue;
    std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
    for (int q = 0; q < 5; ++q) {
      const GridPath p = find_grid_path(graph, free[pick(rng)], free[pick(rng)]);
      for (std::size_t i = 0; i + 1 < p.cells.size(); ++i) {
        const Vec2 a = g.cell_center(p.cells[i].first, p.cells[i].second);
        const Vec2 b = g.cell_center(p.cells[i + 1].first, p.cells[i + 1].second);
        for (int s = 0; s <= 16; ++s) {
          const Vec2 m = a + (b - a) * (s / 16.0);
          for (const Polygon& o : obstacles) ASSERT_NE(locate(o, m), PointLocation::inside) << "trial " << trial;
        }
      }
    }
  }
}
