#include "freeway/planner/cso/roadmap.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "freeway/planner/cso/testing/baselines.hpp"
#include "roadmap_grid.hpp"
#include "roadmap_index.hpp"
#include "roadmap_query.hpp"
#include "roadmap_segment.hpp"
#include "roadmap_sweep.hpp"

namespace freeway::planner {

VisibilityRoadmap::VisibilityRoadmap(CObstacleRegion region)
    : index_(std::make_unique<detail::RoadmapIndex>(std::move(region))) {}
VisibilityRoadmap::~VisibilityRoadmap() = default;
VisibilityRoadmap::VisibilityRoadmap(VisibilityRoadmap&&) noexcept = default;
VisibilityRoadmap& VisibilityRoadmap::operator=(VisibilityRoadmap&&) noexcept = default;

const CObstacleRegion& VisibilityRoadmap::region() const {
  return index_->region;
}
const AdjacencyGraph& VisibilityRoadmap::graph() const {
  return index_->graph;
}
std::size_t VisibilityRoadmap::node_count() const {
  return index_->graph.node_count();
}
std::size_t VisibilityRoadmap::edge_count() const {
  return index_->graph.edge_count();
}
std::size_t VisibilityRoadmap::node_ring(std::size_t u) const {
  return index_->node_ring[u];
}

bool VisibilityRoadmap::segment_free(Vec2 p, Vec2 q) const {
  return index_->segment_free(p, q, false, false, index_->buffers().segment);
}

bool VisibilityRoadmap::is_free(Vec2 p) const {
  return index_->is_free(p);
}

std::vector<std::pair<std::size_t, double>> VisibilityRoadmap::connections(Vec2 p) const {
  std::vector<std::pair<std::size_t, double>> out;
  index_->connections(p, out);
  return out;
}

std::pair<std::size_t, double> VisibilityRoadmap::least_connection(Vec2 p, Vec2 focus, double bound,
                                                                   const std::vector<double>& cost) const {
  return index_->least_connection(p, focus, bound, cost);
}

void VisibilityRoadmap::prepare_shortest_paths() const {
  index_->prepare_landmarks();
}

RoadmapPath VisibilityRoadmap::shortest_path(Vec2 start, Vec2 goal, bool heuristic) const {
  RoadmapPath out;
  index_->shortest_path(start, goal, heuristic, out);
  return out;
}

std::vector<std::pair<Vec2, Vec2>> VisibilityRoadmap::edge_segments() const {
  std::vector<std::pair<Vec2, Vec2>> out;
  const AdjacencyGraph& g = index_->graph;
  for (std::size_t u = 0; u < g.node_count(); ++u) {
    for (const auto& e : g.edges(u)) {
      if (e.to > u) out.emplace_back(g.position(u), g.position(e.to));
    }
  }
  return out;
}

LazyVisibilityRoadmap::LazyVisibilityRoadmap(CObstacleRegion region)
    : index_(std::make_unique<detail::RoadmapIndex>(std::move(region), true)) {}
LazyVisibilityRoadmap::~LazyVisibilityRoadmap() = default;
LazyVisibilityRoadmap::LazyVisibilityRoadmap(LazyVisibilityRoadmap&&) noexcept = default;
LazyVisibilityRoadmap& LazyVisibilityRoadmap::operator=(LazyVisibilityRoadmap&&) noexcept = default;

const CObstacleRegion& LazyVisibilityRoadmap::region() const {
  return index_->region;
}
bool LazyVisibilityRoadmap::is_free(Vec2 p) const {
  return index_->is_free(p);
}
std::size_t LazyVisibilityRoadmap::node_count() const {
  return index_->node_vertex.size();
}
Vec2 LazyVisibilityRoadmap::position(std::size_t u) const {
  return index_->verts[index_->node_vertex[u]];
}
std::size_t LazyVisibilityRoadmap::swept_count() const {
  return index_->swept.load(std::memory_order_relaxed);
}

std::vector<std::pair<std::size_t, double>> LazyVisibilityRoadmap::edges(std::size_t u) const {
  std::vector<std::pair<std::size_t, double>> out;
  edges(u, out);
  return out;
}

void LazyVisibilityRoadmap::edges(std::size_t u, std::vector<std::pair<std::size_t, double>>& out) const {
  out.clear();
  for (const auto& a : index_->swept_arcs(static_cast<std::uint32_t>(u), index_->buffers())) {
    out.emplace_back(a.to, a.weight);
  }
}

std::vector<std::pair<Vec2, Vec2>> LazyVisibilityRoadmap::edge_segments() const {
  std::vector<std::pair<Vec2, Vec2>> out;
  for (std::size_t u = 0; u < node_count(); ++u) {
    for (const auto& a : index_->swept_arcs(static_cast<std::uint32_t>(u), index_->buffers())) {
      if (a.to > u) out.emplace_back(position(u), position(a.to));
    }
  }
  return out;
}

bool LazyVisibilityRoadmap::segment_free(Vec2 p, Vec2 q) const {
  return index_->segment_free(p, q, false, false, index_->buffers().segment);
}

std::vector<std::pair<std::size_t, double>> LazyVisibilityRoadmap::connections(Vec2 p) const {
  std::vector<std::pair<std::size_t, double>> out;
  index_->connections(p, out);
  return out;
}

RoadmapPath LazyVisibilityRoadmap::shortest_path(Vec2 start, Vec2 goal) const {
  RoadmapPath out;
  index_->shortest_path(start, goal, true, out);
  return out;
}

RoadmapPath shortest_path_fresh_rounds(const VisibilityRoadmap& roadmap, Vec2 start, Vec2 goal, bool heuristic) {
  return detail::RoadmapTesting::shortest_path_fresh_rounds(roadmap, start, goal, heuristic);
}

RoadmapPath detail::RoadmapTesting::shortest_path_fresh_rounds(const VisibilityRoadmap& roadmap, Vec2 start, Vec2 goal,
                                                               bool heuristic) {
  RoadmapPath out;
  roadmap.index_->shortest_path(start, goal, heuristic, out, false);
  return out;
}

AdjacencyGraph naive_graph(const VisibilityRoadmap& roadmap) {
  return detail::RoadmapTesting::naive_graph(roadmap);
}

AdjacencyGraph detail::RoadmapTesting::naive_graph(const VisibilityRoadmap& roadmap) {
  const detail::RoadmapIndex& x = *roadmap.index_;
  AdjacencyGraph g;
  for (std::uint32_t v : x.node_vertex) g.add_node(x.verts[v]);
  for (std::uint32_t u = 0; u < x.node_vertex.size(); ++u) {
    const Vec2 p = x.verts[x.node_vertex[u]];
    for (std::uint32_t w = u + 1; w < x.node_vertex.size(); ++w) {
      const Vec2 q = x.verts[x.node_vertex[w]];
      if (!x.passes(x.node_vertex[u], p, q) || !x.passes(x.node_vertex[w], q, p)) continue;
      if (!x.segment_free_naive(p, q, true, true)) continue;
      g.add_edge(u, w, distance(p, q));
    }
  }
  return g;
}

}  // namespace freeway::planner
