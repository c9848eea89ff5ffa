// The build of the visibility roadmap's index (roadmap_index.hpp): vertices and their
// occurrences, the grid, the point-location slabs, the nodes, the graph's edges (one
// sweep per node) and its arcs, or for a lazy index one node's arcs when a search asks.
// The landmarks are roadmap_landmarks.cpp's.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <utility>
#include <vector>

#include "freeway/core/orient_filter.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "roadmap_grid.hpp"
#include "roadmap_index.hpp"
#include "roadmap_segment.hpp"
#include "roadmap_sweep.hpp"

namespace freeway::planner::detail {
namespace {

struct VecKey {
  std::uint64_t x, y;
  bool operator==(const VecKey&) const = default;
};
struct VecKeyHash {
  std::size_t operator()(const VecKey& k) const {
    return static_cast<std::size_t>(k.x * 0x9E3779B97F4A7C15ULL ^
                                    (k.y + 0x632BE59BD9B4E019ULL + (k.x << 6) + (k.x >> 2)));
  }
};
inline VecKey key_of(Vec2 p) {
  const double x = p.x + 0.0, y = p.y + 0.0;  // -0.0 and 0.0 share a key
  VecKey k{};
  std::memcpy(&k.x, &x, sizeof x);
  std::memcpy(&k.y, &y, sizeof y);
  return k;
}

}  // namespace

RoadmapIndex::RoadmapIndex(CObstacleRegion r, bool lazy_arcs_only) : region(std::move(r)), lazy(lazy_arcs_only) {
  index_vertices();
  build_grid();
  build_slabs();
  build_nodes();
  if (lazy) {
    lazy_arcs = std::make_unique<std::atomic<const std::vector<SweptArc>*>[]>(node_vertex.size());
    return;
  }
  build_edges();
  build_arcs();
}

RoadmapIndex::~RoadmapIndex() {
  if (!lazy_arcs) return;
  for (std::size_t u = 0; u < node_vertex.size(); ++u) delete lazy_arcs[u].load(std::memory_order_acquire);
}

inline void RoadmapIndex::index_vertices() {
  std::unordered_map<VecKey, std::uint32_t, VecKeyHash> id;
  std::vector<std::vector<Occurrence>> per;
  const Box& fb = region.free_box;
  for (std::uint32_t r = 0; r < region.rings.size(); ++r) {
    const auto& v = region.rings[r].vertices;
    const std::size_t n = v.size();
    std::vector<std::uint32_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) {
      auto [it, inserted] = id.emplace(key_of(v[i]), static_cast<std::uint32_t>(verts.size()));
      if (inserted) {
        verts.push_back(v[i]);
        per.emplace_back();
      }
      ids[i] = it->second;
      const Vec2 prev = v[(i + n - 1) % n], next = v[(i + 1) % n];
      per[it->second].push_back({prev, next, r, orient2d_inline(prev, v[i], next)});
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = v[i], b = v[(i + 1) % n];
      // An edge that cannot meet the closed free box never meets a free segment.
      if (std::max(a.x, b.x) < fb.min.x || std::min(a.x, b.x) > fb.max.x || std::max(a.y, b.y) < fb.min.y ||
          std::min(a.y, b.y) > fb.max.y) {
        continue;
      }
      edges.push_back({ids[i], ids[(i + 1) % n]});
      edge_ends.push_back({verts[ids[i]], verts[ids[(i + 1) % n]]});
    }
  }
  occ_begin.assign(verts.size() + 1, 0);
  for (std::size_t i = 0; i < per.size(); ++i)
    occ_begin[i + 1] = occ_begin[i] + static_cast<std::uint32_t>(per[i].size());
  occs.reserve(occ_begin.back());
  for (auto& p : per) occs.insert(occs.end(), p.begin(), p.end());
}

