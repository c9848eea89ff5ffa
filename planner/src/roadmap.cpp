#include "freeway/planner/budget.hpp"
#include "freeway/planner/roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"

namespace freeway::planner {
namespace detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kBins = 1024;  // angular occlusion bins per visibility sweep
constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

struct VecKey {
  std::uint64_t x, y;
  bool operator==(const VecKey&) const = default;
};
struct VecKeyHash {
  std::size_t operator()(const VecKey& k) const {
    return static_cast<std::size_t>(k.x * 0x9E3779B97F4A7C15ULL ^ (k.y + 0x632BE59BD9B4E019ULL + (k.x << 6) + (k.x >> 2)));
  }
};
inline VecKey key_of(Vec2 p) {
  const double x = p.x + 0.0, y = p.y + 0.0;  // -0.0 and 0.0 share a key
  VecKey k{};
  std::memcpy(&k.x, &x, sizeof x);
  std::memcpy(&k.y, &y, sizeof y);
  return k;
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
};

/// Per-query mutable buffers (edge stamps, occlusion bins).
struct Scratch {
  std::vector<std::uint32_t> stamp;       // per region edge
  std::vector<std::uint32_t> cell_stamp;  // per grid cell (sweeps only)
  std::uint32_t generation = 0;
  std::vector<double> bins;
  std::vector<std::uint32_t> ring_a, ring_b, visible_cells;
  Scratch(std::size_t edges, std::size_t cells) : stamp(edges, 0), cell_stamp(cells, 0), bins(kBins, kInf) {}
  void next() {
    if (++generation == 0) {
      std::fill(stamp.begin(), stamp.end(), 0);
      std::fill(cell_stamp.begin(), cell_stamp.end(), 0);
      generation = 1;
    }
  }
};

class RoadmapIndex {
 public:
  explicit RoadmapIndex(CObstacleRegion r) : region(std::move(r)) {
    index_vertices();
    build_grid();
    build_nodes();
    build_edges();
  }

  CObstacleRegion region;
  std::vector<Vec2> verts;
  std::vector<std::uint32_t> occ_begin;  // CSR: occurrences of vertex v in [occ_begin[v], occ_begin[v+1])
  std::vector<Occurrence> occs;
  struct Edge {
    std::uint32_t a, b;  // vertex ids, in ring direction
  };
  std::vector<Edge> edges;  // only those that can meet the free box
  std::vector<std::uint32_t> node_vertex, node_ring;
  AdjacencyGraph graph;

