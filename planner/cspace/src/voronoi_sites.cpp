// The sites of the EP graph's Voronoi diagram: the free-space boundary (the world's box
// minus the union of the obstacles, by Clipper on an integer grid) as integer segments,
// noded so that no two of them cross (Boost.Polygon's construction requires it).

#include <algorithm>
#include <clipper.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "clipper_union.hpp"
#include "freeway/planner/cspace/voronoi.hpp"

namespace freeway::planner {

namespace detail {
namespace {

using I64 = long long;
using I128 = __int128;

struct IPt {
  I64 x = 0, y = 0;
  bool operator==(const IPt&) const = default;
  bool operator<(const IPt& o) const { return x != o.x ? x < o.x : y < o.y; }
};

struct ISeg {
  IPt a, b;
};

int orient(IPt a, IPt b, IPt c) {
  const I128 v = static_cast<I128>(b.x - a.x) * (c.y - a.y) - static_cast<I128>(b.y - a.y) * (c.x - a.x);
  return (v > 0) - (v < 0);
}

/// p on the closed segment [a, b] but not one of its ends (exact).
bool strictly_inside(IPt a, IPt b, IPt p) {
  if (p == a || p == b || orient(a, b, p) != 0) return false;
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

/// The intersection of two properly crossing segments, rounded to the grid.
IPt crossing_point(const ISeg& s, const ISeg& t) {
  const long double rx = static_cast<long double>(s.b.x - s.a.x), ry = static_cast<long double>(s.b.y - s.a.y);
  const long double qx = static_cast<long double>(t.b.x - t.a.x), qy = static_cast<long double>(t.b.y - t.a.y);
  const long double wx = static_cast<long double>(t.a.x - s.a.x), wy = static_cast<long double>(t.a.y - s.a.y);
  const long double den = rx * qy - ry * qx;
  const long double u = (wx * qy - wy * qx) / den;
  return {static_cast<I64>(std::llround(static_cast<long double>(s.a.x) + u * rx)),
          static_cast<I64>(std::llround(static_cast<long double>(s.a.y) + u * ry))};
}

/// Makes the segments meet only at shared endpoints: a segment with another's endpoint
/// in its interior is split there, properly crossing segments are split at their
/// rounded crossing (and the check repeated), zero-length and duplicate segments are
/// removed. Directions are kept. Clipper's output normally passes unchanged.
void node_segments(std::vector<ISeg>& segs) {
  for (int round = 0; round < 32; ++round) {
    const std::size_t n = segs.size();
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    auto xmin = [&](std::size_t i) { return std::min(segs[i].a.x, segs[i].b.x); };
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return xmin(i) < xmin(j); });
    std::vector<std::vector<IPt>> splits;
    auto add_split = [&](std::size_t i, IPt p) {
      if (splits.empty()) splits.resize(n);
      splits[i].push_back(p);
    };
    for (std::size_t oi = 0; oi < n; ++oi) {
      const std::size_t i = order[oi];
      const ISeg& s = segs[i];
      const I64 sx1 = std::max(s.a.x, s.b.x);
      const I64 sy0 = std::min(s.a.y, s.b.y), sy1 = std::max(s.a.y, s.b.y);
      for (std::size_t oj = oi + 1; oj < n && xmin(order[oj]) <= sx1; ++oj) {
        const std::size_t j = order[oj];
        const ISeg& t = segs[j];
        if (std::max(t.a.y, t.b.y) < sy0 || std::min(t.a.y, t.b.y) > sy1) continue;
        const int o1 = orient(s.a, s.b, t.a), o2 = orient(s.a, s.b, t.b);
        const int o3 = orient(t.a, t.b, s.a), o4 = orient(t.a, t.b, s.b);
        if (o1 * o2 < 0 && o3 * o4 < 0) {
          const IPt p = crossing_point(s, t);
          add_split(i, p);
          add_split(j, p);
          continue;
        }
        if (strictly_inside(s.a, s.b, t.a)) add_split(i, t.a);
        if (strictly_inside(s.a, s.b, t.b)) add_split(i, t.b);
        if (strictly_inside(t.a, t.b, s.a)) add_split(j, s.a);
        if (strictly_inside(t.a, t.b, s.b)) add_split(j, s.b);
      }
    }
    bool changed = !splits.empty();
    if (changed) {
      std::vector<ISeg> out;
      out.reserve(n + 16);
      for (std::size_t i = 0; i < n; ++i) {
        if (splits[i].empty()) {
          out.push_back(segs[i]);
          continue;
        }
        const ISeg s = segs[i];
        std::vector<IPt>& pts = splits[i];
        const long double dx = static_cast<long double>(s.b.x - s.a.x), dy = static_cast<long double>(s.b.y - s.a.y);
        auto key = [&](IPt p) {
          return static_cast<long double>(p.x - s.a.x) * dx + static_cast<long double>(p.y - s.a.y) * dy;
        };
        std::sort(pts.begin(), pts.end(), [&](IPt p, IPt q) { return key(p) < key(q); });
        IPt prev = s.a;
        for (const IPt& p : pts) {
          if (!(p == prev)) out.push_back({prev, p});
          prev = p;
        }
        if (!(prev == s.b)) out.push_back({prev, s.b});
      }
      segs = std::move(out);
    }
    // Zero-length and duplicate segments (either direction): keep the first.
    std::vector<std::pair<std::pair<IPt, IPt>, std::size_t>> keys;
    keys.reserve(segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i) {
      if (segs[i].a == segs[i].b) {
        changed = true;
        continue;
      }
      IPt p = segs[i].a, q = segs[i].b;
      if (q < p) std::swap(p, q);
      keys.push_back({{p, q}, i});
    }
    std::sort(keys.begin(), keys.end(), [](const auto& u, const auto& v) {
      if (!(u.first.first == v.first.first)) return u.first.first < v.first.first;
      if (!(u.first.second == v.first.second)) return u.first.second < v.first.second;
      return u.second < v.second;
    });
    std::vector<char> keep(segs.size(), 0);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (k > 0 && keys[k].first.first == keys[k - 1].first.first && keys[k].first.second == keys[k - 1].first.second) {
        changed = true;
        continue;
      }
      keep[keys[k].second] = 1;
    }
    if (changed) {
      std::vector<ISeg> out;
      out.reserve(segs.size());
      for (std::size_t i = 0; i < segs.size(); ++i)
        if (keep[i]) out.push_back(segs[i]);
      segs = std::move(out);
    }
    if (!changed) return;
  }
  throw std::runtime_error("EP graph: could not make the boundary segments non-crossing");
}

/// The rings of a strictly simple Clipper result (Paths, in its output order) in the
/// order of its PolyTree: depth first, each ring before the rings it holds, siblings in
/// output order. A ring's parent is the smallest ring holding a vertex of it strictly
/// inside (the rings do not cross, so containment nests). Clipper's own PolyTree builds
/// the same nesting while it joins common edges, testing containment for every join: on
/// a 512-cell map of touching cells that was most of the EP graph's build. Here every
/// pair of rings costs a bounding-box test at most (633 rings on 16room_000: under a
/// millisecond), and only rings in a larger one's box a point location.
std::vector<std::size_t> polytree_order(const ClipperLib::Paths& rings) {
  const std::size_t n = rings.size();
  struct Ring {
    ClipperLib::cInt x0, y0, x1, y1;
    double area;
  };
  std::vector<Ring> info(n);
  for (std::size_t i = 0; i < n; ++i) {
    Ring& r = info[i];
    r.x0 = r.y0 = std::numeric_limits<ClipperLib::cInt>::max();
    r.x1 = r.y1 = std::numeric_limits<ClipperLib::cInt>::min();
    for (const ClipperLib::IntPoint& p : rings[i]) {
      r.x0 = std::min(r.x0, p.X), r.y0 = std::min(r.y0, p.Y), r.x1 = std::max(r.x1, p.X), r.y1 = std::max(r.y1, p.Y);
    }
    r.area = std::abs(ClipperLib::Area(rings[i]));
  }
  // Whether ring j holds ring i: a vertex of i strictly inside j (vertices on j's
  // boundary, where the rings touch, decide nothing).
  auto holds = [&](std::size_t j, std::size_t i) {
    const Ring &a = info[j], &b = info[i];
    if (!(a.area > b.area) || b.x0 < a.x0 || b.y0 < a.y0 || b.x1 > a.x1 || b.y1 > a.y1) return false;
    for (const ClipperLib::IntPoint& p : rings[i]) {
      const int where = ClipperLib::PointInPolygon(p, rings[j]);
      if (where != -1) return where == 1;
    }
    return false;
  };
  constexpr std::size_t kRoot = static_cast<std::size_t>(-1);
  std::vector<std::size_t> parent(n, kRoot);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || (parent[i] != kRoot && !(info[j].area < info[parent[i]].area))) continue;
      if (holds(j, i)) parent[i] = j;
    }
  }
  std::vector<std::vector<std::size_t>> children(n + 1);
  for (std::size_t i = 0; i < n; ++i) children[parent[i] == kRoot ? n : parent[i]].push_back(i);
  std::vector<std::size_t> order, stack;
  order.reserve(n);
  for (auto it = children[n].rbegin(); it != children[n].rend(); ++it) stack.push_back(*it);
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    order.push_back(i);
    for (auto it = children[i].rbegin(); it != children[i].rend(); ++it) stack.push_back(*it);
  }
  return order;
}

}  // namespace

