// The CSO planner's fast paths on grid worlds (unit cells as rectangles, a point robot,
// corner-point queries as in the MovingAI any-angle convention):
//  - the union of axis-parallel rectangles against Clipper's (forced by one extra
//    triangle far away): the same region, area and ring corners;
//  - the roadmap's row-indexed point location against CObstacleRegion::locate;
//  - shortest queries (bounded sweeps, connections tested when taken, taut turns,
//    landmark heuristic) against every connection of start and goal searched with the
//    search family's Dijkstra, on rooms with doors, random cells with pinches and mazes
//    where detours force second and unbounded rounds; every path segment free;
//  - the roadmap's edges against the naive build's, with their lengths and order;
//  - the roadmap swept on demand (LazyVisibilityRoadmap): each node's edges those of the
//    eager build in the same order, and its shortest paths as long as the eager roadmap's, the same points
//    whatever was swept before;
//  - the least connection of a point inside an ellipse, against every connection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/cspace.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

/// A grid world: `blocked[y][x]` cells as unit squares, bounds = the grid.
fw::Scenario grid_world(const std::vector<std::vector<bool>>& blocked) {
  fw::Scenario s;
  s.name = "grid";
  const int h = static_cast<int>(blocked.size()), w = static_cast<int>(blocked[0].size());
  s.bounds = {{0, 0}, {double(w), double(h)}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (blocked[y][x]) s.obstacles.push_back({"cell", fw::rectangle(x, y, 1, 1), {}});
  fw::finalize(s);
  return s;
}

std::vector<std::vector<bool>> random_cells(std::mt19937& rng, int w, int h, double density) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<bool>> b(h, std::vector<bool>(w, false));
  for (auto& row : b)
    for (int x = 0; x < w; ++x) row[x] = u(rng) < density;
  return b;
}

std::vector<std::vector<bool>> rooms(std::mt19937& rng, int room, int count) {
  const int n = room * count + 1;
  std::vector<std::vector<bool>> b(n, std::vector<bool>(n, false));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) b[y][x] = x % room == 0 || y % room == 0;
  std::uniform_int_distribution<int> door(1, room - 1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int by = 0; by + room < n; by += room)
    for (int bx = 0; bx + room < n; bx += room) {
      if (bx + room < n - 1 && u(rng) < 0.8) b[by + door(rng)][bx + room] = false;
      if (by + room < n - 1 && u(rng) < 0.8) b[by + room][bx + door(rng)] = false;
    }
  // Open the outer wall in places, knock a few cells out of the walls diagonally.
  for (int k = 0; k < n / 2; ++k) b[rng() % n][rng() % n] = false;
  return b;
}

/// Queries between random free corner points; returns how many found a path.
int compare_queries(const std::vector<std::vector<bool>>& cells, std::mt19937& rng, int queries,
                    const std::string& what) {
  const fw::Scenario s = grid_world(cells);
  const fp::CsoSpace space(s, 0.0, 0.0);
  const fp::VisibilityRoadmap& roadmap = space.roadmap();
  const int h = static_cast<int>(cells.size()), w = static_cast<int>(cells[0].size());
  std::uniform_int_distribution<int> xs(0, w), ys(0, h);
  int found = 0;
  for (int q = 0; q < queries; ++q) {
    const fw::Vec2 a{double(xs(rng)), double(ys(rng))}, b{double(xs(rng)), double(ys(rng))};
    const bool free_a = space.region().is_free(a), free_b = space.region().is_free(b);
    EXPECT_EQ(roadmap.is_free(a), free_a) << what;
    const fp::CsoQueryResult r = space.query(a, b, fp::SearchAlgorithm::astar);
    const fp::CsoQueryResult d = space.query(a, b, fp::SearchAlgorithm::dijkstra);
    if (!free_a) {
      EXPECT_EQ(r.status, fw::PlanStatus::invalid_start) << what;
      continue;
    }
    if (!free_b) {
      EXPECT_EQ(r.status, fw::PlanStatus::invalid_goal) << what;
      continue;
    }
    double want = std::numeric_limits<double>::infinity();
    if (a == b) {
      want = 0;
    } else {
      // Reference: every connection of start and goal (unbounded sweeps, each tested
      // exactly) and the direct segment, then Dijkstra of the search family.
      const fp::CsoQueryResult ref = fp::query_all_connections(space, a, b, fp::SearchAlgorithm::dijkstra);
      if (ref.status == fw::PlanStatus::found) want = ref.length;
    }
    const std::string where = what + " query " + std::to_string(q) + " (" + std::to_string(a.x) + ", " +
                              std::to_string(a.y) + ") -> (" + std::to_string(b.x) + ", " + std::to_string(b.y) + ")";
    if (!std::isfinite(want)) {
      EXPECT_EQ(r.status, fw::PlanStatus::no_path) << where;
      EXPECT_EQ(d.status, fw::PlanStatus::no_path) << where;
      continue;
    }
    ++found;
    EXPECT_EQ(r.status, fw::PlanStatus::found) << where;
    EXPECT_EQ(d.status, fw::PlanStatus::found) << where;
    if (r.status != fw::PlanStatus::found || d.status != fw::PlanStatus::found) continue;
    EXPECT_NEAR(r.length, want, 1e-9 * (1 + want)) << where;
    EXPECT_NEAR(d.length, want, 1e-9 * (1 + want)) << where;
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    for (std::size_t i = 1; i < r.path.size(); ++i)
      EXPECT_TRUE(roadmap.segment_free(r.path[i - 1], r.path[i])) << where;
  }
  return found;
}

}  // namespace

