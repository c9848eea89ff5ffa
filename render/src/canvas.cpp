#include "canvas.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

// A header-only function collection (all functions static, no implementation macro).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

namespace freeway::render::detail {
namespace {

/// stb_easy_font covers printable ASCII only.
std::string printable(std::string_view s) {
  std::string out(s);
  for (char& ch : out) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 32 || u > 126) ch = '?';
  }
  return out;
}

int circle_segments(double radius) {
  const int n = static_cast<int>(std::ceil(2.0 * std::numbers::pi * radius / 2.5));
  return std::clamp(n, 8, 64);
}

}  // namespace

void Canvas::clear(Rgba background) {
  vertices_.clear();
  commands_.clear();
  background_ = background;
  static_set_ = top_set_ = panels_set_ = fixed_set_ = false;
  panel_commands_ = fixed_begin_ = fixed_end_ = 0;
  fixed_vertices_ = {0, 0};
  fixed_rect_ = {};
  static_vertices_ = static_commands_ = top_vertices_ = top_commands_ = 0;
}

void Canvas::end_static() {
  static_set_ = true;
  static_vertices_ = vertices_.size();
  static_commands_ = commands_.size();
}

void Canvas::begin_panels() {
  panels_set_ = true;
  panel_commands_ = commands_.size();
}

void Canvas::begin_fixed(const Box& rect) {
  fixed_set_ = true;
  fixed_rect_ = rect;
  fixed_begin_ = fixed_end_ = commands_.size();
  fixed_vertices_ = {vertices_.size(), vertices_.size()};
}

void Canvas::end_fixed() {
  fixed_end_ = commands_.size();
  fixed_vertices_.second = vertices_.size();
}

void Canvas::begin_static_top() {
  top_set_ = true;
  top_vertices_ = vertices_.size();
  top_commands_ = commands_.size();
}

void Canvas::begin(Pass p, bool blend, bool lines) {
  // A command never spans the boundary of the static part or of the static top.
  if (commands_.empty() || (static_set_ && commands_.size() == static_commands_) ||
      (top_set_ && commands_.size() == top_commands_) || (panels_set_ && commands_.size() == panel_commands_) ||
      (fixed_set_ && (commands_.size() == fixed_begin_ || commands_.size() == fixed_end_)) ||
      commands_.back().pass != p || commands_.back().blend != blend || commands_.back().lines != lines) {
    commands_.push_back({p, blend, lines, vertices_.size(), 0});
  }
}

void Canvas::push(Vec2 p, Rgba c) {
  vertices_.push_back({static_cast<float>(p.x), static_cast<float>(p.y), c.r, c.g, c.b, c.a});
  ++commands_.back().count;
}

void Canvas::triangle(Vec2 a, Vec2 b, Vec2 c, Rgba col) {
  begin(Pass::color, col.a != 255);
  push(a, col);
  push(b, col);
  push(c, col);
}

void Canvas::quad(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Rgba col) {
  triangle(a, b, c, col);
  triangle(a, c, d, col);
}

void Canvas::rect(double x0, double y0, double x1, double y1, Rgba col) {
  quad({x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, col);
}

void Canvas::convex(const std::vector<Vec2>& pts, Rgba col) {
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) triangle(pts[0], pts[i], pts[i + 1], col);
}

namespace {

struct Bounds {
  double x0, y0, x1, y1;
  bool overlaps(const Bounds& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

Bounds bounds_of(const std::vector<Vec2>& ring) {
  Bounds b{ring[0].x, ring[0].y, ring[0].x, ring[0].y};
  for (const Vec2& p : ring) {
    b.x0 = std::min(b.x0, p.x);
    b.y0 = std::min(b.y0, p.y);
    b.x1 = std::max(b.x1, p.x);
    b.y1 = std::max(b.y1, p.y);
  }
  return b;
}

/// Strictly convex or with collinear vertices, either orientation, no self-overlap
/// (turns all of one sign and winding once).
bool convex_ring(const std::vector<Vec2>& r) {
  const std::size_t n = r.size();
  int sign = 0;
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = r[i], b = r[(i + 1) % n], c = r[(i + 2) % n];
    const Vec2 u = b - a, v = c - b;
    const double k = cross(u, v);
    if (k != 0.0) {
      const int s = k > 0 ? 1 : -1;
      if (sign != 0 && s != sign) return false;
      sign = s;
    } else if (dot(u, v) < 0.0) {
      return false;  // folds back on itself
    }
    turning += std::atan2(k, dot(u, v));
  }
  return sign != 0 && std::abs(std::abs(turning) - 2.0 * std::numbers::pi) < 1e-6;
}

}  // namespace

void Canvas::even_odd(const std::vector<std::vector<Vec2>>& rings, Rgba col) {
  std::vector<std::size_t> idx;
  std::vector<Bounds> boxes;
  for (std::size_t i = 0; i < rings.size(); ++i) {
    if (rings[i].size() < 3) continue;
    idx.push_back(i);
    boxes.push_back(bounds_of(rings[i]));
  }
  // A ring that shares no bounding-box area with another cannot interact with it under
  // the even-odd rule; when it is also convex, its fan is exactly its region.
  std::vector<char> alone(idx.size(), 1);
  std::vector<std::size_t> order(idx.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return boxes[a].x0 < boxes[b].x0; });
  for (std::size_t a = 0; a < order.size(); ++a) {
    for (std::size_t b = a + 1; b < order.size() && boxes[order[b]].x0 <= boxes[order[a]].x1; ++b) {
      if (boxes[order[a]].overlaps(boxes[order[b]])) alone[order[a]] = alone[order[b]] = 0;
    }
  }
  std::vector<const std::vector<Vec2>*> rest;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto& ring = rings[idx[k]];
    if (alone[k] && convex_ring(ring)) {
      convex(ring, col);
    } else {
      rest.push_back(&ring);
    }
  }
  if (!rest.empty()) stencil_fill(rest, col);
}