  // Uniform grid over the free box.
  Vec2 g0{};
  double cw = 1.0, ch = 1.0, ex = 0.0, ey = 0.0;
  int nx = 1, ny = 1;
  std::vector<std::uint32_t> cell_edge_begin, cell_edges, cell_node_begin, cell_nodes;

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
        per[it->second].push_back({v[(i + n - 1) % n], v[(i + 1) % n], r});
      }
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = v[i], b = v[(i + 1) % n];
        // An edge that cannot meet the closed free box never meets a free segment.
        if (std::max(a.x, b.x) < fb.min.x || std::min(a.x, b.x) > fb.max.x || std::max(a.y, b.y) < fb.min.y ||
            std::min(a.y, b.y) > fb.max.y) {
          continue;
        }
        edges.push_back({ids[i], ids[(i + 1) % n]});
      }
    }
    occ_begin.assign(verts.size() + 1, 0);
    for (std::size_t i = 0; i < per.size(); ++i) occ_begin[i + 1] = occ_begin[i] + static_cast<std::uint32_t>(per[i].size());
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
      const int turn = orient2d(o.prev, c, o.next);
      if (turn < 0) return false;  // reflex region corner: every line through it enters
      const int s1 = orient2d(P, Q, o.next), s2 = orient2d(P, Q, o.prev);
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
      const int turn = orient2d(o.prev, c, o.next);
      if (turn > 0) {
        if (orient2d(c, o.next, Q) > 0 && orient2d(c, o.prev, Q) < 0) return false;
      } else if (turn < 0) {
        if (orient2d(c, o.prev, Q) < 0 || orient2d(c, o.next, Q) > 0) return false;
      } else {
        if (orient2d(o.prev, o.next, Q) > 0) return false;
      }
    }
    return true;
  }

  /// The closed segment [p, q] against one region edge: false when they prove it blocked.
  /// tp / tq: p / q is a node and the segment must be tangent there.
  bool edge_ok(const Edge& e, Vec2 p, Vec2 q, bool tp, bool tq) const {
    const Vec2 a = verts[e.a], b = verts[e.b];
    const SegmentContact c = segment_contact(p, q, a, b);
    if (c == SegmentContact::disjoint) return true;
    if (c == SegmentContact::crossing) return false;
    for (int k = 0; k < 2; ++k) {
      const std::uint32_t vid = k == 0 ? e.a : e.b;
      const Vec2 x = verts[vid];
      if (!point_on_segment(x, p, q)) continue;
      bool ok;
      if (x == p) {
        ok = tp ? passes(vid, p, q) : leaves(vid, q);
      } else if (x == q) {
        ok = tq ? passes(vid, q, p) : leaves(vid, p);
      } else {
        ok = passes(vid, p, q);
      }
      if (!ok) return false;
    }
    if (!(p == a) && !(p == b) && point_on_segment(p, a, b) && orient2d(a, b, q) > 0) return false;
    if (!(q == a) && !(q == b) && point_on_segment(q, a, b) && orient2d(a, b, p) > 0) return false;
    return true;
  }

  // ---- grid ---------------------------------------------------------------------------
  int col(double x) const {
    const double t = std::floor((x - g0.x) / cw);
    return t < 0 ? 0 : (t >= nx ? nx - 1 : static_cast<int>(t));
  }
  int row(double y) const {
    const double t = std::floor((y - g0.y) / ch);
    return t < 0 ? 0 : (t >= ny ? ny - 1 : static_cast<int>(t));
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
    const double target = std::clamp(static_cast<double>(edges.size()) / 1.5, 1.0, 4.0e6);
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
        convex = orient2d(occs[k].prev, verts[v], occs[k].next) > 0;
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
  bool segment_free(Vec2 p, Vec2 q, bool tp, bool tq, Scratch& sc) const {
    if (p == q) return true;
    sc.next();
    return for_each_cell(p, q, [&](std::size_t k) {
      for (std::uint32_t i = cell_edge_begin[k]; i < cell_edge_begin[k + 1]; ++i) {
        const std::uint32_t id = cell_edges[i];
        if (sc.stamp[id] == sc.generation) continue;
        sc.stamp[id] = sc.generation;
        if (!edge_ok(edges[id], p, q, tp, tq)) return false;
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
  /// Calls f(node) for every node that may be visible from s: nodes are skipped only when
  /// a region edge provably separates them from s (the segment would cross that edge
  /// properly). The sweep floods outwards over grid cells in square rings around s and
  /// enters a cell only when some direction into it is not yet blocked nearer than the
  /// cell: the work follows what s can see, not the size of the world.
  ///
  /// Occlusion is kept per angular bin (a pseudo-angle, monotone in the true angle): the
  /// squared distance beyond which a region edge spanning the whole bin blocks every ray
  /// of the bin. Margins of 1e-9 (angle) and 1e-12 (relative distance) keep the pruning
  /// on the safe side of rounding; every candidate is then tested exactly.
  ///
  /// With `tangent_at` set to a node's vertex, only directions along which a segment can
  /// be tangent there are swept (both it and its opposite must avoid every region
  /// corner at the vertex): the other bins start out blocked.
  template <class F>
  void for_each_candidate(Vec2 s, Scratch& sc, F&& f, std::uint32_t tangent_at = kNoVertex) const {
    std::fill(sc.bins.begin(), sc.bins.end(), kInf);
    sc.next();
    const std::uint32_t gen = sc.generation;
    constexpr double per = static_cast<double>(kBins) / 4.0;  // bins per pseudo-angle unit
    // Pseudo-angle in [0, 4): monotone in atan2 over the full turn.
    auto pseudo = [](double dx, double dy) {
      const double t = dy / (std::abs(dx) + std::abs(dy));
      return dx >= 0 ? (dy >= 0 ? t : 4.0 + t) : 2.0 - t;
    };
    auto bin_of = [&](double a) {
      const long k = static_cast<long>(std::floor(a * per));
      return static_cast<std::size_t>(((k % static_cast<long>(kBins)) + static_cast<long>(kBins)) % static_cast<long>(kBins));
    };
    auto block = [&](double lo, double hi, double D) {  // bins inside (lo, hi), lo < hi < lo + 4
      const long k0 = static_cast<long>(std::ceil((lo + 1e-9) * per));
      const long k1 = static_cast<long>(std::floor((hi - 1e-9) * per)) - 1;
      for (long k = k0; k <= k1; ++k) {
        double& bin = sc.bins[static_cast<std::size_t>(k % static_cast<long>(kBins))];
        bin = std::min(bin, D);
      }
    };
    if (tangent_at != kNoVertex) {
      for (std::uint32_t k = occ_begin[tangent_at]; k < occ_begin[tangent_at + 1]; ++k) {
        const Occurrence& o = occs[k];
        if (orient2d(o.prev, s, o.next) <= 0) continue;
        // The corner runs counter-clockwise from next to prev (below half a turn).
        for (const double sign : {1.0, -1.0}) {
          const double a0 = pseudo(sign * (o.next.x - s.x), sign * (o.next.y - s.y));
          double a1 = pseudo(sign * (o.prev.x - s.x), sign * (o.prev.y - s.y));
          if (a1 < a0) a1 += 4.0;
          block(a0, a1, -1.0);
        }
      }
    }
    auto add_edge = [&](const Edge& e) {
      Vec2 a = verts[e.a], b = verts[e.b];
      const int o = orient2d(s, a, b);
      if (o == 0) return;
      if (o < 0) std::swap(a, b);
      const double aa = pseudo(a.x - s.x, a.y - s.y);
      double ab = pseudo(b.x - s.x, b.y - s.y);
      if (ab < aa) ab += 4.0;
      block(aa, ab, std::max(norm2(a - s), norm2(b - s)) * (1.0 + 1e-12));
    };
    const int cx = col(s.x), cy = row(s.y);
    auto ring_of = [&](int x, int y) { return std::max(std::abs(x - cx), std::abs(y - cy)); };
    /// Some ray into the cell is not blocked before the cell.
    auto cell_visible = [&](int x, int y) {
      if (ring_of(x, y) <= 1) return true;
      const double x0 = g0.x + x * cw, x1 = x0 + cw, y0 = g0.y + y * ch, y1 = y0 + ch;
      const double dx = s.x < x0 ? x0 - s.x : (s.x > x1 ? s.x - x1 : 0.0);
      const double dy = s.y < y0 ? y0 - s.y : (s.y > y1 ? s.y - y1 : 0.0);
      const double near2 = (dx * dx + dy * dy) * (1.0 - 1e-12);
      // Angular span of the cell (it does not contain s, so it is below half a turn).
      const double c = pseudo(0.5 * (x0 + x1) - s.x, 0.5 * (y0 + y1) - s.y);
      double lo = 8, hi = -8;
      for (const Vec2 q : {Vec2{x0, y0}, Vec2{x1, y0}, Vec2{x1, y1}, Vec2{x0, y1}}) {
        double a = pseudo(q.x - s.x, q.y - s.y) - c;
        if (a > 2.0) a -= 4.0;
        if (a < -2.0) a += 4.0;
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
      const long k0 = static_cast<long>(std::floor((c + lo - 1e-9) * per));
      const long k1 = static_cast<long>(std::floor((c + hi + 1e-9) * per));
      for (long k = k0; k <= k1; ++k) {
        if (sc.bins[static_cast<std::size_t>(((k % static_cast<long>(kBins)) + static_cast<long>(kBins)) % static_cast<long>(kBins))] > near2) {
          return true;
        }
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
        const int x = static_cast<int>(k % static_cast<std::uint32_t>(nx)), y = static_cast<int>(k / static_cast<std::uint32_t>(nx));
        if (!cell_visible(x, y)) continue;
        seen.push_back(k);
        for (std::uint32_t i = cell_edge_begin[k]; i < cell_edge_begin[k + 1]; ++i) {
          const std::uint32_t id = cell_edges[i];
          if (sc.stamp[id] == gen) continue;
          sc.stamp[id] = gen;
          add_edge(edges[id]);
        }
        for (int ddy = -1; ddy <= 1; ++ddy) {
          for (int ddx = -1; ddx <= 1; ++ddx) {
            const int xx = x + ddx, yy = y + ddy;
            if (xx < 0 || yy < 0 || xx >= nx || yy >= ny) continue;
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
          f(u);
        }
      }
      std::swap(current, next);
      next.clear();
    }
  }

  void build_edges() {
    Scratch sc(edges.size(), cell_count());
    Scratch seg(edges.size(), 0);
    for (std::uint32_t u = 0; u < node_vertex.size(); ++u) {
      check_budget();
      const std::uint32_t vu = node_vertex[u];
      const Vec2 p = verts[vu];
      for_each_candidate(
          p, sc,
          [&](std::uint32_t w) {
        if (w <= u) return;
        const std::uint32_t vw = node_vertex[w];
        const Vec2 q = verts[vw];
        if (!passes(vu, p, q) || !passes(vw, q, p)) return;
        if (!segment_free(p, q, true, true, seg)) return;
        graph.add_edge(u, w, distance(p, q));
          },
          vu);
    }
  }

  std::vector<std::pair<std::size_t, double>> connections(Vec2 p) const {
    std::vector<std::pair<std::size_t, double>> out;
    Scratch sc(edges.size(), cell_count());
    Scratch seg(edges.size(), 0);
    for_each_candidate(p, sc, [&](std::uint32_t w) {
      const std::uint32_t vw = node_vertex[w];
      const Vec2 q = verts[vw];
      if (p == q) {
        out.emplace_back(w, 0.0);
        return;
      }
      if (!passes(vw, q, p)) return;
      if (!segment_free(p, q, false, true, seg)) return;
      out.emplace_back(w, distance(p, q));
    });
    std::sort(out.begin(), out.end());
    return out;
  }
};

}  // namespace detail

VisibilityRoadmap::VisibilityRoadmap(CObstacleRegion region)
    : index_(std::make_unique<detail::RoadmapIndex>(std::move(region))) {}
VisibilityRoadmap::~VisibilityRoadmap() = default;
VisibilityRoadmap::VisibilityRoadmap(VisibilityRoadmap&&) noexcept = default;
VisibilityRoadmap& VisibilityRoadmap::operator=(VisibilityRoadmap&&) noexcept = default;

const CObstacleRegion& VisibilityRoadmap::region() const { return index_->region; }
const AdjacencyGraph& VisibilityRoadmap::graph() const { return index_->graph; }
std::size_t VisibilityRoadmap::node_count() const { return index_->graph.node_count(); }
std::size_t VisibilityRoadmap::edge_count() const { return index_->graph.edge_count(); }
std::size_t VisibilityRoadmap::node_ring(std::size_t u) const { return index_->node_ring[u]; }

bool VisibilityRoadmap::segment_free(Vec2 p, Vec2 q) const {
  detail::Scratch sc(index_->edges.size(), 0);
  return index_->segment_free(p, q, false, false, sc);
}

std::vector<std::pair<std::size_t, double>> VisibilityRoadmap::connections(Vec2 p) const {
  return index_->connections(p);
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

AdjacencyGraph VisibilityRoadmap::naive_graph() const {
  const detail::RoadmapIndex& x = *index_;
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
