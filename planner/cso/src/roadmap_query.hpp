#pragma once
/// RoadmapIndex (roadmap_index.hpp): point-to-point shortest paths (bounded rounds of A*
/// with landmark bounds) and the connections of a free point. Inline (hot); included
/// only by roadmap.cpp.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "freeway/planner/budget.hpp"
#include "freeway/planner/search/astar_core.hpp"
#include "roadmap_index.hpp"
#include "roadmap_segment.hpp"
#include "roadmap_sweep.hpp"

namespace freeway::planner::detail {

/// The first bound on a point-to-point shortest path, as a multiple of the straight-line
/// distance (VisibilityRoadmap::shortest_path): on the MovingAI maps about three queries
/// in four are no longer.
inline constexpr double kFirstBound = 1.25;

/// acc[k] = std::min(acc[k], row[k] + x) for k < kLandmarks.
inline void min_plus(double* acc, const double* row, double x) {
#if defined(__SSE2__)
  const __m128d v = _mm_set1_pd(x);
  for (std::size_t k = 0; k < kLandmarks; k += 2) {
    // minpd(a, b) is a < b ? a : b, as std::min(b, a).
    _mm_storeu_pd(acc + k, _mm_min_pd(_mm_add_pd(_mm_loadu_pd(row + k), v), _mm_loadu_pd(acc + k)));
  }
#else
  for (std::size_t k = 0; k < kLandmarks; ++k) acc[k] = std::min(acc[k], row[k] + x);
#endif
}

/// The largest a[k] - b[k], k < kLandmarks, for differences that are never NaN.
inline double max_difference(const double* a, const double* b) {
  static_assert(kLandmarks % 8 == 0);
#if defined(__SSE2__)
  __m128d m0 = _mm_sub_pd(_mm_loadu_pd(a), _mm_loadu_pd(b));
  __m128d m1 = _mm_sub_pd(_mm_loadu_pd(a + 2), _mm_loadu_pd(b + 2));
  __m128d m2 = _mm_sub_pd(_mm_loadu_pd(a + 4), _mm_loadu_pd(b + 4));
  __m128d m3 = _mm_sub_pd(_mm_loadu_pd(a + 6), _mm_loadu_pd(b + 6));
  for (std::size_t k = 8; k < kLandmarks; k += 8) {
    m0 = _mm_max_pd(m0, _mm_sub_pd(_mm_loadu_pd(a + k), _mm_loadu_pd(b + k)));
    m1 = _mm_max_pd(m1, _mm_sub_pd(_mm_loadu_pd(a + k + 2), _mm_loadu_pd(b + k + 2)));
    m2 = _mm_max_pd(m2, _mm_sub_pd(_mm_loadu_pd(a + k + 4), _mm_loadu_pd(b + k + 4)));
    m3 = _mm_max_pd(m3, _mm_sub_pd(_mm_loadu_pd(a + k + 6), _mm_loadu_pd(b + k + 6)));
  }
  const __m128d m = _mm_max_pd(_mm_max_pd(m0, m1), _mm_max_pd(m2, m3));
  return std::max(_mm_cvtsd_f64(m), _mm_cvtsd_f64(_mm_unpackhi_pd(m, m)));
#else
  double m = a[0] - b[0];
  for (std::size_t k = 1; k < kLandmarks; ++k) m = std::max(m, a[k] - b[k]);
  return m;
#endif
}

inline RoadmapIndex::QueryBuffers& RoadmapIndex::buffers() const {
  // The buffers of the last indexes this thread queried (planners that alternate
  // between several roadmaps, such as the rotation mode's 32 slices and its bound, keep
  // theirs), the least recently used replaced. With 8, the rotation mode's searches
  // remade buffers all the time: on a 668 m route of 16room_000 that was 15 % of the plan
  // (bench_se2_scale, docs/performance.md).
  struct Entry {
    std::uint64_t owner = 0, used = 0;
    std::unique_ptr<QueryBuffers> buffers;
  };
  thread_local std::array<Entry, 64> cache;
  thread_local std::uint64_t clock = 0;
  Entry* slot = &cache[0];
  for (Entry& e : cache) {
    if (e.owner == instance && e.buffers) {
      e.used = ++clock;
      return *e.buffers;
    }
    if (e.used < slot->used) slot = &e;
  }
  // The point-to-point search's own parts come with its first call (shortest_round):
  // the rotation mode's slices never search point to point.
  slot->buffers.reset(new QueryBuffers{Scratch(edges.size(), cell_count()),
                                       Scratch(0, 0),
                                       Scratch(edges.size(), 0),
                                       SearchWorkspace(),
                                       {},
                                       {},
                                       {},
                                       {},
                                       0,
                                       {},
                                       {},
                                       {},
                                       {},
                                       false});
  slot->owner = instance;
  slot->used = ++clock;
  return *slot->buffers;
}

/// The A* core's policy for one round of RoadmapIndex::shortest_round: nodes are roadmap
/// nodes (ids below n + 1), the start's candidate connections and the goal's entries are
/// own entries (see shortest_round), and the heuristic is the landmark bound.
struct RoundPolicy {
  static constexpr bool kHeuristic = true;  // without astar, heuristic() is 0: Dijkstra's order
  static constexpr bool kPruneUnreachable = true;
  static constexpr bool kSpecialEntries = true;

