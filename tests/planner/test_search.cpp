#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "freeway/planner/search/search.hpp"

using namespace freeway;
using namespace freeway::planner;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr SearchAlgorithm kAll[] = {SearchAlgorithm::dijkstra, SearchAlgorithm::astar, SearchAlgorithm::bfs,
                                    SearchAlgorithm::best_first};

/// A random graph whose weights are at least the Euclidean distance between the
/// endpoints (so the A* heuristic is admissible). Edges are unique and loop-free.
AdjacencyGraph random_graph(std::mt19937& rng, std::size_t n, double edge_probability) {
  std::uniform_real_distribution<double> coord(0.0, 10.0), stretch(1.0, 2.0), unit(0.0, 1.0);
  AdjacencyGraph g;
  for (std::size_t i = 0; i < n; ++i) g.add_node({coord(rng), coord(rng)});
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t v = u + 1; v < n; ++v)
      if (unit(rng) < edge_probability) {
        // Some edges exactly as long as the straight line: heuristic ties.
        const double s = unit(rng) < 0.3 ? 1.0 : stretch(rng);
        g.add_edge(u, v, distance(g.position(u), g.position(v)) * s);
      }
  return g;
}

std::vector<std::vector<double>> floyd(const AdjacencyGraph& g, bool hops) {
  const std::size_t n = g.node_count();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, kInf));
  for (std::size_t u = 0; u < n; ++u) {
    d[u][u] = 0.0;
    for (const auto& e : g.edges(u)) d[u][e.to] = std::min(d[u][e.to], hops ? 1.0 : e.weight);
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (d[i][k] + d[k][j] < d[i][j]) d[i][j] = d[i][k] + d[k][j];
  return d;
}

/// Bellman–Ford from one source, as an independent check of Floyd.
std::vector<double> bellman_ford(const AdjacencyGraph& g, std::size_t s) {
  std::vector<double> d(g.node_count(), kInf);
  d[s] = 0.0;
  for (std::size_t round = 0; round < g.node_count(); ++round)
    for (std::size_t u = 0; u < g.node_count(); ++u)
      for (const auto& e : g.edges(u))
        if (d[u] + e.weight < d[e.to]) d[e.to] = d[u] + e.weight;
  return d;
}

double min_edge(const AdjacencyGraph& g, std::size_t u, std::size_t v) {
  double w = kInf;
  for (const auto& e : g.edges(u))
    if (e.to == v) w = std::min(w, e.weight);
  return w;
}

/// Checks that the path runs start..goal over existing edges and returns its weight.
double path_weight(const AdjacencyGraph& g, const std::vector<std::size_t>& path) {
  double w = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double e = min_edge(g, path[i], path[i + 1]);
    EXPECT_LT(e, kInf) << "no edge " << path[i] << "-" << path[i + 1];
    w += e;
  }
  return w;
}

bool loopless(const std::vector<std::size_t>& path) {
  std::set<std::size_t> s(path.begin(), path.end());
  return s.size() == path.size();
}

void all_simple_paths(const AdjacencyGraph& g, std::size_t u, std::size_t goal, std::vector<char>& on, double cost,
                      std::vector<double>& out) {
  if (u == goal) {
    out.push_back(cost);
    return;
  }
  on[u] = 1;
  std::set<std::size_t> seen;
  for (const auto& e : g.edges(u)) {
    if (on[e.to] || !seen.insert(e.to).second) continue;
    all_simple_paths(g, e.to, goal, on, cost + min_edge(g, u, e.to), out);
  }
  on[u] = 0;
}

/// A path 0-1-2-...-n-1 with weight 2 per edge.
struct Line {
  std::size_t n;
  std::size_t node_count() const { return n; }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    if (u > 0) f(u - 1, 2.0);
    if (u + 1 < n) f(u + 1, 2.0);
  }
  double heuristic(std::size_t u, std::size_t v) const { return u > v ? double(u - v) : double(v - u); }
};

/// Edges 0-1 (1), 0-2 (4), 1-2 (1), 2-3 (5); goal 3. h(1) = 6 equals the true remaining
/// cost (admissible) but exceeds 1 + h(2) = 1 (inconsistent).
struct Inconsistent {
  std::size_t node_count() const { return 4; }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    static const std::vector<std::vector<std::pair<std::size_t, double>>> adj = {
        {{1, 1.0}, {2, 4.0}}, {{0, 1.0}, {2, 1.0}}, {{0, 4.0}, {1, 1.0}, {3, 5.0}}, {{2, 5.0}}};
    for (auto [v, w] : adj[u]) f(v, w);
  }
  double heuristic(std::size_t u, std::size_t) const {
    static const double h[] = {0.0, 6.0, 0.0, 0.0};
    return h[u];
  }
};

}  // namespace