void Canvas::stencil_fill(const std::vector<const std::vector<Vec2>*>& rings, Rgba col) {
  // Mark: a fan over every ring inverts the stencil bit, leaving it set exactly where an
  // odd number of fan triangles overlap (the even-odd interior). Cover: each ring's
  // bounding box, a pixel larger each way, so every marked sample is reached once per
  // box instead of once per fan triangle over it; the first hit blends and clears the
  // bit, so each sample is blended once and the stencil is all zero afterwards.
  begin(Pass::stencil_mark, false);
  for (const auto* ring : rings) {
    for (std::size_t i = 1; i + 1 < ring->size(); ++i) {
      push((*ring)[0], col);
      push((*ring)[i], col);
      push((*ring)[i + 1], col);
    }
  }
  begin(Pass::stencil_cover, col.a != 255);
  for (const auto* ring : rings) {
    const Bounds b = bounds_of(*ring);
    const Vec2 p0{b.x0 - 1.0, b.y0 - 1.0}, p1{b.x1 + 1.0, b.y0 - 1.0}, p2{b.x1 + 1.0, b.y1 + 1.0},
        p3{b.x0 - 1.0, b.y1 + 1.0};
    for (const Vec2& v : {p0, p1, p2, p0, p2, p3}) push(v, col);
  }
}

void Canvas::line(Vec2 a, Vec2 b, double width, Rgba col) {
  const Vec2 d = b - a;
  const double len = norm(d);
  if (len <= 0.0) return;
  const Vec2 n = perp(d) * (0.5 * width / len);
  quad(a + n, b + n, b - n, a - n, col);
}

void Canvas::hairline(Vec2 a, Vec2 b, Rgba col) {
  begin(Pass::color, col.a != 255, true);
  push(a, col);
  push(b, col);
}

void Canvas::polyline(const std::vector<Vec2>& pts, double width, Rgba col, bool closed, bool round_joins) {
  if (pts.size() < 2) {
    if (pts.size() == 1 && round_joins) disc(pts[0], 0.5 * width, col);
    return;
  }
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) line(pts[i], pts[i + 1], width, col);
  if (closed && pts.size() > 2) line(pts.back(), pts.front(), width, col);
  if (round_joins && width >= 2.0) {
    for (const Vec2& p : pts) disc(p, 0.5 * width, col);
  }
}

void Canvas::disc(Vec2 c, double radius, Rgba col) {
  if (radius <= 0.0) return;
  const int n = circle_segments(radius);
  Vec2 prev{c.x + radius, c.y};
  for (int i = 1; i <= n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    const Vec2 next{c.x + radius * std::cos(t), c.y + radius * std::sin(t)};
    triangle(c, prev, next, col);
    prev = next;
  }
}

void Canvas::circle(Vec2 c, double radius, double width, Rgba col) {
  if (radius <= 0.0 || width <= 0.0) return;
  const double r0 = std::max(0.0, radius - 0.5 * width), r1 = radius + 0.5 * width;
  const int n = circle_segments(r1);
  for (int i = 0; i < n; ++i) {
    const double t0 = 2.0 * std::numbers::pi * i / n, t1 = 2.0 * std::numbers::pi * (i + 1) / n;
    const Vec2 u0{std::cos(t0), std::sin(t0)}, u1{std::cos(t1), std::sin(t1)};
    quad(c + u0 * r0, c + u0 * r1, c + u1 * r1, c + u1 * r0, col);
  }
}

void Canvas::text(double x, double y, std::string_view s, double scale, Rgba col) {
  if (s.empty()) return;
  std::string str = printable(s);
  // stb_easy_font writes 4 vertices of 16 bytes per quad, ~270 bytes per character.
  std::vector<char> buf(str.size() * 400 + 64);
  const int quads = stb_easy_font_print(0.0f, 0.0f, str.data(), nullptr, buf.data(), static_cast<int>(buf.size()));
  auto corner = [&](int q, int j) {
    const char* v = buf.data() + (std::size_t(q) * 4 + j) * 16;
    float vx, vy;
    std::copy(v, v + 4, reinterpret_cast<char*>(&vx));
    std::copy(v + 4, v + 8, reinterpret_cast<char*>(&vy));
    return Vec2{x + vx * scale, y + vy * scale};
  };
  for (int q = 0; q < quads; ++q) {
    quad(corner(q, 0), corner(q, 1), corner(q, 2), corner(q, 3), col);
  }
}

double Canvas::text_width(std::string_view s, double scale) {
  std::string str = printable(s);
  return stb_easy_font_width(str.data()) * scale;
}

}  // namespace freeway::render::detail
