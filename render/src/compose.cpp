#include "compose.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace freeway::render::detail {
namespace {

Rgba lerp(Rgba a, Rgba b, double t) {
  auto mix = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (double(y) - double(x)) * t));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), mix(a.a, b.a)};
}

/// `top` blended over the opaque colour `bottom`.
Rgba opaque_over(Rgba top, Rgba bottom) {
  Rgba out = lerp(bottom, top, top.a / 255.0);
  out.a = 255;
  return out;
}

/// Everything the layer functions share.
struct Ctx {
  const FrameLayers& f;
  const RenderOptions& o;
  const Palette& pal;
  const Camera& cam;
  Canvas& c;
  double u;           ///< pixels per width unit (1 at 720 lines)
  double text_scale;  ///< stb_easy_font scale

  Vec2 px(Vec2 w) const { return cam.to_pixel(w); }

  std::vector<Vec2> pixels(const std::vector<Vec2>& pts) const {
    std::vector<Vec2> out;
    out.reserve(pts.size());
    for (Vec2 p : pts) out.push_back(px(p));
    return out;
  }

  /// Pose positions in pixels, dropping points closer than `spacing` pixels to the
  /// previous kept one (the last point is always kept).
  std::vector<Vec2> pixels(const std::vector<Pose>& poses, double spacing) const {
    std::vector<Vec2> out;
    out.reserve(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Vec2 p = px(poses[i].position());
      if (!out.empty() && i + 1 < poses.size() && norm2(p - out.back()) < spacing * spacing) continue;
      out.push_back(p);
    }
    return out;
  }

  /// A world polygon moved by `pose`, in pixels.
  std::vector<Vec2> placed(const Polygon& poly, const Pose& pose) const {
    std::vector<Vec2> out;
    out.reserve(poly.size());
    for (Vec2 v : poly.vertices) out.push_back(px(pose.apply(v)));
    return out;
  }

  /// Fills a simple polygon: its convex pieces when known (a fan each), else the
  /// stencil even-odd rule over the outline. Never a fan over a non-convex outline.
  void fill(const Polygon& poly, const std::vector<Polygon>& pieces, const Pose& pose, Rgba col) {
    if (!pieces.empty()) {
      for (const Polygon& piece : pieces) c.convex(placed(piece, pose), col);
    } else if (poly.size() >= 3) {
      c.even_odd({placed(poly, pose)}, col);
    }
  }
};

/// The letterbox: up to four bars around the view (the frame starts as background,
/// which is cheaper than filling the view).
void draw_letterbox(Ctx& x, const Box& view) {
  const Vec2 a = x.px(view.min), b = x.px(view.max);
  const double W = x.cam.width, H = x.cam.height;
  const double left = std::clamp(a.x, 0.0, W), right = std::clamp(b.x, 0.0, W);
  const double top = std::clamp(b.y, 0.0, H), bottom = std::clamp(a.y, 0.0, H);
  if (top > 0) x.c.rect(0, 0, W, top, x.pal.letterbox);
  if (bottom < H) x.c.rect(0, bottom, W, H, x.pal.letterbox);
  if (left > 0) x.c.rect(0, top, left, bottom, x.pal.letterbox);
  if (right < W) x.c.rect(right, top, W, bottom, x.pal.letterbox);
}

void draw_bounds(Ctx& x, const Box& view) {
  const Vec2 a = x.px(view.min), b = x.px(view.max);
  x.c.polyline({{a.x, a.y}, {b.x, a.y}, {b.x, b.y}, {a.x, b.y}}, 2.0 * x.u, x.pal.bounds, true, true);
}

void draw_obstacles(Ctx& x) {
  if (!x.f.scenario) return;
  const Pose identity{};
  for (const Obstacle& ob : x.f.scenario->obstacles) {
    x.fill(ob.polygon, ob.pieces, identity, x.pal.obstacle);
  }
  for (const Obstacle& ob : x.f.scenario->obstacles) {
    x.c.polyline(x.placed(ob.polygon, identity), 1.5 * x.u, x.pal.obstacle_edge, true, true);
  }
}