TEST(RectilinearUnion, MatchesClipper) {
  std::mt19937 rng(11);
  for (int t = 0; t < 200; ++t) {
    std::uniform_int_distribution<int> c(0, 12), w(1, 4);
    std::vector<fw::Polygon> in;
    for (int i = 0; i < 1 + t % 30; ++i)
      in.push_back(fw::rectangle(c(rng) * 0.5, c(rng) * 0.5, w(rng) * 0.5, w(rng) * 0.5));
    const std::vector<fw::Polygon> fast = fp::polygon_union(in);
    std::vector<fw::Polygon> with_triangle = in;
    with_triangle.push_back(fw::Polygon{{{100, 100}, {101, 100}, {100, 101}}});
    std::vector<fw::Polygon> clipper = fp::polygon_union(with_triangle);
    std::erase_if(clipper, [](const fw::Polygon& p) { return p.vertices[0].x >= 100; });
    double area_fast = 0, area_clipper = 0;
    std::multiset<std::pair<double, double>> corners_fast, corners_clipper;
    for (const auto& p : fast) {
      area_fast += fw::signed_area(p);
      for (const auto& v : p.vertices) corners_fast.insert({v.x, v.y});
    }
    for (const auto& p : clipper) {
      area_clipper += fw::signed_area(p);
      for (const auto& v : p.vertices) corners_clipper.insert({v.x, v.y});
    }
    EXPECT_EQ(area_fast, area_clipper) << "trial " << t;
    EXPECT_EQ(corners_fast, corners_clipper) << "trial " << t;
    const fp::CObstacleRegion rf{fast, fw::Box{{-1, -1}, {20, 20}}}, rc{clipper, fw::Box{{-1, -1}, {20, 20}}};
    for (double x = -0.25; x < 9; x += 0.25)
      for (double y = -0.25; y < 9; y += 0.25) ASSERT_EQ(rf.locate({x, y}), rc.locate({x, y})) << "trial " << t;
    // Every ring corner turns, and where two cells meet only at a corner both passes
    // through it are convex corners.
    for (const auto& p : fast) {
      const std::size_t n = p.size();
      for (std::size_t i = 0; i < n; ++i) EXPECT_NE(fw::orient2d(p[(i + n - 1) % n], p[i], p[(i + 1) % n]), 0);
    }
  }
  // Two cells touching at a corner: two squares.
  const std::vector<fw::Polygon> pinch = fp::polygon_union({fw::rectangle(0, 0, 1, 1), fw::rectangle(1, 1, 1, 1)});
  ASSERT_EQ(pinch.size(), 2u);
  for (const auto& p : pinch) EXPECT_DOUBLE_EQ(fw::signed_area(p), 1.0);
  // A frame: an outer ring and a hole.
  const std::vector<fw::Polygon> frame = fp::polygon_union(
      {fw::rectangle(0, 0, 3, 1), fw::rectangle(0, 2, 3, 1), fw::rectangle(0, 1, 1, 1), fw::rectangle(2, 1, 1, 1)});
  ASSERT_EQ(frame.size(), 2u);
  EXPECT_DOUBLE_EQ(fw::signed_area(frame[0]) + fw::signed_area(frame[1]), 8.0);
}

TEST(CsoGridQueries, MatchFullSearchOnRandomCells) {
  std::mt19937 rng(5);
  int found = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const int w = 12 + 4 * trial, h = 10 + 3 * trial;
    found += compare_queries(random_cells(rng, w, h, 0.15 + 0.03 * trial), rng, 40, "cells " + std::to_string(trial));
  }
  EXPECT_GT(found, 150);
}

TEST(CsoGridQueries, MatchFullSearchInRooms) {
  std::mt19937 rng(9);
  int found = 0;
  for (int trial = 0; trial < 5; ++trial) {
    found += compare_queries(rooms(rng, 4 + trial, 5), rng, 40, "rooms " + std::to_string(trial));
  }
  EXPECT_GT(found, 100);
}

