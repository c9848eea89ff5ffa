#pragma once
/// Template implementations of the search family declared in search.hpp (included
/// from there; do not include directly).
///
/// Every algorithm keeps per-node state in flat arrays and its open list in a binary
/// heap with lazy deletion (an entry is skipped when popped if a better one for the
/// same node has been pushed since, or the node is already closed). Ties are broken
/// by fixed rules that end with the node id, so results do not depend on anything but
/// the graph, the query and the neighbour order of the graph.
///
/// Edge weights must be non-negative and finite. Heuristics must be admissible (never
/// over-estimate the remaining cost); A* reopens closed nodes when it finds a cheaper
/// way to them, so an admissible but inconsistent heuristic still yields a minimum-cost
/// path.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace freeway::planner {

/// Reusable per-node buffers for search(). Passing the same workspace to many
/// queries avoids allocating and clearing O(node_count) memory for each of them:
/// entries are invalidated by a generation stamp instead. One workspace must not be
/// used by two searches at the same time.
class SearchWorkspace {
 public:
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();

  struct NodeState {
    double g = 0.0;              ///< best known cost from the start (sum of weights)
    std::size_t parent = none;   ///< predecessor on that best path, `none` at the start
    std::uint32_t stamp = 0;     ///< valid only when equal to the workspace generation
    bool closed = false;         ///< expanded with its current g
  };

  struct HeapEntry {
    double key;        ///< priority: g (Dijkstra), g + h (A*), h (best-first)
    double tie;        ///< second priority: h (A*), g (best-first), 0 (Dijkstra)
    double g;          ///< g when pushed; the entry is stale once the node's g is lower
    std::size_t node;  ///< last tie-breaker: the smaller node id first
  };

  /// Starts a new search over `n` nodes: every node reads as unvisited afterwards.
  /// Amortised O(1) unless the node count grows.
  void begin(std::size_t n) {
    if (states_.size() < n) states_.resize(n);
    if (++generation_ == 0) {  // the stamp wrapped: clear once, then start over
      for (NodeState& s : states_) s.stamp = 0;
      generation_ = 1;
    }
    heap_.clear();
    fifo_.clear();
  }

  bool visited(std::size_t u) const { return states_[u].stamp == generation_; }
  /// The node's state; initialises it as unvisited (g = infinity) on first touch in
  /// this search.
  NodeState& touch(std::size_t u) {
    NodeState& s = states_[u];
    if (s.stamp != generation_) {
      s.stamp = generation_;
      s.g = std::numeric_limits<double>::infinity();
      s.parent = none;
      s.closed = false;
    }
    return s;
  }
  NodeState& state(std::size_t u) { return states_[u]; }

  void push(const HeapEntry& e) {
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), later);
  }
  HeapEntry pop() {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    HeapEntry e = heap_.back();
    heap_.pop_back();
    return e;
  }
  bool heap_empty() const { return heap_.empty(); }

  std::vector<std::size_t>& fifo() { return fifo_; }

 private:
  /// Heap order: true when `a` comes out after `b`.
  static bool later(const HeapEntry& a, const HeapEntry& b) {
    if (a.key != b.key) return a.key > b.key;
    if (a.tie != b.tie) return a.tie > b.tie;
    return a.node > b.node;
  }

  std::vector<NodeState> states_;
  std::vector<HeapEntry> heap_;
  std::vector<std::size_t> fifo_;
  std::uint32_t generation_ = 0;
};

