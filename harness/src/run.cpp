#include "freeway/harness/run.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <utility>

#include "external.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/moving_check.hpp"
#include "freeway/harness/commands.hpp"
#include "freeway/harness/run_record.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "freeway/sim/execute.hpp"
#include "harness_detail.hpp"

namespace freeway::harness {

using nlohmann::json;

namespace {

using detail::vec_json;

bool write_trajectory_csv(const std::string& path, const sim::Execution& e, std::ostream& err) {
  std::ofstream f(path);
  if (!f) {
    err << "freeway: cannot write " << path << "\n";
    return false;
  }
  const char* sep = "";
  for (const char* c : detail::kTrajectoryColumns) f << std::exchange(sep, ",") << c;
  f << '\n' << std::setprecision(10);
  for (const auto& s : e.trajectory) {
    f << s.t << ',' << s.pose.x << ',' << s.pose.y << ',' << s.pose.theta << ',' << s.clearance << ',' << s.contacts
      << '\n';
  }
  return static_cast<bool>(f);
}

/// Frames, video and still of an executed run. Problems are reported and skipped.
void render_run(const Scenario& s, const Plan& plan, const sim::Execution& e, const VisualOutputs& v,
                std::ostream& err) {
  detail::draw_pictures(s, plan, &e, detail::planner_label(plan), v,
                        [&](detail::PictureProblem kind, const std::string& what) {
                          using detail::PictureProblem;
                          switch (kind) {
                            case PictureProblem::renderer:
                              err << "freeway: no images written: ";
                              break;
                            case PictureProblem::still:
                              err << "freeway: still image not written: ";
                              break;
                            case PictureProblem::video_open:
                              err << "freeway: no video written: ";
                              break;
                            case PictureProblem::video:
                              err << "freeway: video stopped: ";
                              break;
                            case PictureProblem::video_close:
                              err << "freeway: video not finished: ";
                              break;
                            case PictureProblem::frame:
                              err << "freeway: frame not written: ";
                              break;
                          }
                          err << what << "\n";
                        });
}

}  // namespace

namespace detail {

RunResult execute_run(const Scenario& s, const Plan& plan) {
  RunResult result;
  RunRecord& record = result.record;
  record.run.scenario = s.name;
  record.plan = PlanRecord::of(plan);
  result.code = exit_negative;
  if (!plan.found()) {
    record.verdict = "fail";
    record.reasons = {"no plan: " + std::string(to_string(plan.status))};
    return result;
  }
  sim::SimOptions options = sim::SimOptions::from_params(s.sim, s);
  sim::Execution e = sim::execute(s, plan, options);
  record.sim = SimRecord::of(e);
  record.verdict = e.verdict;
  record.reasons = e.reasons;
  result.code = e.pass ? exit_ok : exit_negative;
  if (external_method(plan.method)) {
    if (const auto collision = external_collision(s, plan)) {
      record.verdict = "fail";
      record.reasons.push_back(*collision);
      result.code = exit_negative;
    }
  }
  result.execution = std::move(e);
  return result;
}

std::string run_text(const RunRecord& record) {
  return json(record).dump(2) + "\n";
}

nlohmann::json trajectory_json(const sim::Execution& e) {
  json rows = json::array();
  for (const auto& s : e.trajectory) {
    rows.push_back({s.t, s.pose.x, s.pose.y, s.pose.theta, s.clearance, s.contacts});
  }
  return {{"columns", kTrajectoryColumns}, {"rows", std::move(rows)}};
}

}  // namespace detail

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
    bool external_failure = false;
    auto planned = detail::make_plan(s, cmd.method, overrides, visuals, error, &external_failure);
    if (!planned) {
      err << cmd.scenario_path << ": " << (external_failure ? "error: " : "") << error << "\n";
      return external_failure ? exit_negative : exit_bad_input;
    }
    plan = std::move(*planned);
  }

  detail::RunResult result;
  try {
    result = detail::execute_run(s, plan);
    if (result.execution) {
      if (!cmd.trajectory_csv.empty() && !write_trajectory_csv(cmd.trajectory_csv, *result.execution, err)) {
        result.code = exit_bad_input;
      }
      render_run(s, plan, *result.execution, cmd.visuals, err);
    }
  } catch (const std::invalid_argument& ex) {
    err << cmd.scenario_path << ": cannot execute: " << ex.what() << "\n";
    return exit_bad_input;
  }
  const RunRecord& record = result.record;
  const int code = result.code;
  const std::string text = detail::run_text(record);
  if (cmd.output.empty()) {
    out << text;
  } else if (!detail::write_file(cmd.output, text, err)) {
    return exit_bad_input;
  }
  err << s.name << ": " << record.verdict;
  for (const auto& r : record.reasons) err << "; " << r;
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
  // In a moving world a timed plan is checked in space-time: the static obstacles and the
  // bounds as ever, each moving obstacle over each interval. An untimed plan has no times to
  // place the moving obstacles by: it is checked against the obstacles at t = 0.
  const bool moving = s.has_moving_obstacles();
  if (plan.timed() && plan.times.size() != plan.waypoints.size()) {
    err << plan_path << ": /times: expected " << plan.waypoints.size() << " times (one per waypoint), got "
        << plan.times.size() << "\n";
    return exit_bad_input;
  }
  const Scenario world = !moving ? s : plan.timed() ? without_moving_obstacles(s) : frozen_at(s, 0.0);
  MotionCheck c = check_motion(world, plan.waypoints, plan.motions);
  // Grazes (rounding overlaps of a touching plan) count as touching, which is allowed.
  constexpr double graze = detail::kGrazeTolerance;
  bool free = c.collision_free || c.penetration <= graze;
  std::optional<TimedMotionCheck> timed;
  std::optional<ScheduleCheck> schedule;
  if (plan.timed()) {
    schedule = check_schedule(plan.waypoints, plan.times, motion_limits(s.sim, s.robot));
    try {
      if (moving) timed = check_timed_motion(s, plan.waypoints, plan.times);
    } catch (const std::invalid_argument& e) {
      err << plan_path << ": /times: cannot check this schedule: " << e.what() << "\n";
      return exit_bad_input;
    }
  }
  std::vector<std::string> warnings;
  if (moving && !plan.timed()) {
    std::string names;
    for (const Obstacle& o : s.obstacles) {
      if (o.moves()) names += (names.empty() ? "\"" : ", \"") + o.name + "\"";
    }
    warnings.push_back("the plan is untimed: checked against the obstacles at t = 0 only, not against the motion of " +
                       names);
  }
  // The closest approach over static and moving obstacles.
  if (timed) {
    for (const ClosestApproach& a : timed->closest) {
      if (a.distance < c.min_clearance) {
        c.min_clearance = a.distance;
        c.exact = a.exact;
        c.segment = a.segment;
        c.robot_point = a.robot_point;
        c.obstacle_point = a.obstacle_point;
        c.obstacle = a.obstacle;
      }
    }
    if (!timed->collision_free && timed->penetration > graze) free = false;
  }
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
  j["penetration"] = timed ? std::max(c.penetration, timed->penetration) : c.penetration;
  if (c.collision_segment) {
    j["collision"] = {{"segment", *c.collision_segment}, {"obstacle", c.collision_obstacle}};
  }
  if (plan.min_clearance) {
    j["planner_min_clearance"] = *plan.min_clearance;
    j["agrees"] = std::abs(*plan.min_clearance - c.min_clearance) <= 1e-6;
  }
  if (moving || plan.timed()) j["timed"] = plan.timed();
  if (schedule) {
    const MotionLimits limits = motion_limits(s.sim, s.robot);
    j["schedule"] = {{"within_limits", schedule->within_limits},
                     {"arrival_time", plan.times.back()},
                     {"max_speed", schedule->max_speed},
                     {"max_turn_rate", schedule->max_turn_rate},
                     {"speed_limit", limits.max_speed},
                     {"turn_rate_limit", limits.max_turn_rate},
                     {"first_violation", schedule->first_violation ? json(*schedule->first_violation) : json(nullptr)}};
  }
  if (timed) {
    json closest = json::array();
    for (const ClosestApproach& a : timed->closest) {
      closest.push_back({{"name", a.obstacle},
                         {"distance", std::isfinite(a.distance) ? json(a.distance) : json(nullptr)},
                         {"time", a.time},
                         {"exact", a.exact},
                         {"segment", a.segment},
                         {"pose", detail::pose_json(a.robot)},
                         {"robot_point", vec_json(a.robot_point)},
                         {"obstacle_point", vec_json(a.obstacle_point)}});
    }
    j["moving"] = std::move(closest);
    json contacts = json::array();
    for (const Contact& k : timed->contacts) {
      if (k.penetration <= graze) continue;
      contacts.push_back({{"obstacle", k.obstacle},
                          {"time", k.time},
                          {"pose", detail::pose_json(k.robot)},
                          {"segment", k.segment},
                          {"penetration", k.penetration}});
    }
    j["first_contact"] = contacts.empty() ? json(nullptr) : contacts.front();
    j["contacts"] = std::move(contacts);
  }
  if (!warnings.empty()) j["warnings"] = warnings;
  out << j.dump(2) << "\n";
  for (const std::string& w : warnings) err << s.name << ": warning: " << w << "\n";
  if (!c.collision_free && c.penetration > graze) {
    err << s.name << ": collision on segment " << c.collision_segment.value_or(0) << " with \"" << c.collision_obstacle
        << "\" (penetration " << c.penetration << " m)\n";
  }
  if (timed && j["first_contact"].is_object()) {
    const json& k = j["first_contact"];
    err << s.name << ": contact with moving obstacle \"" << k["obstacle"].get<std::string>()
        << "\" at t = " << k["time"].get<double>() << " s on segment " << k["segment"].get<std::size_t>()
        << " (penetration " << k["penetration"].get<double>() << " m)\n";
  }
  if (schedule && !schedule->within_limits) {
    err << s.name << ": the schedule is beyond the robot's limits from segment " << *schedule->first_violation
        << " (max speed " << schedule->max_speed << " m/s, max turn rate " << schedule->max_turn_rate << " rad/s)\n";
  }
  const bool ok = free && (!schedule || schedule->within_limits);
  return ok ? exit_ok : exit_negative;
}

}  // namespace freeway::harness
