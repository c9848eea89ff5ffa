#include "freeway/harness/run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/harness/commands.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/render/frame.hpp"
#include "freeway/render/image.hpp"
#include "freeway/render/renderer.hpp"
#include "freeway/render/video.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "freeway/sim/execute.hpp"
#include "harness_detail.hpp"

namespace freeway::harness {

using nlohmann::json;

namespace detail {
json vec_json(Vec2 v) {
  return json::array({v.x, v.y});
}
json pose_json(const Pose& p) {
  return json::array({p.x, p.y, p.theta});
}
}  // namespace detail

namespace {
using detail::pose_json;
using detail::vec_json;

bool write_trajectory_csv(const std::string& path, const sim::Execution& e, std::ostream& err) {
  std::ofstream f(path);
  if (!f) {
    err << "freeway: cannot write " << path << "\n";
    return false;
  }
  f << "t,x,y,theta,clearance,contacts\n" << std::setprecision(10);
  for (const auto& s : e.trajectory) {
    f << s.t << ',' << s.pose.x << ',' << s.pose.y << ',' << s.pose.theta << ',' << s.clearance << ',' << s.contacts
      << '\n';
  }
  return static_cast<bool>(f);
}

std::string planner_label(const Plan& p) {
  return p.search.empty() ? p.method : p.method + " (" + p.search + ")";
}

}  // namespace

namespace detail {

/// Closest robot/obstacle points at a pose, over all pieces (frames only: the sim
/// measured the run's minimum with its own witness).
std::optional<std::pair<Vec2, Vec2>> witness_at(const Scenario& s, const Pose& pose) {
  double best = std::numeric_limits<double>::infinity();
  std::optional<std::pair<Vec2, Vec2>> w;
  std::vector<Polygon> robot;
  if (s.robot.is_point()) {
    robot.push_back(Polygon{{pose.position()}});
  } else {
    for (const Polygon& p : s.robot.pieces) robot.push_back(transformed(p, pose));
  }
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& piece : o.pieces) {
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

json execution_json(const sim::Execution& e) {
  json j;
  j["dt"] = e.dt;
  j["steps"] = e.steps;
  j["sim_time"] = e.sim_time;
  j["reference_duration"] = e.reference_duration;
  j["time_limit"] = e.time_limit;
  j["control"] = e.control;
  j["disturbance"] = e.disturbance;
  j["skin"] = e.skin;
  if (e.point_robot_radius) j["point_robot_radius"] = *e.point_robot_radius;
  j["contacts"] = e.contacts;
  j["contact_steps"] = e.contact_steps;
  if (e.first_contact) {
    j["first_contact"] = {
        {"t", e.first_contact->t}, {"point", vec_json(e.first_contact->point)}, {"name", e.first_contact->obstacle}};
  } else {
    j["first_contact"] = nullptr;
  }
  json by = json::array();
  for (const auto& c : e.contacts_by_obstacle) {
    by.push_back({{"name", c.obstacle}, {"count", c.count}, {"first_t", c.first_t}});
  }
  j["contacts_by_obstacle"] = by;
  j["min_clearance"] = e.min_clearance;
  j["min_clearance_at"] = {{"t", e.min_clearance_at.t},
                           {"robot", vec_json(e.min_clearance_at.robot_point)},
                           {"obstacle", vec_json(e.min_clearance_at.obstacle_point)},
                           {"name", e.min_clearance_at.obstacle}};
  j["required_clearance"] = e.required_clearance;
  j["allowed_tracking_error"] = e.allowed_tracking_error;
  j["max_step_displacement"] = e.max_step_displacement;
  j["continuity_bound"] = e.continuity_bound;
  j["substepped_steps"] = e.substepped_steps;
  j["max_tracking_error"] = e.max_tracking_error;
  j["rms_tracking_error"] = e.rms_tracking_error;
  j["reached_goal"] = e.reached_goal;
  j["final_pose"] = pose_json(e.final_pose);
  j["goal_position_error"] = e.goal_position_error;
  j["goal_angle_error"] = e.goal_angle_error;
  if (!e.notes.empty()) j["notes"] = e.notes;
  return j;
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

render::RenderOptions render_options(const Scenario& s, const VisualOutputs& v) {
  render::RenderOptions o;
  o.width = v.width > 0 ? v.width : static_cast<int>(param_number(s.render, "width", 1280));
  o.height = v.height > 0 ? v.height : static_cast<int>(param_number(s.render, "height", 720));
  o.names = param_bool(s.render, "names", true);
  return o;
}

}  // namespace detail

bool render_plan_still(const Scenario& s, const Plan& plan, const VisualOutputs& v, std::ostream& err) {
  if (v.still.empty()) return true;
  try {
    render::Renderer renderer(detail::render_options(s, v));
    render::FrameLayers layers = detail::plan_layers(s, plan);
    layers.overlay_lines = render::overlay_lines(
        {s.name, planner_label(plan), std::nullopt, plan.min_clearance, std::string(to_string(plan.status))});
    render::write_png(v.still, renderer.render(render::still_frame(layers, {})));
    return true;
  } catch (const std::exception& e) {
    err << "freeway: still image not written: " << e.what() << "\n";
    return false;
  }
}

namespace {

/// Frames, video and still of an executed run. Problems are reported and skipped.
void render_run(const Scenario& s, const Plan& plan, const sim::Execution& e, const VisualOutputs& v,
                std::ostream& err) {
  if (v.frames_dir.empty() && v.video.empty() && v.still.empty()) return;
  std::optional<render::Renderer> renderer;
  try {
    renderer.emplace(detail::render_options(s, v));
  } catch (const std::exception& ex) {
    err << "freeway: no images written: " << ex.what() << "\n";
    return;
  }
  const render::FrameLayers base = detail::plan_layers(s, plan);
  std::vector<Pose> poses;
  for (const auto& t : e.trajectory) poses.push_back(t.pose);

  if (!v.still.empty()) {
    render::FrameLayers layers = base;
    layers.clearance_witness = std::make_pair(e.min_clearance_at.robot_point, e.min_clearance_at.obstacle_point);
    layers.clearance = e.min_clearance;
    if (e.first_contact) layers.contacts.push_back(e.first_contact->point);
    layers.overlay_lines = render::overlay_lines({s.name, planner_label(plan), e.sim_time, e.min_clearance, e.verdict});
    try {
      render::write_png(v.still, renderer->render(render::still_frame(layers, poses)));
    } catch (const std::exception& ex) {
      err << "freeway: still image not written: " << ex.what() << "\n";
    }
  }
  if (v.frames_dir.empty() && v.video.empty()) return;
  if (!v.frames_dir.empty()) std::filesystem::create_directories(v.frames_dir);
  std::optional<render::VideoWriter> video;
  if (!v.video.empty()) {
    try {
      render::VideoOptions vo;
      vo.fps = v.fps;
      video.emplace(v.video, renderer->width(), renderer->height(), vo);
    } catch (const std::exception& ex) {
      err << "freeway: no video written: " << ex.what() << "\n";
    }
  }
  if (!video && v.frames_dir.empty()) return;
  const auto schedule = render::frame_schedule(e.trajectory.size(), e.dt, v.fps);
  render::Image image;
  std::size_t written = 0;
  for (const render::FrameSample& fs : schedule) {
    const bool want_png = !v.frames_dir.empty() && fs.frame % std::max(1, v.every) == 0;
    if (!video && !want_png) continue;
    const auto& sample = e.trajectory[fs.sample];
    render::FrameLayers layers = base;
    layers.trail.assign(poses.begin(), poses.begin() + fs.sample + 1);
    layers.robot_pose = sample.pose;
    layers.clearance_witness = detail::witness_at(s, sample.pose);
    layers.clearance = sample.clearance;
    if (e.first_contact && e.first_contact->t <= fs.time) {
      layers.contacts.push_back(e.first_contact->point);
    }
    const bool last = fs.frame + 1 == schedule.size();
    layers.overlay_lines = render::overlay_lines(
        {s.name, planner_label(plan), fs.time, sample.clearance, last ? e.verdict : std::string("running")});
    renderer->render_into(layers, image);
    if (want_png) {
      try {
        render::write_png(render::frame_path(v.frames_dir, written++), image);
      } catch (const std::exception& ex) {
        err << "freeway: frame not written: " << ex.what() << "\n";
      }
    }
    if (video) {
      try {
        video->write(image);
      } catch (const std::exception& ex) {
        err << "freeway: video stopped: " << ex.what() << "\n";
        video.reset();
      }
    }
  }
  if (video) {
    try {
      video->close();
    } catch (const std::exception& ex) {
      err << "freeway: video not finished: " << ex.what() << "\n";
    }
  }
}

}  // namespace

int run(const RunCommand& cmd, std::ostream& out, std::ostream& err) {
  Scenario s;
  Plan plan;
  try {
    s = scenarios::load_scenario(cmd.scenario_path);
    if (!cmd.plan_path.empty()) plan = scenarios::load_plan(cmd.plan_path);
  } catch (const scenarios::InputError& e) {
    for (const auto& issue : e.issues()) err << issue.to_string() << "\n";
    return exit_bad_input;
  }
  if (cmd.plan_path.empty()) {
    ParamMap overrides = cmd.overrides;
    const bool visuals = !cmd.visuals.still.empty() || !cmd.visuals.video.empty() || !cmd.visuals.frames_dir.empty();
    std::string error;
    auto planned = detail::make_plan(s, cmd.method, overrides, visuals, error);
    if (!planned) {
      err << cmd.scenario_path << ": " << error << "\n";
      return exit_bad_input;
    }
    plan = std::move(*planned);
  }

  json record;
  record["format"] = "freeway/run@1";
  record["scenario"] = s.name;
  record["plan"] = scenarios::plan_to_json(plan);
  int code = exit_negative;
  if (!plan.found()) {
    record["sim"] = nullptr;
    record["verdict"] = "fail";
    record["reasons"] = json::array({"no plan: " + std::string(to_string(plan.status))});
  } else {
    try {
      sim::SimOptions options = sim::SimOptions::from_params(s.sim, s);
      sim::Execution e = sim::execute(s, plan, options);
      record["sim"] = detail::execution_json(e);
      record["verdict"] = e.verdict;
      record["reasons"] = e.reasons;
      code = e.pass ? exit_ok : exit_negative;
      if (!cmd.trajectory_csv.empty() && !write_trajectory_csv(cmd.trajectory_csv, e, err)) {
        code = exit_bad_input;
      }
      render_run(s, plan, e, cmd.visuals, err);
    } catch (const std::invalid_argument& ex) {
      err << cmd.scenario_path << ": cannot execute: " << ex.what() << "\n";
      return exit_bad_input;
    }
  }
  const std::string text = record.dump(2) + "\n";
  if (cmd.output.empty()) {
    out << text;
  } else if (!detail::write_file(cmd.output, text, err)) {
    return exit_bad_input;
  }
  err << s.name << ": " << record["verdict"].get<std::string>();
  for (const auto& r : record["reasons"]) err << "; " << r.get<std::string>();
  err << "\n";
  return code;
}

int check(const std::string& scenario_path, const std::string& plan_path, std::ostream& out, std::ostream& err) {
  Scenario s;
  Plan plan;
  try {
    s = scenarios::load_scenario(scenario_path);
    plan = scenarios::load_plan(plan_path);
  } catch (const scenarios::InputError& e) {
    for (const auto& issue : e.issues()) err << issue.to_string() << "\n";
    return exit_bad_input;
  }
  if (plan.waypoints.empty()) {
    err << plan_path << ": the plan has no waypoints to check (status " << to_string(plan.status) << ")\n";
    return exit_negative;
  }
  MotionCheck c = check_motion(s, plan.waypoints, plan.motions);
  // A plan that touches an obstacle exactly overlaps it by rounding (~1e-15 m) once its
  // waypoints are doubles: such grazes count as touching, which is allowed.
  constexpr double graze = 1e-9;
  const bool free = c.collision_free || c.penetration <= graze;
  json j;
  j["format"] = "freeway/check@1";
  j["scenario"] = s.name;
  j["collision_free"] = free;
  j["graze_tolerance"] = graze;
  j["min_clearance"] = std::isfinite(c.min_clearance) ? json(c.min_clearance) : json(nullptr);
  j["exact"] = c.exact;
  j["segment"] = c.segment;
  j["robot_point"] = vec_json(c.robot_point);
  j["obstacle_point"] = vec_json(c.obstacle_point);
  j["obstacle"] = c.obstacle;
  j["penetration"] = c.penetration;
  if (c.collision_segment) {
    j["collision"] = {{"segment", *c.collision_segment}, {"obstacle", c.collision_obstacle}};
  }
  if (plan.min_clearance) {
    j["planner_min_clearance"] = *plan.min_clearance;
    j["agrees"] = std::abs(*plan.min_clearance - c.min_clearance) <= 1e-6;
  }
  out << j.dump(2) << "\n";
  if (!free) {
    err << s.name << ": collision on segment " << c.collision_segment.value_or(0) << " with \"" << c.collision_obstacle
        << "\" (penetration " << c.penetration << " m)\n";
  }
  return free ? exit_ok : exit_negative;
}

}  // namespace freeway::harness
