#pragma once
/// Template implementations of the search family declared in search.hpp (included
/// from there; do not include directly).
///
/// Every algorithm keeps per-node state in flat arrays and its open list in a binary
/// min-heap (an array, as std::priority_queue keeps it) with lazy deletion: a node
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

namespace freeway::planner {

/// Reusable per-node buffers for search(). Passing the same workspace to many
/// queries avoids allocating and clearing O(node_count) memory for each of them:
/// entries are invalidated by a generation stamp instead. One workspace must not be
/// used by two searches at the same time. Node ids are stored in 32 bits, so graphs
/// may have at most 2^32 - 2 nodes.
class SearchWorkspace {
 public:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::size_t max_nodes = std::size_t{none} - 1;

  struct NodeState {
    double g;              ///< best known cost from the start (sum of weights)
    std::uint32_t parent;  ///< predecessor on that best path, `none` at the start
    std::uint32_t mark;    ///< 2·generation + closed; stale unless the generation matches
  };

  /// An open-list entry: priority key, tie value and node id packed into one unsigned
  /// 128-bit number ordered exactly like (key, tie, node), so the heap compares with a
  /// single branch-free integer comparison. Valid because the bit patterns of
  /// non-negative IEEE doubles and floats order like their values.
  struct HeapEntry {
    unsigned __int128 order;
    std::size_t node() const { return static_cast<std::uint32_t>(order); }
  };

  /// Starts a new search over `n` nodes: every node reads as unvisited afterwards.
  /// Amortised O(1) unless the node count grows.
  void begin(std::size_t n) {
    if (states_.size() < n) states_.resize(n, NodeState{0.0, none, 0});
    if (++generation_ >= (1u << 31)) {  // the stamp would wrap: clear once, start over
      for (NodeState& s : states_) s.mark = 0;
      generation_ = 1;
    }
    heap_.clear();
    has_next_ = false;
    fifo_.clear();
  }

  bool visited(std::size_t u) const { return (states_[u].mark >> 1) == generation_; }
  bool closed(std::size_t u) const { return states_[u].mark == 2 * generation_ + 1; }
  void close(std::size_t u) { states_[u].mark = 2 * generation_ + 1; }
  void reopen(std::size_t u) { states_[u].mark = 2 * generation_; }
  /// The node's state; initialises it as unvisited (g = infinity, open) on first touch
  /// in this search.
  NodeState& touch(std::size_t u) {
    NodeState& s = states_[u];
    if ((s.mark >> 1) != generation_) {
      s.mark = 2 * generation_;
      s.g = std::numeric_limits<double>::infinity();
      s.parent = none;
    }
    return s;
  }
  NodeState& state(std::size_t u) { return states_[u]; }

  /// Pushes a node with priority `key` and tie value `tie` (both >= 0; smaller first).
  void push(double key, float tie, std::size_t node) {
    const auto kb = std::bit_cast<std::uint64_t>(key + 0.0);  // + 0.0 turns -0 into +0
    const auto tb = std::bit_cast<std::uint32_t>(tie + 0.0f);
    HeapEntry e{(static_cast<unsigned __int128>(kb) << 64) | (static_cast<std::uint64_t>(tb) << 32) |
                static_cast<std::uint32_t>(node)};
    // An entry below everything queued waits in `next_` instead of the heap: A*
    // usually expands such a node right away, which then costs no heap operation.
    // The order entries come out in is the heap's order all the same.
    if (has_next_) {
      if (e.order < next_.order) std::swap(next_, e);
      heap_push(e);
    } else if (heap_.empty() || e.order < heap_.front().order) {
      next_ = e;
      has_next_ = true;
    } else {
      heap_push(e);
    }
  }
  /// Removes and returns the smallest entry.
  HeapEntry pop() {
    if (has_next_) {
      has_next_ = false;
      return next_;
    }
    return heap_pop();
  }
  bool heap_empty() const { return !has_next_ && heap_.empty(); }

  std::vector<std::uint32_t>& fifo() { return fifo_; }

 private:
  void heap_push(HeapEntry e) { sift_up(heap_.size(), e); }
  /// Bottom-up pop: the hole left at the root descends along the smaller children to a
  /// leaf (one branch-free comparison per level), then the last entry is sifted up.
  HeapEntry heap_pop() {
    const HeapEntry top = heap_.front();
    const HeapEntry last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n == 0) return top;
    std::size_t hole = 0;
    for (std::size_t c = 1; c < n; c = 2 * hole + 1) {
      if (c + 1 < n) c += static_cast<std::size_t>(heap_[c + 1].order < heap_[c].order);
      heap_[hole] = heap_[c];
      hole = c;
    }
    sift_up(hole, last);
    return top;
  }
  /// Places `e` at index `i` (== size() to append) and moves it up to its place.
  void sift_up(std::size_t i, HeapEntry e) {
    if (i == heap_.size()) heap_.push_back(e);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!(e.order < heap_[parent].order)) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = e;
  }

  std::vector<NodeState> states_;
  std::vector<HeapEntry> heap_;
  HeapEntry next_{};  // the smallest entry when has_next_; never also in heap_
  bool has_next_ = false;
  std::vector<std::uint32_t> fifo_;
  std::uint32_t generation_ = 0;
};

namespace search_detail {

/// Relative improvement below which a closed node is not reopened by A*.
inline constexpr double kReopenTolerance = 1e-12;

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

/// Dijkstra (kHeuristic = false) or A* (true).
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
  while (!ws.heap_empty()) {
    const std::size_t u = ws.pop().node();
    // Lazy deletion: a node's priority grows with its g, so its best entry comes out
    // first and closes it; later entries for it are skipped here.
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
      const double gv = gu + w;
      SearchWorkspace::NodeState& sv = ws.touch(v);
      if (!(gv < sv.g)) return;
      if (ws.closed(v)) {
        // Reopened only for a real improvement (possible with an inconsistent
        // heuristic), not for the rounding difference between two sums of the same
        // weights in another order.
        if (!(gv < sv.g - kReopenTolerance * sv.g)) return;
        ws.reopen(v);
      }
      sv.g = gv;
      sv.parent = static_cast<std::uint32_t>(u);
      if constexpr (kHeuristic) {
        const double h = graph.heuristic(v, goal);
        ws.push(gv + h, static_cast<float>(h), v);
      } else {
        ws.push(gv, 0.0f, v);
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