  const RoadmapIndex& ix;
  RoadmapIndex::QueryBuffers& b;
  SearchWorkspace& ws;
  Vec2 s, g;
  bool astar;
  std::uint32_t stamp, start_base, goal_base;
  const double* to_goal;  // kLandmarks entries: d(L, goal), see shortest_round
  RoadmapPath& out;

  std::size_t node_count() const { return start_base; }
  bool is_goal(std::size_t) const { return false; }

  /// The larger of the straight-line distance and the landmark bounds (see
  /// shortest_round), once per node and round; infinite when u reaches no goal candidate.
  double heuristic(std::size_t v) {
    if (!astar) return 0.0;
    const auto u = static_cast<std::uint32_t>(v);
    if (b.h_stamp[u] != stamp) {
      b.h_stamp[u] = stamp;
      // sqrt of the rounded square: within an ulp of the distance, cheaper than hypot.
      const double straight = std::sqrt(norm2(ix.verts[ix.node_vertex[u]] - g)) * (1.0 - 0x1p-50);
      const double best =
          ix.lazy ? straight
                  : std::max(straight, max_difference(to_goal, ix.landmark_dist.data() + std::size_t{u} * kLandmarks));
      b.h[u] = best >= std::numeric_limits<double>::max() ? kInf : best;
    }
    return b.h[u];
  }

  bool verified(Vec2 p, std::uint32_t w) {
    const std::uint32_t vw = ix.node_vertex[w];
    const Vec2 q = ix.verts[vw];
    return p == q || ix.segment_free(p, q, false, true, b.segment, kNoVertex, vw);
  }

  /// A start candidate: checked exactly when it comes off the open list, then expanded as
  /// a node entered from the start. A goal entry: its connection checked, the path read off.
  std::size_t special(std::size_t id) {
    if (id < goal_base) {
      const auto w = static_cast<std::uint32_t>(id - start_base);
      const double c = b.start_len[w];
      SearchWorkspace::NodeState& sw = ws.touch(w);
      if (ws.closed(w) || !(c < sw.g)) return kAStarSkip;
      if (!verified(s, w)) return kAStarSkip;
      out.connections.emplace_back(s, ix.verts[ix.node_vertex[w]]);
      sw.g = c;
      sw.parent = SearchWorkspace::none;  // the start
      return w;
    }
    const auto u = static_cast<std::uint32_t>(id - goal_base);
    if (!verified(g, u)) return kAStarSkip;
    out.connections.emplace_back(g, ix.verts[ix.node_vertex[u]]);
    out.found = true;
    out.length = ws.state(u).g + b.goal_len[u];
    std::vector<Vec2>& pts = out.points;
    pts.assign(1, g);
    for (std::uint32_t v = u;; v = ws.state(v).parent) {
      const Vec2 q = ix.verts[ix.node_vertex[v]];
      if (!(pts.back() == q)) pts.push_back(q);
      if (ws.state(v).parent == SearchWorkspace::none) break;
    }
    if (!(pts.back() == s)) pts.push_back(s);
    std::reverse(pts.begin(), pts.end());
    return kAStarStop;
  }