inline void RoadmapIndex::build_grid() {
  const Box& fb = region.free_box;
  const double W = std::max(0.0, fb.width()), H = std::max(0.0, fb.height());
  const double extent = std::max({W, H, 1e-9});
  g0 = {fb.min.x - 1e-9 * extent, fb.min.y - 1e-9 * extent};
  const double GW = W + 2e-9 * extent, GH = H + 2e-9 * extent;
  // About 4.5 region edges per cell: on the MovingAI maps 3 took 2-3 % more instructions
  // (queries and builds), 6 about the same, 2 and 9 4-9 % more.
  const double target = std::clamp(static_cast<double>(edges.size()) / 4.5, 1.0, 4.0e6);
  nx = std::clamp(static_cast<int>(std::ceil(std::sqrt(target * GW / GH))), 1, 2048);
  ny = std::clamp(static_cast<int>(std::ceil(target / nx)), 1, 2048);
  cw = GW / nx;
  ch = GH / ny;
  ex = 1e-6 * cw;
  ey = 1e-6 * ch;
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<std::uint32_t> count(cells + 1, 0);
  for (const Edge& e : edges) {
    for_each_cell(verts[e.a], verts[e.b], [&](std::size_t k) {
      ++count[k + 1];
      return true;
    });
  }
  for (std::size_t k = 0; k < cells; ++k) count[k + 1] += count[k];
  cell_edge_begin = count;
  cell_edges.assign(count.back(), 0);
  for (std::uint32_t id = 0; id < edges.size(); ++id) {
    for_each_cell(verts[edges[id].a], verts[edges[id].b], [&](std::size_t k) {
      cell_edges[count[k]++] = id;
      return true;
    });
  }
}

inline void RoadmapIndex::build_slabs() {
  std::vector<std::uint32_t> count(static_cast<std::size_t>(ny) + 1, 0);
  auto for_each_ring_edge = [&](auto&& f) {
    for (const Polygon& ring : region.rings) {
      const auto& v = ring.vertices;
      for (std::size_t i = 0; i < v.size(); ++i) f(v[i], v[(i + 1) % v.size()]);
    }
  };
  for_each_ring_edge([&](Vec2 a, Vec2 b) {
    for (int r = row(std::min(a.y, b.y)); r <= row(std::max(a.y, b.y)); ++r) ++count[static_cast<std::size_t>(r) + 1];
  });
  for (std::size_t r = 0; r < static_cast<std::size_t>(ny); ++r) count[r + 1] += count[r];
  slab_begin = count;
  slab_edges.resize(count.back());
  for_each_ring_edge([&](Vec2 a, Vec2 b) {
    for (int r = row(std::min(a.y, b.y)); r <= row(std::max(a.y, b.y)); ++r) {
      slab_edges[count[static_cast<std::size_t>(r)]++] = {a, b, std::max(a.x, b.x)};
    }
  });
  for (std::size_t r = 0; r < static_cast<std::size_t>(ny); ++r) {
    std::sort(slab_edges.begin() + slab_begin[r], slab_edges.begin() + slab_begin[r + 1],
              [](const SlabEdge& e, const SlabEdge& f) { return e.max_x > f.max_x; });
  }
}

inline void RoadmapIndex::build_nodes() {
  const Box& fb = region.free_box;
  for (std::uint32_t v = 0; v < verts.size(); ++v) {
    if (!fb.contains(verts[v])) continue;
    bool convex = true;
    for (std::uint32_t k = occ_begin[v]; k < occ_begin[v + 1] && convex; ++k) {
      convex = occs[k].turn > 0;
    }
    if (!convex) continue;
    node_vertex.push_back(v);
    node_ring.push_back(occs[occ_begin[v]].ring);
    // A lazy index has no graph: its nodes' positions are their vertices', its edges the
    // swept arcs (on a 668 m route of 16room_000, the 32 slices' graphs held 26 MB).
    if (!lazy) graph.add_node(verts[v]);
  }
  const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<std::uint32_t> count(cells + 1, 0);
  for (std::uint32_t v : node_vertex) ++count[cell_of(verts[v]) + 1];
  for (std::size_t k = 0; k < cells; ++k) count[k + 1] += count[k];
  cell_node_begin = count;
  cell_nodes.assign(count.back(), 0);
  for (std::uint32_t u = 0; u < node_vertex.size(); ++u) cell_nodes[count[cell_of(verts[node_vertex[u]])]++] = u;
}

