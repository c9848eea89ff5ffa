#include "compose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "freeway/core/polygon.hpp"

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
  unsigned layers;    ///< Layer bits drawn (layer_auto: density rules apply)
  const std::vector<std::vector<Vec2>>& outlines;
  Box visible;  ///< the world area on screen

  Vec2 px(Vec2 w) const { return cam.to_pixel(w); }
  bool on(Layer l) const { return (layers & l) != 0; }
  bool automatic() const { return (layers & layer_auto) != 0; }

  /// Whether a world box meets the screen.
  bool shown(double x0, double y0, double x1, double y1) const {
    return x1 >= visible.min.x && x0 <= visible.max.x && y1 >= visible.min.y && y0 <= visible.max.y;
  }
  bool shown(const std::vector<Vec2>& pts) const {
    if (pts.empty()) return false;
    double x0 = pts[0].x, y0 = pts[0].y, x1 = x0, y1 = y0;
    for (Vec2 p : pts) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
    return shown(x0, y0, x1, y1);
  }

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

/// Obstacles filled piece by piece, outlined as their union: map cells and touching
/// obstacles read as one wall. Only what meets the screen is drawn.
void draw_obstacles(Ctx& x) {
  if (!x.f.scenario) return;
  const Pose identity{};
  for (const Obstacle& ob : x.f.scenario->obstacles) {
    if (ob.moves() || !x.shown(ob.polygon.vertices)) continue;
    x.fill(ob.polygon, ob.pieces, identity, x.pal.obstacle);
  }
  for (const auto& ring : x.outlines) {
    if (!x.shown(ring)) continue;
    x.c.polyline(x.pixels(ring), 1.5 * x.u, x.pal.obstacle_edge, true, true);
  }
}

double abs_area(const Polygon& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p.at_cyclic(i + 1));
  return 0.5 * std::abs(a);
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

