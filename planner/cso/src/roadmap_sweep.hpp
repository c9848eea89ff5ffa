#pragma once
/// RoadmapIndex (roadmap_index.hpp): the visibility sweep over the grid and the exact test
/// of its candidates against the edges it met. Inline (hot in the build and in queries);
/// included only by the roadmap's source files.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "freeway/core/orient_filter.hpp"
#include "freeway/core/segment.hpp"
#include "roadmap_grid.hpp"
#include "roadmap_index.hpp"
#include "roadmap_segment.hpp"

namespace freeway::planner::detail {

/// std::floor(x) as an integer for |x| below 2^62 (pseudo-angles times bins per unit):
/// without SSE4.1, std::floor is a library call.
inline long floor_long(double x) {
  const auto k = static_cast<long>(x);  // truncates towards zero
  return k - static_cast<long>(static_cast<double>(k) > x);
}
/// std::ceil(x) as an integer, likewise.
inline long ceil_long(double x) {
  const auto k = static_cast<long>(x);
  return k + static_cast<long>(static_cast<double>(k) < x);
}

/// bins[k] = std::min(bins[k], D) for k < count.
inline void lower_bins(double* bins, std::size_t count, double D) {
  std::size_t k = 0;
#if defined(__SSE2__)
  // minpd(a, b) is a < b ? a : b per lane, as std::min(b, a).
  const __m128d v = _mm_set1_pd(D);
  for (; k + 4 <= count; k += 4) {
    _mm_storeu_pd(bins + k, _mm_min_pd(v, _mm_loadu_pd(bins + k)));
    _mm_storeu_pd(bins + k + 2, _mm_min_pd(v, _mm_loadu_pd(bins + k + 2)));
  }
#endif
  for (; k < count; ++k) bins[k] = std::min(bins[k], D);
}

/// Some bins[k] > x, k < count.
inline bool any_above(const double* bins, std::size_t count, double x) {
  std::size_t k = 0;
#if defined(__SSE2__)
  const __m128d v = _mm_set1_pd(x);
  for (; k + 8 <= count; k += 8) {
    const __m128d a = _mm_cmpgt_pd(_mm_loadu_pd(bins + k), v), b = _mm_cmpgt_pd(_mm_loadu_pd(bins + k + 2), v);
    const __m128d c = _mm_cmpgt_pd(_mm_loadu_pd(bins + k + 4), v), d = _mm_cmpgt_pd(_mm_loadu_pd(bins + k + 6), v);
    if (_mm_movemask_pd(_mm_or_pd(_mm_or_pd(a, b), _mm_or_pd(c, d))) != 0) return true;
  }
  for (; k + 2 <= count; k += 2) {
    if (_mm_movemask_pd(_mm_cmpgt_pd(_mm_loadu_pd(bins + k), v)) != 0) return true;
  }
#else
  for (; k + 4 <= count; k += 4) {
    if ((bins[k] > x) | (bins[k + 1] > x) | (bins[k + 2] > x) | (bins[k + 3] > x)) return true;
  }
#endif
  for (; k < count; ++k) {
    if (bins[k] > x) return true;
  }
  return false;
}

/// The bins k0..k1 (k0 <= k1 + 1, indices modulo kB) as at most two ranges of
/// [first, last] indices in 0..kB-1; returns how many.
template <std::size_t kB = kBins>
inline int bin_ranges(long k0, long k1, std::size_t (&first)[2], std::size_t (&last)[2]) {
  constexpr long n = static_cast<long>(kB);
  if (k1 < k0) return 0;
  if (k1 - k0 >= n - 1) {
    first[0] = 0;
    last[0] = kB - 1;
    return 1;
  }
  static_assert((kB & (kB - 1)) == 0, "kB is a power of two");
  const long a = k0 & (n - 1);  // k0 modulo n, also for negative k0 (two's complement)
  const long b = a + (k1 - k0);
  first[0] = static_cast<std::size_t>(a);
  if (b < n) {
    last[0] = static_cast<std::size_t>(b);
    return 1;
  }
  last[0] = kB - 1;
  first[1] = 0;
  last[1] = static_cast<std::size_t>(b - n);
  return 2;
}

/// Calls f(node) for every node that may be visible from s: nodes are skipped only when
/// a region edge provably separates them from s (the segment would cross that edge
/// properly). The sweep floods outwards over grid cells in square rings around s and
/// enters a cell only when some direction into it is not yet blocked nearer than the
/// cell: the work follows what s can see, not the size of the world.
///
/// Occlusion is kept per angular bin (a pseudo-angle, monotone in the true angle): the
/// squared distance beyond which a region edge spanning the whole bin blocks every ray
/// of the bin. Margins of 1e-9 (angle) and 1e-12 (relative distance) keep the pruning
/// on the safe side of rounding; every candidate is then tested exactly, with
/// sweep_free().
///
/// With `tangent_at` set to a node's vertex, only directions along which a segment can
/// be tangent there are swept (both it and its opposite must avoid every region
/// corner at the vertex): the other bins start out blocked.
///
/// With `bound` finite, the sweep keeps to the ellipse of the points x with
/// |s x| + |x focus| <= bound: cells wholly outside it (by the distances from s and
/// from `focus` to the cell) are not entered and only nodes inside it are offered,
/// every node inside that the unbounded sweep offers, since the ellipse is convex and so
/// holds the segment from s to such a node and the cells it passes through. (focus = s:
/// the disc of radius bound / 2.)
///
/// kFile: file the edges met for sweep_free(); without it, candidates are tested with
/// segment_free() (cheaper when few of them are).
///
/// kDefer (bounded sweeps without kFile or tangent_at): the cells not entered and the
/// nodes not offered only because they lie outside the ellipse are kept in `sc`, so that
/// a later call with `resume`, the same s and focus and a larger bound carries the sweep
/// on from where it stopped instead of starting again: it offers the nodes the sweep
/// with the larger bound would offer and were not offered yet, and possibly a few that
/// it would find hidden (by an edge it would meet first; every node offered lies in no
/// region edge's shadow that the sweep has met when offering it). Occlusion does not
/// depend on the order in which the edges are met, only the pruning does.
template <bool kFile, std::size_t kN, bool kDefer, class F>
inline void RoadmapIndex::for_each_candidate(Vec2 s, Scratch& sc, F&& f, std::uint32_t tangent_at, Vec2 focus,
                                             double bound, bool right_half, bool resume) const {
  static_assert(!(kDefer && kFile), "deferred sweeps do not file edges");
  // Widened against rounding: cells more than nodes, so that the cells along a segment
  // to an offered node are entered.
  const double node_bound = bound * (1.0 + 1e-9), cell_bound = bound * (1.0 + 2e-9);
  static_assert(kN <= kBins && (!kFile || kN == kBins), "sweep_free reads kBins bins");
  constexpr double per = static_cast<double>(kN) / 4.0;  // bins per pseudo-angle unit
  if (!resume) {
    std::fill(sc.bins.begin(), sc.bins.begin() + kN, kInf);
    sc.wide.clear();
    sc.next();
  }
  const std::uint32_t gen = sc.generation;
  auto bin_of = [&](double a) { return static_cast<std::size_t>(floor_long(a * per) & static_cast<long>(kN - 1)); };
  auto block = [&](double lo, double hi, double D) {  // bins inside (lo, hi), lo < hi < lo + 4
    const long k0 = ceil_long((lo + 1e-9) * per);
    const long k1 = floor_long((hi - 1e-9) * per) - 1;
    std::size_t first[2], last[2];
    const int n = bin_ranges<kN>(k0, k1, first, last);
    double* const bins = sc.bins.data();
    for (int r = 0; r < n; ++r) lower_bins(bins + first[r], last[r] + 1 - first[r], D);
  };
  // Files edge `id` under every bin its closed span [lo, hi] meets (with the angle margin).
  auto file = [&](std::uint32_t id, double lo, double hi) {
    const long k0 = floor_long((lo - 1e-9) * per);
    const long k1 = floor_long((hi + 1e-9) * per);
    if (k1 - k0 >= kWideBins) {
      sc.wide.push_back(id);
      return;
    }
    std::size_t first[2], last[2];
    const int n = bin_ranges<kN>(k0, k1, first, last);
    for (int r = 0; r < n; ++r) {
      for (std::size_t k = first[r]; k <= last[r]; ++k) {
        if (sc.bin_stamp[k] != gen) {
          sc.bin_stamp[k] = gen;
          sc.bin_edges[k].clear();
        }
        sc.bin_edges[k].push_back(id);
      }
    }
  };
  if (tangent_at != kNoVertex && !resume) {
    for (std::uint32_t k = occ_begin[tangent_at]; k < occ_begin[tangent_at + 1]; ++k) {
      const Occurrence& o = occs[k];
      if (orient2d_inline(o.prev, s, o.next) <= 0) continue;
      // The corner runs counter-clockwise from next to prev (below half a turn).
      for (const double sign : {1.0, -1.0}) {
        const double a0 = pseudo(sign * (o.next.x - s.x), sign * (o.next.y - s.y));
        double a1 = pseudo(sign * (o.prev.x - s.x), sign * (o.prev.y - s.y));
        if (a1 < a0) a1 += 4.0;
        block(a0, a1, -1.0);
      }
    }
  }
  auto add_edge = [&](std::uint32_t id) {
    Vec2 a = edge_ends[id].a, b = edge_ends[id].b;
    if constexpr (kFile) {
      // Squared distance from s to the edge, lowered by far more than its rounding.
      const Vec2 ab = b - a, as = s - a;
      const double len2 = norm2(ab);
      const double t = len2 > 0 ? std::clamp((as.x * ab.x + as.y * ab.y) / len2, 0.0, 1.0) : 0.0;
      const double d = std::sqrt(norm2(as - ab * t));
      const double slack = 1e-12 * (std::abs(as.x) + std::abs(as.y) + std::abs(ab.x) + std::abs(ab.y));
      const double lower = std::max(0.0, d * (1.0 - 1e-12) - slack);
      sc.edge_near2[id] = lower * lower * (1.0 - 1e-12);
    }
    const int o = orient2d_inline(s, a, b);
    if (o == 0) {
      // On a line through s: no angular width, nothing to block. An edge through s
      // meets every segment from s; one beside s, the segments along its direction.
      if (!kFile) return;
      if (point_on_segment_inline(s, a, b)) {
        sc.wide.push_back(id);
      } else {
        const double t = pseudo(a.x - s.x, a.y - s.y);
        if constexpr (kFile) file(id, t, t);
      }
      return;
    }
    if (o < 0) std::swap(a, b);
    const double aa = pseudo(a.x - s.x, a.y - s.y);
    double ab = pseudo(b.x - s.x, b.y - s.y);
    if (ab < aa) ab += 4.0;
    block(aa, ab, std::max(norm2(a - s), norm2(b - s)) * (1.0 + 1e-12));
    if constexpr (kFile) file(id, aa, ab);
  };
  const int cx = col(s.x), cy = row(s.y);
  // With right_half, only the cells that can meet the half-plane x >= s.x (the cells
  // left of the column of s.x - 2 ex are not entered).
  const int min_col = right_half ? col(s.x - 2 * ex) : 0;
  auto ring_of = [&](int x, int y) { return std::max(std::abs(x - cx), std::abs(y - cy)); };
  /// Some ray into the cell is not blocked before the cell (1), every ray is (0), or the
  /// cell lies outside the ellipse (-1).
  auto cell_visible = [&](int x, int y) {
    if (ring_of(x, y) <= 1) return 1;
    const double x0 = g0.x + x * cw, x1 = x0 + cw, y0 = g0.y + y * ch, y1 = y0 + ch;
    const double dx = s.x < x0 ? x0 - s.x : (s.x > x1 ? s.x - x1 : 0.0);
    const double dy = s.y < y0 ? y0 - s.y : (s.y > y1 ? s.y - y1 : 0.0);
    const double near2 = (dx * dx + dy * dy) * (1.0 - 1e-12);
    if (cell_bound < kInf) {
      const double fx = focus.x < x0 ? x0 - focus.x : (focus.x > x1 ? focus.x - x1 : 0.0);
      const double fy = focus.y < y0 ? y0 - focus.y : (focus.y > y1 ? focus.y - y1 : 0.0);
      if (std::sqrt(near2) + std::sqrt(fx * fx + fy * fy) * (1.0 - 1e-12) > cell_bound) return -1;
    }
    // Angular span of the cell (it does not contain s, so it is below half a turn): it
    // runs counter-clockwise from corner A to corner B, which depend on where s lies
    // among the nine regions around the cell (ix, iy = 0 before, 1 within, 2 after the
    // cell's x / y range; (1, 1) cannot occur).
    const int ix = s.x < x0 ? 0 : (s.x > x1 ? 2 : 1), iy = s.y < y0 ? 0 : (s.y > y1 ? 2 : 1);
    // Corners as (x index, y index): 0 = x0 / y0, 1 = x1 / y1; per region iy * 3 + ix.
    static constexpr int kA[9][2] = {{1, 0}, {1, 0}, {1, 1}, {0, 0}, {0, 0}, {1, 1}, {0, 0}, {0, 1}, {0, 1}};
    static constexpr int kB[9][2] = {{0, 1}, {0, 0}, {0, 0}, {0, 1}, {0, 0}, {1, 0}, {1, 1}, {1, 1}, {1, 0}};
    const int region_of_s = iy * 3 + ix;
    const double ax = kA[region_of_s][0] ? x1 : x0, ay = kA[region_of_s][1] ? y1 : y0;
    const double bx = kB[region_of_s][0] ? x1 : x0, by = kB[region_of_s][1] ? y1 : y0;
    const double lo = pseudo(ax - s.x, ay - s.y);
    double hi = pseudo(bx - s.x, by - s.y);
    if (hi < lo) hi += 4.0;
    const long k0 = floor_long((lo - 1e-9) * per);
    const long k1 = floor_long((hi + 1e-9) * per);
    std::size_t first[2], last[2];
    const int n = bin_ranges<kN>(k0, k1, first, last);
    const double* const bins = sc.bins.data();
    for (int r = 0; r < n; ++r) {
      if (any_above(bins + first[r], last[r] + 1 - first[r], near2)) return 1;
    }
    return 0;
  };
  std::vector<std::uint32_t>& current = sc.ring_a;
  std::vector<std::uint32_t>& next = sc.ring_b;
  std::vector<std::uint32_t>& seen = sc.visible_cells;
  current.clear();
  next.clear();
  auto cell_id = [&](int x, int y) { return static_cast<std::uint32_t>(y * nx + x); };
  // The nodes and cells left outside the ellipse by the sweep being resumed: the nodes
  // offered now if inside (and not hidden by what the sweep has met since), the cells
  // entered again in their rings.
  std::size_t far_next = 0;
  int first_ring = 0;
  if constexpr (kDefer) {
    sc.far_cells_next.clear();
    sc.far_nodes_next.clear();
    if (resume) {
      for (const std::uint32_t u : sc.far_nodes) {
        const Vec2 w = verts[node_vertex[u]];
        const double d2 = norm2(w - s);
        if (d2 > sc.bins[bin_of(pseudo(w.x - s.x, w.y - s.y))]) continue;
        if (std::sqrt(d2) + std::sqrt(norm2(w - focus)) > node_bound) {
          sc.far_nodes_next.push_back(u);
          continue;
        }
        f(u);
      }
      if (!sc.far_cells.empty()) first_ring = sc.far_cells.front().ring;
    } else {
      sc.far_cells.clear();
    }
  }
  if (!resume) {
    current.push_back(cell_id(cx, cy));
    sc.cell_stamp[cell_id(cx, cy)] = gen;
  }
  for (int r = first_ring;; ++r) {
    if constexpr (kDefer) {
      if (current.empty() && far_next < sc.far_cells.size()) r = std::max(r, sc.far_cells[far_next].ring);
      for (; far_next < sc.far_cells.size() && sc.far_cells[far_next].ring == r; ++far_next)
        current.push_back(sc.far_cells[far_next].cell);
    }
    if (current.empty()) break;
    seen.clear();
    for (std::size_t qi = 0; qi < current.size(); ++qi) {
      const std::uint32_t k = current[qi];
      const int x = static_cast<int>(k % static_cast<std::uint32_t>(nx)),
                y = static_cast<int>(k / static_cast<std::uint32_t>(nx));
      const int visible = cell_visible(x, y);
      if (visible <= 0) {
        if constexpr (kDefer) {
          if (visible < 0) sc.far_cells_next.push_back({r, k});
        }
        continue;
      }
      seen.push_back(k);
      for (std::uint32_t i = cell_edge_begin[k]; i < cell_edge_begin[k + 1]; ++i) {
        const std::uint32_t id = cell_edges[i];
        if (sc.stamp[id] == gen) continue;
        sc.stamp[id] = gen;
        add_edge(id);
      }
      const int xa = std::max(x - 1, min_col), xb = std::min(x + 1, nx - 1);
      const int ya = std::max(y - 1, 0), yb = std::min(y + 1, ny - 1);
      for (int yy = ya; yy <= yb; ++yy) {
        for (int xx = xa; xx <= xb; ++xx) {
          const std::uint32_t kk = cell_id(xx, yy);
          if (sc.cell_stamp[kk] == gen) continue;
          const int rr = ring_of(xx, yy);
          if (rr < r) continue;
          sc.cell_stamp[kk] = gen;
          (rr == r ? current : next).push_back(kk);
        }
      }
    }
    for (const std::uint32_t k : seen) {
      for (std::uint32_t i = cell_node_begin[k]; i < cell_node_begin[k + 1]; ++i) {
        const std::uint32_t u = cell_nodes[i];
        const Vec2 w = verts[node_vertex[u]];
        const double d2 = norm2(w - s);
        if (d2 > 0 && d2 > sc.bins[bin_of(pseudo(w.x - s.x, w.y - s.y))]) continue;
        // sqrt of rounded squares: within ulps of the distances, far inside node_bound's margin.
        if (node_bound < kInf && std::sqrt(d2) + std::sqrt(norm2(w - focus)) > node_bound) {
          if constexpr (kDefer) sc.far_nodes_next.push_back(u);
          continue;
        }
        f(u);
      }
    }
    std::swap(current, next);
    next.clear();
  }
  if constexpr (kDefer) {
    std::swap(sc.far_cells, sc.far_cells_next);
    std::swap(sc.far_nodes, sc.far_nodes_next);
  }
}

/// Inside a for_each_candidate(s, sc, ...) callback: segment_free(s, q, ts, tq) for the
/// offered candidate q, tested against the edges the sweep has met along q's direction
/// only. Those are all that can meet [s, q] when q may be visible: an edge meeting the
/// segment at x != s lies in a cell the segment passes through, every such cell lies
/// in a ring up to q's and is entered and visible (an edge spanning a whole bin nearer
/// than the cell would cross the segment properly), so the edge was met, and its
/// angular span, filed with the 1e-9 margin, covers q's direction; edges through s
/// and the widest ones are tested for every candidate. Edges farther from s than q
/// (by a lower bound of their distance) cannot meet the segment and are skipped.
inline bool RoadmapIndex::sweep_free(const Scratch& sc, Vec2 s, Vec2 q, bool ts, bool tq, std::uint32_t checked_s,
                                     std::uint32_t checked_q) const {
  if (s == q) return true;
  // An edge meeting [s, q] lies no farther from s than q does.
  const double d2 = norm2(q - s);
  for (const std::uint32_t id : sc.wide) {
    if (sc.edge_near2[id] > d2) continue;
    if (!edge_ok(edges[id], s, q, ts, tq, checked_s, checked_q)) return false;
  }
  const double t = pseudo(q.x - s.x, q.y - s.y);
  std::size_t first[2], last[2];
  const int n = bin_ranges(floor_long((t - 1e-9) * kPer), floor_long((t + 1e-9) * kPer), first, last);
  for (int r = 0; r < n; ++r) {
    for (std::size_t k = first[r]; k <= last[r]; ++k) {
      if (sc.bin_stamp[k] != sc.generation) continue;
      for (const std::uint32_t id : sc.bin_edges[k]) {
        if (sc.edge_near2[id] > d2) continue;
        if (!edge_ok(edges[id], s, q, ts, tq, checked_s, checked_q)) return false;
      }
    }
  }
  return true;
}

}  // namespace freeway::planner::detail
