#include "freeway/planner/cspace/minkowski.hpp"

#include <algorithm>
#include <clipper.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/testing/baselines.hpp"

namespace freeway::planner {
namespace detail {

inline bool lower(Vec2 p, Vec2 q) {
  return p.y < q.y || (p.y == q.y && p.x < q.x);
}

/// Index of the lowest (then leftmost) vertex.
std::size_t lowest(const std::vector<Vec2>& v) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (lower(v[i], v[k])) k = i;
  }
  return k;
}

/// Vertices with consecutive duplicates (cyclically) removed.
std::vector<Vec2> distinct_cycle(const std::vector<Vec2>& in) {
  std::vector<Vec2> v;
  v.reserve(in.size());
  for (const Vec2& p : in) {
    if (v.empty() || !(v.back() == p)) v.push_back(p);
  }
  while (v.size() > 1 && v.back() == v.front()) v.pop_back();
  return v;
}

/// Repairs a cyclic vertex sequence that is convex up to rounding (the sums of a
/// merge) into a strictly convex counter-clockwise polygon in O(k): a Graham scan
/// without sorting, started at the lowest vertex (an extreme point of the hull), which
/// is valid because the sequence is angularly ordered around it.
Polygon strict_convex(const std::vector<Vec2>& cyc) {
  std::vector<Vec2> v = distinct_cycle(cyc);
  if (v.size() < 3) return Polygon{v};
  const std::size_t k = lowest(v);
  std::rotate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  std::vector<Vec2> s;
  s.reserve(v.size() + 1);
  for (std::size_t i = 0; i <= v.size(); ++i) {
    const Vec2 p = v[i % v.size()];
    while (s.size() >= 2 && orient2d(s[s.size() - 2], s.back(), p) <= 0) s.pop_back();
    if (i < v.size()) s.push_back(p);
  }
  if (s.size() < 3) {
    // Collinear input: its extreme points.
    return convex_hull(v);
  }
  return Polygon{std::move(s)};
}

/// Uniform grid over a polygon's edges, for overlap tests against many placements.
class EdgeBuckets {
 public:
  explicit EdgeBuckets(const Polygon& p) : p_(p) {
    box_ = bounding_box(p);
    n_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(static_cast<double>(p.size()))));
    w_ = std::max(box_.width(), 1e-300) / static_cast<double>(n_);
    h_ = std::max(box_.height(), 1e-300) / static_cast<double>(n_);
    cells_.resize(n_ * n_);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 a = p[i], b = p.at_cyclic(i + 1);
      for_cells(std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y),
                [&](std::size_t k) { cells_[k].push_back(static_cast<std::uint32_t>(i)); });
    }
  }
  /// True when the closed segment [a, b] meets some edge of the polygon.
  bool hits(Vec2 a, Vec2 b) const {
    bool hit = false;
    for_cells(std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y), [&](std::size_t k) {
      for (std::uint32_t i = 0; !hit && i < cells_[k].size(); ++i) {
        const std::uint32_t e = cells_[k][i];
        hit = segments_intersect(a, b, p_[e], p_.at_cyclic(e + 1));
      }
    });
    return hit;
  }

 private:
  template <class F>
  void for_cells(double x0, double y0, double x1, double y1, F&& f) const {
    if (x1 < box_.min.x || y1 < box_.min.y || x0 > box_.max.x || y0 > box_.max.y) return;
    const std::size_t c0 = index(x0, box_.min.x, w_), c1 = index(x1, box_.min.x, w_);
    const std::size_t r0 = index(y0, box_.min.y, h_), r1 = index(y1, box_.min.y, h_);
    for (std::size_t r = r0; r <= r1; ++r)
      for (std::size_t c = c0; c <= c1; ++c) f(r * n_ + c);
  }
  std::size_t index(double v, double lo, double step) const {
    const double t = std::floor((v - lo) / step);
    return t <= 0 ? 0 : std::min(n_ - 1, static_cast<std::size_t>(t));
  }
  const Polygon& p_;
  Box box_;
  std::size_t n_ = 1;
  double w_ = 1, h_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
};

/// x lies in A ⊕ B (closed) iff A and x − B share a point.
bool in_sum(const Polygon& A, const EdgeBuckets& edges_a, const Polygon& B, Vec2 x) {
  Polygon C;
  C.vertices.reserve(B.size());
  for (const Vec2& v : B.vertices) C.vertices.push_back(x - v);
  for (std::size_t i = 0; i < C.size(); ++i) {
    if (edges_a.hits(C[i], C.at_cyclic(i + 1))) return true;
  }
  return contains(A, C[0]) || contains(C, A[0]);
}