double abs_area(const Polygon& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p.at_cyclic(i + 1));
  return 0.5 * std::abs(a);
}

/// Area centroid of a polygon (vertex mean when degenerate).
Vec2 centroid(const Polygon& p) {
  double a = 0.0;
  Vec2 c{};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 v = p[i], w = p.at_cyclic(i + 1);
    const double k = cross(v, w);
    a += k;
    c += (v + w) * k;
  }
  if (std::abs(a) > 1e-300) return c / (3.0 * a);
  Vec2 m{};
  for (Vec2 v : p.vertices) m += v;
  return p.size() ? m / double(p.size()) : m;
}

/// Even-odd point-in-polygon test (labels only; exactness does not matter here).
bool inside(const Polygon& p, Vec2 q) {
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    const Vec2 a = p[i], b = p[j];
    if ((a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y)) {
      in = !in;
    }
  }
  return in;
}

/// A point inside the polygon to centre a label on: the centroid when it is inside,
/// else the middle of the widest inside stretch of the horizontal line through it.
Vec2 label_point(const Polygon& p) {
  const Vec2 c = centroid(p);
  if (inside(p, c)) return c;
  std::vector<double> xs;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    const Vec2 a = p[i], b = p[j];
    if ((a.y > c.y) != (b.y > c.y)) xs.push_back(a.x + (c.y - a.y) * (b.x - a.x) / (b.y - a.y));
  }
  std::sort(xs.begin(), xs.end());
  Vec2 best = c;
  double widest = -1.0;
  for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
    if (xs[i + 1] - xs[i] > widest) {
      widest = xs[i + 1] - xs[i];
      best = {0.5 * (xs[i] + xs[i + 1]), c.y};
    }
  }
  return best;
}

void draw_names(Ctx& x) {
  if (!x.f.scenario || !x.o.names) return;
  const double scale = std::max(1.0, x.text_scale - 1.0);
  for (const Obstacle& ob : x.f.scenario->obstacles) {
    if (ob.name.empty() || ob.polygon.size() < 3) continue;
    // Label the largest convex piece (inside the obstacle even when it is not convex).
    const Polygon* host = &ob.polygon;
    double best = -1.0;
    for (const Polygon& piece : ob.pieces) {
      const double a = abs_area(piece);
      if (a > best) {
        best = a;
        host = &piece;
      }
    }
    double x0 = 1e300, x1 = -1e300;
    for (Vec2 v : host->vertices) {
      x0 = std::min(x0, x.px(v).x);
      x1 = std::max(x1, x.px(v).x);
    }
    const double w = Canvas::text_width(ob.name, scale);
    if (w + 4.0 * x.u > x1 - x0) continue;  // does not fit: leave it out
    const Vec2 at = x.px(label_point(*host));
    x.c.text(at.x - 0.5 * w, at.y - 0.5 * Canvas::kCapHeight * scale, ob.name, scale, x.pal.obstacle_label);
  }
}

void draw_footprint(Ctx& x, const Pose& pose, Rgba col) {
  const Robot& robot = x.f.scenario->robot;
  const Vec2 p = x.px(pose.position());
  if (robot.is_point()) {
    x.c.circle(p, 6.0 * x.u, 1.5 * x.u, col);
  } else {
    x.c.polyline(x.placed(robot.polygon, pose), 1.5 * x.u, col, true, true);
  }
  x.c.disc(p, 3.0 * x.u, col);
}

void draw_robot(Ctx& x, const Pose& pose, Rgba fill, Rgba edge, bool solid) {
  const Vec2 p = x.px(pose.position());
  const Robot* robot = x.f.scenario ? &x.f.scenario->robot : nullptr;
  if (!robot || robot->is_point()) {
    x.c.disc(p, 5.0 * x.u, fill);
    if (solid) x.c.circle(p, 5.0 * x.u, 1.5 * x.u, edge);
    return;
  }
  x.fill(robot->polygon, robot->pieces, pose, fill);
  x.c.polyline(x.placed(robot->polygon, pose), (solid ? 1.5 : 1.0) * x.u, edge, true, solid);
  if (solid) x.c.disc(p, 2.5 * x.u, edge);
}

