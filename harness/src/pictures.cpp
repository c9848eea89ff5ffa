// Pictures of a plan or a run, for `freeway run`, `freeway plan` and the sweeps: the still,
// the video and the PNG frames.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ostream>

#include "freeway/core/distance.hpp"
#include "freeway/core/options.hpp"
#include "freeway/render/frame.hpp"
#include "freeway/render/image.hpp"
#include "freeway/render/renderer.hpp"
#include "freeway/render/video.hpp"
#include "harness_detail.hpp"

namespace freeway::harness {

namespace {

/// Closest robot/obstacle points at a pose at time t (the moving obstacles where they are
/// then), over all pieces (frames only: the sim measured the run's minimum with its own
/// witness).
std::optional<std::pair<Vec2, Vec2>> witness_at(const Scenario& s, const Pose& pose, double t) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<std::pair<Vec2, Vec2>> w;
  std::vector<Polygon> robot;
  if (s.robot.is_point()) {
    robot.push_back(Polygon{{pose.position()}});
  } else {
    for (const Polygon& p : s.robot.pieces) robot.push_back(transformed(p, pose));
  }
  if (robot.empty()) return w;
  // The gap between bounding boxes is a lower bound of the distance: a piece whose box is
  // farther than the best distance so far (with room for rounding) cannot give a smaller
  // one, so the witness is the same as from trying every piece (maps have hundreds).
  const Box reach = bounding_box(robot);
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& piece : o.moves() ? o.pieces_at(t) : o.pieces) {
      if (box_gap(bounding_box(piece), reach) > best + 1e-9) continue;
      for (const Polygon& r : robot) {
        DistanceResult d = convex_distance(r, piece);
        if (d.distance < best) {
          best = d.distance;
          w = std::make_pair(d.a, d.b);
        }
      }
    }
  }
  return w;
}

render::FrameLayers plan_layers(const Scenario& s, const Plan& plan) {
  render::FrameLayers layers;
  layers.scenario = &s;
  if (plan.geometry) {
    for (const Polygon& ring : plan.geometry->cso) layers.cso_rings.push_back(ring.vertices);
    layers.roadmap = plan.geometry->roadmap;
    for (const EpEdge& e : plan.geometry->ep_graph) {
      for (std::size_t i = 0; i + 1 < e.points.size(); ++i) {
        layers.roadmap.emplace_back(e.points[i], e.points[i + 1]);
      }
    }
  }
  layers.alternatives = plan.alternatives;
  layers.path = plan.waypoints;
  return layers;
}

/// A render option from the command line, else from the scenario's render block; null
/// when neither gives it.
const ParamValue* render_option(const Scenario& s, const VisualOutputs& v, const std::string& name) {
  if (const auto it = v.render.find(name); it != v.render.end()) return &it->second;
  if (const auto it = s.render.find(name); it != s.render.end()) return &it->second;
  return nullptr;
}

render::RenderOptions render_options(const Scenario& s, const VisualOutputs& v) {
  render::RenderOptions o;
  using opts::Block;
  o.width = v.width > 0
                ? v.width
                : static_cast<int>(param_number(s.render, "width", opts::default_number(Block::render, "width")));
  o.height = v.height > 0
                 ? v.height
                 : static_cast<int>(param_number(s.render, "height", opts::default_number(Block::render, "height")));
  const ParamValue* names = render_option(s, v, "names");
  o.names = !names                   ? render::NameMode::automatic
            : std::get<bool>(*names) ? render::NameMode::all
                                     : render::NameMode::none;
  const ParamValue* layers = render_option(s, v, "layers");
  // The loader and the flags checked the list against the same names.
  o.layers =
      render::parse_layers(layers ? std::get<std::string>(*layers) : opts::default_string(Block::render, "layers"))
          .value_or(render::layer_auto);
  return o;
}

/// Whether video frames follow the robot (render.view "follow").
bool follow_view(const Scenario& s, const VisualOutputs& v) {
  const ParamValue* view = render_option(s, v, "view");
  return (view ? std::get<std::string>(*view) : opts::default_string(opts::Block::render, "view")) == "follow";
}

/// Simulated seconds per second of video: render.speed, else 1 or, for runs that would
/// make a video of more than 20 s, the whole number that brings it to 20 s or less.
double video_speed(const Scenario& s, const VisualOutputs& v, double duration) {
  if (const ParamValue* speed = render_option(s, v, "speed")) return std::get<double>(*speed);
  constexpr double kLongest = 20.0;
  return duration > kLongest ? std::ceil(duration / kLongest - 1e-9) : 1.0;
}

/// Video frames per simulated second: the command's, else the scenario's render.fps, else the declared default.
double frames_per_second(const Scenario& s, const VisualOutputs& v) {
  return v.fps > 0 ? v.fps : param_number(s.render, "fps", opts::default_number(opts::Block::render, "fps"));
}

/// Every how many video frames one is kept as a PNG, chosen the same way.
int png_every(const Scenario& s, const VisualOutputs& v) {
  return v.every > 0
             ? v.every
             : static_cast<int>(param_number(s.render, "every", opts::default_number(opts::Block::render, "every")));
}

}  // namespace