/// A point strictly inside a closed ring (either orientation; it may touch itself at
/// vertices): an edge midpoint nudged a little to the ring's inner side, checked by
/// exact point location, trying edges from the longest.
Vec2 interior_point(const Polygon& ring) {
  const double s = signed_area(ring) < 0 ? -1.0 : 1.0;  // inner side: left for CCW
  std::vector<std::size_t> order(ring.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto len2 = [&](std::size_t i) { return norm2(ring.at_cyclic(i + 1) - ring[i]); };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return len2(i) > len2(j); });
  for (std::size_t i : order) {
    const Vec2 a = ring[i], b = ring.at_cyclic(i + 1);
    for (double t : {1e-6, 1e-9, 1e-3}) {
      const Vec2 p = (a + b) * 0.5 + perp(b - a) * (s * t);
      if (locate(ring, p) == PointLocation::inside) return p;
    }
  }
  return ring[0];
}

}  // namespace detail

Polygon convex_hull(std::vector<Vec2> pts) {
  std::vector<Vec2> h = convex_hull_points(std::move(pts));
  if (h.size() < 3) return Polygon{std::move(h)};  // a point, or the two extremes of collinear points
  const std::size_t low = detail::lowest(h);
  std::rotate(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(low), h.end());
  return Polygon{std::move(h)};
}

Polygon minkowski_sum_convex(const Polygon& a, const Polygon& b) {
  if (a.size() == 0 || b.size() == 0) return {};
  std::vector<Vec2> P = detail::distinct_cycle(a.vertices);
  std::vector<Vec2> Q = detail::distinct_cycle(b.vertices);
  if (P.size() < 3 || Q.size() < 3) {
    // A point or a segment: the hull of the pairwise sums (at most 2 x m points).
    std::vector<Vec2> sums;
    sums.reserve(P.size() * Q.size());
    for (const Vec2& p : P)
      for (const Vec2& q : Q) sums.push_back(p + q);
    return convex_hull(std::move(sums));
  }
  std::rotate(P.begin(), P.begin() + static_cast<std::ptrdiff_t>(detail::lowest(P)), P.end());
  std::rotate(Q.begin(), Q.begin() + static_cast<std::ptrdiff_t>(detail::lowest(Q)), Q.end());
  const std::size_t n = P.size(), m = Q.size();
  std::vector<Vec2> out;
  out.reserve(n + m);
  std::size_t i = 0, j = 0;
  // Both edge sequences are sorted by direction angle in [0, 2pi) from their lowest
  // vertex; merging them walks the boundary of the sum. Parallel edges (exact test)
  // are taken together, so no collinear vertex is produced.
  while (i < n || j < m) {
    out.push_back(P[i % n] + Q[j % m]);
    if (i == n) {
      ++j;
      continue;
    }
    if (j == m) {
      ++i;
      continue;
    }
    const int c = cross_sign(P[i], P[(i + 1) % n], Q[j], Q[(j + 1) % m]);
    if (c >= 0) ++i;
    if (c <= 0) ++j;
  }
  // The vertex sums are rounded: repair the (rare) rounding-induced non-convex or
  // collinear triples in linear time.
  return detail::strict_convex(out);
}

std::vector<Polygon> minkowski_sum_pieces(const std::vector<Polygon>& a_pieces, const std::vector<Polygon>& b_pieces) {
  std::vector<Polygon> sums;
  sums.reserve(a_pieces.size() * b_pieces.size());
  for (const Polygon& pa : a_pieces) {
    for (const Polygon& pb : b_pieces) {
      Polygon s = minkowski_sum_convex(pa, pb);
      if (s.size() >= 3) sums.push_back(std::move(s));
    }
  }
  return polygon_union(sums);
}

std::vector<Polygon> minkowski_sum(const Polygon& a, const Polygon& b) {
  const Polygon na = normalize(a), nb = normalize(b);
  if (na.size() < 3 || nb.size() < 3) {
    // Degenerate operands: hull of pairwise sums when one is a point or segment and the
    // other convex; otherwise sum the other's pieces with it.
    const Polygon& deg = na.size() < 3 ? na : nb;
    const Polygon& other = na.size() < 3 ? nb : na;
    if (deg.size() == 0) return {};
    std::vector<Polygon> pieces = other.size() >= 3 ? convex_decomposition(other) : std::vector<Polygon>{other};
    return minkowski_sum_pieces(pieces, {deg});
  }
  const bool ca = is_convex(na), cb = is_convex(nb);
  if (ca && cb) return {minkowski_sum_convex(na, nb)};
  // Chosen by measurement (docs/decisions.md): with Clipper's union run as a tree
  // over small spatially coherent batches, the union of pairwise convex sums is as fast
  // as the reduced convolution for two 200-vertex stars (about 160 ms each) and faster
  // for smaller or convex operands (200 x 8: 1 ms against 7 ms), and needs no hole
  // classification, so it is used throughout; minkowski_sum_reduced stays available.
  return minkowski_sum_pieces(ca ? std::vector<Polygon>{na} : convex_decomposition(na),
                              cb ? std::vector<Polygon>{nb} : convex_decomposition(nb));
}

