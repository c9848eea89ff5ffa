#include "freeway/harness/run.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <utility>

#include "external.hpp"
#include "freeway/core/motion_check.hpp"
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
  MotionCheck c = check_motion(s, plan.waypoints, plan.motions);
  // Grazes (rounding overlaps of a touching plan) count as touching, which is allowed.
  constexpr double graze = detail::kGrazeTolerance;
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
