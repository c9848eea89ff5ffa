#include "freeway/core/polygon.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"

namespace freeway {
namespace {

inline bool lex_less(Vec2 p, Vec2 q) {
  return p.x < q.x || (p.x == q.x && p.y < q.y);
}

/// A pair of edges (edge i runs from vertex i to vertex i+1) that makes a polygon
/// non-simple, and how they meet.
struct EdgeConflict {
  std::size_t i;
  std::size_t j;
  SegmentContact contact;
};

/// Finds two edges that violate simplicity: non-adjacent edges with any common point,
/// or adjacent edges that overlap (the boundary doubles back). Exact.
///
/// Sweep over the edges sorted by their lower end on one axis (the one along which
/// edges are shortest relative to the polygon's extent), keeping the edges whose
/// range still overlaps; only pairs whose boxes overlap on both axes are tested.
std::optional<EdgeConflict> find_conflict(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  if (n < 3) return std::nullopt;
  struct EdgeBox {
    double lo, hi, olo, ohi;
    std::size_t edge;
  };
  double ext_x = 0, ext_y = 0;
  Box bb{v[0], v[0]};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    ext_x += std::fabs(b.x - a.x);
    ext_y += std::fabs(b.y - a.y);
    bb.min.x = std::min(bb.min.x, a.x);
    bb.min.y = std::min(bb.min.y, a.y);
    bb.max.x = std::max(bb.max.x, a.x);
    bb.max.y = std::max(bb.max.y, a.y);
  }
  // Sweep along x when edges are, relative to the width, shorter in x than in y.
  const bool along_x = ext_x * bb.height() <= ext_y * bb.width();
  std::vector<EdgeBox> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    const double ax = along_x ? a.x : a.y, bx = along_x ? b.x : b.y;
    const double ay = along_x ? a.y : a.x, by = along_x ? b.y : b.x;
    boxes[i] = {std::min(ax, bx), std::max(ax, bx), std::min(ay, by), std::max(ay, by), i};
  }
  std::sort(boxes.begin(), boxes.end(),
            [](const EdgeBox& p, const EdgeBox& q) { return p.lo < q.lo || (p.lo == q.lo && p.edge < q.edge); });
  std::vector<std::size_t> active;  // indices into boxes
  std::optional<EdgeConflict> best;
  for (std::size_t k = 0; k < n; ++k) {
    const EdgeBox& e = boxes[k];
    std::size_t keep = 0;
    for (std::size_t idx : active) {
      const EdgeBox& o = boxes[idx];
      if (o.hi < e.lo) continue;  // finished: drop from the active list
      active[keep++] = idx;
      if (o.ohi < e.olo || e.ohi < o.olo) continue;
      const std::size_t i = std::min(e.edge, o.edge), j = std::max(e.edge, o.edge);
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      const SegmentContact c = segment_contact(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]);
      const bool bad = adjacent ? c == SegmentContact::overlapping : c != SegmentContact::disjoint;
      if (bad && (!best || i < best->i || (i == best->i && j < best->j))) best = EdgeConflict{i, j, c};
    }
    active.resize(keep);
    if (best) return best;
    active.push_back(k);
  }
  return best;
}

std::string format_number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string format_point(Vec2 p) {
  std::string s;
  s.push_back('(');
  s.append(format_number(p.x));
  s.push_back(',');
  s.append(format_number(p.y));
  s.push_back(')');
  return s;
}

}  // namespace

double signed_area(const Polygon& p) {
  const std::size_t n = p.size();
  if (n < 3) return 0.0;
  // Shoelace relative to the first vertex: avoids the cancellation of large absolute
  // coordinates.
  const Vec2 o = p[0];
  double sum = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) sum += cross(p[i] - o, p[i + 1] - o);
  return 0.5 * sum;
}

Vec2 centroid(const Polygon& p) {
  const std::size_t n = p.size();
  if (n == 0) return {};
  // Relative to the first vertex for accuracy; the weights are normalised before use so
  // that tiny shapes do not underflow.
  const Vec2 o = p[0];
  double a2 = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) a2 += cross(p[i] - o, p[i + 1] - o);
  if (a2 == 0.0) {
    Vec2 mean;
    for (const Vec2& v : p.vertices) mean += v;
    return mean / static_cast<double>(n);
  }
  Vec2 c;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 u = p[i] - o, v = p[i + 1] - o;
    c += (u + v) * (cross(u, v) / a2);
  }
  return o + c / 3.0;
}

Box bounding_box(const Polygon& p) {
  if (p.vertices.empty()) return {};
  Box b{p[0], p[0]};
  for (const Vec2& v : p.vertices) {
    b.min.x = std::min(b.min.x, v.x);
    b.min.y = std::min(b.min.y, v.y);
    b.max.x = std::max(b.max.x, v.x);
    b.max.y = std::max(b.max.y, v.y);
  }
  return b;
}

