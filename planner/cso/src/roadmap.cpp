#include "freeway/planner/cso/roadmap.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>
#include <unordered_map>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "freeway/core/orient_filter.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"

namespace freeway::planner {
namespace detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kBins = 1024;  // angular occlusion bins per visibility sweep
/// Bins of the roadmap build's sweeps (unbounded, from nodes), fewer: on 16room_000 512
/// took 6 % fewer instructions than 1024 and 256 3 % fewer; the point-to-point queries'
/// bounded sweeps keep 1024 (AR0011SR: 512 took 20 % more, 2048 4 % fewer but 10 % more
/// on 16room_000).
constexpr std::size_t kBuildBins = 512;
/// The first bound on a point-to-point shortest path, as a multiple of the straight-line
/// distance (VisibilityRoadmap::shortest_path): on the MovingAI maps about three queries
/// in four are no longer.
constexpr double kFirstBound = 1.25;
constexpr std::size_t kLandmarks = 16;  // landmarks of the A* heuristic (RoadmapIndex::build_landmarks)
constexpr long kWideBins = 24;          // edges spanning more bins are tested by every candidate
constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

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

/// Sign of dot(w - u, Q - P) for four collinear points, exactly: along a line the
/// coordinate order on the axis of larger extent is the order on the line.
int collinear_direction(Vec2 u, Vec2 w, Vec2 P, Vec2 Q) {
  const bool use_x = std::abs(Q.x - P.x) >= std::abs(Q.y - P.y);
  const double a = use_x ? w.x - u.x : w.y - u.y;
  const double b = use_x ? Q.x - P.x : Q.y - P.y;
  const int sa = (a > 0) - (a < 0), sb = (b > 0) - (b < 0);
  return sa * sb;
}

}  // namespace

/// One pass of the region boundary through a vertex: its neighbours on the ring
/// (the region interior is to the left of prev -> v -> next).
struct Occurrence {
  Vec2 prev, next;
  std::uint32_t ring;
  std::int32_t turn;  // orient2d_inline(prev, v, next): +1 a convex corner, -1 reflex, 0 straight
};

/// Per-query mutable buffers (edge stamps, occlusion bins, the edges a sweep has met).
struct Scratch {
  std::vector<std::uint32_t> stamp;       // per region edge
  std::vector<std::uint32_t> cell_stamp;  // per grid cell (sweeps only)
  std::uint32_t generation = 0;
  std::vector<double> bins;
  std::vector<std::uint32_t> ring_a, ring_b, visible_cells;
  /// Sweeps: the region edges met so far whose angular span (from the sweep's centre)
  /// covers each bin; `wide` those spanning more than kWideBins bins, and those through
  /// the centre, which every segment from the centre is tested against.
  std::vector<std::vector<std::uint32_t>> bin_edges;
  std::vector<std::uint32_t> bin_stamp;  // bin_edges[k] belongs to this sweep when == generation
  std::vector<std::uint32_t> wide;
  std::vector<double> edge_near2;  // per edge met: a lower bound of its squared distance from the centre
  Scratch(std::size_t edges, std::size_t cells)
      : stamp(edges, 0),
        cell_stamp(cells, 0),
        bins(kBins, kInf),
        bin_edges(cells > 0 ? kBins : 0),
        bin_stamp(cells > 0 ? kBins : 0, 0),
        edge_near2(cells > 0 ? edges : 0, 0.0) {}
  void next() {
    if (++generation == 0) {
      std::fill(stamp.begin(), stamp.end(), 0);
      std::fill(cell_stamp.begin(), cell_stamp.end(), 0);
      std::fill(bin_stamp.begin(), bin_stamp.end(), 0);
      generation = 1;
    }
  }
};

class RoadmapIndex {
 public:
  explicit RoadmapIndex(CObstacleRegion r) : region(std::move(r)) {
    index_vertices();
    build_grid();
    build_slabs();
    build_nodes();
    build_edges();
    build_arcs();
    build_landmarks();
  }

  /// Tells apart indexes for the per-thread query buffers (addresses may be reused).
  const std::uint64_t instance = next_instance.fetch_add(1) + 1;
  static inline std::atomic<std::uint64_t> next_instance{0};