TEST(SearchNames, RoundTrip) {
  for (SearchAlgorithm a : kAll) {
    auto parsed = parse_search(to_string(a));
    ASSERT_TRUE(parsed.has_value()) << to_string(a);
    EXPECT_EQ(*parsed, a);
  }
  EXPECT_EQ(to_string(SearchAlgorithm::best_first), "best-first");
  EXPECT_FALSE(parse_search("a*").has_value());
  EXPECT_FALSE(parse_search("").has_value());
  EXPECT_FALSE(parse_search("Dijkstra").has_value());
}

TEST(AdjacencyGraph, CountsNodesAndEdges) {
  AdjacencyGraph g;
  EXPECT_EQ(g.add_node({0, 0}), 0u);
  EXPECT_EQ(g.add_node({3, 4}), 1u);
  g.add_edge(0, 1, 5.0);
  EXPECT_EQ(g.node_count(), 2u);
  EXPECT_EQ(g.edge_count(), 1u);
  ASSERT_EQ(g.edges(0).size(), 1u);
  ASSERT_EQ(g.edges(1).size(), 1u);
  EXPECT_EQ(g.edges(1)[0].to, 0u);
  EXPECT_DOUBLE_EQ(g.heuristic(0, 1), 5.0);
  EXPECT_THROW(g.add_edge(0, 2, 1.0), std::out_of_range);
  EXPECT_THROW(g.add_edge(0, 1, -1.0), std::invalid_argument);
}

TEST(Search, DijkstraAndAStarMatchBruteForce) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = 2 + trial % 25;
    AdjacencyGraph g = random_graph(rng, n, trial % 3 == 0 ? 0.15 : 0.35);
    const auto d = floyd(g, false);
    SearchWorkspace ws;  // shared across queries of different graphs
    for (std::size_t s = 0; s < n; ++s) {
      const auto bf = bellman_ford(g, s);
      for (std::size_t t = 0; t < n; ++t) {
        ASSERT_NEAR(bf[t] == kInf ? -1 : bf[t], d[s][t] == kInf ? -1 : d[s][t], 1e-9);
        for (SearchAlgorithm a : {SearchAlgorithm::dijkstra, SearchAlgorithm::astar}) {
          SearchResult r = search(g, s, t, a, ws);
          if (d[s][t] == kInf) {
            EXPECT_FALSE(r.found);
            EXPECT_TRUE(r.path.empty());
            continue;
          }
          ASSERT_TRUE(r.found) << to_string(a) << " trial " << trial << " " << s << "->" << t;
          EXPECT_NEAR(r.cost, d[s][t], 1e-9) << to_string(a);
          ASSERT_FALSE(r.path.empty());
          EXPECT_EQ(r.path.front(), s);
          EXPECT_EQ(r.path.back(), t);
          EXPECT_TRUE(loopless(r.path));
          EXPECT_NEAR(path_weight(g, r.path), r.cost, 1e-9);
          EXPECT_GE(r.expanded, 1u);
        }
      }
    }
  }
}

TEST(Search, AStarExpandsNoMoreThanDijkstraOnAverage) {
  std::mt19937 rng(7);
  std::size_t da = 0, dd = 0;
  for (int trial = 0; trial < 20; ++trial) {
    AdjacencyGraph g = random_graph(rng, 60, 0.1);
    for (std::size_t t = 1; t < 60; t += 7) {
      dd += search(g, 0, t, SearchAlgorithm::dijkstra).expanded;
      da += search(g, 0, t, SearchAlgorithm::astar).expanded;
    }
  }
  EXPECT_LE(da, dd);
}

TEST(Search, BfsFindsFewestEdgesAndReportsTrueWeight) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 2 + trial % 20;
    AdjacencyGraph g = random_graph(rng, n, 0.25);
    const auto hops = floyd(g, true);
    for (std::size_t s = 0; s < n; ++s)
      for (std::size_t t = 0; t < n; ++t) {
        SearchResult r = search(g, s, t, SearchAlgorithm::bfs);
        if (hops[s][t] == kInf) {
          EXPECT_FALSE(r.found);
          continue;
        }
        ASSERT_TRUE(r.found);
        EXPECT_EQ(r.path.size() - 1, static_cast<std::size_t>(hops[s][t]));
        EXPECT_EQ(r.path.front(), s);
        EXPECT_EQ(r.path.back(), t);
        EXPECT_NEAR(path_weight(g, r.path), r.cost, 1e-9);
      }
  }
}

