#include "freeway/render/frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace freeway::render {
namespace {

struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -x0, y1 = -x0;
  void add(Vec2 p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  void add(const Pose& p) { add(p.position()); }
  bool empty() const { return x0 > x1; }
};

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::vector<std::string> overlay_lines(const OverlayInfo& info) {
  std::vector<std::string> lines;
  if (!info.scenario.empty()) lines.push_back("scenario: " + info.scenario);
  if (!info.planner.empty()) lines.push_back("planner: " + info.planner);
  if (info.time) {
    std::string t = "time: " + fixed(*info.time, 2) + " s";
    if (info.speed && *info.speed != 1.0) {
      const double sp = *info.speed;
      t += " (" + (sp == std::round(sp) ? fixed(sp, 0) : fixed(sp, 2)) + "x)";
    }
    lines.push_back(t);
  }
  if (info.clearance) lines.push_back("clearance: " + fixed(*info.clearance, 3) + " m");
  if (!info.verdict.empty()) lines.push_back("verdict: " + info.verdict);
  return lines;
}

Camera fit_camera(const Box& view, int width, int height, double margin_px) {
  Camera cam;
  cam.width = width;
  cam.height = height;
  double w = view.width(), h = view.height();
  const Vec2 centre = (view.min + view.max) * 0.5;
  if (!(w > 0.0) && !(h > 0.0)) w = h = 1.0;
  if (!(w > 0.0)) w = h;
  if (!(h > 0.0)) h = w;
  const double avail_w = std::max(1.0, width - 2.0 * margin_px);
  const double avail_h = std::max(1.0, height - 2.0 * margin_px);
  cam.scale = std::min(avail_w / w, avail_h / h);
  cam.world_origin = centre;
  cam.pixel_origin = {0.5 * width, 0.5 * height};
  return cam;
}

Camera follow_camera(const Camera& whole, Vec2 centre, double robot_size, double robot_px) {
  Camera cam = whole;
  const double span = std::min(whole.width, whole.height) / whole.scale;  // metres across the whole view
  const double size = robot_size > 0.0 ? robot_size : span / 8.0;
  cam.scale = std::max(whole.scale, robot_px / size);
  // The whole view's world origin stays, at a whole pixel: from frame to frame the world
  // moves on screen by whole pixels, so the renderer can scroll its static layers.
  cam.world_origin = whole.world_origin;
  cam.pixel_origin = {std::round(0.5 * whole.width - (centre.x - whole.world_origin.x) * cam.scale),
                      std::round(0.5 * whole.height + (centre.y - whole.world_origin.y) * cam.scale)};
  return cam;
}

double scale_bar_length(double scale, double target_px) {
  if (!(scale > 0.0) || !(target_px > 0.0)) return 1.0;
  const double metres = target_px / scale;
  double p = std::pow(10.0, std::floor(std::log10(metres)));
  double best = p;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p <= metres * (1.0 + 1e-9)) best = m * p;
  }
  return best;
}

Box frame_view(const FrameLayers& f) {
  if (f.view) return *f.view;
  if (f.scenario) return f.scenario->bounds;
  Extent e;
  for (const auto& ring : f.cso_rings)
    for (Vec2 p : ring) e.add(p);
  for (const auto& [a, b] : f.roadmap) {
    e.add(a);
    e.add(b);
  }
  for (const auto& alt : f.alternatives)
    for (const Pose& p : alt) e.add(p);
  for (const Pose& p : f.path) e.add(p);
  for (const Pose& p : f.trail) e.add(p);
  for (const Pose& p : f.ghost_poses) e.add(p);
  if (f.robot_pose) e.add(*f.robot_pose);
  if (f.clearance_witness) {
    e.add(f.clearance_witness->first);
    e.add(f.clearance_witness->second);
  }
  for (Vec2 p : f.contacts) e.add(p);
  if (e.empty()) return {{-0.5, -0.5}, {0.5, 0.5}};
  const double pad = 0.05 * std::max(e.x1 - e.x0, e.y1 - e.y0) + 1e-9;
  return {{e.x0 - pad, e.y0 - pad}, {e.x1 + pad, e.y1 + pad}};
}

FrameLayers still_frame(FrameLayers layers, const std::vector<Pose>& trajectory, std::size_t ghosts) {
  layers.trail = trajectory;
  const std::vector<Pose>& route = trajectory.size() >= 2 ? trajectory : layers.path;

  // Robot size, to weigh turning on the spot against driving.
  double radius = 0.0;
  if (layers.scenario) {
    for (Vec2 v : layers.scenario->robot.polygon.vertices) radius = std::max(radius, norm(v));
  }
  std::vector<double> along(route.size(), 0.0);
  for (std::size_t i = 1; i < route.size(); ++i) {
    along[i] = along[i - 1] + distance(route[i - 1].position(), route[i].position()) +
               radius * std::abs(wrap_angle(route[i].theta - route[i - 1].theta));
  }
  layers.ghost_poses.clear();
  if (route.size() >= 2 && ghosts > 0) {
    const double total = along.back();
    for (std::size_t k = 0; k < ghosts; ++k) {
      // Evenly spaced, first at the start, excluding the final pose (drawn solid).
      const double s = ghosts == 1 ? 0.0 : total * double(k) / double(ghosts);
      std::size_t i = 0;
      if (total > 0.0) {
        i = std::size_t(std::lower_bound(along.begin(), along.end(), s) - along.begin());
        if (i >= route.size()) i = route.size() - 1;
      } else {
        i = std::min(route.size() - 1, k * route.size() / ghosts);
      }
      if (i > 0 && total > 0.0 && along[i] > along[i - 1]) {
        // Interpolate between samples i-1 and i.
        const double t = (s - along[i - 1]) / (along[i] - along[i - 1]);
        const Pose& a = route[i - 1];
        const Pose& b = route[i];
        // The pose moves as the plan's motions do: position and heading together, by the
        // shortest signed turn (a translate_rotate step turns while it moves).
        layers.ghost_poses.push_back(
            {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * wrap_angle(b.theta - a.theta)});
      } else {
        layers.ghost_poses.push_back(route[i]);
      }
    }
  }
  if (!trajectory.empty()) {
    layers.robot_pose = trajectory.back();
  } else if (!layers.path.empty()) {
    layers.robot_pose = layers.path.back();
  } else if (layers.scenario) {
    layers.robot_pose = layers.scenario->goal;
  }
  return layers;
}

}  // namespace freeway::render