Box bounding_box(const std::vector<Polygon>& ps) {
  bool any = false;
  Box b;
  for (const Polygon& p : ps) {
    if (p.vertices.empty()) continue;
    const Box q = bounding_box(p);
    if (!any) {
      b = q;
      any = true;
    } else {
      b.min.x = std::min(b.min.x, q.min.x);
      b.min.y = std::min(b.min.y, q.min.y);
      b.max.x = std::max(b.max.x, q.max.x);
      b.max.y = std::max(b.max.y, q.max.y);
    }
  }
  return b;
}

Box bounding_box(const std::vector<Vec2>& points) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Box b{{inf, inf}, {-inf, -inf}};
  for (const Vec2& v : points) {
    b.min.x = std::min(b.min.x, v.x);
    b.min.y = std::min(b.min.y, v.y);
    b.max.x = std::max(b.max.x, v.x);
    b.max.y = std::max(b.max.y, v.y);
  }
  return b;
}

std::vector<Vec2> convex_hull_points(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (const Vec2& p : pts) {
    while (k >= 2 && orient2d(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && orient2d(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

std::vector<Vec2> clip_to_box(const std::vector<Vec2>& poly, const Box& b) {
  std::vector<Vec2> cur = poly;
  for (int side = 0; side < 4 && !cur.empty(); ++side) {
    auto inside = [&](Vec2 p) {
      switch (side) {
        case 0:
          return p.x >= b.min.x;
        case 1:
          return p.x <= b.max.x;
        case 2:
          return p.y >= b.min.y;
        default:
          return p.y <= b.max.y;
      }
    };
    auto cut = [&](Vec2 p, Vec2 q) {
      double t = 0;
      switch (side) {
        case 0:
          t = (b.min.x - p.x) / (q.x - p.x);
          break;
        case 1:
          t = (b.max.x - p.x) / (q.x - p.x);
          break;
        case 2:
          t = (b.min.y - p.y) / (q.y - p.y);
          break;
        default:
          t = (b.max.y - p.y) / (q.y - p.y);
          break;
      }
      Vec2 r = p + (q - p) * t;
      if (side < 2)
        r.x = side == 0 ? b.min.x : b.max.x;
      else
        r.y = side == 2 ? b.min.y : b.max.y;
      return r;
    };
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const Vec2 p = cur[i], q = cur[(i + 1) % cur.size()];
      const bool ip = inside(p), iq = inside(q);
      if (ip) out.push_back(p);
      if (ip != iq) out.push_back(cut(p, q));
    }
    cur = std::move(out);
  }
  return cur;
}

std::vector<Vec2> clean_ring(const std::vector<Vec2>& ring) {
  // Single pass with a stack: a vertex equal to the top is skipped; while the top two
  // and the new vertex are collinear (straight continuation or a spike doubling back)
  // the top is dropped. Then the seam between the end and the start is repaired the
  // same way until stable.
  std::vector<Vec2> s;
  s.reserve(ring.size());
  for (const Vec2& v : ring) {
    if (!s.empty() && s.back() == v) continue;
    while (s.size() >= 2 && orient2d(s[s.size() - 2], s.back(), v) == 0) s.pop_back();
    if (!s.empty() && s.back() == v) continue;
    s.push_back(v);
  }
  std::size_t lo = 0;  // s[lo..] is the current cycle
  for (bool changed = true; changed;) {
    changed = false;
    const std::size_t m = s.size() - lo;
    if (m >= 2 && s.back() == s[lo]) {
      s.pop_back();
      changed = true;
    } else if (m >= 3 && orient2d(s[s.size() - 2], s.back(), s[lo]) == 0) {
      s.pop_back();
      changed = true;
    } else if (m >= 3 && orient2d(s.back(), s[lo], s[lo + 1]) == 0) {
      ++lo;
      changed = true;
    }
  }
  return {s.begin() + static_cast<std::ptrdiff_t>(lo), s.end()};
}

Polygon normalize(const Polygon& p) {
  Polygon out;
  out.vertices = clean_ring(p.vertices);
  const std::size_t n = out.size();
  if (n < 3) return out;
  // Orientation from the lexicographically smallest vertex: it is a strictly convex
  // vertex of a simple polygon, so its exact turn gives the orientation.
  std::size_t k = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (lex_less(out[i], out[k])) k = i;
  }
  if (orient2d(out[(k + n - 1) % n], out[k], out[(k + 1) % n]) < 0) {
    // Reverse, keeping the first vertex first.
    std::reverse(out.vertices.begin() + 1, out.vertices.end());
  }
  return out;
}

bool is_simple(const Polygon& p) {
  if (p.size() < 3) return false;
  return !find_conflict(p.vertices).has_value();
}

bool is_convex(const Polygon& p) {
  // Distinct consecutive vertices only.
  std::vector<Vec2> v;
  v.reserve(p.size());
  for (const Vec2& q : p.vertices) {
    if (v.empty() || v.back() != q) v.push_back(q);
  }
  while (v.size() > 1 && v.back() == v.front()) v.pop_back();
  const std::size_t n = v.size();
  if (n < 3) return false;
  bool any_turn = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[(i + n - 1) % n], b = v[i], c = v[(i + 1) % n];
    const int o = orient2d(a, b, c);
    if (o < 0) return false;
    if (o == 0) {
      // Collinear: allowed only as a straight continuation, not a spike.
      if (dot_sign(b, a, c) >= 0) return false;
    } else {
      any_turn = true;
    }
  }
  if (!any_turn) return false;
  // Left turns of less than pi each: the edge directions turn monotonically, and the
  // polygon is convex iff they turn exactly once around (a pentagram turns twice).
  // Count the passes of the direction from the lower half-plane to the upper one.
  auto upper = [](Vec2 d) { return d.y > 0 || (d.y == 0 && d.x > 0); };
  int passes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d0 = v[(i + 1) % n] - v[i];
    const Vec2 d1 = v[(i + 2) % n] - v[(i + 1) % n];
    // Differences of doubles may round, but their signs (and zero-ness) are exact.
    if (!upper(d0) && upper(d1)) ++passes;
  }
  return passes == 1;
}

PointLocation locate(const Polygon& p, Vec2 q) {
  const std::size_t n = p.size();
  if (n == 0) return PointLocation::outside;
  for (std::size_t i = 0; i < n; ++i) {
    if (point_on_segment(q, p[i], p.at_cyclic(i + 1))) return PointLocation::boundary;
  }
  // Crossing number along the ray from q towards +x; edges are half-open in y.
  bool inside = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[i], b = p.at_cyclic(i + 1);
    const bool a_above = a.y > q.y, b_above = b.y > q.y;
    if (a_above == b_above) continue;
    // The edge crosses the line y = q.y; the crossing is right of q iff q is on the
    // inner side of the edge's upward direction.
    const int o = orient2d(a, b, q);
    if (b_above ? o > 0 : o < 0) inside = !inside;
  }
  return inside ? PointLocation::inside : PointLocation::outside;
}