TEST(Search, BestFirstFindsAValidPathWhenReachable) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 2 + trial % 20;
    AdjacencyGraph g = random_graph(rng, n, 0.25);
    const auto d = floyd(g, false);
    for (std::size_t s = 0; s < n; ++s)
      for (std::size_t t = 0; t < n; ++t) {
        SearchResult r = search(g, s, t, SearchAlgorithm::best_first);
        ASSERT_EQ(r.found, d[s][t] < kInf);
        if (!r.found) continue;
        EXPECT_EQ(r.path.front(), s);
        EXPECT_EQ(r.path.back(), t);
        EXPECT_TRUE(loopless(r.path));
        EXPECT_NEAR(path_weight(g, r.path), r.cost, 1e-9);
        EXPECT_GE(r.cost, d[s][t] - 1e-9);
      }
  }
}

TEST(Search, BestFirstFollowsTheHeuristicOnly) {
  // 0 -> 1 is cheap but leads away from the goal; 0 -> 2 is expensive but close to it.
  AdjacencyGraph g;
  g.add_node({0, 0});   // 0 start
  g.add_node({-1, 0});  // 1
  g.add_node({4, 0});   // 2
  g.add_node({5, 0});   // 3 goal
  g.add_edge(0, 1, 1.0);
  g.add_edge(1, 3, 6.0);
  g.add_edge(0, 2, 100.0);
  g.add_edge(2, 3, 1.0);
  SearchResult greedy = search(g, 0, 3, SearchAlgorithm::best_first);
  ASSERT_TRUE(greedy.found);
  EXPECT_EQ(greedy.path, (std::vector<std::size_t>{0, 2, 3}));
  EXPECT_DOUBLE_EQ(greedy.cost, 101.0);
  SearchResult best = search(g, 0, 3, SearchAlgorithm::astar);
  EXPECT_EQ(best.path, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_DOUBLE_EQ(best.cost, 7.0);
}

TEST(Search, ParallelEdgesUseTheCheapest) {
  AdjacencyGraph g;
  g.add_node({0, 0});
  g.add_node({1, 0});
  g.add_edge(0, 1, 5.0);
  g.add_edge(0, 1, 2.0);
  for (SearchAlgorithm a : kAll) {
    SearchResult r = search(g, 0, 1, a);
    ASSERT_TRUE(r.found);
    EXPECT_DOUBLE_EQ(r.cost, 2.0) << to_string(a);
  }
}

TEST(Search, UnreachableGoalIsNotFound) {
  AdjacencyGraph g;
  for (int i = 0; i < 5; ++i) g.add_node({double(i), 0.0});
  g.add_edge(0, 1, 1.0);
  g.add_edge(1, 2, 1.0);
  g.add_edge(3, 4, 1.0);
  for (SearchAlgorithm a : kAll) {
    SearchResult r = search(g, 0, 4, a);
    EXPECT_FALSE(r.found) << to_string(a);
    EXPECT_TRUE(r.path.empty());
    EXPECT_EQ(r.cost, kInf);
    EXPECT_EQ(r.expanded, 3u) << to_string(a);  // the whole component of the start
  }
  EXPECT_TRUE(k_shortest_paths(g, 0, 4, 3).empty());
  // Out-of-range ids are not found either.
  EXPECT_FALSE(search(g, 0, 9, SearchAlgorithm::astar).found);
  EXPECT_FALSE(search(g, 9, 0, SearchAlgorithm::dijkstra).found);
}

TEST(Search, StartEqualsGoal) {
  AdjacencyGraph g;
  g.add_node({0, 0});
  g.add_node({1, 0});
  g.add_edge(0, 1, 1.0);
  for (SearchAlgorithm a : kAll) {
    SearchResult r = search(g, 1, 1, a);
    ASSERT_TRUE(r.found);
    EXPECT_EQ(r.path, std::vector<std::size_t>{1});
    EXPECT_EQ(r.cost, 0.0);
    EXPECT_EQ(r.expanded, 1u);
  }
  auto k = k_shortest_paths(g, 1, 1, 4);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_EQ(k[0].path, std::vector<std::size_t>{1});
  EXPECT_EQ(k[0].cost, 0.0);
  // A single isolated node.
  AdjacencyGraph one;
  one.add_node({0, 0});
  EXPECT_TRUE(search(one, 0, 0, SearchAlgorithm::bfs).found);
}

TEST(Search, DeterministicTieBreaking) {
  // A 6x6 lattice with unit weights has many equal-cost paths; every run (and a
  // fresh or reused workspace) must return the same one.
  AdjacencyGraph g;
  const int w = 6;
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) g.add_node({double(x), double(y)});
  for (int y = 0; y < w; ++y)
    for (int x = 0; x < w; ++x) {
      if (x + 1 < w) g.add_edge(y * w + x, y * w + x + 1, 1.0);
      if (y + 1 < w) g.add_edge(y * w + x, (y + 1) * w + x, 1.0);
    }
  SearchWorkspace ws;
  for (SearchAlgorithm a : kAll) {
    const SearchResult ref = search(g, 0, w * w - 1, a);
    ASSERT_TRUE(ref.found);
    if (a != SearchAlgorithm::best_first) {
      EXPECT_DOUBLE_EQ(ref.cost, 10.0);
    }
    for (int run = 0; run < 5; ++run) {
      search(g, 3, 20, a, ws);  // an unrelated query in between
      const SearchResult again = search(g, 0, w * w - 1, a, ws);
      EXPECT_EQ(again.path, ref.path);
      EXPECT_EQ(again.expanded, ref.expanded);
    }
  }
}