namespace detail {

std::string planner_label(const Plan& p) {
  return p.search.empty() ? p.method : p.method + " (" + p.search + ")";
}

void draw_pictures(const Scenario& s, const Plan& plan, const sim::Execution* e, const std::string& label,
                   const VisualOutputs& v, const PictureProblems& problem) {
  if (v.frames_dir.empty() && v.video.empty() && v.still.empty()) return;
  std::optional<render::Renderer> renderer;
  try {
    renderer.emplace(render_options(s, v));
  } catch (const std::exception& ex) {
    problem(PictureProblem::renderer, ex.what());
    return;
  }
  const render::FrameLayers base = plan_layers(s, plan);
  if (!e) {
    // The plan alone.
    if (v.still.empty()) return;
    render::FrameLayers layers = base;
    layers.overlay_lines =
        render::overlay_lines({s.name, label, std::nullopt, plan.min_clearance, std::string(to_string(plan.status))});
    try {
      render::write_png(v.still, renderer->render(render::still_frame(layers, {})));
    } catch (const std::exception& ex) {
      problem(PictureProblem::still, ex.what());
    }
    return;
  }
  std::vector<Pose> poses;
  for (const auto& t : e->trajectory) poses.push_back(t.pose);

  if (!v.still.empty()) {
    render::FrameLayers layers = base;
    layers.clearance_witness = std::make_pair(e->min_clearance_at.robot_point, e->min_clearance_at.obstacle_point);
    layers.clearance = e->min_clearance;
    if (e->first_contact) layers.contacts.push_back(e->first_contact->point);
    layers.overlay_lines = render::overlay_lines({s.name, label, e->sim_time, e->min_clearance, e->verdict});
    render::FrameLayers still = render::still_frame(layers, poses);
    if (s.has_moving_obstacles() && !e->trajectory.empty()) {
      // The moving obstacles where they were at the least clearance, and the robot then.
      still.time = e->min_clearance_at.t;
      const auto at = std::lower_bound(e->trajectory.begin(), e->trajectory.end(), still.time,
                                       [](const sim::TrajectorySample& a, double t) { return a.t < t; });
      still.ghost_poses.push_back(at == e->trajectory.end() ? e->trajectory.back().pose : at->pose);
      char when[48];
      std::snprintf(when, sizeof when, "obstacles at: %.2f s", still.time);
      still.overlay_lines.push_back(when);
    }
    try {
      render::write_png(v.still, renderer->render(still));
    } catch (const std::exception& ex) {
      problem(PictureProblem::still, ex.what());
    }
  }
  if (v.frames_dir.empty() && v.video.empty()) return;
  if (!v.frames_dir.empty()) std::filesystem::create_directories(v.frames_dir);
  std::optional<render::VideoWriter> video;
  if (!v.video.empty()) {
    try {
      render::VideoOptions vo;
      vo.fps = frames_per_second(s, v);
      video.emplace(v.video, renderer->width(), renderer->height(), vo);
    } catch (const std::exception& ex) {
      problem(PictureProblem::video_open, ex.what());
    }
  }
  if (!video && v.frames_dir.empty()) return;
  const double duration = e->trajectory.empty() ? 0.0 : double(e->trajectory.size() - 1) * e->dt;
  const double speed = video_speed(s, v, duration);
  const bool follow = follow_view(s, v);
  const auto schedule = render::frame_schedule(e->trajectory.size(), e->dt, frames_per_second(s, v) / speed);
  const int every = png_every(s, v);
  render::Image image;
  std::size_t written = 0;
  for (const render::FrameSample& fs : schedule) {
    const bool want_png = !v.frames_dir.empty() && fs.frame % std::max(1, every) == 0;
    if (!video && !want_png) continue;
    const auto& sample = e->trajectory[fs.sample];
    render::FrameLayers layers = base;
    layers.trail.assign(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(fs.sample) + 1);
    layers.robot_pose = sample.pose;
    layers.time = sample.t;
    layers.clearance_witness = witness_at(s, sample.pose, sample.t);
    layers.clearance = sample.clearance;
    if (e->first_contact && e->first_contact->t <= fs.time) layers.contacts.push_back(e->first_contact->point);
    const bool last = fs.frame + 1 == schedule.size();
    layers.follow = follow;
    layers.overlay_lines = render::overlay_lines(
        {s.name, label, fs.time, sample.clearance, last ? e->verdict : std::string("running"), speed});
    renderer->render_into(layers, image);
    if (want_png) {
      try {
        render::write_png(render::frame_path(v.frames_dir, written++), image);
      } catch (const std::exception& ex) {
        problem(PictureProblem::frame, ex.what());
      }
    }
    if (video) {
      try {
        video->write(std::move(image));  // image gets an earlier frame's buffer back
      } catch (const std::exception& ex) {
        problem(PictureProblem::video, ex.what());
        video.reset();
      }
    }
  }
  if (video) {
    try {
      video->close();
    } catch (const std::exception& ex) {
      problem(PictureProblem::video_close, ex.what());
    }
  }
}

}  // namespace detail

bool render_plan_still(const Scenario& s, const Plan& plan, const VisualOutputs& v, std::ostream& err) {
  if (v.still.empty()) return true;
  bool ok = true;
  VisualOutputs still_only;
  still_only.still = v.still;
  still_only.width = v.width;
  still_only.height = v.height;
  still_only.render = v.render;
  detail::draw_pictures(s, plan, nullptr, detail::planner_label(plan), still_only,
                        [&](detail::PictureProblem, const std::string& what) {
                          err << "freeway: still image not written: " << what << "\n";
                          ok = false;
                        });
  return ok;
}

}  // namespace freeway::harness
