#include "freeway/planner/cspace/cspace.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <clipper.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <unordered_map>
#include <utility>

#include "clipper_union.hpp"
#include "freeway/core/decomposition.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cspace/minkowski.hpp"

namespace freeway::planner {
namespace detail {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BBox = bg::model::box<BPoint>;

struct IntPointHash {
  std::size_t operator()(const std::pair<ClipperLib::cInt, ClipperLib::cInt>& p) const {
    const auto a = static_cast<std::uint64_t>(p.first), b = static_cast<std::uint64_t>(p.second);
    return static_cast<std::size_t>(a * 0x9E3779B97F4A7C15ULL ^ (b + 0x632BE59BD9B4E019ULL + (a << 6) + (a >> 2)));
  }
};

inline bool lex_less(Vec2 p, Vec2 q) {
  return p.x < q.x || (p.x == q.x && p.y < q.y);
}

/// The simple loops of a ring that passes through a vertex more than once, each closed
/// at a repeated vertex (the ring itself when it repeats none).
std::vector<Polygon> split_pinched(const Polygon& ring) {
  struct Hash {
    std::size_t operator()(Vec2 p) const {
      return std::hash<double>{}(p.x) * 0x9e3779b97f4a7c15ULL ^ std::hash<double>{}(p.y);
    }
  };
  std::unordered_map<Vec2, std::size_t, Hash> at;  // vertex -> its place in the stack
  std::vector<Vec2> stack;
  std::vector<Polygon> loops;
  stack.reserve(ring.size());
  for (const Vec2& v : ring.vertices) {
    const auto it = at.find(v);
    if (it == at.end()) {
      at.emplace(v, stack.size());
      stack.push_back(v);
      continue;
    }
    const std::size_t i = it->second;
    for (std::size_t k = i + 1; k < stack.size(); ++k) at.erase(stack[k]);
    std::vector<Vec2> loop(stack.begin() + static_cast<std::ptrdiff_t>(i), stack.end());
    if (loop.size() >= 3) loops.push_back(Polygon{std::move(loop)});
    stack.resize(i + 1);
  }
  if (loops.empty()) return {ring};
  if (stack.size() >= 3) loops.push_back(Polygon{std::move(stack)});
  return loops;
}

/// Splits every ring edge at the ring vertices (of any ring) that lie in its relative
/// interior, so that rings touch each other only at common vertices.
void split_touching(std::vector<Polygon>& rings) {
  struct EdgeRef {
    std::size_t ring, index;
  };
  std::vector<std::pair<BBox, std::size_t>> boxes;
  std::vector<EdgeRef> refs;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& v = rings[r].vertices;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2 a = v[i], b = v[(i + 1) % v.size()];
      boxes.emplace_back(
          BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)), BPoint(std::max(a.x, b.x), std::max(a.y, b.y))),
          refs.size());
      refs.push_back({r, i});
    }
  }
  if (refs.empty()) return;
  bgi::rtree<std::pair<BBox, std::size_t>, bgi::quadratic<16>> tree(boxes.begin(), boxes.end());
  std::unordered_map<std::size_t, std::vector<Vec2>> inserts;  // edge id -> points inside it
  std::vector<std::pair<BBox, std::size_t>> hits;
  for (const Polygon& ring : rings) {
    for (const Vec2& p : ring.vertices) {
      hits.clear();
      tree.query(bgi::intersects(BPoint(p.x, p.y)), std::back_inserter(hits));
      for (const auto& h : hits) {
        const EdgeRef& e = refs[h.second];
        const auto& v = rings[e.ring].vertices;
        const Vec2 a = v[e.index], b = v[(e.index + 1) % v.size()];
        if (p == a || p == b || !point_on_segment(p, a, b)) continue;
        inserts[h.second].push_back(p);
      }
    }
  }
  if (inserts.empty()) return;
  std::vector<Polygon> out(rings.size());
  for (std::size_t id = 0; id < refs.size(); ++id) {
    const EdgeRef& e = refs[id];
    const auto& v = rings[e.ring].vertices;
    auto& dst = out[e.ring].vertices;
    const Vec2 a = v[e.index], b = v[(e.index + 1) % v.size()];
    dst.push_back(a);
    const auto it = inserts.find(id);
    if (it == inserts.end()) continue;
    std::vector<Vec2> pts = it->second;
    // Lexicographic order is exact along a line; orient it from a to b.
    std::sort(pts.begin(), pts.end(), lex_less);
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (lex_less(b, a)) std::reverse(pts.begin(), pts.end());
    dst.insert(dst.end(), pts.begin(), pts.end());
  }
  rings = std::move(out);
}

