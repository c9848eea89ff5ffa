#pragma once
/// The search family over one graph interface: Dijkstra, A*, breadth-first (fewest
/// edges) and greedy best-first, plus Yen's k shortest loopless paths. The roadmap
/// (CSO), the EP graph and the grid all present themselves through this interface.
///
/// A Graph type G provides:
///   std::size_t node_count() const;
///   template <class F> void for_each_neighbor(std::size_t u, F&& f) const;  // f(v, weight)
///   double heuristic(std::size_t u, std::size_t goal) const;  // admissible lower bound
///
/// The algorithms are templates so the grid's implicit graph is searched without
/// virtual calls; AdjacencyGraph is the explicit graph most planners build.

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "freeway/core/geometry.hpp"

namespace freeway::planner {

enum class SearchAlgorithm { dijkstra, astar, bfs, best_first };
std::string_view to_string(SearchAlgorithm a);
std::optional<SearchAlgorithm> parse_search(std::string_view s);  ///< "dijkstra", "astar", "bfs", "best-first"

struct SearchResult {
  bool found = false;
  std::vector<std::size_t> path;                          ///< node ids from start to goal (inclusive)
  double cost = std::numeric_limits<double>::infinity();  ///< sum of edge weights along path
  std::size_t expanded = 0;                               ///< nodes taken off the open list
};

/// An explicit weighted undirected graph with a planar position per node (the A* and
/// best-first heuristics are Euclidean distances between positions).
class AdjacencyGraph {
 public:
  struct Edge {
    std::size_t to;
    double weight;
  };
  std::size_t add_node(Vec2 position);
  void add_edge(std::size_t u, std::size_t v, double weight);  ///< both directions
  std::size_t node_count() const { return positions_.size(); }
  std::size_t edge_count() const { return edge_count_; }
  Vec2 position(std::size_t u) const { return positions_[u]; }
  const std::vector<Edge>& edges(std::size_t u) const { return adjacency_[u]; }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    for (const Edge& e : adjacency_[u]) f(e.to, e.weight);
  }
  double heuristic(std::size_t u, std::size_t goal) const { return distance(positions_[u], positions_[goal]); }

 private:
  std::vector<Vec2> positions_;
  std::vector<std::vector<Edge>> adjacency_;
  std::size_t edge_count_ = 0;
};

/// Runs the chosen algorithm from `start` to `goal`. Dijkstra and A* return a
/// minimum-cost path; bfs a path with the fewest edges; best-first the path its
/// greedy order finds. `cost` is always the true weight of the returned path.
template <class G>
SearchResult search(const G& graph, std::size_t start, std::size_t goal, SearchAlgorithm algorithm);

/// Up to k distinct loopless start->goal paths in increasing cost (Yen's algorithm over
/// Dijkstra), the first being a shortest path.
std::vector<SearchResult> k_shortest_paths(const AdjacencyGraph& graph, std::size_t start, std::size_t goal,
                                           std::size_t k);

}  // namespace freeway::planner

#include "freeway/planner/search/search_impl.hpp"