TEST(CsoGridQueries, DetoursAndWalledInGoals) {
  // A long wall with one gap at the far end: most queries across it are more than 1.25
  // times their straight-line distance (a second round); a walled-in cell is unreachable.
  std::vector<std::vector<bool>> cells(20, std::vector<bool>(30, false));
  for (int y = 0; y < 19; ++y) cells[y][15] = true;
  for (int x = 3; x <= 5; ++x) cells[3][x] = cells[5][x] = true;
  cells[4][3] = cells[4][5] = true;  // the cell (4, 4) walled in
  std::mt19937 rng(2);
  const int found = compare_queries(cells, rng, 80, "wall");
  EXPECT_GT(found, 40);
  const fw::Scenario s = grid_world(cells);
  const fp::CsoSpace space(s, 0.0, 0.0);
  const fp::CsoQueryResult r = space.query({1, 1}, {4.5, 4.5}, fp::SearchAlgorithm::astar);
  EXPECT_EQ(r.status, fw::PlanStatus::no_path);
  const fp::CsoQueryResult across = space.query({14, 2}, {16, 2}, fp::SearchAlgorithm::astar);
  ASSERT_EQ(across.status, fw::PlanStatus::found);
  EXPECT_GT(across.length, 1.25 * 2.0 * 8);
  // The connections reported: those taken and found free.
  for (const auto& [p, q] : across.connections) EXPECT_TRUE(space.roadmap().segment_free(p, q));
}

TEST(CsoGridQueries, RoadmapEdgesMatchTheNaiveBuild) {
  // The indexed build (each pair from its lexicographically smaller end, half-plane
  // sweeps) against every node pair tested against every region edge: the same edges
  // with the same lengths, each node's edges in increasing order of the other end. And
  // the roadmap swept on demand: each node's edges those of the build, in its order.
  std::mt19937 rng(11);
  std::vector<std::vector<std::vector<bool>>> worlds;
  for (int trial = 0; trial < 4; ++trial)
    worlds.push_back(random_cells(rng, 10 + 3 * trial, 8 + 2 * trial, 0.2 + 0.04 * trial));
  worlds.push_back(rooms(rng, 4, 3));
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    const fw::Scenario s = grid_world(worlds[i]);
    const fp::CsoSpace space(s, 0.0, 0.0);
    const fp::AdjacencyGraph& graph = space.roadmap().graph();
    const fp::AdjacencyGraph naive = fp::naive_graph(space.roadmap());
    const fp::LazyVisibilityRoadmap lazy(fp::c_obstacle_region(s, 0.0, 0.0));
    ASSERT_EQ(lazy.node_count(), graph.node_count());
    EXPECT_EQ(lazy.swept_count(), 0u);
    ASSERT_EQ(graph.node_count(), naive.node_count());
    EXPECT_GT(graph.edge_count(), 0u) << "world " << i;
    EXPECT_EQ(graph.edge_count(), naive.edge_count()) << "world " << i;
    for (std::size_t u = 0; u < graph.node_count(); ++u) {
      std::set<std::pair<std::size_t, double>> got, want;
      std::size_t previous = 0;
      bool first = true;
      for (const auto& e : graph.edges(u)) {
        got.emplace(e.to, e.weight);
        EXPECT_TRUE(first || e.to > previous) << "world " << i << " node " << u;
        previous = e.to;
        first = false;
      }
      for (const auto& e : naive.edges(u)) want.emplace(e.to, e.weight);
      EXPECT_EQ(got, want) << "world " << i << " node " << u;
      EXPECT_EQ(lazy.position(u), graph.position(u));
      std::vector<std::pair<std::size_t, double>> in_order;
      for (const auto& e : graph.edges(u)) in_order.emplace_back(e.to, e.weight);
      EXPECT_EQ(lazy.edges(u), in_order) << "world " << i << " node " << u;
    }
    EXPECT_EQ(lazy.swept_count(), graph.node_count());
    EXPECT_EQ(lazy.edge_segments(), space.roadmap().edge_segments());
  }
}

