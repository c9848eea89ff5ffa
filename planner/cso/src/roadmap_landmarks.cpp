// The landmarks of the roadmap's A* heuristic (RoadmapIndex, roadmap_index.hpp).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "freeway/planner/budget.hpp"
#include "roadmap_index.hpp"

namespace freeway::planner::detail {

/// Roadmap distances from landmarks chosen farthest first: the first is node 0, each
/// next the node farthest (by roadmap distance) from those chosen, a node none of them
/// reaches first (lowest id among equals).
void RoadmapIndex::build_landmarks() {
  const std::size_t n = node_vertex.size();
  if (n == 0) return;
  std::vector<double> nearest(n, kInf);
  std::vector<double> dist;
  std::vector<double> rows;  // one row of n per landmark
  // Dijkstra with a binary heap of nodes that moves a node up when its distance drops
  // (pos: its heap index, or none). The distances do not depend on the order nodes of
  // equal distance are settled in.
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> heap, pos(n, none);
  heap.reserve(n);
  auto before = [&](std::uint32_t a, std::uint32_t b) { return dist[a] < dist[b] || (dist[a] == dist[b] && a < b); };
  auto sift_up = [&](std::size_t i) {
    const std::uint32_t v = heap[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!before(v, heap[parent])) break;
      heap[i] = heap[parent];
      pos[heap[i]] = static_cast<std::uint32_t>(i);
      i = parent;
    }
    heap[i] = v;
    pos[v] = static_cast<std::uint32_t>(i);
  };
  auto pop = [&] {
    const std::uint32_t top = heap.front();
    pos[top] = none;
    const std::uint32_t v = heap.back();
    heap.pop_back();
    if (!heap.empty()) {
      std::size_t i = 0;
      const std::size_t m = heap.size();
      for (;;) {
        std::size_t c = 2 * i + 1;
        if (c >= m) break;
        if (c + 1 < m && before(heap[c + 1], heap[c])) ++c;
        if (!before(heap[c], v)) break;
        heap[i] = heap[c];
        pos[heap[i]] = static_cast<std::uint32_t>(i);
        i = c;
      }
      heap[i] = v;
      pos[v] = static_cast<std::uint32_t>(i);
    }
    return top;
  };
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < kLandmarks; ++k) {
    dist.assign(n, kInf);
    dist[next] = 0.0;
    heap.assign(1, next);
    pos[next] = 0;
    std::size_t settled = 0;
    while (!heap.empty()) {
      const std::uint32_t u = pop();
      const double d = dist[u];
      if (++settled % 1024 == 0) check_budget();
      for (std::uint32_t i = arc_begin[u]; i < arc_begin[u + 1]; ++i) {
        const std::uint32_t v = arcs[i].to;
        const double dv = d + arcs[i].weight;
        if (dv < dist[v]) {
          dist[v] = dv;
          if (pos[v] == none) {
            heap.push_back(v);
            sift_up(heap.size() - 1);
          } else {
            sift_up(pos[v]);
          }
        }
      }
    }
    rows.insert(rows.end(), dist.begin(), dist.end());
    ++landmark_count;
    for (std::size_t v = 0; v < n; ++v) nearest[v] = std::min(nearest[v], dist[v]);
    std::size_t far = 0;
    for (std::size_t v = 1; v < n; ++v) {
      if (nearest[v] > nearest[far]) far = v;
    }
    if (!(nearest[far] > 0)) break;  // every node is a landmark already
    next = static_cast<std::uint32_t>(far);
  }
  landmark_dist.assign(n * kLandmarks, 0.0);
  for (std::size_t k = 0; k < landmark_count; ++k) {
    for (std::size_t v = 0; v < n; ++v) landmark_dist[v * kLandmarks + k] = rows[k * n + v];
  }
}

}  // namespace freeway::planner::detail