TEST(Search, WorksOnAnImplicitGraph) {
  // A graph type other than AdjacencyGraph.
  Line line{50};
  for (SearchAlgorithm a : kAll) {
    SearchResult r = search(line, 10, 40, a);
    ASSERT_TRUE(r.found);
    EXPECT_DOUBLE_EQ(r.cost, 60.0);
    EXPECT_EQ(r.path.size(), 31u);
  }
}

TEST(Search, InconsistentAdmissibleHeuristicStillOptimal) {
  // h is admissible but inconsistent; a closed node must be reopened.
  SearchResult r = search(Inconsistent{}, 0, 3, SearchAlgorithm::astar);
  ASSERT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.cost, 7.0);
  EXPECT_EQ(r.path, (std::vector<std::size_t>{0, 1, 2, 3}));
}

TEST(KShortestPaths, MatchesEnumerationOfSimplePaths) {
  std::mt19937 rng(4242);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = 2 + trial % 8;
    AdjacencyGraph g = random_graph(rng, n, 0.5);
    for (std::size_t s = 0; s < n; ++s)
      for (std::size_t t = 0; t < n; t += 2) {
        std::vector<double> all;
        std::vector<char> on(n, 0);
        all_simple_paths(g, s, t, on, 0.0, all);
        std::sort(all.begin(), all.end());
        for (std::size_t k : {1u, 3u, 10u}) {
          auto paths = k_shortest_paths(g, s, t, k);
          ASSERT_EQ(paths.size(), std::min(k, all.size())) << "trial " << trial << " " << s << "->" << t << " k=" << k;
          std::set<std::vector<std::size_t>> distinct;
          for (std::size_t i = 0; i < paths.size(); ++i) {
            const SearchResult& p = paths[i];
            EXPECT_TRUE(p.found);
            EXPECT_NEAR(p.cost, all[i], 1e-9) << "path " << i;
            EXPECT_NEAR(path_weight(g, p.path), p.cost, 1e-9);
            EXPECT_EQ(p.path.front(), s);
            EXPECT_EQ(p.path.back(), t);
            EXPECT_TRUE(loopless(p.path));
            EXPECT_TRUE(distinct.insert(p.path).second) << "duplicate path " << i;
            if (i > 0) {
              EXPECT_GE(p.cost, paths[i - 1].cost);
            }
          }
          if (!paths.empty()) {
            EXPECT_NEAR(paths[0].cost, search(g, s, t, SearchAlgorithm::dijkstra).cost, 1e-12);
          }
        }
      }
  }
}

TEST(KShortestPaths, ZeroKAndDeterminism) {
  std::mt19937 rng(5);
  AdjacencyGraph g = random_graph(rng, 9, 0.5);
  EXPECT_TRUE(k_shortest_paths(g, 0, 5, 0).empty());
  auto a = k_shortest_paths(g, 0, 5, 8);
  auto b = k_shortest_paths(g, 0, 5, 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].path, b[i].path);
}
