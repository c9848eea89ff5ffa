#include "freeway/core/decomposition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "freeway/core/predicates.hpp"

namespace freeway {
namespace {

using Tri = std::array<std::uint32_t, 3>;

/// Uniform grid over the non-convex (reflex or straight) vertices, the only ones an ear
/// test has to look at. Vertices that turn convex are dropped lazily (by flag).
class ReflexGrid {
 public:
  ReflexGrid(const std::vector<Vec2>& v, const std::vector<char>& nonconvex) {
    std::size_t count = 0;
    box_ = {v[0], v[0]};
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!nonconvex[i]) continue;
      ++count;
      box_.min.x = std::min(box_.min.x, v[i].x);
      box_.min.y = std::min(box_.min.y, v[i].y);
      box_.max.x = std::max(box_.max.x, v[i].x);
      box_.max.y = std::max(box_.max.y, v[i].y);
    }
    cells_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(static_cast<double>(count) / 2.0)));
    const double w = box_.width(), h = box_.height();
    inv_w_ = w > 0 ? static_cast<double>(cells_) / w : 0.0;
    inv_h_ = h > 0 ? static_cast<double>(cells_) / h : 0.0;
    buckets_.resize(cells_ * cells_);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (nonconvex[i])
        buckets_[cell(v[i].y, box_.min.y, inv_h_) * cells_ + cell(v[i].x, box_.min.x, inv_w_)].push_back(
            static_cast<std::uint32_t>(i));
    }
  }

  /// Calls f(index) for every stored vertex that may lie in the closed box [lo, hi];
  /// stops early and returns true when f returns true.
  template <class F>
  bool any_in(Vec2 lo, Vec2 hi, F&& f) const {
    if (hi.x < box_.min.x || hi.y < box_.min.y || lo.x > box_.max.x || lo.y > box_.max.y) return false;
    // cell() is monotone in its argument even with rounding, so every vertex inside the
    // box falls in the cell range computed from the box's corners.
    const std::size_t x0 = cell(lo.x, box_.min.x, inv_w_), x1 = cell(hi.x, box_.min.x, inv_w_);
    const std::size_t y0 = cell(lo.y, box_.min.y, inv_h_), y1 = cell(hi.y, box_.min.y, inv_h_);
    for (std::size_t y = y0; y <= y1; ++y) {
      for (std::size_t x = x0; x <= x1; ++x) {
        for (std::uint32_t r : buckets_[y * cells_ + x]) {
          if (f(r)) return true;
        }
      }
    }
    return false;
  }

 private:
  std::size_t cell(double c, double origin, double inv) const {
    const double t = (c - origin) * inv;
    if (!(t > 0)) return 0;
    const auto k = static_cast<std::size_t>(t);
    return std::min(k, cells_ - 1);
  }

  Box box_;
  std::size_t cells_ = 1;
  double inv_w_ = 0, inv_h_ = 0;
  std::vector<std::vector<std::uint32_t>> buckets_;
};

/// orient2d's floating-point filter alone: the exact sign when the filter is certain, 0
/// when only the exact evaluation can tell.
inline int filtered_orient(Vec2 a, Vec2 b, Vec2 c) {
  return orient_filter((a.x - c.x) * (b.y - c.y), (a.y - c.y) * (b.x - c.x));
}

/// r in the closed counter-clockwise triangle (a, b, c), exact. Candidates nearly
/// collinear with one edge but clearly outside another are common (long chains of
/// nearly collinear vertices), so every side is first tried with the cheap filter.
inline bool in_closed_triangle(Vec2 a, Vec2 b, Vec2 c, Vec2 r) {
  const int o1 = filtered_orient(a, b, r), o2 = filtered_orient(b, c, r), o3 = filtered_orient(c, a, r);
  if (o1 < 0 || o2 < 0 || o3 < 0) return false;
  return (o1 != 0 || orient2d(a, b, r) >= 0) && (o2 != 0 || orient2d(b, c, r) >= 0) &&
         (o3 != 0 || orient2d(c, a, r) >= 0);
}