  /// A shortest path turns only around a region corner at its bend, which lies on the
  /// inner side of the turn for both segments (else the bend could be cut short, through
  /// free space): arcs turning the other way are skipped. Straight continuations are
  /// kept, and so is everything at a node whose corners lie on both sides. An arc whose
  /// corners lie on the other side of it than of the incoming segment (side == -inner)
  /// never continues a shortest path: it turns away from the corners, or goes straight
  /// back (a straight continuation has the incoming segment's side), so only the arcs
  /// of turn_arcs are looked at (of a lazy index's arcs, those with side 0 or inner).
  /// Then the goal entry through u, when u is a goal candidate.
  template <class Relax>
  void expand(std::size_t node, double gu, Relax&& relax) {
    const auto u = static_cast<std::uint32_t>(node);
    const std::uint32_t parent = ws.state(u).parent;
    const Vec2 up = ix.verts[ix.node_vertex[u]];
    const Vec2 from = parent == SearchWorkspace::none ? s : ix.verts[ix.node_vertex[parent]];
    const int inner = from == up ? 0 : ix.corner_side(ix.node_vertex[u], from, up);
    const Vec2 in = up - from;
    // One arc to `to` (at `at`, or looked up when null): skipped when it turns away from
    // the corners (a.side == inner was kept).
    auto take = [&](std::uint32_t to, int side, double weight, const Vec2* at) {
      if (inner != 0 && side != 0) {
        if (side != inner) return;  // a lazy index's arcs only: turn_arcs have none
        // The turn's sign where the rounded cross product is clear by far more than its
        // error; a turn not clear counts as straight (the arc is kept).
        const Vec2 out_dir = (at ? *at : ix.verts[ix.node_vertex[to]]) - up;
        const double l = in.x * out_dir.y, r = in.y * out_dir.x;
        const double margin = 1e-12 * (std::fabs(l) + std::fabs(r));
        const int turn = l - r > margin ? 1 : (r - l > margin ? -1 : 0);
        if (turn != 0 && turn != inner) return;
      }
      relax(to, weight);
    };
    if (ix.lazy) {
      for (const RoadmapIndex::SweptArc& a : ix.swept_arcs(u, b)) take(a.to, a.side, a.weight, nullptr);
    } else {
      using Arc = RoadmapIndex::Arc;
      const Arc* first = ix.arcs.data() + ix.arc_begin[u];
      const Arc* last = ix.arcs.data() + ix.arc_begin[u + 1];
      if (inner != 0) {
        const int t = inner > 0 ? 0 : 1;
        first = ix.turn_arcs[t].data() + ix.turn_begin[t][u];
        last = ix.turn_arcs[t].data() + ix.turn_begin[t][u + 1];
      }
      for (const Arc* ap = first; ap != last; ++ap) take(ap->to, ap->side, ap->weight, &ap->at);
    }
    if (b.goal_stamp[u] == stamp) ws.push(gu + b.goal_len[u], 0.0f, goal_base + u);
  }
};

/// One bounded round of a point-to-point shortest path (see
/// VisibilityRoadmap::shortest_path): the start's and goal's tangent candidates w with
/// |s w| + |w g| <= bound from their sweeps, then A* (Dijkstra without the heuristic) in which a
/// candidate connection is checked exactly only when the search takes it: a start
/// candidate when it comes off the open list, a goal connection when the goal entry
/// it made does. Entries are node ids below n + 1 (the goal is n), start candidates
/// offset by n + 1, goal entries through node u by 2 (n + 1).
///
/// With `resume`, the round after one with a smaller bound on the same s and g: the
/// candidates of that round are kept and the sweeps carried on to the larger ellipse
/// (for_each_candidate with kDefer), not made again.
inline void RoadmapIndex::shortest_round(Vec2 s, Vec2 g, bool astar, double bound, bool resume,
                                         RoadmapPath& out) const {
  QueryBuffers& b = buffers();
  const auto n = static_cast<std::uint32_t>(node_vertex.size());
  if (!b.paths_ready) {
    b.goal_sweep = Scratch(edges.size(), cell_count());
    b.start_len.assign(n, 0.0);
    b.goal_len.assign(n, 0.0);
    b.start_stamp.assign(n, 0);
    b.goal_stamp.assign(n, 0);
    b.h.assign(n, 0.0);
    b.h_stamp.assign(n, 0);
    b.paths_ready = true;
  }
  if (++b.stamp == 0) {
    std::fill(b.start_stamp.begin(), b.start_stamp.end(), 0);
    std::fill(b.goal_stamp.begin(), b.goal_stamp.end(), 0);
    std::fill(b.h_stamp.begin(), b.h_stamp.end(), 0);
    b.stamp = 1;
  }
  const std::uint32_t stamp = b.stamp;
  std::vector<std::uint32_t>& start_nodes = b.start_nodes;
  std::vector<std::uint32_t>& goal_nodes = b.goal_nodes;
  if (resume) {
    for (const std::uint32_t w : start_nodes) b.start_stamp[w] = stamp;
    for (const std::uint32_t w : goal_nodes) b.goal_stamp[w] = stamp;
  } else {
    start_nodes.clear();
    goal_nodes.clear();
  }
  auto collect = [&](Vec2 p, Vec2 other, Scratch& sc, std::vector<double>& len, std::vector<std::uint32_t>& stamps,
                     std::vector<std::uint32_t>* list) {
    for_each_candidate<false, kBins, true>(
        p, sc,
        [&](std::uint32_t w) {
          const std::uint32_t vw = node_vertex[w];
          const Vec2 q = verts[vw];
          if (!(p == q) && !passes(vw, q, p)) return;
          len[w] = distance(p, q);
          stamps[w] = stamp;
          if (list) list->push_back(w);
        },
        kNoVertex, other, bound, false, resume);
  };
  collect(s, g, b.sweep, b.start_len, b.start_stamp, &start_nodes);
  collect(g, s, b.goal_sweep, b.goal_len, b.goal_stamp, &goal_nodes);

  SearchWorkspace& ws = b.search;
  ws.begin(n + 1);
  const std::uint32_t start_base = n + 1, goal_base = 2 * (n + 1);
  // The heuristic: the larger of the straight-line distance and, per landmark L,
  // d(L, goal) - d(L, u), where d(L, goal) is the least d(L, w) + |w goal| over the goal
  // candidates w (a superset of its connections, so no more than the distance) and
  // d(L, u) the roadmap distance (no less than the distance with the goal's
  // connections): a lower bound by the triangle inequality, and consistent. Infinite
  // when u reaches no goal candidate.
  //
  // Evaluated without branches: an unreachable goal side (d(L, goal) infinite) is held
  // as the largest double, so that d(L, goal) - d(L, u) is -infinity where u is not
  // reachable from L either (no bound, as it should) and the largest double where it
  // is (u reaches no goal candidate: infinite); landmarks beyond landmark_count give
  // -infinity.
  alignas(16) std::array<double, kLandmarks> to_goal;
  if (astar && !lazy) {  // a lazy index has no landmarks: the straight-line bound alone
    prepare_landmarks();
    to_goal.fill(kInf);
    for (const std::uint32_t w : goal_nodes)
      min_plus(to_goal.data(), landmark_dist.data() + std::size_t{w} * kLandmarks, b.goal_len[w]);
    for (std::size_t k = 0; k < kLandmarks; ++k) {
      if (k >= landmark_count) {
        to_goal[k] = -kInf;
      } else if (to_goal[k] == kInf) {
        to_goal[k] = std::numeric_limits<double>::max();
      }
    }
  }
  RoundPolicy policy{*this, b, ws, s, g, astar, stamp, start_base, goal_base, to_goal.data(), out};
  for (const std::uint32_t w : start_nodes) {
    const double hw = policy.heuristic(w);
    if (hw == kInf) continue;
    ws.push(b.start_len[w] + hw, static_cast<float>(hw), start_base + w);
  }
  const AStarRun run = astar_core(ws, policy);
  out.expanded += 1 + run.expanded + (run.found ? 1 : 0);  // the start, the nodes, the goal
}

inline const std::vector<RoadmapIndex::SweptArc>& RoadmapIndex::swept_arcs(std::uint32_t u, QueryBuffers& b) const {
  if (const std::vector<SweptArc>* done = lazy_arcs[u].load(std::memory_order_acquire)) return *done;
  // One node-sweep scratch per thread for every lazy index (a sweep starts a new
  // generation of its stamps, so another index's stamps never match), grown as needed:
  // the rotation mode holds 32 slices.
  thread_local std::unique_ptr<Scratch> node_sweep;
  if (!node_sweep || node_sweep->stamp.size() < edges.size() || node_sweep->cell_stamp.size() < cell_count()) {
    const std::size_t e = std::max(edges.size(), node_sweep ? node_sweep->stamp.size() : 0);
    const std::size_t c = std::max(cell_count(), node_sweep ? node_sweep->cell_stamp.size() : 0);
    node_sweep = std::make_unique<Scratch>(e, c);
  }
  auto made = std::make_unique<std::vector<SweptArc>>();
  sweep_node(u, *node_sweep, b.segment, *made);
  const std::vector<SweptArc>* expected = nullptr;
  if (!lazy_arcs[u].compare_exchange_strong(expected, made.get(), std::memory_order_acq_rel)) return *expected;
  swept.fetch_add(1, std::memory_order_relaxed);
  return *made.release();
}

inline void RoadmapIndex::shortest_path(Vec2 s, Vec2 g, bool astar, RoadmapPath& out, bool resume) const {
  out = RoadmapPath{};
  const double direct = distance(s, g);
  if (segment_free(s, g, false, false, buffers().segment)) {
    out.found = true;
    out.points = {s, g};
    out.length = direct;
    out.connections.emplace_back(s, g);
    return;
  }
  // A bound U on the shortest length: the connections to nodes w with
  // |s w| + |w g| <= U suffice (a path through another costs more than U), so a path
  // found no longer than U is shortest. Otherwise U becomes the length found (the next
  // round is then shortest), or unbounded when there was none.
  // (A third bounded round, which only rounding could ask for, is made unbounded.)
  double bound = kFirstBound * direct;
  for (int round = 1;; ++round) {
    out.found = false;
    out.points.clear();
    out.connections.clear();
    shortest_round(s, g, astar, bound, resume && round > 1, out);
    if (!std::isfinite(bound) || (out.found && out.length <= bound)) return;
    bound = out.found && round < 2 ? out.length : kInf;
  }
}

/// The least |p w| + cost[w] over the connections of the free point p to nodes w with
/// |p w| + |w focus| <= bound: the sweep's tangent candidates (not tested against the
/// edges it met) by increasing value, each tested exactly until one passes, those of
/// infinite cost last.
inline std::pair<std::size_t, double> RoadmapIndex::least_connection(Vec2 p, Vec2 focus, double bound,
                                                                     const std::vector<double>& cost) const {
  QueryBuffers& b = buffers();
  thread_local std::vector<std::pair<double, std::uint32_t>> candidates;
  candidates.clear();
  for_each_candidate<false, kLeastBins>(
      p, b.sweep,
      [&](std::uint32_t w) {
        const Vec2 q = verts[node_vertex[w]];
        if (!(p == q) && !passes(node_vertex[w], q, p)) return;
        candidates.emplace_back(distance(p, q) + cost[w], w);
      },
      kNoVertex, focus, bound);
  std::sort(candidates.begin(), candidates.end());
  for (const auto& [value, w] : candidates) {
    const std::uint32_t vw = node_vertex[w];
    const Vec2 q = verts[vw];
    if (p == q || segment_free(p, q, false, true, b.segment, kNoVertex, vw)) return {w, value};
  }
  return {kNone, kInf};
}

/// Every connection of the free point p.
inline void RoadmapIndex::connections(Vec2 p, std::vector<std::pair<std::size_t, double>>& out) const {
  out.clear();
  Scratch& sc = buffers().sweep;
  for_each_candidate(p, sc, [&](std::uint32_t w) {
    const std::uint32_t vw = node_vertex[w];
    const Vec2 q = verts[vw];
    if (p == q) {
      out.emplace_back(w, 0.0);
      return;
    }
    if (!passes(vw, q, p)) return;
    if (!sweep_free(sc, p, q, false, true, kNoVertex, vw)) return;
    out.emplace_back(w, distance(p, q));
  });
  std::sort(out.begin(), out.end());
}

}  // namespace freeway::planner::detail