TEST(CsoGridQueries, RoadmapSweptOnDemandGivesShortestPaths) {
  std::mt19937 rng(17);
  std::vector<std::vector<std::vector<bool>>> worlds;
  for (int trial = 0; trial < 3; ++trial) worlds.push_back(random_cells(rng, 20 + 5 * trial, 16, 0.22));
  worlds.push_back(rooms(rng, 5, 4));
  std::vector<std::vector<bool>> wall(20, std::vector<bool>(30, false));
  for (int y = 0; y < 19; ++y) wall[y][15] = true;
  worlds.push_back(wall);
  int found = 0;
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    const fw::Scenario s = grid_world(worlds[i]);
    const fp::CsoSpace space(s, 0.0, 0.0);
    const fp::LazyVisibilityRoadmap lazy(fp::c_obstacle_region(s, 0.0, 0.0));
    const int h = static_cast<int>(worlds[i].size()), w = static_cast<int>(worlds[i][0].size());
    std::uniform_int_distribution<int> xs(0, w), ys(0, h);
    std::vector<std::pair<fw::Vec2, fw::Vec2>> queries;
    std::vector<fp::RoadmapPath> paths;
    while (queries.size() < 30) {
      const fw::Vec2 a{double(xs(rng)), double(ys(rng))}, b{double(xs(rng)), double(ys(rng))};
      if (a == b || !lazy.is_free(a) || !lazy.is_free(b)) continue;
      EXPECT_EQ(space.roadmap().is_free(a), true);
      const fp::RoadmapPath want = space.roadmap().shortest_path(a, b);
      const fp::RoadmapPath got = lazy.shortest_path(a, b);
      const std::string where = "world " + std::to_string(i) + " query " + std::to_string(queries.size());
      ASSERT_EQ(got.found, want.found) << where;
      queries.emplace_back(a, b);
      paths.push_back(got);
      if (!want.found) continue;
      ++found;
      EXPECT_NEAR(got.length, want.length, 1e-9 * (1 + want.length)) << where;
      EXPECT_EQ(got.points.front(), a);
      EXPECT_EQ(got.points.back(), b);
      for (std::size_t k = 1; k < got.points.size(); ++k)
        EXPECT_TRUE(space.roadmap().segment_free(got.points[k - 1], got.points[k])) << where;
    }
    // A second roadmap, asked in the opposite order, sweeps other nodes first: the same paths.
    const fp::LazyVisibilityRoadmap other(fp::c_obstacle_region(s, 0.0, 0.0));
    for (std::size_t k = queries.size(); k-- > 0;) {
      const fp::RoadmapPath again = other.shortest_path(queries[k].first, queries[k].second);
      EXPECT_EQ(again.points, paths[k].points) << "world " << i << " query " << k;
      EXPECT_EQ(again.length, paths[k].length) << "world " << i << " query " << k;
    }
  }
  EXPECT_GT(found, 100);
}

TEST(CsoGridQueries, LeastConnectionInsideAnEllipseIsTheBruteForceLeast) {
  // least_connection (candidates inside the ellipse round p and a focus, tested exactly
  // by increasing |p u| + cost[u]) against every connection of p filtered by the ellipse,
  // with random costs, some infinite: the same least value, at a connection that gives it.
  std::mt19937 rng(19);
  const fw::Scenario s = grid_world(rooms(rng, 5, 4));
  const fp::CsoSpace space(s, 0.0, 0.0);
  const fp::VisibilityRoadmap& roadmap = space.roadmap();
  const fp::AdjacencyGraph& graph = roadmap.graph();
  std::uniform_int_distribution<int> xy(0, 20);
  std::uniform_real_distribution<double> stretch(1.0, 2.0), costs(0.0, 30.0), coin(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  int checked = 0, cut = 0;
  while (checked < 200) {
    const fw::Vec2 p{double(xy(rng)), double(xy(rng))}, focus{double(xy(rng)), double(xy(rng))};
    if (!roadmap.is_free(p)) continue;
    std::vector<double> cost(graph.node_count());
    for (double& c : cost) c = coin(rng) < 0.1 ? inf : costs(rng);
    const double bound = stretch(rng) * fw::distance(p, focus) + 0.5;
    const auto [u, value] = roadmap.least_connection(p, focus, bound, cost);
    // Every connection inside the ellipse counts; those beyond it by the sweep's slack may.
    double inside = inf, loose = inf;
    bool any_loose = false;
    for (const auto& [w, len] : roadmap.connections(p)) {
      const double sum = len + fw::distance(graph.position(w), focus);
      if (sum <= bound) inside = std::min(inside, len + cost[w]);
      if (sum <= bound * (1 + 1e-9)) {
        loose = std::min(loose, len + cost[w]);
        any_loose = true;
      }
      if (sum > bound * (1 + 1e-9) && len + cost[w] < loose) ++cut;
      if (w == u) {
        EXPECT_EQ(value, len + cost[w]) << "the value is that of the connection returned";
      }
    }
    if (!any_loose) {
      EXPECT_EQ(u, static_cast<std::size_t>(-1));
      EXPECT_EQ(value, inf);
    } else {
      ASSERT_NE(u, static_cast<std::size_t>(-1));
      EXPECT_LE(value, inside);
      EXPECT_GE(value, loose);
    }
    ++checked;
  }
  EXPECT_GT(cut, 100);  // connections outside the ellipse that would have given less
}