/// Ear clipping of a simple polygon without repeated vertices (counter-clockwise).
/// Returns counter-clockwise triangles of positive area as vertex indices; together
/// they form a triangulation whose triangles meet along diagonals between vertices.
///
/// A vertex is an ear when it is strictly convex and no other vertex lies in the
/// closed triangle it forms with its neighbours. Only non-convex vertices need to be
/// checked: if any vertex lies in that triangle, the one farthest from the diagonal
/// is reflex or straight. Straight (collinear) vertices are never clipped — that would
/// create a zero-area triangle — and a simple polygon always has a strict ear, so
/// they disappear as their neighbours are clipped.
std::vector<Tri> ear_clip(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  std::vector<Tri> out;
  if (n < 3) return out;
  out.reserve(n - 2);
  std::vector<std::uint32_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = static_cast<std::uint32_t>((i + n - 1) % n);
    next[i] = static_cast<std::uint32_t>((i + 1) % n);
  }
  std::vector<char> convex(n), nonconvex(n);
  for (std::size_t i = 0; i < n; ++i) {
    convex[i] = orient2d(v[prev[i]], v[i], v[next[i]]) > 0;
    nonconvex[i] = !convex[i];
  }
  const ReflexGrid grid(v, nonconvex);

  auto is_ear = [&](std::uint32_t i) {
    if (!convex[i]) return false;
    const std::uint32_t p = prev[i], q = next[i];
    const Vec2 a = v[p], b = v[i], c = v[q];
    const Vec2 lo{std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y})};
    const Vec2 hi{std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y})};
    return !grid.any_in(lo, hi, [&](std::uint32_t r) {
      if (!nonconvex[r] || r == p || r == i || r == q) return false;
      const Vec2 w = v[r];
      if (w.x < lo.x || w.x > hi.x || w.y < lo.y || w.y > hi.y) return false;
      return in_closed_triangle(a, b, c, w);
    });
  };
  auto update = [&](std::uint32_t i) {
    convex[i] = orient2d(v[prev[i]], v[i], v[next[i]]) > 0;
    if (convex[i]) nonconvex[i] = 0;  // a vertex's angle only shrinks as ears go
  };
  auto clip = [&](std::uint32_t i) {
    const std::uint32_t p = prev[i], q = next[i];
    if (orient2d(v[p], v[i], v[q]) > 0) out.push_back({p, i, q});
    next[p] = q;
    prev[q] = p;
    nonconvex[i] = 0;
    convex[i] = 0;
    update(p);
    update(q);
  };

  // Numerically flat ears (height below ~1e-9 of the longest side: nearly collinear
  // vertices, as rotated rectilinear outlines produce) are exact but useless pieces, so
  // they are deferred while some other ear exists; a full turn without a proper ear
  // clips the first flat one seen.
  auto is_flat = [&](std::uint32_t i) {
    const Vec2 a = v[prev[i]], b = v[i], c = v[next[i]];
    const double l2 = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
    const double twice_area = std::fabs(cross(b - a, c - a));
    return twice_area * twice_area <= 1e-18 * l2 * l2;
  };

  std::size_t remaining = n;
  std::uint32_t i = 0;
  std::size_t stall = 0;
  constexpr std::uint32_t kNone = UINT32_MAX;
  std::uint32_t flat_ear = kNone;
  while (remaining > 3) {
    if (is_ear(i)) {
      if (!is_flat(i)) {
        const std::uint32_t p = prev[i];
        clip(i);
        --remaining;
        stall = 0;
        flat_ear = kNone;
        // Continue from the previous vertex: it may have just become an ear, and
        // sweeping steadily around avoids long fans of slivers.
        i = p;
        continue;
      }
      if (flat_ear == kNone) flat_ear = i;
    }
    i = next[i];
    if (++stall > remaining) {
      std::uint32_t j = flat_ear;
      if (j == kNone) {
        // No ear in a full turn: the input is not simple. Clip a convex vertex anyway
        // (or drop one) so that the loop ends; the output then overlaps, as the input did.
        j = i;
        for (std::size_t k = 0; k < remaining && !convex[j]; ++k) j = next[j];
      }
      i = prev[j];
      clip(j);
      --remaining;
      stall = 0;
      flat_ear = kNone;
    }
  }
  if (orient2d(v[prev[i]], v[i], v[next[i]]) > 0) out.push_back({prev[i], i, next[i]});
  return out;
}

/// Splits a strictly convex counter-clockwise polygon into the fewest pieces of at most
/// max_vertices vertices, ceil((m - 2) / (max_vertices - 2)), by chords from vertex 0
/// that share the triangles out evenly; sub-sequences of a strictly convex polygon's
/// vertices are strictly convex.
void split_convex(const std::vector<Vec2>& v, std::size_t max_vertices, std::vector<Polygon>& out) {
  const std::size_t m = v.size();
  if (m <= max_vertices) {
    out.push_back(Polygon{v});
    return;
  }
  const std::size_t k = (m - 2 + max_vertices - 3) / (max_vertices - 2);  // pieces needed
  const std::size_t k1 = k / 2;
  const std::size_t t1 = (m - 2) * k1 / k;  // triangles (of a fan) given to the first part
  split_convex(std::vector<Vec2>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(t1) + 2), max_vertices, out);
  std::vector<Vec2> rest(v.begin() + static_cast<std::ptrdiff_t>(t1) + 1, v.end());
  rest.push_back(v[0]);
  split_convex(rest, max_vertices, out);
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