/// Non-zero union of many paths, as a balanced tree of Clipper unions over spatially
/// coherent batches (Morton order of the bounding-box centres). One sweep over all paths
/// keeps every path's edges in its active list across the whole height of the input;
/// batches keep those lists short and each merge sees only the batches' boundaries.
ClipperLib::Paths tree_union(ClipperLib::Paths in) {
  constexpr std::size_t kBatch = 8;
  auto run = [](const ClipperLib::Paths& a, const ClipperLib::Paths* b) {
    check_budget();
    ClipperLib::Clipper c;
    c.AddPaths(a, ClipperLib::ptSubject, true);
    if (b) c.AddPaths(*b, ClipperLib::ptSubject, true);
    ClipperLib::Paths out;
    c.Execute(ClipperLib::ctUnion, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    return out;
  };
  if (in.size() <= kBatch) return run(in, nullptr);
  // Morton codes of the path centres on a 2^16 grid over the input's box.
  ClipperLib::cInt x0 = std::numeric_limits<ClipperLib::cInt>::max(), y0 = x0,
                   x1 = std::numeric_limits<ClipperLib::cInt>::min(), y1 = x1;
  std::vector<std::pair<double, double>> centre(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    ClipperLib::cInt a = std::numeric_limits<ClipperLib::cInt>::max(), b = a,
                     c = std::numeric_limits<ClipperLib::cInt>::min(), d = c;
    for (const auto& p : in[i]) {
      a = std::min(a, p.X), b = std::min(b, p.Y), c = std::max(c, p.X), d = std::max(d, p.Y);
    }
    centre[i] = {0.5 * (static_cast<double>(a) + static_cast<double>(c)),
                 0.5 * (static_cast<double>(b) + static_cast<double>(d))};
    x0 = std::min(x0, a), y0 = std::min(y0, b), x1 = std::max(x1, c), y1 = std::max(y1, d);
  }
  auto spread = [](std::uint64_t v) {
    v &= 0xFFFF;
    v = (v | (v << 8)) & 0x00FF00FF;
    v = (v | (v << 4)) & 0x0F0F0F0F;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  const double w = std::max(1.0, static_cast<double>(x1) - static_cast<double>(x0));
  const double h = std::max(1.0, static_cast<double>(y1) - static_cast<double>(y0));
  std::vector<std::pair<std::uint64_t, std::size_t>> order(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto gx = static_cast<std::uint64_t>((centre[i].first - static_cast<double>(x0)) / w * 65535.0);
    const auto gy = static_cast<std::uint64_t>((centre[i].second - static_cast<double>(y0)) / h * 65535.0);
    order[i] = {spread(gx) | (spread(gy) << 1), i};
  }
  std::sort(order.begin(), order.end());
  std::vector<ClipperLib::Paths> level;
  for (std::size_t i = 0; i < order.size(); i += kBatch) {
    ClipperLib::Paths batch;
    for (std::size_t j = i; j < std::min(order.size(), i + kBatch); ++j)
      batch.push_back(std::move(in[order[j].second]));
    level.push_back(run(batch, nullptr));
  }
  while (level.size() > 1) {
    std::vector<ClipperLib::Paths> up;
    for (std::size_t i = 0; i < level.size(); i += 2)
      up.push_back(i + 1 < level.size() ? run(level[i], &level[i + 1]) : std::move(level[i]));
    level = std::move(up);
  }
  return std::move(level[0]);
}

/// An axis-parallel rectangle [x0, x1] x [y0, y1] of positive area, with the winding
/// number its interior has: +1 counter-clockwise, -1 clockwise.
struct Rect {
  double x0, x1, y0, y1;
  int winding;
};

/// The rectangle a 4-vertex polygon is, when it is one with axis-parallel sides (either
/// orientation); false otherwise or for zero area.
bool as_rectangle(const Polygon& p, Rect& r) {
  if (p.size() != 4) return false;
  const auto& v = p.vertices;
  r = {v[0].x, v[0].x, v[0].y, v[0].y, 0};
  for (const Vec2& q : v) {
    r.x0 = std::min(r.x0, q.x), r.x1 = std::max(r.x1, q.x), r.y0 = std::min(r.y0, q.y), r.y1 = std::max(r.y1, q.y);
  }
  if (!(r.x0 < r.x1) || !(r.y0 < r.y1)) return false;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % 4];
    if ((a.x != r.x0 && a.x != r.x1) || (a.y != r.y0 && a.y != r.y1)) return false;  // not a corner
    if ((a.x == b.x) == (a.y == b.y)) return false;  // a side must change exactly one coordinate
  }
  r.winding = signed_area(p) > 0 ? 1 : -1;
  return true;
}