inline bool RoadmapIndex::joins(std::uint32_t vp, Vec2 p, std::uint32_t vq, Vec2 q, Scratch& segment) const {
  return passes(vp, p, q) && passes(vq, q, p) && segment_free(p, q, true, true, segment, vp, vq);
}

/// Each pair of nodes is tested from its lexicographically smaller end (x, then y),
/// whose sweep keeps to the half-plane right of it; the edges are added to the graph
/// by node pair, lower id first.
inline void RoadmapIndex::build_edges() {
  Scratch sc(edges.size(), cell_count()), seg(edges.size(), 0);
  struct Found {
    std::uint32_t lo, hi;
    double length;
  };
  std::vector<Found> found;
  for (std::uint32_t u = 0; u < node_vertex.size(); ++u) {
    check_budget();
    const std::uint32_t vu = node_vertex[u];
    const Vec2 p = verts[vu];
    for_each_candidate<false, kBuildBins>(
        p, sc,
        [&](std::uint32_t w) {
          const std::uint32_t vw = node_vertex[w];
          const Vec2 q = verts[vw];
          if (!freeway::detail::lex_less(p, q)) return;
          if (!joins(vu, p, vw, q, seg)) return;
          found.push_back({std::min(u, w), std::max(u, w), distance(p, q)});
        },
        vu, {}, kInf, true);
  }
  std::sort(found.begin(), found.end(),
            [](const Found& a, const Found& b) { return a.lo != b.lo ? a.lo < b.lo : a.hi < b.hi; });
  for (const Found& e : found) graph.add_edge(e.lo, e.hi, e.length);
}

void RoadmapIndex::sweep_node(std::uint32_t u, Scratch& sweep, Scratch& segment, std::vector<SweptArc>& out) const {
  check_budget();
  const std::uint32_t vu = node_vertex[u];
  const Vec2 p = verts[vu];
  out.clear();
  for_each_candidate<false, kBuildBins>(
      p, sweep,
      [&](std::uint32_t w) {
        const std::uint32_t vw = node_vertex[w];
        const Vec2 q = verts[vw];
        if (w == u) return;
        if (const std::vector<SweptArc>* known = lazy_arcs[w].load(std::memory_order_acquire)) {
          // w is swept: the pair is an edge exactly when w's arcs hold u (joins is symmetric).
          const auto it = std::lower_bound(known->begin(), known->end(), u,
                                           [](const SweptArc& a, std::uint32_t v) { return a.to < v; });
          if (it == known->end() || it->to != u) return;
        } else if (!joins(vu, p, vw, q, segment)) {
          return;
        }
        out.push_back({w, corner_side(vu, p, q), distance(p, q)});
      },
      vu, {}, kInf, false);
  std::sort(out.begin(), out.end(), [](const SweptArc& a, const SweptArc& b) { return a.to < b.to; });
}

inline void RoadmapIndex::build_arcs() {
  const std::size_t n = graph.node_count();
  arc_begin.assign(n + 1, 0);
  for (std::size_t u = 0; u < n; ++u)
    arc_begin[u + 1] = arc_begin[u] + static_cast<std::uint32_t>(graph.edges(u).size());
  arcs.reserve(arc_begin.back());
  for (std::size_t u = 0; u < n; ++u) {
    const Vec2 p = verts[node_vertex[u]];
    for (const AdjacencyGraph::Edge& e : graph.edges(u)) {
      const Vec2 q = verts[node_vertex[e.to]];
      const int side = corner_side(node_vertex[u], p, q);
      arcs.push_back({static_cast<std::uint32_t>(e.to), side, e.weight, q});
    }
  }
  for (int t = 0; t < 2; ++t) {
    const int side = t == 0 ? 1 : -1;
    turn_begin[t].assign(n + 1, 0);
    turn_arcs[t].clear();
    for (std::size_t u = 0; u < n; ++u) {
      for (std::uint32_t i = arc_begin[u]; i < arc_begin[u + 1]; ++i) {
        if (arcs[i].side == 0 || arcs[i].side == side) turn_arcs[t].push_back(arcs[i]);
      }
      turn_begin[t][u + 1] = static_cast<std::uint32_t>(turn_arcs[t].size());
    }
  }
}

}  // namespace freeway::planner::detail
