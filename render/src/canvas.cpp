#include "canvas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

void Canvas::clear() {
  vertices_.clear();
  commands_.clear();
}

void Canvas::begin(Pass p) {
  if (commands_.empty() || commands_.back().pass != p) {
    commands_.push_back({p, vertices_.size(), 0});
  }
}

void Canvas::push(Vec2 p, Rgba c) {
  vertices_.push_back({static_cast<float>(p.x), static_cast<float>(p.y), c.r, c.g, c.b, c.a});
  ++commands_.back().count;
}

void Canvas::triangle(Vec2 a, Vec2 b, Vec2 c, Rgba col) {
  begin(Pass::color);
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

void Canvas::even_odd(const std::vector<std::vector<Vec2>>& rings, Rgba col) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -x0, y1 = -x0;
  bool any = false;
  for (const auto& ring : rings) {
    if (ring.size() < 3) continue;
    if (!any) begin(Pass::stencil_mark);
    any = true;
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) {
      push(ring[0], col);
      push(ring[i], col);
      push(ring[i + 1], col);
    }
    for (const Vec2& p : ring) {
      x0 = std::min(x0, p.x);
      y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x);
      y1 = std::max(y1, p.y);
    }
  }
  if (!any) return;
  // The cover quad encloses every marked sample (with a pixel to spare), so the cover
  // pass leaves the stencil all zero again.
  begin(Pass::stencil_cover);
  const Vec2 a{x0 - 1, y0 - 1}, b{x1 + 1, y0 - 1}, c{x1 + 1, y1 + 1}, d{x0 - 1, y1 + 1};
  for (Vec2 p : {a, b, c, a, c, d}) push(p, col);
}

void Canvas::line(Vec2 a, Vec2 b, double width, Rgba col) {
  const Vec2 d = b - a;
  const double len = norm(d);
  if (len <= 0.0) return;
  const Vec2 n = perp(d) * (0.5 * width / len);
  quad(a + n, b + n, b - n, a - n, col);
}

void Canvas::polyline(const std::vector<Vec2>& pts, double width, Rgba col, bool closed,
                      bool round_joins) {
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
  const int quads = stb_easy_font_print(0.0f, 0.0f, str.data(), nullptr, buf.data(),
                                        static_cast<int>(buf.size()));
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