/// The union of axis-parallel rectangles under the non-zero rule, exactly (comparisons
/// only): the distinct x and y coordinates cut the plane into a grid of cells, each with
/// the sum of the windings of the rectangles over it, covered when not 0; the rings follow
/// the cell sides between covered and uncovered cells with the covered side on the left
/// (outer boundaries counter-clockwise, holes clockwise), and where two covered cells
/// meet only at a corner the ring turns left, around each cell's corner (as Clipper
/// separates them). Rings have only their corner vertices, which are input coordinates.
/// Returns false, leaving `rings` alone, when the grid would exceed `max_cells`.
bool rectilinear_union(const std::vector<Rect>& rects, std::vector<Polygon>& rings, std::size_t max_cells) {
  std::vector<double> xs, ys;
  xs.reserve(2 * rects.size());
  ys.reserve(2 * rects.size());
  for (const Rect& r : rects) {
    xs.push_back(r.x0), xs.push_back(r.x1), ys.push_back(r.y0), ys.push_back(r.y1);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  if (xs.size() < 2 || ys.size() < 2) return true;
  const std::size_t W = xs.size() - 1, H = ys.size() - 1;
  if (static_cast<double>(W) * static_cast<double>(H) > static_cast<double>(max_cells)) return false;
  // Coverage counts by a two-dimensional difference array over the cells.
  std::vector<std::int32_t> cover((W + 1) * (H + 1), 0);
  auto at = [&](std::size_t i, std::size_t j) -> std::int32_t& { return cover[j * (W + 1) + i]; };
  auto index = [](const std::vector<double>& v, double c) {
    return static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), c) - v.begin());
  };
  for (const Rect& r : rects) {
    const std::size_t i0 = index(xs, r.x0), i1 = index(xs, r.x1), j0 = index(ys, r.y0), j1 = index(ys, r.y1);
    at(i0, j0) += r.winding, at(i1, j0) -= r.winding, at(i0, j1) -= r.winding, at(i1, j1) += r.winding;
  }
  for (std::size_t j = 0; j <= H; ++j)
    for (std::size_t i = 1; i <= W; ++i) at(i, j) += at(i - 1, j);
  for (std::size_t j = 1; j <= H; ++j)
    for (std::size_t i = 0; i <= W; ++i) at(i, j) += at(i, j - 1);
  auto covered = [&](std::ptrdiff_t i, std::ptrdiff_t j) {
    return i >= 0 && j >= 0 && static_cast<std::size_t>(i) < W && static_cast<std::size_t>(j) < H &&
           at(static_cast<std::size_t>(i), static_cast<std::size_t>(j)) != 0;
  };
  // Boundary edges out of each lattice point (i, j) (id j (W + 1) + i), by direction:
  // 0 = +x, 1 = +y, 2 = -x, 3 = -y; bit d of out[v] set when the edge from v along d is
  // on the boundary and not yet traced.
  std::vector<std::uint8_t> out((W + 1) * (H + 1), 0);
  auto vid = [&](std::size_t i, std::size_t j) { return j * (W + 1) + i; };
  std::size_t remaining = 0;
  for (std::size_t j = 0; j < H; ++j) {
    for (std::size_t i = 0; i < W; ++i) {
      if (!covered(static_cast<std::ptrdiff_t>(i), static_cast<std::ptrdiff_t>(j))) continue;
      const auto si = static_cast<std::ptrdiff_t>(i), sj = static_cast<std::ptrdiff_t>(j);
      if (!covered(si, sj - 1)) out[vid(i, j)] |= 1, ++remaining;          // bottom, +x
      if (!covered(si + 1, sj)) out[vid(i + 1, j)] |= 2, ++remaining;      // right, +y
      if (!covered(si, sj + 1)) out[vid(i + 1, j + 1)] |= 4, ++remaining;  // top, -x
      if (!covered(si - 1, sj)) out[vid(i, j + 1)] |= 8, ++remaining;      // left, -y
    }
  }
  static constexpr int kDx[4] = {1, 0, -1, 0}, kDy[4] = {0, 1, 0, -1};
  // The outgoing edge after arriving along d: the left turn, else straight on, else the
  // right turn, among the edges in `avail`.
  auto pick = [](unsigned avail, int d) {
    const int left = (d + 1) & 3, right = (d + 3) & 3;
    return (avail & (1u << left)) ? left : ((avail & (1u << d)) ? d : right);
  };
  for (std::size_t start = 0; start < out.size() && remaining > 0; ++start) {
    while (out[start] != 0) {
      // Trace one ring from an unused edge at `start`.
      const int d0 = __builtin_ctz(out[start]);
      std::size_t v = start;
      int d = d0;
      std::vector<Vec2> ring;
      int prev_d = -1;
      for (;;) {
        out[v] = static_cast<std::uint8_t>(out[v] & ~(1u << d));
        --remaining;
        const std::size_t i = v % (W + 1), j = v / (W + 1);
        if (d != prev_d) ring.push_back({xs[i], ys[j]});
        prev_d = d;
        v = vid(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + kDx[d]),
                static_cast<std::size_t>(static_cast<std::ptrdiff_t>(j) + kDy[d]));
        if (v == start) {
          // Closed when the ring would go on along its first edge (a ring may also pass
          // through its start point twice).
          if (pick(out[v] | (1u << d0), d) == d0) break;
        }
        d = pick(out[v], d);
      }
      // The start point is no corner when the ring closes straight into it.
      if (prev_d == d0 && ring.size() > 1) ring.erase(ring.begin());
      rings.push_back(Polygon{std::move(ring)});
    }
  }
  return true;
}

