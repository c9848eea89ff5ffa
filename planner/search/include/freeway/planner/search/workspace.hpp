#pragma once
/// SearchWorkspace: the per-node state and the open list that every search of the family
/// (search_impl.hpp), the A* core (astar_core.hpp) and the planners' own A* policies share.
///
/// Per-node state lives in flat arrays stamped with a generation, so a new search costs no
/// clearing; the open list is a binary min-heap (an array, as std::priority_queue keeps it)
/// with lazy deletion, whose entries order exactly like (key, tie, node id).

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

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
  const NodeState& state(std::size_t u) const { return states_[u]; }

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

}  // namespace freeway::planner