std::vector<Polygon> minkowski_sum_clipper(const Polygon& a, const Polygon& b) {
  const Polygon na = normalize(a), nb = normalize(b);
  if (na.size() < 3 || nb.size() < 3) return minkowski_sum(a, b);
  double M = 0.0;
  for (const Polygon* p : {&na, &nb})
    for (const Vec2& v : p->vertices) M = std::max({M, std::abs(v.x), std::abs(v.y)});
  int e = 0;
  std::frexp(2.0 * M, &e);  // sums stay below 2^e
  const double scale = std::ldexp(1.0, 52 - e);
  auto to_path = [&](const Polygon& p) {
    ClipperLib::Path path;
    for (const Vec2& v : p.vertices) path.emplace_back(std::llround(v.x * scale), std::llround(v.y * scale));
    return path;
  };
  ClipperLib::Paths sum;
  ClipperLib::MinkowskiSum(to_path(nb), to_path(na), sum, true);
  std::vector<Polygon> parts;
  parts.reserve(sum.size() + 2);
  for (const ClipperLib::Path& path : sum) {
    Polygon p;
    for (const ClipperLib::IntPoint& ip : path)
      p.vertices.push_back({static_cast<double>(ip.X) / scale, static_cast<double>(ip.Y) / scale});
    parts.push_back(std::move(p));
  }
  Polygon a_at = na, b_at = nb;
  for (Vec2& v : a_at.vertices) v += nb[0];
  for (Vec2& v : b_at.vertices) v += na[0];
  parts.push_back(std::move(a_at));
  parts.push_back(std::move(b_at));
  return polygon_union(parts);
}

std::vector<Polygon> minkowski_sum_reduced(const Polygon& a, const Polygon& b) {
  const Polygon A = normalize(a), B = normalize(b);
  if (A.size() < 3 || B.size() < 3) return minkowski_sum(a, b);
  std::vector<Polygon> parts;
  parts.reserve(A.size() + B.size() + 2);
  auto add_parallelogram = [&](Vec2 e0, Vec2 e1, Vec2 f0, Vec2 f1) {
    Polygon q{{e0 + f0, e1 + f0, e1 + f1, e0 + f1}};
    const int o = cross_sign(e0, e1, f0, f1);
    if (o == 0) return false;
    if (o < 0) std::reverse(q.vertices.begin(), q.vertices.end());
    parts.push_back(std::move(q));
    return true;
  };
  // Reduced convolution: edge e of one polygon placed at a convex vertex v of the other
  // whose edge directions bracket e's (counter-clockwise, closed). Each such segment
  // e + v is covered by the parallelogram e ⊕ (an edge at v not parallel to e).
  auto convolve = [&](const Polygon& P, const Polygon& Q, bool p_first) {
    const std::size_t n = P.size(), m = Q.size();
    for (std::size_t j = 0; j < m; ++j) {
      const Vec2 qp = Q[(j + m - 1) % m], qv = Q[j], qn = Q[(j + 1) % m];
      if (orient2d(qp, qv, qn) <= 0) continue;  // reflex vertices contribute nothing
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 e0 = P[i], e1 = P[(i + 1) % n];
        if (cross_sign(qp, qv, e0, e1) < 0 || cross_sign(e0, e1, qv, qn) < 0) continue;
        if (p_first ? !add_parallelogram(e0, e1, qp, qv) : !add_parallelogram(qp, qv, e0, e1)) {
          p_first ? add_parallelogram(e0, e1, qv, qn) : add_parallelogram(qv, qn, e0, e1);
        }
      }
    }
  };
  convolve(A, B, true);
  convolve(B, A, false);
  Polygon a_at = A, b_at = B;
  for (Vec2& v : a_at.vertices) v += B[0];
  for (Vec2& v : b_at.vertices) v += A[0];
  parts.push_back(std::move(a_at));
  parts.push_back(std::move(b_at));
  // The union lies inside the sum and contains its boundary, so each of its holes lies
  // wholly inside or wholly outside the sum: one overlap test per hole decides.
  const detail::EdgeBuckets edges_a(A);
  return detail::polygon_union_filtered(
      parts, [&](const Polygon& hole) { return !detail::in_sum(A, edges_a, B, detail::interior_point(hole)); });
}

Polygon reflected_robot(const Polygon& robot, double theta) {
  Polygon out;
  out.vertices.reserve(robot.size());
  for (const Vec2& v : robot.vertices) out.vertices.push_back(-rotate(v, theta));
  return out;
}

std::vector<Polygon> cso(const Polygon& obstacle, const Polygon& robot, double theta) {
  if (robot.size() == 0) {
    const Polygon o = normalize(obstacle);
    if (o.size() < 3) return {};
    return {o};
  }
  return minkowski_sum(obstacle, reflected_robot(robot, theta));
}

}  // namespace freeway::planner