std::vector<Polygon> triangulate(const Polygon& p) {
  const Polygon q = normalize(p);
  std::vector<Polygon> out;
  if (q.size() < 3) return out;
  for (const Tri& t : ear_clip(q.vertices)) out.push_back(Polygon{{q[t[0]], q[t[1]], q[t[2]]}});
  return out;
}

// Box2D note: b2PolygonShape::Set welds points closer than 0.5 * b2_linearSlop
// (0.0025 m) and asserts on a degenerate hull, so pieces of tiny or very thin shapes can
// be rejected there even though they are exactly convex with positive area. Pieces are
// not welded here (scenes in millimetres are legitimate); the simulator handles it.
std::vector<Polygon> convex_decomposition(const Polygon& p, std::size_t max_vertices) {
  max_vertices = std::max<std::size_t>(max_vertices, 3);
  const Polygon q = normalize(p);
  std::vector<Polygon> out;
  if (q.size() < 3) return out;
  if (is_convex(q)) {
    split_convex(q.vertices, max_vertices, out);
    return out;
  }
  const std::vector<Vec2>& v = q.vertices;
  const std::size_t n = v.size();
  const std::vector<Tri> tris = ear_clip(v);

  // Diagonals: triangle edges that are not polygon edges, each shared by two triangles.
  struct Diagonal {
    std::uint32_t u, w;    // vertex indices
    std::uint32_t t0, t1;  // the two triangles
    double length2;
  };
  std::vector<Diagonal> diagonals;
  std::unordered_map<std::uint64_t, std::uint32_t> first_side;
  first_side.reserve(tris.size() * 2);
  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tris[t][e], b = tris[t][(e + 1) % 3];
      if (b == (a + 1) % n || a == (b + 1) % n) continue;  // polygon edge
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = first_side.try_emplace(key, t);
      if (!inserted) diagonals.push_back({a, b, it->second, t, norm2(v[a] - v[b])});
    }
  }
  // Remove long diagonals first: they are the ones bounding slivers.
  std::sort(diagonals.begin(), diagonals.end(),
            [](const Diagonal& x, const Diagonal& y) { return x.length2 > y.length2; });

  std::vector<std::vector<std::uint32_t>> pieces(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) pieces[t] = {tris[t][0], tris[t][1], tris[t][2]};
  std::vector<std::uint32_t> parent(tris.size());
  std::iota(parent.begin(), parent.end(), 0u);

  for (const Diagonal& d : diagonals) {
    std::uint32_t ra = find_root(parent, d.t0), rb = find_root(parent, d.t1);
    if (ra == rb) continue;
    const std::vector<std::uint32_t>& A = pieces[ra];
    const std::vector<std::uint32_t>& B = pieces[rb];
    const std::size_t na = A.size(), nb = B.size();
    // In A the diagonal runs i -> j (counter-clockwise), in B it runs j -> i.
    std::size_t ia = na;
    for (std::size_t k = 0; k < na; ++k) {
      const std::uint32_t x = A[k], y = A[(k + 1) % na];
      if ((x == d.u && y == d.w) || (x == d.w && y == d.u)) {
        ia = k;
        break;
      }
    }
    if (ia == na) continue;
    const std::uint32_t i = A[ia], j = A[(ia + 1) % na];
    std::size_t jb = nb;
    for (std::size_t k = 0; k < nb; ++k) {
      if (B[k] == j && B[(k + 1) % nb] == i) {
        jb = k;
        break;
      }
    }
    if (jb == nb) continue;
    const std::uint32_t a_prev_i = A[(ia + na - 1) % na], a_next_j = A[(ia + 2) % na];
    const std::uint32_t b_prev_j = B[(jb + nb - 1) % nb], b_next_i = B[(jb + 2) % nb];
    // Straight angles are allowed here; those vertices are removed at the end.
    if (orient2d(v[a_prev_i], v[i], v[b_next_i]) < 0 || orient2d(v[b_prev_j], v[j], v[a_next_j]) < 0) continue;
    std::vector<std::uint32_t> merged;
    merged.reserve(na + nb - 2);
    // A from j round to i, then B strictly between i and j.
    for (std::size_t k = 0; k < na; ++k) merged.push_back(A[(ia + 1 + k) % na]);
    for (std::size_t k = 2; k < nb; ++k) merged.push_back(B[(jb + k) % nb]);
    pieces[ra] = std::move(merged);
    pieces[rb].clear();
    parent[rb] = ra;
  }

  for (std::uint32_t t = 0; t < tris.size(); ++t) {
    if (find_root(parent, t) != t) continue;
    Polygon piece;
    piece.vertices.reserve(pieces[t].size());
    for (std::uint32_t k : pieces[t]) piece.vertices.push_back(v[k]);
    piece = normalize(piece);  // drops the straight vertices left by merging
    if (piece.size() >= 3) split_convex(piece.vertices, max_vertices, out);
  }
  return out;
}

}  // namespace freeway