Polygon transformed(const Polygon& p, const Pose& pose) {
  Polygon out;
  out.vertices.reserve(p.size());
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const Vec2& v : p.vertices) out.vertices.push_back({c * v.x - s * v.y + pose.x, s * v.x + c * v.y + pose.y});
  return out;
}

Polygon reflected(const Polygon& p) {
  Polygon out;
  out.vertices.reserve(p.size());
  for (const Vec2& v : p.vertices) out.vertices.push_back(-v);
  return out;
}

Polygon rectangle(double x, double y, double w, double h) {
  return Polygon{{{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}};
}

Polygon box_polygon(const Box& b) {
  return Polygon{{{b.min.x, b.min.y}, {b.max.x, b.min.y}, {b.max.x, b.max.y}, {b.min.x, b.max.y}}};
}

std::string polygon_problem(const Polygon& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y)) {
      return "polygon vertex " + std::to_string(i) + " " + format_point(p[i]) + " is not finite";
    }
  }
  // Repeated consecutive vertices (including a closing copy of the first) are harmless;
  // drop them, remembering the input indices for messages.
  std::vector<Vec2> v;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!v.empty() && v.back() == p[i]) continue;
    v.push_back(p[i]);
    index.push_back(i);
  }
  while (v.size() > 1 && v.back() == v.front()) {
    v.pop_back();
    index.pop_back();
  }
  if (v.size() < 3) {
    return "polygon has fewer than 3 distinct vertices (" + std::to_string(v.size()) + " of " +
           std::to_string(p.size()) + " given)";
  }
  if (normalize(Polygon{v}).size() < 3) return "polygon has zero area (all its vertices are collinear)";
  if (auto c = find_conflict(v)) {
    const std::size_t n = v.size();
    auto edge = [&](std::size_t e) {
      return "edge " + std::to_string(index[e]) + " (" + format_point(v[e]) + "-" + format_point(v[(e + 1) % n]) + ")";
    };
    std::string how;
    switch (c->contact) {
      case SegmentContact::crossing:
        how = " crosses ";
        break;
      case SegmentContact::overlapping:
        how = " overlaps ";
        break;
      default:
        how = " touches ";
        break;
    }
    std::string msg = "polygon is self-intersecting: " + edge(c->i) + how + edge(c->j);
    if (c->contact == SegmentContact::overlapping && (c->j == c->i + 1 || (c->i == 0 && c->j == n - 1))) {
      msg += " (the boundary doubles back on itself)";
    }
    return msg;
  }
  return {};
}

}  // namespace freeway