EpSites ep_sites(const EpRegion& region, bool via_polytree) {
  const Box& box = region.box;
  if (!(box.width() > 0) || !(box.height() > 0) || !std::isfinite(box.width()) || !std::isfinite(box.height()))
    throw std::invalid_argument("EP graph: the world bounds are empty");
  EpSites out;
  out.origin = {0.5 * (box.min.x + box.max.x), 0.5 * (box.min.y + box.max.y)};
  const double half = 0.5 * std::max(box.width(), box.height());
  const double limit = std::ldexp(1.0, 30);
  int k = static_cast<int>(std::floor(std::log2(limit / half)));
  while (half * std::ldexp(1.0, k) > limit) --k;
  const double per_m = std::ldexp(1.0, k);
  out.unit = std::ldexp(1.0, -k);
  auto to_grid = [&](Vec2 p) {
    return ClipperLib::IntPoint(static_cast<ClipperLib::cInt>(std::llround((p.x - out.origin.x) * per_m)),
                                static_cast<ClipperLib::cInt>(std::llround((p.y - out.origin.y) * per_m)));
  };

  // Free space = box minus the union of the obstacles.
  ClipperLib::Path frame{to_grid(box.min), to_grid({box.max.x, box.min.y}), to_grid(box.max),
                         to_grid({box.min.x, box.max.y})};
  const Box window{{out.origin.x - 2 * half, out.origin.y - 2 * half},
                   {out.origin.x + 2 * half, out.origin.y + 2 * half}};
  ClipperLib::Paths clip;
  clip.reserve(region.obstacles.size());
  for (const Polygon& p : region.obstacles) {
    if (p.size() < 3) continue;
    const Box bb = bounding_box(p);
    if (!bb.overlaps(box)) continue;
    const bool far = !(window.contains(bb.min) && window.contains(bb.max));
    // Polygons reaching far outside the world are clipped, to keep integer coordinates in
    // Clipper's fast range.
    const std::vector<Vec2> pts = far ? clip_to_box(p.vertices, window) : p.vertices;
    if (pts.size() < 3) continue;
    ClipperLib::Path path;
    path.reserve(pts.size());
    for (const Vec2& v : pts) path.push_back(to_grid(v));
    clip.push_back(std::move(path));
  }
  std::vector<ISeg> segs;
  auto add_ring = [&](const ClipperLib::Path& ring, bool hole) {
    if (ring.size() < 3) return;
    const bool ccw = ClipperLib::Orientation(ring);  // true: positive area (counter-clockwise)
    const bool reverse = (ccw == hole);              // outer rings ccw, holes cw: free on the left
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const ClipperLib::IntPoint& p = ring[reverse ? n - 1 - i : i];
      const ClipperLib::IntPoint& q = ring[reverse ? (2 * n - 2 - i) % n : (i + 1) % n];
      segs.push_back({{p.X, p.Y}, {q.X, q.Y}});
    }
  };
  if (clip.empty()) {
    add_ring(frame, false);
  } else {
    // The obstacles' union first, batch by batch: one difference over thousands of
    // touching map cells spends its time joining their common edges (quadratic in the
    // rings), while the union of their union has few left to join.
    clip = tree_union(std::move(clip));
    ClipperLib::Clipper c;
    c.StrictlySimple(true);
    c.AddPath(frame, ClipperLib::ptSubject, true);
    c.AddPaths(clip, ClipperLib::ptClip, true);
    if (via_polytree) {
      ClipperLib::PolyTree tree;
      c.Execute(ClipperLib::ctDifference, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      for (ClipperLib::PolyNode* node = tree.GetFirst(); node; node = node->GetNext())
        add_ring(node->Contour, node->IsHole());
    } else {
      // Outer rings counter-clockwise, holes clockwise (Clipper's orientation of a
      // result), in the PolyTree's order: the Voronoi input, and so the graph, is the same.
      ClipperLib::Paths rings;
      c.Execute(ClipperLib::ctDifference, rings, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      for (const std::size_t i : polytree_order(rings)) add_ring(rings[i], !ClipperLib::Orientation(rings[i]));
    }
  }
  node_segments(segs);
  out.segments.reserve(segs.size());
  for (const ISeg& s : segs) {
    out.segments.push_back({static_cast<std::int32_t>(s.a.x), static_cast<std::int32_t>(s.a.y),
                            static_cast<std::int32_t>(s.b.x), static_cast<std::int32_t>(s.b.y)});
  }
  return out;
}

}  // namespace detail

}  // namespace freeway::planner