void draw_panel_text(Ctx& x, double left, double top, const std::vector<std::string>& lines) {
  const double s = x.text_scale, pad = 6.0 * x.u, lh = Canvas::kLineHeight * s;
  double w = 0.0;
  for (const auto& l : lines) w = std::max(w, Canvas::text_width(l, s));
  const double h = lh * double(lines.size()) - (Canvas::kLineHeight - Canvas::kCapHeight - 2) * s;
  x.c.rect(left, top, left + w + 2 * pad, top + h + 2 * pad, x.pal.panel);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    x.c.text(left + pad, top + pad + lh * double(i), lines[i], s, x.pal.text);
  }
}

enum class Swatch { fill, line, dot, gradient };
struct Entry {
  std::string label;
  Swatch kind;
  Rgba color;
};

void draw_legend(Ctx& x) {
  const FrameLayers& f = x.f;
  const Palette& p = x.pal;
  std::vector<Entry> entries;
  if (f.scenario && !f.scenario->obstacles.empty()) entries.push_back({"obstacle", Swatch::fill, p.obstacle});
  if (!f.cso_rings.empty()) entries.push_back({"C-obstacle", Swatch::fill, p.cso});
  if (!f.roadmap.empty()) entries.push_back({"roadmap", Swatch::line, p.roadmap});
  if (!f.alternatives.empty()) entries.push_back({"alternative", Swatch::line, p.alternative});
  if (!f.path.empty()) entries.push_back({"path", Swatch::line, p.path});
  if (!f.trail.empty()) entries.push_back({"trail", Swatch::line, p.trail});
  if (f.robot_pose || !f.ghost_poses.empty()) entries.push_back({"robot", Swatch::fill, p.robot});
  if (f.scenario) {
    entries.push_back({"start", Swatch::dot, p.start});
    entries.push_back({"goal", Swatch::dot, p.goal});
  }
  if (f.clearance_witness) entries.push_back({"clearance", Swatch::gradient, p.clearance_high});
  if (!f.contacts.empty()) entries.push_back({"contact", Swatch::dot, p.contact});
  if (entries.empty()) return;

  const double s = x.text_scale, u = x.u, pad = 6.0 * u;
  const double row = std::max(Canvas::kLineHeight * s, 14.0 * u);
  const double sw = 22.0 * u, gap = 6.0 * u;
  double tw = 0.0;
  for (const auto& e : entries) tw = std::max(tw, Canvas::text_width(e.label, s));
  const double w = pad + sw + gap + tw + pad, h = 2 * pad + row * double(entries.size());
  const double right = x.cam.width - 8.0 * u, bottom = x.cam.height - 8.0 * u;
  const double left = right - w, top = bottom - h;
  x.c.rect(left, top, right, bottom, p.panel);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const double cy = top + pad + row * (double(i) + 0.5);
    const double sx0 = left + pad, sx1 = sx0 + sw;
    switch (e.kind) {
      case Swatch::fill:
        x.c.rect(sx0, cy - 0.35 * row, sx1, cy + 0.35 * row, p.background);
        x.c.rect(sx0, cy - 0.35 * row, sx1, cy + 0.35 * row, e.color);
        break;
      case Swatch::line:
        if (e.color == p.path) x.c.line({sx0, cy}, {sx1, cy}, 6.5 * u, p.path_edge);
        x.c.line({sx0, cy}, {sx1, cy}, (e.color == p.path ? 4.0 : 2.5) * u, e.color);
        break;
      case Swatch::dot:
        x.c.disc({0.5 * (sx0 + sx1), cy}, 4.5 * u, e.color);
        break;
      case Swatch::gradient: {
        const double t = sw / 3.0;
        x.c.line({sx0, cy}, {sx0 + t, cy}, 3.0 * u, p.clearance_low);
        x.c.line({sx0 + t, cy}, {sx0 + 2 * t, cy}, 3.0 * u, p.clearance_mid);
        x.c.line({sx0 + 2 * t, cy}, {sx1, cy}, 3.0 * u, p.clearance_high);
        break;
      }
    }
    x.c.text(sx1 + gap, cy - 0.5 * Canvas::kCapHeight * s, e.label, s, p.text);
  }
}

}  // namespace