/// The obstacle's name inside it (polygon and pieces where it is drawn), when it fits.
void draw_name(Ctx& x, const Obstacle& ob, const Polygon& polygon, const std::vector<Polygon>& pieces) {
  if (ob.name.empty() || polygon.size() < 3) return;
  if (ob.generated_name && x.o.names != NameMode::all) return;
  if (!x.shown(polygon.vertices)) return;
  const double scale = std::max(1.0, x.text_scale - 1.0);
  // Label the largest convex piece (inside the obstacle even when it is not convex).
  const Polygon* host = &polygon;
  double best = -1.0;
  for (const Polygon& piece : pieces) {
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
  if (w + 4.0 * x.u > x1 - x0) return;  // does not fit: leave it out
  const Vec2 at = x.px(label_point(*host));
  x.c.text(at.x - 0.5 * w, at.y - 0.5 * Canvas::kCapHeight * scale, ob.name, scale, x.pal.obstacle_label);
}

bool names_on(const Ctx& x) {
  return x.f.scenario && x.o.names != NameMode::none && x.on(layer_obstacles);
}

void draw_names(Ctx& x) {
  if (!names_on(x)) return;
  for (const Obstacle& ob : x.f.scenario->obstacles) {
    if (!ob.moves()) draw_name(x, ob, ob.polygon, ob.pieces);
  }
}

/// The moving obstacles at the frame's time, each over a faint trace of where it goes
/// next: its outline every half second and the path of its pivot over the next
/// RenderOptions::trace_seconds. Drawn per frame, over the static layers.
void draw_moving(Ctx& x) {
  if (!x.f.scenario || !x.on(layer_obstacles)) return;
  const double t = x.f.time;
  const double ahead = std::max(0.0, x.o.trace_seconds);
  for (const Obstacle& ob : x.f.scenario->obstacles) {
    if (!ob.moves()) continue;
    const ObstacleMotion& m = *ob.motion;
    if (ahead > 0.0) {
      constexpr double kOutlineEvery = 0.5, kPivotEvery = 0.05;
      for (double dt = kOutlineEvery; dt <= ahead + 1e-9; dt += kOutlineEvery) {
        const Polygon later = ob.polygon_at(t + dt);
        if (x.shown(later.vertices)) x.c.polyline(x.pixels(later.vertices), 1.0 * x.u, x.pal.moving_trace, true, false);
      }
      std::vector<Vec2> pivot;
      for (double dt = 0.0; dt <= ahead + 1e-9; dt += kPivotEvery) pivot.push_back(m.apply(m.at(t + dt), m.pivot));
      x.c.polyline(x.pixels(pivot), 1.5 * x.u, x.pal.moving_trace, false, false);
    }
    const Polygon now = ob.polygon_at(t);
    if (!x.shown(now.vertices)) continue;
    const std::vector<Polygon> pieces = ob.pieces_at(t);
    x.fill(now, pieces, Pose{}, x.pal.moving);
    x.c.polyline(x.pixels(now.vertices), 1.5 * x.u, x.pal.moving_edge, true, true);
    if (names_on(x)) draw_name(x, ob, now, pieces);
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

/// Robots smaller than this many pixels across (at 720 lines) get the heading marker.
constexpr double kMarkerBelowPx = 8.0;

/// A fixed-size arrow along the heading, for a robot too small to see.
void draw_marker(Ctx& x, const Pose& pose, Rgba fill, Rgba edge, bool solid) {
  const Vec2 p = x.px(pose.position());
  const Vec2 d{std::cos(pose.theta), -std::sin(pose.theta)};  // pixel rows go down
  const Vec2 n = perp(d);
  const double u = x.u;
  // 16 px long, 13 px wide at 720 lines; the robot's point a quarter from the back.
  const std::vector<Vec2> tri = {p + d * (12.0 * u), p - d * (4.0 * u) + n * (6.5 * u),
                                 p - d * (4.0 * u) - n * (6.5 * u)};
  x.c.convex(tri, fill);
  x.c.polyline(tri, (solid ? 1.5 : 1.0) * u, edge, true, false);
}

void draw_robot(Ctx& x, const Pose& pose, Rgba fill, Rgba edge, bool solid) {
  const Vec2 p = x.px(pose.position());
  const Robot* robot = x.f.scenario ? &x.f.scenario->robot : nullptr;
  if (robot && !robot->is_point() && 2.0 * robot->radius() * x.cam.scale < kMarkerBelowPx * x.u) {
    draw_marker(x, pose, fill, edge, solid);
    return;
  }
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

/// How the roadmap was drawn: left out (none), faded by density, or in full.
enum class RoadmapDrawn { none, faded, full };

void draw_legend(Ctx& x, RoadmapDrawn roadmap) {
  const FrameLayers& f = x.f;
  const Palette& p = x.pal;
  std::vector<Entry> entries;
  if (x.on(layer_obstacles) && f.scenario && !f.scenario->obstacles.empty()) {
    const auto& obs = f.scenario->obstacles;
    if (std::any_of(obs.begin(), obs.end(), [](const Obstacle& o) { return !o.moves(); })) {
      entries.push_back({"obstacle", Swatch::fill, p.obstacle});
    }
    if (f.scenario->has_moving_obstacles()) entries.push_back({"moving obstacle", Swatch::fill, p.moving});
  }
  if (x.on(layer_cso) && !f.cso_rings.empty()) entries.push_back({"C-obstacle", Swatch::fill, p.cso});
  if (roadmap == RoadmapDrawn::full) entries.push_back({"roadmap", Swatch::line, p.roadmap});
  if (roadmap == RoadmapDrawn::faded) entries.push_back({"roadmap (faded)", Swatch::line, p.roadmap});
  if (x.on(layer_alternatives) && !f.alternatives.empty()) {
    entries.push_back({"alternative", Swatch::line, p.alternative});
  }
  if (x.on(layer_path) && !f.path.empty()) entries.push_back({"path", Swatch::line, p.path});
  if (x.on(layer_trail) && !f.trail.empty()) entries.push_back({"trail", Swatch::line, p.trail});
  if (x.on(layer_robot) && (f.robot_pose || !f.ghost_poses.empty())) {
    entries.push_back({"robot", Swatch::fill, p.robot});
  }
  if (x.on(layer_endpoints) && f.scenario) {
    entries.push_back({"start", Swatch::dot, p.start});
    entries.push_back({"goal", Swatch::dot, p.goal});
  }
  if (x.on(layer_clearance) && f.clearance_witness)
    entries.push_back({"clearance", Swatch::gradient, p.clearance_high});
  if (x.on(layer_clearance) && !f.contacts.empty()) entries.push_back({"contact", Swatch::dot, p.contact});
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

/// Roadmap edges per screen area at which the roadmap starts to fade, and past which it
/// is left out (layers auto): total pixel length of the visible edges over the pixel area
/// of the world on screen. 0.08 is a line every 12 px on average; 0.6 nearly solid.
constexpr double kRoadmapFade = 0.08, kRoadmapOmit = 0.6;

RoadmapDrawn draw_roadmap(Ctx& x, const Box& view) {
  const FrameLayers& f = x.f;
  if (!x.on(layer_roadmap) || f.roadmap.empty()) return RoadmapDrawn::none;
  const double W = x.cam.width, H = x.cam.height;
  std::vector<std::pair<Vec2, Vec2>> edges;
  edges.reserve(f.roadmap.size());
  double length = 0.0;
  for (const auto& [wa, wb] : f.roadmap) {
    const Vec2 a = x.px(wa), b = x.px(wb);
    if ((a.x < 0 && b.x < 0) || (a.y < 0 && b.y < 0) || (a.x > W && b.x > W) || (a.y > H && b.y > H)) continue;
    edges.emplace_back(a, b);
    length += distance(a, b);
  }
  if (edges.empty()) return RoadmapDrawn::none;
  Rgba col = x.pal.roadmap;
  RoadmapDrawn drawn = RoadmapDrawn::full;
  if (x.automatic() && !(x.o.layers & layer_roadmap)) {  // "auto,roadmap": in full
    const Vec2 lo = x.px(view.min), hi = x.px(view.max);
    const double area = std::max(1.0, (std::clamp(hi.x, 0.0, W) - std::clamp(lo.x, 0.0, W)) *
                                          (std::clamp(lo.y, 0.0, H) - std::clamp(hi.y, 0.0, H)));
    const double density = length / area;
    if (density > kRoadmapOmit) return RoadmapDrawn::none;
    if (density > kRoadmapFade) {
      // Opaque and mixed toward the background: fading without blending thousands of lines.
      const Rgba opaque = opaque_over(col, x.pal.background);
      col = lerp(x.pal.background, opaque, std::max(0.3, kRoadmapFade / density));
      drawn = RoadmapDrawn::faded;
    }
  }
  for (const auto& [a, b] : edges) x.c.hairline(a, b, col);
  return drawn;
}

/// A bar of 1, 2 or 5 x 10^k metres, bottom left, with its length.
void draw_scale_bar(Ctx& x) {
  const double u = x.u, s = x.text_scale;
  const double metres = scale_bar_length(x.cam.scale, 120.0 * u);
  const double len = metres * x.cam.scale;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g m", metres);
  const double pad = 6.0 * u, tw = Canvas::text_width(buf, s);
  const double left = 8.0 * u, bottom = x.cam.height - 8.0 * u;
  const double w = pad + std::max(len, 0.0) + 8.0 * u + tw + pad, h = 2 * pad + Canvas::kCapHeight * s + 2.0 * u;
  x.c.rect(left, bottom - h, left + w, bottom, x.pal.panel);
  const double y = bottom - pad - 0.5 * Canvas::kCapHeight * s - 1.0 * u;
  const double x0 = left + pad, x1 = x0 + len;
  x.c.line({x0, y}, {x1, y}, 2.0 * u, x.pal.text);
  x.c.line({x0, y - 4.0 * u}, {x0, y + 4.0 * u}, 1.5 * u, x.pal.text);
  x.c.line({x1, y - 4.0 * u}, {x1, y + 4.0 * u}, 1.5 * u, x.pal.text);
  x.c.text(x1 + 8.0 * u, y - 0.5 * Canvas::kCapHeight * s, buf, s, x.pal.text);
}

/// Where the inset map goes: its backdrop (whole pixels) and the camera mapping the
/// whole view into it.
struct Inset {
  Box backdrop;  ///< pixels, rows down
  Camera map;
};

Inset inset_layout(const Ctx& x, const Box& view) {
  const double u = x.u, W = x.cam.width, H = x.cam.height;
  const double vw = std::max(view.width(), 1e-9), vh = std::max(view.height(), 1e-9);
  double iw = 0.26 * W, ih = iw * vh / vw;
  if (ih > 0.34 * H) {
    ih = 0.34 * H;
    iw = ih * vw / vh;
  }
  const double border = 3.0 * u;
  const double right = std::round(W - 8.0 * u), top = std::round(8.0 * u);
  const double left = std::round(right - iw - 2 * border), bottom = std::round(top + ih + 2 * border);
  Inset in;
  in.backdrop = {{left, top}, {right, bottom}};
  in.map.width = int(iw);
  in.map.height = int(ih);
  in.map.scale = std::min(iw / vw, ih / vh);
  in.map.world_origin = (view.min + view.max) * 0.5;
  in.map.pixel_origin = {0.5 * (left + right), 0.5 * (top + bottom)};
  return in;
}

/// The whole view as a small map in the top right corner: obstacles and path on an
/// opaque backdrop (the canvas's fixed part, kept by the follow view between frames),
/// then the moving obstacles, the trail and the robot.
void draw_inset(Ctx& x, const Box& view, const Inset& in) {
  const double u = x.u;
  const Camera& m = in.map;
  const Palette& p = x.pal;
  x.c.begin_fixed(in.backdrop);
  x.c.rect(in.backdrop.min.x, in.backdrop.min.y, in.backdrop.max.x, in.backdrop.max.y,
           opaque_over(p.panel, p.obstacle));  // opaque: as dark as the panels over a wall
  const Vec2 a = m.to_pixel(view.min), b = m.to_pixel(view.max);
  x.c.rect(a.x, b.y, b.x, a.y, p.background);
  auto pts = [&m](const std::vector<Vec2>& w) {
    std::vector<Vec2> out;
    out.reserve(w.size());
    for (Vec2 q : w) out.push_back(m.to_pixel(q));
    return out;
  };
  const bool obstacles = x.f.scenario && x.on(layer_obstacles);
  if (obstacles) {
    for (const Obstacle& ob : x.f.scenario->obstacles) {
      if (ob.moves()) continue;
      if (!ob.pieces.empty()) {
        for (const Polygon& piece : ob.pieces) x.c.convex(pts(piece.vertices), p.obstacle);
      } else if (ob.polygon.size() >= 3) {
        x.c.even_odd({pts(ob.polygon.vertices)}, p.obstacle);
      }
    }
  }
  auto route = [&](const std::vector<Pose>& poses, double width, Rgba col) {
    std::vector<Vec2> out;
    out.reserve(poses.size());
    for (const Pose& q : poses) {
      const Vec2 v = m.to_pixel(q.position());
      if (!out.empty() && out.size() + 1 < poses.size() && norm2(v - out.back()) < 1.0) continue;
      out.push_back(v);
    }
    x.c.polyline(out, width, col, false, false);
  };
  if (x.on(layer_path) && !x.f.path.empty()) route(x.f.path, 1.5 * u, p.path_edge);
  x.c.end_fixed();
  if (obstacles) {
    for (const Obstacle& ob : x.f.scenario->obstacles) {
      if (ob.moves()) {
        for (const Polygon& piece : ob.pieces_at(x.f.time)) x.c.convex(pts(piece.vertices), p.moving);
      }
    }
  }
  if (x.on(layer_trail) && !x.f.trail.empty()) route(x.f.trail, 1.5 * u, p.trail);
  if (x.f.robot_pose) {
    const Vec2 q = m.to_pixel(x.f.robot_pose->position());
    x.c.disc(q, 3.5 * u, p.robot_edge);
    x.c.disc(q, 2.5 * u, {255, 255, 255, 255});
  }
}

/// The rectangle the camera shows, on the inset, clipped to its map: whole pixels, so it
/// is drawn with the panels (no multisampling needed). Its lines are 2 px wide at 720
/// lines, as four rectangles that do not overlap.
void draw_inset_camera(Ctx& x, const Box& view, const Inset& in) {
  const Camera& m = in.map;
  const Vec2 a = m.to_pixel(view.min), b = m.to_pixel(view.max);
  const Vec2 c0 = m.to_pixel(x.visible.min), c1 = m.to_pixel(x.visible.max);
  const double l = std::round(std::max(c0.x, a.x)), r = std::round(std::min(c1.x, b.x));
  const double t = std::round(std::max(c1.y, b.y)), bt = std::round(std::min(c0.y, a.y));
  if (!(l < r && t < bt)) return;
  const double h = std::max(1.0, std::round(x.u));  // half the line width
  const Rgba col = x.pal.contact;
  x.c.rect(l - h, t - h, r + h, t + h, col);
  x.c.rect(l - h, bt - h, r + h, bt + h, col);
  if (bt - t > 2 * h) {
    x.c.rect(l - h, t + h, l + h, bt - h, col);
    x.c.rect(r - h, t + h, r + h, bt - h, col);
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

void compose(const FrameLayers& f, const RenderOptions& o, const Camera& cam,
             const std::vector<std::vector<Vec2>>& outlines, Canvas& c, const Camera* static_cam) {
  const double u = std::max(0.5, std::min(cam.width, cam.height) / 720.0);
  const double ts = std::max(1.0, std::round(std::min(cam.width, cam.height) / 360.0));
  constexpr unsigned kAll = (layer_inset << 1) - 1;
  const unsigned layers = (o.layers & layer_auto) ? (o.layers | kAll) : o.layers;
  auto context = [&](const Camera& k) {
    const Vec2 corner0 = k.to_world({0.0, double(k.height)}), corner1 = k.to_world({double(k.width), 0.0});
    return Ctx{f, o, o.palette, k, c, u, ts, layers, outlines, Box{corner0, corner1}};
  };
  // xs draws the static layers (on the renderer's larger scrolled image when given), x
  // the rest.
  Ctx x = context(cam), xs = context(static_cam ? *static_cam : cam);
  const Palette& p = o.palette;
  const Box view = frame_view(f);

  c.clear(p.background);

  // C-obstacles under the obstacles they grow from.
  if (xs.on(layer_cso) && !f.cso_rings.empty()) {
    std::vector<std::vector<Vec2>> rings;
    rings.reserve(f.cso_rings.size());
    // Each ring clipped to the image and 2 px more: the same pixels, while the stencil fill
    // no longer sweeps over edges far outside the image.
    const Box image{{-2.0, -2.0}, {xs.cam.width + 2.0, xs.cam.height + 2.0}};
    for (const auto& ring : f.cso_rings) {
      if (!xs.shown(ring)) continue;
      if (auto clipped = clip_to_box(xs.pixels(ring), image); clipped.size() >= 3) rings.push_back(std::move(clipped));
    }
    // The first layer over the uniform background: blend once here, draw opaque.
    c.even_odd(rings, opaque_over(p.cso, p.background));
  }
  if (xs.on(layer_obstacles)) draw_obstacles(xs);
  // The letterbox hides what the C-obstacles and obstacles have outside the view (the
  // planner's ring around the world bounds, for one).
  draw_letterbox(xs, view);
  if (xs.on(layer_obstacles)) draw_bounds(xs, view);

  // Hairlines at every resolution: the roadmap can have thousands of edges.
  const RoadmapDrawn roadmap = draw_roadmap(xs, view);
  if (xs.on(layer_alternatives)) {
    for (const auto& alt : f.alternatives) {
      c.polyline(xs.pixels(alt, 0.5), 1.5 * u, p.alternative, false, false);
    }
  }
  if (f.scenario && xs.on(layer_endpoints)) {
    draw_footprint(xs, f.scenario->start, p.start);
    draw_footprint(xs, f.scenario->goal, p.goal);
  }
  if (!f.path.empty() && xs.on(layer_path)) {
    const auto pts = xs.pixels(f.path, 0.5);
    c.polyline(pts, 6.5 * u, p.path_edge, false, true);
    c.polyline(pts, 4.0 * u, p.path, false, true);
  }
  draw_names(xs);
  // The scale bar changes only with the camera: with the static layers (under the robot)
  // in the whole view, on top in the follow view, whose every layer moves anyway.
  if (!f.follow && x.on(layer_scale)) draw_scale_bar(x);
  // Everything above changes rarely between the frames of a run; the renderer keeps
  // its pixels and redraws only what follows when it is unchanged.
  c.end_static();

  draw_moving(x);
  if (x.on(layer_robot)) {
    for (const Pose& g : f.ghost_poses) draw_robot(x, g, p.ghost, {p.ghost.r, p.ghost.g, p.ghost.b, 110}, false);
  }
  if (!f.trail.empty() && x.on(layer_trail)) c.polyline(x.pixels(f.trail, 1.0), 2.0 * u, p.trail, false, true);
  if (f.robot_pose && x.on(layer_robot)) draw_robot(x, *f.robot_pose, p.robot, p.robot_edge, true);

  if (f.clearance_witness && x.on(layer_clearance)) {
    const auto [a, b] = *f.clearance_witness;
    const double d = f.clearance.value_or(distance(a, b));
    const Rgba col = clearance_color(p, d, o.clearance_reference);
    c.line(x.px(a), x.px(b), 2.5 * u, col);
    c.disc(x.px(a), 3.0 * u, col);
    c.disc(x.px(b), 3.0 * u, col);
  }
  if (x.on(layer_clearance)) {
    for (Vec2 q : f.contacts) {
      c.disc(x.px(q), 5.5 * u, {255, 255, 255, 220});
      c.disc(x.px(q), 4.5 * u, p.contact);
    }
  }

  const bool inset = f.follow && x.on(layer_inset);
  const Inset layout = inset ? inset_layout(x, view) : Inset{};
  if (inset) draw_inset(x, view, layout);
  c.begin_panels();
  if (inset) draw_inset_camera(x, view, layout);
  if (!f.overlay_lines.empty() && x.on(layer_overlay)) draw_panel_text(x, 8.0 * u, 8.0 * u, f.overlay_lines);
  if (f.follow && x.on(layer_scale)) draw_scale_bar(x);
  // The legend changes only with the layers present: kept with the static layers, and
  // redrawn only where the layers below it change.
  c.begin_static_top();
  if (o.legend && x.on(layer_legend)) draw_legend(x, roadmap);
}

}  // namespace freeway::render::detail