  CObstacleRegion region;
  std::vector<Vec2> verts;
  std::vector<std::uint32_t> occ_begin;  // CSR: occurrences of vertex v in [occ_begin[v], occ_begin[v+1])
  std::vector<Occurrence> occs;
  struct Edge {
    std::uint32_t a, b;  // vertex ids, in ring direction
  };
  std::vector<Edge> edges;  // only those that can meet the free box
  struct EdgeEnds {
    Vec2 a, b;  // verts[edges[id].a], verts[edges[id].b]
  };
  std::vector<EdgeEnds> edge_ends;  // per edge, for the sweeps and segment tests
  std::vector<std::uint32_t> node_vertex, node_ring;
  AdjacencyGraph graph;
  /// The graph's adjacency as one array (CSR), for the point-to-point search. `side`:
  /// the side (+1 left, -1 right) of the directed line from the arc's node to `to` on
  /// which every region corner at the node lies, 0 when they are not all on one side.
  struct Arc {
    std::uint32_t to;
    std::int32_t side;
    double weight;
    Vec2 at;  // the position of `to`
  };
  std::vector<std::uint32_t> arc_begin;
  std::vector<Arc> arcs;
  /// Per node, the arcs that may continue a path whose region corners at the node lie on
  /// the left (turn_arcs[0]) or right (turn_arcs[1]) of the incoming segment: those with
  /// side 0 or that side, in the order of `arcs`. (An arc with the other side is never
  /// on a shortest path through the node: see shortest_round.)
  std::vector<std::uint32_t> turn_begin[2];
  std::vector<Arc> turn_arcs[2];
  /// Landmarks for the A* heuristic: roadmap distances from up to kLandmarks nodes, one
  /// row of kLandmarks per node (infinity where unreachable, 0 for landmarks beyond
  /// landmark_count).
  std::size_t landmark_count = 0;
  std::vector<double> landmark_dist;

  // Uniform grid over the free box.
  Vec2 g0{};
  double cw = 1.0, ch = 1.0, ex = 0.0, ey = 0.0;
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> cell_edge_begin, cell_edges, cell_node_begin, cell_nodes;

  /// Point location: every ring edge (also outside the free box) under each grid row its
  /// y-range meets, each row's edges by decreasing right end.
  struct SlabEdge {
    Vec2 a, b;  // in ring direction
    double max_x;
  };
  std::vector<std::uint32_t> slab_begin;
  std::vector<SlabEdge> slab_edges;

