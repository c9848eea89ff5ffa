#include "freeway/planner/search/search.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

namespace freeway::planner {

std::string_view to_string(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::dijkstra:
      return "dijkstra";
    case SearchAlgorithm::astar:
      return "astar";
    case SearchAlgorithm::bfs:
      return "bfs";
    case SearchAlgorithm::best_first:
      return "best-first";
  }
  return "?";
}

std::optional<SearchAlgorithm> parse_search(std::string_view s) {
  if (s == "dijkstra") return SearchAlgorithm::dijkstra;
  if (s == "astar") return SearchAlgorithm::astar;
  if (s == "bfs") return SearchAlgorithm::bfs;
  if (s == "best-first") return SearchAlgorithm::best_first;
  return std::nullopt;
}

std::size_t AdjacencyGraph::add_node(Vec2 position) {
  positions_.push_back(position);
  adjacency_.emplace_back();
  return positions_.size() - 1;
}

void AdjacencyGraph::add_edge(std::size_t u, std::size_t v, double weight) {
  if (u >= positions_.size() || v >= positions_.size())
    throw std::out_of_range("AdjacencyGraph::add_edge: node id out of range");
  if (!(weight >= 0.0)) throw std::invalid_argument("AdjacencyGraph::add_edge: negative or NaN weight");
  adjacency_[u].push_back({v, weight});
  if (u != v) adjacency_[v].push_back({u, weight});
  ++edge_count_;
}

namespace {

/// The graph with some nodes and some directed edges hidden, for Yen's spur searches.
/// Edges leaving a node are hidden by their target (all parallel edges at once).
class RestrictedGraph {
 public:
  RestrictedGraph(const AdjacencyGraph& g, const std::vector<char>& removed_node,
                  const std::set<std::size_t>& removed_targets, std::size_t spur)
      : g_(g), removed_node_(removed_node), removed_targets_(removed_targets), spur_(spur) {}
  std::size_t node_count() const { return g_.node_count(); }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    for (const AdjacencyGraph::Edge& e : g_.edges(u)) {
      if (removed_node_[e.to]) continue;
      if (u == spur_ && removed_targets_.count(e.to)) continue;
      f(e.to, e.weight);
    }
  }
  double heuristic(std::size_t, std::size_t) const { return 0.0; }

 private:
  const AdjacencyGraph& g_;
  const std::vector<char>& removed_node_;
  const std::set<std::size_t>& removed_targets_;
  std::size_t spur_;
};

/// Weight of the cheapest edge u-v (the one a shortest path would use).
double edge_weight(const AdjacencyGraph& g, std::size_t u, std::size_t v) {
  double best = std::numeric_limits<double>::infinity();
  for (const AdjacencyGraph::Edge& e : g.edges(u))
    if (e.to == v) best = std::min(best, e.weight);
  return best;
}

}  // namespace

std::vector<SearchResult> k_shortest_paths(const AdjacencyGraph& graph, std::size_t start, std::size_t goal,
                                           std::size_t k) {
  std::vector<SearchResult> found;
  if (k == 0) return found;
  SearchWorkspace ws;
  SearchResult first = search(graph, start, goal, SearchAlgorithm::dijkstra, ws);
  if (!first.found) return found;
  found.push_back(std::move(first));

  // Candidates ordered by cost, then by node sequence, so the output is deterministic.
  std::set<std::pair<double, std::vector<std::size_t>>> candidates;
  std::set<std::vector<std::size_t>> known;  // every path ever found or queued
  known.insert(found.front().path);
  std::vector<char> removed_node(graph.node_count(), 0);

  while (found.size() < k) {
    const std::vector<std::size_t> last = found.back().path;
    for (std::size_t i = 0; i + 1 < last.size(); ++i) {
      const std::size_t spur = last[i];
      // Hide the edges that would repeat a found path sharing this root.
      std::set<std::size_t> removed_targets;
      for (const SearchResult& p : found) {
        if (p.path.size() > i + 1 && std::equal(last.begin(), last.begin() + i + 1, p.path.begin()))
          removed_targets.insert(p.path[i + 1]);
      }
      // Hide the root's nodes before the spur so the whole path stays loopless.
      std::fill(removed_node.begin(), removed_node.end(), 0);
      for (std::size_t j = 0; j < i; ++j) removed_node[last[j]] = 1;

      RestrictedGraph restricted(graph, removed_node, removed_targets, spur);
      SearchResult spur_path = search(restricted, spur, goal, SearchAlgorithm::dijkstra, ws);
      if (spur_path.found) {
        std::vector<std::size_t> total(last.begin(), last.begin() + i);
        total.insert(total.end(), spur_path.path.begin(), spur_path.path.end());
        if (known.insert(total).second) {
          // Summed front to back, as a search would, so equal paths get equal costs.
          double cost = 0.0;
          for (std::size_t j = 0; j + 1 < total.size(); ++j) cost += edge_weight(graph, total[j], total[j + 1]);
          candidates.emplace(cost, std::move(total));
        }
      }
    }
    if (candidates.empty()) break;
    auto best = candidates.begin();
    SearchResult r;
    r.found = true;
    r.cost = best->first;
    r.path = best->second;
    candidates.erase(best);
    found.push_back(std::move(r));
  }
  return found;
}

}  // namespace freeway::planner