namespace search_detail {

inline void reconstruct(SearchWorkspace& ws, std::size_t start, std::size_t goal, SearchResult& r) {
  r.found = true;
  r.cost = ws.state(goal).g;
  r.path.clear();
  for (std::size_t u = goal; u != SearchWorkspace::none; u = ws.state(u).parent) {
    r.path.push_back(u);
    if (u == start) break;
  }
  std::reverse(r.path.begin(), r.path.end());
}

/// Dijkstra (use_heuristic = false) or A* (true).
template <class G>
SearchResult best_cost(const G& graph, std::size_t start, std::size_t goal, bool use_heuristic,
                       SearchWorkspace& ws) {
  SearchResult r;
  ws.begin(graph.node_count());
  auto& s0 = ws.touch(start);
  s0.g = 0.0;
  const double h0 = use_heuristic ? graph.heuristic(start, goal) : 0.0;
  ws.push({h0, h0, 0.0, start});
  while (!ws.heap_empty()) {
    const SearchWorkspace::HeapEntry e = ws.pop();
    SearchWorkspace::NodeState& su = ws.state(e.node);
    if (su.closed || e.g != su.g) continue;  // stale or duplicate entry
    su.closed = true;
    ++r.expanded;
    const std::size_t u = e.node;
    if (u == goal) {
      reconstruct(ws, start, goal, r);
      return r;
    }
    const double gu = su.g;
    graph.for_each_neighbor(u, [&](std::size_t v, double w) {
      const double gv = gu + w;
      SearchWorkspace::NodeState& sv = ws.touch(v);
      if (!(gv < sv.g)) return;
      sv.g = gv;
      sv.parent = u;
      sv.closed = false;  // reopens a closed node (only with an inconsistent heuristic)
      if (use_heuristic) {
        const double h = graph.heuristic(v, goal);
        ws.push({gv + h, h, gv, v});
      } else {
        ws.push({gv, 0.0, gv, v});
      }
    });
  }
  return r;
}

/// Greedy best-first: open list ordered by the heuristic alone; a node's parent is
/// the node that discovered it.
template <class G>
SearchResult greedy(const G& graph, std::size_t start, std::size_t goal, SearchWorkspace& ws) {
  SearchResult r;
  ws.begin(graph.node_count());
  ws.touch(start).g = 0.0;
  ws.push({graph.heuristic(start, goal), 0.0, 0.0, start});
  while (!ws.heap_empty()) {
    const SearchWorkspace::HeapEntry e = ws.pop();
    SearchWorkspace::NodeState& su = ws.state(e.node);
    if (su.closed) continue;
    su.closed = true;
    ++r.expanded;
    const std::size_t u = e.node;
    if (u == goal) {
      reconstruct(ws, start, goal, r);
      return r;
    }
    const double gu = su.g;
    graph.for_each_neighbor(u, [&](std::size_t v, double w) {
      const bool seen = ws.visited(v);
      SearchWorkspace::NodeState& sv = ws.touch(v);
      if (!seen) {
        sv.g = gu + w;
        sv.parent = u;
        ws.push({graph.heuristic(v, goal), sv.g, sv.g, v});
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
  std::vector<std::size_t>& fifo = ws.fifo();
  ws.touch(start).g = 0.0;
  fifo.push_back(start);
  for (std::size_t head = 0; head < fifo.size(); ++head) {
    const std::size_t u = fifo[head];
    SearchWorkspace::NodeState& su = ws.state(u);
    su.closed = true;
    ++r.expanded;
    if (u == goal) {
      reconstruct(ws, start, goal, r);
      return r;
    }
    const double gu = su.g;
    graph.for_each_neighbor(u, [&](std::size_t v, double w) {
      const bool seen = ws.visited(v);
      SearchWorkspace::NodeState& sv = ws.touch(v);
      if (!seen) {
        sv.g = gu + w;
        sv.parent = u;
        fifo.push_back(v);
      } else if (sv.parent == u && gu + w < sv.g) {
        sv.g = gu + w;  // a cheaper parallel edge from the same parent
      }
    });
  }
  return r;
}

}  // namespace search_detail

/// As search(graph, start, goal, algorithm), reusing `workspace`'s buffers. Returns
/// found = false when start or goal is not a node of the graph.
template <class G>
SearchResult search(const G& graph, std::size_t start, std::size_t goal, SearchAlgorithm algorithm,
                    SearchWorkspace& workspace) {
  const std::size_t n = graph.node_count();
  if (start >= n || goal >= n) return {};
  switch (algorithm) {
    case SearchAlgorithm::dijkstra:
      return search_detail::best_cost(graph, start, goal, false, workspace);
    case SearchAlgorithm::astar:
      return search_detail::best_cost(graph, start, goal, true, workspace);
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