Rgba clearance_color(const Palette& p, double clearance, double reference) {
  double t = reference > 0.0 ? clearance / reference : (clearance > 0.0 ? 1.0 : 0.0);
  if (!std::isfinite(t)) t = clearance > 0.0 ? 1.0 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return t < 0.5 ? lerp(p.clearance_low, p.clearance_mid, 2.0 * t)
                 : lerp(p.clearance_mid, p.clearance_high, 2.0 * t - 1.0);
}

void compose(const FrameLayers& f, const RenderOptions& o, const Camera& cam, Canvas& c) {
  const double u = std::max(0.5, std::min(cam.width, cam.height) / 720.0);
  const double ts = std::max(1.0, std::round(std::min(cam.width, cam.height) / 360.0));
  Ctx x{f, o, o.palette, cam, c, u, ts};
  const Palette& p = o.palette;
  const Box view = frame_view(f);

  c.clear(p.background);

  // C-obstacles under the obstacles they grow from.
  if (!f.cso_rings.empty()) {
    std::vector<std::vector<Vec2>> rings;
    rings.reserve(f.cso_rings.size());
    for (const auto& ring : f.cso_rings) rings.push_back(x.pixels(ring));
    // The first layer over the uniform background: blend once here, draw opaque.
    c.even_odd(rings, opaque_over(p.cso, p.background));
  }
  draw_obstacles(x);
  // The letterbox hides what the C-obstacles and obstacles have outside the view (the
  // planner's ring around the world bounds, for one).
  draw_letterbox(x, view);
  draw_bounds(x, view);

  // Hairlines at every resolution: the roadmap can have thousands of edges.
  for (const auto& [a, b] : f.roadmap) c.hairline(x.px(a), x.px(b), p.roadmap);
  for (const auto& alt : f.alternatives) {
    c.polyline(x.pixels(alt, 0.5), 1.5 * u, p.alternative, false, false);
  }
  if (f.scenario) {
    draw_footprint(x, f.scenario->start, p.start);
    draw_footprint(x, f.scenario->goal, p.goal);
  }
  if (!f.path.empty()) {
    const auto pts = x.pixels(f.path, 0.5);
    c.polyline(pts, 6.5 * u, p.path_edge, false, true);
    c.polyline(pts, 4.0 * u, p.path, false, true);
  }
  draw_names(x);
  // Everything above changes rarely between the frames of a run; the renderer keeps
  // its pixels and redraws only what follows when it is unchanged.
  c.end_static();

  for (const Pose& g : f.ghost_poses) draw_robot(x, g, p.ghost, {p.ghost.r, p.ghost.g, p.ghost.b, 110}, false);
  if (!f.trail.empty()) c.polyline(x.pixels(f.trail, 1.0), 2.0 * u, p.trail, false, true);
  if (f.robot_pose) draw_robot(x, *f.robot_pose, p.robot, p.robot_edge, true);

  if (f.clearance_witness) {
    const auto [a, b] = *f.clearance_witness;
    const double d = f.clearance.value_or(distance(a, b));
    const Rgba col = clearance_color(p, d, o.clearance_reference);
    c.line(x.px(a), x.px(b), 2.5 * u, col);
    c.disc(x.px(a), 3.0 * u, col);
    c.disc(x.px(b), 3.0 * u, col);
  }
  for (Vec2 q : f.contacts) {
    c.disc(x.px(q), 5.5 * u, {255, 255, 255, 220});
    c.disc(x.px(q), 4.5 * u, p.contact);
  }

  if (!f.overlay_lines.empty()) draw_panel_text(x, 8.0 * u, 8.0 * u, f.overlay_lines);
  if (o.legend) draw_legend(x);
}

}  // namespace freeway::render::detail