/// The robot's convex pieces at theta, reflected and grown by the margin polygon; empty
/// for a point robot without margin (no growth at all).
std::vector<Polygon> robot_kernels(const Scenario& s, double theta, double margin) {
  std::vector<Polygon> out;
  Polygon disk;
  if (margin > 0) disk = circumscribed_disk(margin, margin_polygon_vertices(margin));
  if (s.robot.is_point()) {
    if (margin > 0) out.push_back(disk);
    return out;
  }
  const std::vector<Polygon> pieces =
      s.robot.pieces.empty() ? convex_decomposition(normalize(s.robot.polygon)) : s.robot.pieces;
  for (const Polygon& piece : pieces) {
    // Rotation rounds: the hull restores exact convexity.
    Polygon k = convex_hull(reflected_robot(piece, theta).vertices);
    if (k.size() < 3) continue;
    if (margin > 0) k = minkowski_sum_convex(k, disk);
    out.push_back(std::move(k));
  }
  return out;
}

/// The four thick rectangles outside the bounds, with exact inner sides.
std::vector<Polygon> wall_rectangles(const Box& b) {
  const double T = std::max({b.width(), b.height(), 1.0});
  const double x0 = b.min.x, y0 = b.min.y, x1 = b.max.x, y1 = b.max.y;
  return {
      Polygon{{{x0 - T, y0 - T}, {x0, y0 - T}, {x0, y1 + T}, {x0 - T, y1 + T}}},
      Polygon{{{x1, y0 - T}, {x1 + T, y0 - T}, {x1 + T, y1 + T}, {x1, y1 + T}}},
      Polygon{{{x0 - T, y0 - T}, {x1 + T, y0 - T}, {x1 + T, y0}, {x0 - T, y0}}},
      Polygon{{{x0 - T, y1}, {x1 + T, y1}, {x1 + T, y1 + T}, {x0 - T, y1 + T}}},
  };
}

}  // namespace detail