  // ---- vertices and occurrences -------------------------------------------------
  void index_vertices() {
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

  // ---- local tests at a vertex ----------------------------------------------------
  /// The line through vertex v (on the line P-Q, exactly) keeps every region corner at v
  /// on one closed side and enters none: a segment may pass straight through v, and a
  /// segment ending at v is tangent there.
  bool passes(std::uint32_t v, Vec2 P, Vec2 Q) const {
    const Vec2 c = verts[v];
    int side = 0;
    for (std::uint32_t k = occ_begin[v]; k < occ_begin[v + 1]; ++k) {
      const Occurrence& o = occs[k];
      const int turn = o.turn;
      if (turn < 0) return false;  // reflex region corner: every line through it enters
      const int s1 = orient2d_inline(P, Q, o.next), s2 = orient2d_inline(P, Q, o.prev);
      int sd;
      if (turn > 0) {
        if (s1 >= 0 && s2 >= 0) {
          sd = 1;
        } else if (s1 <= 0 && s2 <= 0) {
          sd = -1;
        } else {
          return false;  // the corner straddles the line
        }
      } else {
        // Straight pass of the boundary (a touching point split into an edge).
        if (s1 != 0 || s2 != 0) return false;
        if (collinear_direction(o.prev, c, c, o.next) <= 0) return false;  // spike
        // The region lies left of prev -> next.
        sd = collinear_direction(o.prev, o.next, P, Q) > 0 ? 1 : -1;
      }
      if (side == 0) {
        side = sd;
      } else if (side != sd) {
        return false;  // corners on both sides: a pinch
      }
    }
    return true;
  }

  /// The direction from vertex v towards Q (Q != v) does not point strictly into the
  /// region at any corner at v.
  bool leaves(std::uint32_t v, Vec2 Q) const {
    const Vec2 c = verts[v];
    for (std::uint32_t k = occ_begin[v]; k < occ_begin[v + 1]; ++k) {
      const Occurrence& o = occs[k];
      const int turn = o.turn;
      if (turn > 0) {
        if (orient2d_inline(c, o.next, Q) > 0 && orient2d_inline(c, o.prev, Q) < 0) return false;
      } else if (turn < 0) {
        if (orient2d_inline(c, o.prev, Q) < 0 || orient2d_inline(c, o.next, Q) > 0) return false;
      } else {
        if (orient2d_inline(o.prev, o.next, Q) > 0) return false;
      }
    }
    return true;
  }

  /// The closed segment [p, q] against one region edge: false when they prove it blocked.
  /// tp / tq: p / q is a node and the segment must be tangent there. checked_p /
  /// checked_q: the vertex at p / q whose tangency the caller has already established
  /// (passes), not tested again.
  bool edge_ok(const Edge& e, Vec2 p, Vec2 q, bool tp, bool tq, std::uint32_t checked_p = kNoVertex,
               std::uint32_t checked_q = kNoVertex) const {
    if (e.a == checked_p || e.b == checked_p || e.a == checked_q || e.b == checked_q) {
      // The edge ends at p or q, where the segment is known to be tangent: unless it is
      // collinear with the segment, it meets the segment only there.
      const bool at_a = e.a == checked_p || e.a == checked_q;
      if (orient2d_inline(p, q, verts[at_a ? e.b : e.a]) != 0) return true;
    }
    const Vec2 a = verts[e.a], b = verts[e.b];
    const SegmentContact c = segment_contact_inline(p, q, a, b);
    if (c == SegmentContact::disjoint) return true;
    if (c == SegmentContact::crossing) return false;
    for (int k = 0; k < 2; ++k) {
      const std::uint32_t vid = k == 0 ? e.a : e.b;
      const Vec2 x = verts[vid];
      if (!point_on_segment_inline(x, p, q)) continue;
      bool ok;
      if (x == p) {
        ok = tp ? (vid == checked_p || passes(vid, p, q)) : leaves(vid, q);
      } else if (x == q) {
        ok = tq ? (vid == checked_q || passes(vid, q, p)) : leaves(vid, p);
      } else {
        ok = passes(vid, p, q);
      }
      if (!ok) return false;
    }
    if (!(p == a) && !(p == b) && point_on_segment_inline(p, a, b) && orient2d_inline(a, b, q) > 0) return false;
    if (!(q == a) && !(q == b) && point_on_segment_inline(q, a, b) && orient2d_inline(a, b, p) > 0) return false;
    return true;
  }

  // ---- grid ---------------------------------------------------------------------------
  int col(double x) const {
    // floor(t) < 0 exactly when t < 0, floor(t) >= nx when t >= nx; truncation is floor
    // in between (and NaN gives column 0).
    const double t = (x - g0.x) / cw;
    return !(t >= 0) ? 0 : (t >= nx ? nx - 1 : static_cast<int>(t));
  }
  int row(double y) const {
    const double t = (y - g0.y) / ch;
    return !(t >= 0) ? 0 : (t >= ny ? ny - 1 : static_cast<int>(t));
  }

  /// Calls f(cell index) for every cell the closed segment [p, q] may touch
  /// (conservative: slabs widened by a small fraction of a cell against rounding);
  /// stops when f returns false and then returns false.
  template <class F>
  bool for_each_cell(Vec2 p, Vec2 q, F&& f) const {
    const double x0 = std::min(p.x, q.x), x1 = std::max(p.x, q.x);
    const double y0 = std::min(p.y, q.y), y1 = std::max(p.y, q.y);
    const int c0 = col(x0 - ex), c1 = col(x1 + ex);
    const double dx = q.x - p.x, dy = q.y - p.y;
    for (int c = c0; c <= c1; ++c) {
      double lo = y0, hi = y1;
      const double slope = dy / dx;
      if (c0 != c1 && std::isfinite(slope)) {
        // The segment's y-range over this column's (widened) x-range; a vertical or
        // nearly vertical segment keeps its whole y-range.
        const double xa = std::max(x0, g0.x + c * cw - ex), xb = std::min(x1, g0.x + (c + 1) * cw + ex);
        const double ya = p.y + (xa - p.x) * slope, yb = p.y + (xb - p.x) * slope;
        if (std::isfinite(ya) && std::isfinite(yb)) {
          lo = std::max(y0, std::min(ya, yb));
          hi = std::min(y1, std::max(ya, yb));
          if (lo > hi) std::swap(lo, hi);
        }
      }
      const int r0 = row(lo - ey), r1 = row(hi + ey);
      for (int r = r0; r <= r1; ++r) {
        if (!f(static_cast<std::size_t>(r) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(c))) return false;
      }
    }
    return true;
  }

  void build_grid() {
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

  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }

  void build_slabs() {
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

  /// CObstacleRegion::locate(p) for p inside the free box, from p's row alone: an edge
  /// that p lies on, or whose crossing with p's horizontal line counts for the winding
  /// number (the crossing lies right of p), has p.y in its y-range and reaches p.x.
  PointLocation locate(Vec2 p) const {
    const auto r = static_cast<std::size_t>(row(p.y));
    long winding = 0;
    for (std::uint32_t i = slab_begin[r]; i < slab_begin[r + 1]; ++i) {
      const SlabEdge& e = slab_edges[i];
      if (e.max_x < p.x) break;
      const Vec2 a = e.a, b = e.b;
      if (point_on_segment_inline(p, a, b)) return PointLocation::boundary;
      if (a.y <= p.y) {
        if (b.y > p.y && orient2d_inline(a, b, p) > 0) ++winding;
      } else if (b.y <= p.y && orient2d_inline(a, b, p) < 0) {
        --winding;
      }
    }
    return winding != 0 ? PointLocation::inside : PointLocation::outside;
  }

  bool is_free(Vec2 p) const { return region.free_box.contains(p) && locate(p) != PointLocation::inside; }

  std::size_t cell_of(Vec2 p) const {
    return static_cast<std::size_t>(row(p.y)) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(col(p.x));
  }

  // ---- nodes --------------------------------------------------------------------------
  void build_nodes() {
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
      graph.add_node(verts[v]);
    }
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    std::vector<std::uint32_t> count(cells + 1, 0);
    for (std::uint32_t v : node_vertex) ++count[cell_of(verts[v]) + 1];
    for (std::size_t k = 0; k < cells; ++k) count[k + 1] += count[k];
    cell_node_begin = count;
    cell_nodes.assign(count.back(), 0);
    for (std::uint32_t u = 0; u < node_vertex.size(); ++u) cell_nodes[count[cell_of(verts[node_vertex[u]])]++] = u;
  }

  // ---- exact segment test -----------------------------------------------------------
  /// checked_p / checked_q as for edge_ok.
  bool segment_free(Vec2 p, Vec2 q, bool tp, bool tq, Scratch& sc, std::uint32_t checked_p = kNoVertex,
                    std::uint32_t checked_q = kNoVertex) const {
    if (p == q) return true;
    sc.next();
    // The side of the line p -> q a point is on where the orientation filter tells it (0 where
    // it does not): an edge with both ends clearly on one side is passed over, and so is
    // one whose bounding box misses the segment's.
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double x0 = std::min(p.x, q.x), x1 = std::max(p.x, q.x), y0 = std::min(p.y, q.y), y1 = std::max(p.y, q.y);
    auto side = [&](Vec2 x) { return orient_filter(dx * (x.y - p.y), dy * (x.x - p.x)); };
    return for_each_cell(p, q, [&](std::size_t k) {
      for (std::uint32_t i = cell_edge_begin[k]; i < cell_edge_begin[k + 1]; ++i) {
        const std::uint32_t id = cell_edges[i];
        if (sc.stamp[id] == sc.generation) continue;
        sc.stamp[id] = sc.generation;
        const Vec2 a = edge_ends[id].a, b = edge_ends[id].b;
        if (std::max(a.x, b.x) < x0 || std::min(a.x, b.x) > x1 || std::max(a.y, b.y) < y0 || std::min(a.y, b.y) > y1)
          continue;
        const int sa = side(a);
        if (sa != 0 && sa == side(b)) continue;
        if (!edge_ok(edges[id], p, q, tp, tq, checked_p, checked_q)) return false;
      }
      return true;
    });
  }

  bool segment_free_naive(Vec2 p, Vec2 q, bool tp, bool tq) const {
    if (p == q) return true;
    for (const Edge& e : edges) {
      if (!edge_ok(e, p, q, tp, tq)) return false;
    }
    return true;
  }

  // ---- visibility sweep ---------------------------------------------------------------
  /// Pseudo-angle of the direction (dx, dy) in [0, 4): monotone in atan2 over the full turn.
  static double pseudo(double dx, double dy) {
    const double t = dy / (std::abs(dx) + std::abs(dy));
    return dx >= 0 ? (dy >= 0 ? t : 4.0 + t) : 2.0 - t;
  }
  static constexpr double kPer = static_cast<double>(kBins) / 4.0;  // bins per pseudo-angle unit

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
  template <bool kFile = true, std::size_t kN = kBins, class F>
  void for_each_candidate(Vec2 s, Scratch& sc, F&& f, std::uint32_t tangent_at = kNoVertex, Vec2 focus = {},
                          double bound = kInf, bool right_half = false) const {
    // Widened against rounding: cells more than nodes, so that the cells along a segment
    // to an offered node are entered.
    const double node_bound = bound * (1.0 + 1e-9), cell_bound = bound * (1.0 + 2e-9);
    static_assert(kN <= kBins && (!kFile || kN == kBins), "sweep_free reads kBins bins");
    constexpr double per = static_cast<double>(kN) / 4.0;  // bins per pseudo-angle unit
    std::fill(sc.bins.begin(), sc.bins.begin() + kN, kInf);
    sc.wide.clear();
    sc.next();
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
    if (tangent_at != kNoVertex) {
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
    /// Some ray into the cell is not blocked before the cell.
    auto cell_visible = [&](int x, int y) {
      if (ring_of(x, y) <= 1) return true;
      const double x0 = g0.x + x * cw, x1 = x0 + cw, y0 = g0.y + y * ch, y1 = y0 + ch;
      const double dx = s.x < x0 ? x0 - s.x : (s.x > x1 ? s.x - x1 : 0.0);
      const double dy = s.y < y0 ? y0 - s.y : (s.y > y1 ? s.y - y1 : 0.0);
      const double near2 = (dx * dx + dy * dy) * (1.0 - 1e-12);
      if (cell_bound < kInf) {
        const double fx = focus.x < x0 ? x0 - focus.x : (focus.x > x1 ? focus.x - x1 : 0.0);
        const double fy = focus.y < y0 ? y0 - focus.y : (focus.y > y1 ? focus.y - y1 : 0.0);
        if (std::sqrt(near2) + std::sqrt(fx * fx + fy * fy) * (1.0 - 1e-12) > cell_bound) return false;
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
        if (any_above(bins + first[r], last[r] + 1 - first[r], near2)) return true;
      }
      return false;
    };
    std::vector<std::uint32_t>& current = sc.ring_a;
    std::vector<std::uint32_t>& next = sc.ring_b;
    std::vector<std::uint32_t>& seen = sc.visible_cells;
    current.clear();
    next.clear();
    auto cell_id = [&](int x, int y) { return static_cast<std::uint32_t>(y * nx + x); };
    current.push_back(cell_id(cx, cy));
    sc.cell_stamp[cell_id(cx, cy)] = gen;
    for (int r = 0; !current.empty(); ++r) {
      seen.clear();
      for (std::size_t qi = 0; qi < current.size(); ++qi) {
        const std::uint32_t k = current[qi];
        const int x = static_cast<int>(k % static_cast<std::uint32_t>(nx)),
                  y = static_cast<int>(k / static_cast<std::uint32_t>(nx));
        if (!cell_visible(x, y)) continue;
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
          if (node_bound < kInf && std::sqrt(d2) + std::sqrt(norm2(w - focus)) > node_bound) continue;
          f(u);
        }
      }
      std::swap(current, next);
      next.clear();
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
  bool sweep_free(const Scratch& sc, Vec2 s, Vec2 q, bool ts, bool tq, std::uint32_t checked_s = kNoVertex,
                  std::uint32_t checked_q = kNoVertex) const {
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

  /// Each pair of nodes is tested from its lexicographically smaller end (x, then y),
  /// whose sweep keeps to the half-plane right of it; the edges are added to the graph
  /// by node pair, lower id first.
  void build_edges() {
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
            if (!passes(vu, p, q) || !passes(vw, q, p)) return;
            if (!segment_free(p, q, true, true, seg, vu, vw)) return;
            found.push_back({std::min(u, w), std::max(u, w), distance(p, q)});
          },
          vu, {}, kInf, true);
    }
    std::sort(found.begin(), found.end(),
              [](const Found& a, const Found& b) { return a.lo != b.lo ? a.lo < b.lo : a.hi < b.hi; });
    for (const Found& e : found) graph.add_edge(e.lo, e.hi, e.length);
  }

  void build_arcs() {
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

  /// Roadmap distances from landmarks chosen farthest first: the first is node 0, each
  /// next the node farthest (by roadmap distance) from those chosen, a node none of them
  /// reaches first (lowest id among equals).
  void build_landmarks() {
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

  /// The side of the directed line a -> b (a != b, through vertex v: v is at a or b) on
  /// which every region corner at v lies: +1 left, -1 right, 0 when they are not all on
  /// one side.
  int corner_side(std::uint32_t v, Vec2 a, Vec2 b) const {
    int side = 0;
    for (std::uint32_t k = occ_begin[v]; k < occ_begin[v + 1]; ++k) {
      const int s1 = orient2d_inline(a, b, occs[k].next), s2 = orient2d_inline(a, b, occs[k].prev);
      const int sd = s1 != 0 ? s1 : s2;
      if (sd == 0 || (s1 != 0 && s2 != 0 && s1 != s2) || (side != 0 && side != sd)) return 0;
      side = sd;
    }
    return side;
  }

  /// Per-thread query buffers for this index, kept by the thread for its next query on
  /// the same index: sweep scratches for a start and a goal, a segment scratch, the
  /// search workspace and per-node candidate lengths (valid where stamped).
  struct QueryBuffers {
    Scratch sweep, goal_sweep, segment;
    SearchWorkspace search;
    std::vector<double> start_len, goal_len;
    std::vector<std::uint32_t> start_stamp, goal_stamp;
    std::uint32_t stamp = 0;
    std::vector<std::uint32_t> start_nodes, goal_nodes;
    std::vector<double> h;  // per node: the heuristic, valid where h_stamp == stamp
    std::vector<std::uint32_t> h_stamp;
  };
  QueryBuffers& buffers() const {
    // The buffers of the last few indexes this thread queried (planners that alternate
    // between several roadmaps, such as orientation slices, keep theirs), the least
    // recently used replaced.
    struct Entry {
      std::uint64_t owner = 0, used = 0;
      std::unique_ptr<QueryBuffers> buffers;
    };
    thread_local std::array<Entry, 8> cache;
    thread_local std::uint64_t clock = 0;
    Entry* slot = &cache[0];
    for (Entry& e : cache) {
      if (e.owner == instance && e.buffers) {
        e.used = ++clock;
        return *e.buffers;
      }
      if (e.used < slot->used) slot = &e;
    }
    const std::size_t n = node_vertex.size();
    slot->buffers.reset(new QueryBuffers{Scratch(edges.size(), cell_count()),
                                         Scratch(edges.size(), cell_count()),
                                         Scratch(edges.size(), 0),
                                         SearchWorkspace(),
                                         std::vector<double>(n, 0.0),
                                         std::vector<double>(n, 0.0),
                                         std::vector<std::uint32_t>(n, 0),
                                         std::vector<std::uint32_t>(n, 0),
                                         0,
                                         {},
                                         {},
                                         std::vector<double>(n, 0.0),
                                         std::vector<std::uint32_t>(n, 0)});
    slot->owner = instance;
    slot->used = ++clock;
    return *slot->buffers;
  }

  /// One bounded round of a point-to-point shortest path (see
  /// VisibilityRoadmap::shortest_path): the start's and goal's tangent candidates w with
  /// |s w| + |w g| <= bound from their sweeps, then A* (Dijkstra without the heuristic) in which a
  /// candidate connection is checked exactly only when the search takes it: a start
  /// candidate when it comes off the open list, a goal connection when the goal entry
  /// it made does. Entries are node ids below n + 1 (the goal is n), start candidates
  /// offset by n + 1, goal entries through node u by 2 (n + 1).
  void shortest_round(Vec2 s, Vec2 g, bool astar, double bound, RoadmapPath& out) const {
    QueryBuffers& b = buffers();
    const auto n = static_cast<std::uint32_t>(node_vertex.size());
    if (++b.stamp == 0) {
      std::fill(b.start_stamp.begin(), b.start_stamp.end(), 0);
      std::fill(b.goal_stamp.begin(), b.goal_stamp.end(), 0);
      std::fill(b.h_stamp.begin(), b.h_stamp.end(), 0);
      b.stamp = 1;
    }
    const std::uint32_t stamp = b.stamp;
    std::vector<std::uint32_t>& start_nodes = b.start_nodes;
    std::vector<std::uint32_t>& goal_nodes = b.goal_nodes;
    start_nodes.clear();
    goal_nodes.clear();
    auto collect = [&](Vec2 p, Vec2 other, Scratch& sc, std::vector<double>& len, std::vector<std::uint32_t>& stamps,
                       std::vector<std::uint32_t>* list) {
      for_each_candidate<false>(
          p, sc,
          [&](std::uint32_t w) {
            const std::uint32_t vw = node_vertex[w];
            const Vec2 q = verts[vw];
            if (!(p == q) && !passes(vw, q, p)) return;
            len[w] = distance(p, q);
            stamps[w] = stamp;
            if (list) list->push_back(w);
          },
          kNoVertex, other, bound);
    };
    collect(s, g, b.sweep, b.start_len, b.start_stamp, &start_nodes);
    collect(g, s, b.goal_sweep, b.goal_len, b.goal_stamp, &goal_nodes);
    auto verified = [&](Vec2 p, std::uint32_t w) {
      const std::uint32_t vw = node_vertex[w];
      const Vec2 q = verts[vw];
      return p == q || segment_free(p, q, false, true, b.segment, kNoVertex, vw);
    };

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
    if (astar) {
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
    auto h = [&](std::uint32_t u) {
      if (!astar) return 0.0;
      if (b.h_stamp[u] != stamp) {
        b.h_stamp[u] = stamp;
        // sqrt of the rounded square: within an ulp of the distance, cheaper than hypot.
        const double straight = std::sqrt(norm2(verts[node_vertex[u]] - g)) * (1.0 - 0x1p-50);
        const double best =
            std::max(straight, max_difference(to_goal.data(), landmark_dist.data() + std::size_t{u} * kLandmarks));
        b.h[u] = best >= std::numeric_limits<double>::max() ? kInf : best;
      }
      return b.h[u];
    };
    for (const std::uint32_t w : start_nodes) {
      const double hw = h(w);
      if (hw == kInf) continue;
      ws.push(b.start_len[w] + hw, static_cast<float>(hw), start_base + w);
    }
    std::size_t expanded = 1;  // the start
    // A shortest path turns only around a region corner at its bend, which lies on the
    // inner side of the turn for both segments (else the bend could be cut short, through
    // free space): arcs turning the other way are skipped. Straight continuations are
    // kept, and so is everything at a node whose corners lie on both sides. An arc whose
    // corners lie on the other side of it than of the incoming segment (side == -inner)
    // never continues a shortest path: it turns away from the corners, or goes straight
    // back (a straight continuation has the incoming segment's side), so only the arcs
    // of turn_arcs are looked at.
    auto expand = [&](std::uint32_t u) {
      ++expanded;
      check_budget();
      const double gu = ws.state(u).g;
      const std::uint32_t parent = ws.state(u).parent;
      const Vec2 up = verts[node_vertex[u]];
      const Vec2 from = parent == SearchWorkspace::none ? s : verts[node_vertex[parent]];
      const int inner = from == up ? 0 : corner_side(node_vertex[u], from, up);
      const Vec2 in = up - from;
      const Arc* first = arcs.data() + arc_begin[u];
      const Arc* last = arcs.data() + arc_begin[u + 1];
      if (inner != 0) {
        const int t = inner > 0 ? 0 : 1;
        first = turn_arcs[t].data() + turn_begin[t][u];
        last = turn_arcs[t].data() + turn_begin[t][u + 1];
      }
      for (const Arc* ap = first; ap != last; ++ap) {
        const Arc& a = *ap;
        if (inner != 0 && a.side != 0) {
          // a.side == inner. The turn's sign where the rounded cross product is clear by
          // far more than its error; a turn not clear counts as straight (the arc is kept).
          const Vec2 out_dir = a.at - up;
          const double l = in.x * out_dir.y, r = in.y * out_dir.x;
          const double margin = 1e-12 * (std::fabs(l) + std::fabs(r));
          const int turn = l - r > margin ? 1 : (r - l > margin ? -1 : 0);
          if (turn != 0 && turn != inner) continue;
        }
        const double gv = gu + a.weight;
        SearchWorkspace::NodeState& sv = ws.touch(a.to);
        if (!(gv < sv.g)) continue;
        if (ws.closed(a.to)) {
          if (!(gv < sv.g - search_detail::kReopenTolerance * sv.g)) continue;
          ws.reopen(a.to);
        }
        sv.g = gv;
        sv.parent = u;
        const double hv = h(a.to);
        if (hv == kInf) continue;
        ws.push(gv + hv, static_cast<float>(hv), a.to);
      }
      if (b.goal_stamp[u] == stamp) ws.push(gu + b.goal_len[u], 0.0f, goal_base + u);
    };
    while (!ws.heap_empty()) {
      const auto id = static_cast<std::uint32_t>(ws.pop().node());
      if (id < start_base) {
        if (ws.closed(id)) continue;
        ws.close(id);
        expand(id);
      } else if (id < goal_base) {
        const std::uint32_t w = id - start_base;
        const double c = b.start_len[w];
        SearchWorkspace::NodeState& sw = ws.touch(w);
        if (ws.closed(w) || !(c < sw.g)) continue;
        if (!verified(s, w)) continue;
        out.connections.emplace_back(s, verts[node_vertex[w]]);
        sw.g = c;
        sw.parent = SearchWorkspace::none;  // the start
        ws.close(w);
        expand(w);
      } else {
        const std::uint32_t u = id - goal_base;
        if (!verified(g, u)) continue;
        out.connections.emplace_back(g, verts[node_vertex[u]]);
        out.found = true;
        out.length = ws.state(u).g + b.goal_len[u];
        std::vector<Vec2>& pts = out.points;
        pts.assign(1, g);
        for (std::uint32_t v = u;; v = ws.state(v).parent) {
          const Vec2 q = verts[node_vertex[v]];
          if (!(pts.back() == q)) pts.push_back(q);
          if (ws.state(v).parent == SearchWorkspace::none) break;
        }
        if (!(pts.back() == s)) pts.push_back(s);
        std::reverse(pts.begin(), pts.end());
        ++expanded;  // the goal
        break;
      }
    }
    out.expanded += expanded;
  }

  void shortest_path(Vec2 s, Vec2 g, bool astar, RoadmapPath& out) const {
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
      shortest_round(s, g, astar, bound, out);
      if (!std::isfinite(bound) || (out.found && out.length <= bound)) return;
      bound = out.found && round < 2 ? out.length : kInf;
    }
  }

  /// The connections of the free point p no longer than max_distance (every one of them).
  void connections(Vec2 p, double max_distance, std::vector<std::pair<std::size_t, double>>& out) const {
    out.clear();
    Scratch& sc = buffers().sweep;
    for_each_candidate(
        p, sc,
        [&](std::uint32_t w) {
          const std::uint32_t vw = node_vertex[w];
          const Vec2 q = verts[vw];
          if (p == q) {
            out.emplace_back(w, 0.0);
            return;
          }
          if (!passes(vw, q, p)) return;
          if (!sweep_free(sc, p, q, false, true, kNoVertex, vw)) return;
          out.emplace_back(w, distance(p, q));
        },
        kNoVertex, p, 2.0 * max_distance);
    std::sort(out.begin(), out.end());
  }
};

}  // namespace detail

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
  index_->connections(p, std::numeric_limits<double>::infinity(), out);
  return out;
}

void VisibilityRoadmap::connections(Vec2 p, double max_distance,
                                    std::vector<std::pair<std::size_t, double>>& out) const {
  index_->connections(p, max_distance, out);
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
