#pragma once
/// The one A* loop of the project. The search family's Dijkstra and A* (search_impl.hpp),
/// the grid planner's jump point search and the visibility roadmap's point-to-point query
/// are each a policy for astar_core(): the policy says what a node's successors are and
/// what the heuristic is; the open list, its order, lazy deletion, the reopening rule, the
/// expansion count and the budget check are written here once.
///
/// The rules:
/// - The open list is SearchWorkspace's heap, ordered by (g + h, h, id) (A*) or (g, id)
///   (Dijkstra: kHeuristic false). The caller seeds it (SearchWorkspace::begin, the start's
///   state, its entries) before calling astar_core().
/// - Lazy deletion: a node improved while open is pushed again; an entry of a node already
///   closed is skipped when popped.
/// - A popped node is closed, counted, charged to the budget (check_budget), then tested
///   against the goal, then expanded.
/// - Relaxing v from u with edge weight w: gv = g(u) + w replaces g(v) when smaller; a
///   closed v is reopened only when gv is smaller by more than a relative
///   kReopenTolerance (a real improvement, possible with an admissible but inconsistent
///   heuristic, not the rounding between two sums of the same weights in another order).
///
/// A policy P provides:
///   static constexpr bool kHeuristic;         // false: Dijkstra's order, heuristic() unused
///   static constexpr bool kPruneUnreachable;  // heuristic() may be +inf: v is then not queued
///   static constexpr bool kSpecialEntries;    // queue ids >= node_count() are the policy's own
///   double heuristic(std::size_t v);          // admissible lower bound to the goal
///   bool is_goal(std::size_t u) const;
///   template <class Relax> void expand(std::size_t u, double gu, Relax&& relax);
///                                             // relax(v, w) for each successor v of u
/// and, with kSpecialEntries:
///   std::size_t node_count() const;           // ids below are nodes
///   std::size_t special(std::size_t id);      // an own entry came off the open list:
///                                             // kAStarSkip, kAStarStop (the search ends,
///                                             // found), or a node (not closed, its state
///                                             // set) to close and expand

#include <cstddef>
#include <cstdint>
#include <limits>

#include "freeway/planner/budget.hpp"
#include "freeway/planner/search/workspace.hpp"

namespace freeway::planner {

/// Relative improvement below which a closed node is not reopened.
inline constexpr double kReopenTolerance = 1e-12;

/// Returned by a policy's special(): drop the entry.
inline constexpr std::size_t kAStarSkip = std::numeric_limits<std::size_t>::max();
/// Returned by a policy's special(): the search ends with a path (the policy recorded it).
inline constexpr std::size_t kAStarStop = kAStarSkip - 1;

struct AStarRun {
  bool found = false;        ///< the goal was reached (is_goal, or kAStarStop)
  std::size_t goal = 0;      ///< the node that met is_goal (when found that way)
  std::size_t expanded = 0;  ///< nodes closed and expanded (or found to be the goal)
};

/// Runs A* on the seeded workspace `ws` with policy `p` (see above).
template <class P>
AStarRun astar_core(SearchWorkspace& ws, P& p) {
  AStarRun run;
  while (!ws.heap_empty()) {
    std::size_t u = ws.pop().node();
    if constexpr (P::kSpecialEntries) {
      if (u >= p.node_count()) {
        u = p.special(u);
        if (u == kAStarSkip) continue;
        if (u == kAStarStop) {
          run.found = true;
          return run;
        }
      } else if (ws.closed(u)) {
        continue;
      }
    } else if (ws.closed(u)) {
      continue;
    }
    ws.close(u);
    ++run.expanded;
    check_budget();
    if (p.is_goal(u)) {
      run.found = true;
      run.goal = u;
      return run;
    }
    const double gu = ws.state(u).g;
    const auto parent = static_cast<std::uint32_t>(u);
    p.expand(u, gu, [&](std::size_t v, double w) {
      const double gv = gu + w;
      SearchWorkspace::NodeState& sv = ws.touch(v);
      if (!(gv < sv.g)) return;
      if (ws.closed(v)) {
        if (!(gv < sv.g - kReopenTolerance * sv.g)) return;
        ws.reopen(v);
      }
      sv.g = gv;
      sv.parent = parent;
      if constexpr (P::kHeuristic) {
        const double h = p.heuristic(v);
        if constexpr (P::kPruneUnreachable) {
          if (h == std::numeric_limits<double>::infinity()) return;
        }
        ws.push(gv + h, static_cast<float>(h), v);
      } else {
        ws.push(gv, 0.0f, v);
      }
    });
  }
  return run;
}

}  // namespace freeway::planner