Polygon circumscribed_disk(double radius, std::size_t vertex_count) {
  const std::size_t k = std::max<std::size_t>(3, vertex_count);
  const double R = radius / std::cos(std::numbers::pi / static_cast<double>(k)) * (1.0 + 1e-12);
  Polygon p;
  p.vertices.reserve(k);
  for (std::size_t i = 0; i < k; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(k);
    p.vertices.push_back({R * std::cos(a), R * std::sin(a)});
  }
  return p;
}

std::size_t margin_polygon_vertices(double radius) {
  if (!(radius > 0)) return 0;
  // radius * (1/cos(pi/k) - 1) <= 1e-3 * radius  <=>  cos(pi/k) >= 1/1.001.
  std::size_t k = 8;
  while (1.0 / std::cos(std::numbers::pi / static_cast<double>(k)) - 1.0 > 1e-3) ++k;
  return k;
}

std::vector<Polygon> c_obstacle_pieces(const Scenario& s, double theta, double margin) {
  const std::vector<Polygon> kernels = detail::robot_kernels(s, theta, margin);
  std::vector<Polygon> out;
  auto add = [&](const Polygon& piece) {
    if (kernels.empty()) {
      out.push_back(piece);
      return;
    }
    for (const Polygon& k : kernels) {
      check_budget();
      Polygon sum = minkowski_sum_convex(piece, k);
      if (sum.size() >= 3) out.push_back(std::move(sum));
    }
  };
  for (const Obstacle& o : s.obstacles) {
    if (!o.pieces.empty()) {
      for (const Polygon& p : o.pieces) add(p);
    } else if (o.polygon.size() >= 3) {
      for (const Polygon& p : convex_decomposition(normalize(o.polygon))) add(p);
    }
  }
  for (const Polygon& w : detail::wall_rectangles(s.bounds)) add(w);
  return out;
}

Box free_box(const Scenario& s, double theta, double margin) {
  const std::vector<Polygon> kernels = detail::robot_kernels(s, theta, margin);
  Vec2 kmin{0, 0}, kmax{0, 0};
  if (!kernels.empty()) {
    const Box kb = bounding_box(kernels);
    kmin = kb.min;
    kmax = kb.max;
  }
  return Box{{s.bounds.min.x + kmax.x, s.bounds.min.y + kmax.y}, {s.bounds.max.x + kmin.x, s.bounds.max.y + kmin.y}};
}

std::vector<Polygon> polygon_union(const std::vector<Polygon>& polygons) {
  return detail::polygon_union_filtered(polygons, nullptr);
}

