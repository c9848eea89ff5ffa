#pragma once
/// Template implementations of the search family declared in search.hpp (included
/// from there; do not include directly).
///
/// Dijkstra and A* are policies of the A* core (astar_core.hpp); best-first and BFS have
/// loops of their own. Every algorithm keeps per-node state in flat arrays and its open
/// list in a binary min-heap (SearchWorkspace, workspace.hpp) with lazy deletion: a node
/// improved while open is pushed again, and entries of a node already closed are
/// skipped when popped. Ties are broken by fixed rules that end with the node id:
/// Dijkstra (g, id), A* (g + h, h, id), best-first (h, id), BFS (discovery order); so
/// results depend on nothing but the graph, the query and the neighbour order of the
/// graph.
///
/// Edge weights must be non-negative and finite. Heuristics must be admissible (never
/// over-estimate the remaining cost); A* reopens a closed node when it finds a way to
/// it cheaper by more than a relative 1e-12 (more than rounding), so an admissible but
/// inconsistent heuristic still yields a minimum-cost path.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "freeway/planner/budget.hpp"
#include "freeway/planner/search/astar_core.hpp"
#include "freeway/planner/search/workspace.hpp"

namespace freeway::planner {

namespace search_detail {

inline void reconstruct(SearchWorkspace& ws, std::size_t start, std::size_t goal, SearchResult& r) {
  r.found = true;
  r.cost = ws.state(goal).g;
  r.path.clear();
  for (std::size_t u = goal;; u = ws.state(u).parent) {
    r.path.push_back(u);
    if (u == start || ws.state(u).parent == SearchWorkspace::none) break;
  }
  std::reverse(r.path.begin(), r.path.end());
}

/// Dijkstra (kHeuristic = false) or A* (true) over a graph of the family's interface: the
/// A* core with the graph's neighbours and heuristic.
template <bool kH, class G>
struct GraphPolicy {
  static constexpr bool kHeuristic = kH;
  static constexpr bool kPruneUnreachable = false;
  static constexpr bool kSpecialEntries = false;
  const G& graph;
  std::size_t goal;
  double heuristic(std::size_t v) const { return graph.heuristic(v, goal); }
  bool is_goal(std::size_t u) const { return u == goal; }
  template <class Relax>
  void expand(std::size_t u, double, Relax&& relax) const {
    graph.for_each_neighbor(u, relax);
  }
};

template <bool kHeuristic, class G>
SearchResult best_cost(const G& graph, std::size_t start, std::size_t goal, SearchWorkspace& ws) {
  SearchResult r;
  ws.begin(graph.node_count());
  ws.touch(start).g = 0.0;
  if constexpr (kHeuristic) {
    const double h0 = graph.heuristic(start, goal);
    ws.push(h0, static_cast<float>(h0), start);
  } else {
    ws.push(0.0, 0.0f, start);
  }
  GraphPolicy<kHeuristic, G> policy{graph, goal};
  const AStarRun run = astar_core(ws, policy);
  r.expanded = run.expanded;
  if (run.found) reconstruct(ws, start, goal, r);
  return r;
}

/// Greedy best-first: open list ordered by the heuristic alone; a node's parent is
/// the node that discovered it.
template <class G>
SearchResult greedy(const G& graph, std::size_t start, std::size_t goal, SearchWorkspace& ws) {
  SearchResult r;
  ws.begin(graph.node_count());
  ws.touch(start).g = 0.0;
  ws.push(graph.heuristic(start, goal), 0.0f, start);
  while (!ws.heap_empty()) {
    const std::size_t u = ws.pop().node();
    if (ws.closed(u)) continue;
    ws.close(u);
    ++r.expanded;
    check_budget();
    if (u == goal) {
      reconstruct(ws, start, goal, r);
      return r;
    }
    const double gu = ws.state(u).g;
    graph.for_each_neighbor(u, [&](std::size_t v, double w) {
      const bool seen = ws.visited(v);
      SearchWorkspace::NodeState& sv = ws.touch(v);
      if (!seen) {
        sv.g = gu + w;
        sv.parent = static_cast<std::uint32_t>(u);
        ws.push(graph.heuristic(v, goal), 0.0f, v);
      } else if (sv.parent == u && gu + w < sv.g) {
        sv.g = gu + w;  // a cheaper parallel edge from the same parent
      }
    });
  }
  return r;
}

/// Breadth-first: fewest edges; ties in hop count go to the first discovered.
template <class G>
SearchResult breadth_first(const G& graph, std::size_t start, std::size_t goal, SearchWorkspace& ws) {
  SearchResult r;
  ws.begin(graph.node_count());
  std::vector<std::uint32_t>& fifo = ws.fifo();
  ws.touch(start).g = 0.0;
  fifo.push_back(static_cast<std::uint32_t>(start));
  for (std::size_t head = 0; head < fifo.size(); ++head) {
    const std::size_t u = fifo[head];
    ws.close(u);
    ++r.expanded;
    check_budget();
    if (u == goal) {
      reconstruct(ws, start, goal, r);
      return r;
    }
    const double gu = ws.state(u).g;
    graph.for_each_neighbor(u, [&](std::size_t v, double w) {
      const bool seen = ws.visited(v);
      SearchWorkspace::NodeState& sv = ws.touch(v);
      if (!seen) {
        sv.g = gu + w;
        sv.parent = static_cast<std::uint32_t>(u);
        fifo.push_back(static_cast<std::uint32_t>(v));
      } else if (sv.parent == u && gu + w < sv.g) {
        sv.g = gu + w;  // a cheaper parallel edge from the same parent
      }
    });
  }
  return r;
}

}  // namespace search_detail

/// As search(graph, start, goal, algorithm), reusing `workspace`'s buffers. Returns
/// found = false when start or goal is not a node of the graph; throws
/// std::length_error for a graph of more than 2^32 - 2 nodes.
template <class G>
SearchResult search(const G& graph, std::size_t start, std::size_t goal, SearchAlgorithm algorithm,
                    SearchWorkspace& workspace) {
  const std::size_t n = graph.node_count();
  if (n > SearchWorkspace::max_nodes) throw std::length_error("search: more than 2^32 - 2 nodes");
  if (start >= n || goal >= n) return {};
  switch (algorithm) {
    case SearchAlgorithm::dijkstra:
      return search_detail::best_cost<false>(graph, start, goal, workspace);
    case SearchAlgorithm::astar:
      return search_detail::best_cost<true>(graph, start, goal, workspace);
    case SearchAlgorithm::bfs:
      return search_detail::breadth_first(graph, start, goal, workspace);
    case SearchAlgorithm::best_first:
      return search_detail::greedy(graph, start, goal, workspace);
  }
  return {};
}

template <class G>
SearchResult search(const G& graph, std::size_t start, std::size_t goal, SearchAlgorithm algorithm) {
  SearchWorkspace workspace;
  return search(graph, start, goal, algorithm, workspace);
}

}  // namespace freeway::planner