namespace detail {

std::vector<Polygon> polygon_union_filtered(const std::vector<Polygon>& polygons,
                                            const std::function<bool(const Polygon&)>& keep_hole) {
  auto finish = [&](std::vector<Polygon> rings) {
    if (keep_hole) {
      // Drop the refused holes, then unite again: whatever was nested inside a dropped
      // hole now lies in its outer ring twice and merges away under the non-zero rule.
      // (Clipper's own nesting tree costs a point-in-polygon test per pair of rings.)
      // A hole touching its outer boundary at one vertex comes back as a clockwise loop
      // of that outer ring, pinched at the vertex: it is offered like any other hole.
      bool dropped = false;
      std::vector<Polygon> kept;
      kept.reserve(rings.size());
      for (Polygon& r : rings) {
        if (signed_area(r) < 0) {
          if (keep_hole(r))
            kept.push_back(std::move(r));
          else
            dropped = true;
          continue;
        }
        std::vector<Polygon> loops = split_pinched(r);
        const std::size_t before = loops.size();
        if (before > 1) std::erase_if(loops, [&](const Polygon& l) { return signed_area(l) < 0 && !keep_hole(l); });
        if (loops.size() == before) {
          kept.push_back(std::move(r));
        } else {
          dropped = true;
          for (Polygon& l : loops) kept.push_back(std::move(l));
        }
      }
      if (dropped) return polygon_union_filtered(kept, nullptr);
      rings = std::move(kept);
    }
    split_touching(rings);
    return rings;
  };
  {
    // Axis-parallel rectangles only (grid maps, a point robot among rectangles): an exact
    // union on the grid of their coordinates, without Clipper.
    std::vector<Rect> rects;
    rects.reserve(polygons.size());
    bool all = true;
    for (const Polygon& p : polygons) {
      if (p.size() < 3) continue;
      Rect r{};
      if (!as_rectangle(p, r)) {
        all = false;
        break;
      }
      rects.push_back(r);
    }
    std::vector<Polygon> rings;
    if (all && !rects.empty() && rectilinear_union(rects, rings, std::size_t{1} << 22)) return finish(std::move(rings));
  }
  // Clipper: a robust integer sweep (Vatti) whose union of many overlapping convex
  // pieces is fast and returns oriented outer boundaries and holes. Coordinates are
  // scaled by a power of two (exact multiplication) so that the largest magnitude is
  // below 2^52: integers convert back to doubles exactly and rounding moves a point by
  // at most 2^-53 of the extent. Input vertices are restored bit-exactly on output.
  double M = 0.0;
  for (const Polygon& p : polygons)
    for (const Vec2& v : p.vertices) M = std::max({M, std::abs(v.x), std::abs(v.y)});
  if (!(M > 0)) M = 1.0;
  int e = 0;
  std::frexp(M, &e);  // M < 2^e
  const double scale = std::ldexp(1.0, 52 - e);
  using Key = std::pair<ClipperLib::cInt, ClipperLib::cInt>;
  std::unordered_map<Key, Vec2, IntPointHash> original;
  ClipperLib::Paths in;
  in.reserve(polygons.size());
  for (const Polygon& p : polygons) {
    if (p.size() < 3) continue;
    ClipperLib::Path path;
    path.reserve(p.size());
    for (const Vec2& v : p.vertices) {
      const ClipperLib::cInt X = std::llround(v.x * scale), Y = std::llround(v.y * scale);
      original.emplace(Key{X, Y}, v);
      path.emplace_back(X, Y);
    }
    in.push_back(std::move(path));
  }
  auto to_doubles = [&](const ClipperLib::Path& path) {
    std::vector<Vec2> v;
    v.reserve(path.size());
    for (const ClipperLib::IntPoint& ip : path) {
      const auto it = original.find(Key{ip.X, ip.Y});
      v.push_back(it != original.end() ? it->second
                                       : Vec2{static_cast<double>(ip.X) / scale, static_cast<double>(ip.Y) / scale});
    }
    return v;
  };
  std::vector<Polygon> rings;
  auto emit = [&](const ClipperLib::Path& path) {
    std::vector<Vec2> c = clean_ring(to_doubles(path));
    if (c.size() >= 3) rings.push_back(Polygon{std::move(c)});
  };
  ClipperLib::Paths out = tree_union(std::move(in));
  rings.reserve(out.size());
  for (const ClipperLib::Path& path : out) emit(path);
  return finish(std::move(rings));
}

}  // namespace detail

PointLocation CObstacleRegion::locate(Vec2 p) const {
  long winding = 0;
  for (const Polygon& ring : rings) {
    const auto& v = ring.vertices;
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = v[i], b = v[(i + 1) % n];
      if (point_on_segment(p, a, b)) return PointLocation::boundary;
      if (a.y <= p.y) {
        if (b.y > p.y && orient2d(a, b, p) > 0) ++winding;
      } else if (b.y <= p.y && orient2d(a, b, p) < 0) {
        --winding;
      }
    }
  }
  return winding != 0 ? PointLocation::inside : PointLocation::outside;
}

bool CObstacleRegion::is_free(Vec2 p) const {
  return free_box.contains(p) && locate(p) != PointLocation::inside;
}

std::size_t CObstacleRegion::vertex_count() const {
  std::size_t n = 0;
  for (const Polygon& r : rings) n += r.size();
  return n;
}

CObstacleRegion union_region(const std::vector<Polygon>& pieces, const Box& box) {
  CObstacleRegion r;
  r.rings = polygon_union(pieces);
  r.free_box = box;
  return r;
}

CObstacleRegion c_obstacle_region(const Scenario& s, double theta, double margin) {
  CObstacleRegion r = union_region(c_obstacle_pieces(s, theta, margin), free_box(s, theta, margin));
  r.theta = theta;
  r.margin = margin;
  return r;
}

}  // namespace freeway::planner
