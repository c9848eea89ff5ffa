// One run of a sweep: planned, executed, checked against the scenario's expectations,
// pictured, and recorded.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <mutex>
#include <sstream>

#include "external.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/sim/execute.hpp"
#include "harness_detail.hpp"
#include "sweep_detail.hpp"

namespace freeway::harness {

namespace fs = std::filesystem;
using detail::Clock;
using detail::ms_since;
using scenarios::PictureMode;
using scenarios::SweepPlanner;
using scenarios::SweepScenario;
using scenarios::SweepSpec;

namespace {

/// The fields every record has, whatever happened to the run.
RunRecord base_record(const SweepSpec& spec, const SweepRun& run) {
  const SweepScenario& sc = spec.scenarios[run.scenario];
  const SweepPlanner& pe = spec.planners[run.planner];
  const Scenario& s = sc.scenario;
  RunRecord r;
  r.sweep = true;
  r.run.index = run.index;
  r.run.id = run.id;
  r.run.scenario = s.name;
  r.run.family = sc.family;
  r.run.origin = sc.origin;
  r.run.planner = pe.label;
  r.run.method = pe.method;
  r.run.options = pe.options;
  r.run.seed = run.seed;
  r.run.repeat = run.repeat;
  r.world.obstacles = s.obstacles.size();
  r.world.obstacle_vertices = sc.obstacle_vertices;
  r.world.robot_vertices = s.robot.polygon.size();
  r.world.robot_radius = s.robot.radius();
  r.world.moving_obstacles = static_cast<std::size_t>(
      std::count_if(s.obstacles.begin(), s.obstacles.end(), [](const Obstacle& o) { return o.moves(); }));
  return r;
}

/// The scenario's expectations for this method, checked against the record.
ExpectationCheck check_expectations(const Scenario& s, const std::string& method, const RunRecord& rec) {
  const Expectation& e = s.expect.for_method(method);
  ExpectationCheck out;
  out.met = true;
  if (!e.status && !e.length && !e.min_clearance && !e.verdict && !e.arrival_time) return out;
  out.checked = true;
  auto fail = [&](const std::string& why) {
    out.met = false;
    out.failures.push_back(why);
  };
  const std::string status = rec.plan ? rec.plan->status : rec.status;
  if (e.status && status != *e.status) fail("status " + status + ", expected " + *e.status);
  if (e.length && rec.plan && status == "found") {
    const double length = rec.plan->length.value_or(0.0);
    if (std::fabs(length - *e.length) > e.tol) {
      std::ostringstream m;
      m << std::setprecision(10) << "length " << length << ", expected " << *e.length << " +- " << e.tol;
      fail(m.str());
    }
  }
  if (e.arrival_time && rec.plan && status == "found") {
    std::ostringstream m;
    m << std::setprecision(10);
    if (!rec.plan->arrival_time) {
      m << "untimed plan, expected arrival at " << *e.arrival_time << " s";
      fail(m.str());
    } else if (std::fabs(*rec.plan->arrival_time - *e.arrival_time) > e.tol) {
      m << "arrival at " << *rec.plan->arrival_time << " s, expected " << *e.arrival_time << " +- " << e.tol;
      fail(m.str());
    }
  }
  if (e.min_clearance && rec.plan && rec.plan->min_clearance) {
    const double c = *rec.plan->min_clearance;
    if (c < *e.min_clearance - 1e-9) {
      std::ostringstream m;
      m << std::setprecision(10) << "planned clearance " << c << ", expected at least " << *e.min_clearance;
      fail(m.str());
    }
  }
  if (e.verdict && rec.verdict != *e.verdict) fail("verdict " + rec.verdict + ", expected " + *e.verdict);
  return out;
}

bool sampled_for_video(const std::string& id, double fraction) {
  if (!(fraction > 0)) return false;
  const std::uint64_t v = std::stoull(id, nullptr, 16);
  return static_cast<double>(v >> 11) * 0x1.0p-53 < fraction;
}

/// Renderers are used by one thread at a time (runs in worker threads share this lock).
std::mutex& render_mutex() {
  static std::mutex m;
  return m;
}

/// The still and video of an executed run; problems are collected, a failed video removed.
void picture_execution(const Scenario& s, const Plan& plan, const sim::Execution& e, const std::string& label,
                       const RunPictures& pics, const std::string& still, const std::string& video,
                       std::vector<std::string>& problems) {
  VisualOutputs v;
  v.still = still;
  v.video = e.trajectory.empty() ? std::string() : video;
  v.fps = pics.fps;
  v.width = pics.width;
  v.height = pics.height;
  bool video_failed = false;
  detail::draw_pictures(s, plan, &e, label, v, [&](detail::PictureProblem kind, const std::string& what) {
    switch (kind) {
      case detail::PictureProblem::renderer:
        problems.push_back("no pictures: " + what);
        break;
      case detail::PictureProblem::still:
        problems.push_back("still not written: " + what);
        break;
      case detail::PictureProblem::video_open:
      case detail::PictureProblem::video:
      case detail::PictureProblem::video_close:
      case detail::PictureProblem::frame:
        problems.push_back("video not written: " + what);
        video_failed = true;
        break;
    }
  });
  if (video_failed) {
    std::error_code ec;
    fs::remove(video, ec);
  }
}

}  // namespace

namespace detail {

RunRecord failed_record(const SweepSpec& spec, const SweepRun& run, const std::string& status,
                        const std::string& message, double total_ms) {
  RunRecord r = base_record(spec, run);
  r.status = status;
  r.message = message;
  r.reasons = {status + ": " + message};
  r.expect = ExpectationCheck{};
  r.timings.plan_ms.reset();
  r.timings.sim_ms.reset();
  r.timings.render_ms = 0.0;
  r.timings.total_ms = total_ms;
  return r;
}

}  // namespace detail

RunRecord run_one(const SweepSpec& spec, const SweepRun& run, const RunPictures& pics) {
  const auto t0 = Clock::now();
  const SweepScenario& sc = spec.scenarios[run.scenario];
  const SweepPlanner& pe = spec.planners[run.planner];
  const Scenario& s = sc.scenario;
  RunRecord rec = base_record(spec, run);

  ParamMap overrides = pe.options;
  bool draws_geometry = false;  // whether a second request would add the planner's geometry
  detail::register_planners();
  if (const planner::PlannerInfo* info = planner::find_planner(pe.method)) {
    for (const auto& p : info->params) {
      if (p.name == "seed" && !overrides.count("seed")) overrides["seed"] = static_cast<double>(run.seed);
      if (p.name == "geometry") draws_geometry = true;
    }
  }
  std::optional<Plan> plan;
  std::string error;
  try {
    plan = detail::make_plan(s, pe.method, overrides, false, error);
  } catch (const std::exception& e) {
    plan.reset();
    error = std::string("the planner threw: ") + e.what();
  }
  const double plan_ms = ms_since(t0);
  std::optional<double> sim_ms;
  std::optional<sim::Execution> execution;
  if (!plan) {
    rec.status = "error";
    rec.message = error;
    rec.reasons = {"error: " + error};
  } else {
    rec.plan = PlanRecord::of(*plan);
    if (!plan->found()) {
      rec.reasons = {"no plan: " + std::string(to_string(plan->status))};
    } else {
      const auto t1 = Clock::now();
      try {
        ParamMap params = s.sim;
        for (const auto& [k, v] : spec.sim) params[k] = v;
        if (!spec.sim.count("disturbance_seed")) params["disturbance_seed"] = static_cast<double>(run.seed);
        const sim::SimOptions options = sim::SimOptions::from_params(params, s);
        execution = sim::execute(s, *plan, options);
        rec.sim = SimRecord::of(*execution);
        rec.verdict = execution->verdict;
        rec.reasons = execution->reasons;
        if (detail::external_method(pe.method)) {
          if (const auto collision = detail::external_collision(s, *plan)) {
            rec.verdict = "fail";
            rec.reasons.push_back(*collision);
          }
        }
      } catch (const std::exception& e) {
        rec.status = "error";
        rec.message = std::string("cannot execute: ") + e.what();
        rec.reasons = {"error: cannot execute: " + std::string(e.what())};
      }
      sim_ms = ms_since(t1);
    }
  }
  rec.expect = check_expectations(s, pe.method, rec);

  // Pictures.
  const auto t2 = Clock::now();
  const bool failed = rec.verdict != "pass";
  auto wanted = [&](PictureMode m) { return m == PictureMode::all || (m == PictureMode::failures && failed); };
  const bool want_still = !pics.out_dir.empty() && wanted(pics.stills);
  const bool want_video =
      !pics.out_dir.empty() && execution && (wanted(pics.video) || sampled_for_video(run.id, pics.video_sample));
  if (want_still || want_video) {
    std::lock_guard<std::mutex> lock(render_mutex());
    std::vector<std::string> problems;
    const std::string still_rel = "stills/" + run.id + ".png", video_rel = "videos/" + run.id + ".mp4";
    const std::string still = want_still ? (fs::path(pics.out_dir) / still_rel).string() : "";
    const std::string video = want_video ? (fs::path(pics.out_dir) / video_rel).string() : "";
    std::error_code ec;
    if (want_still) fs::create_directories(fs::path(pics.out_dir) / "stills", ec);
    if (want_video) fs::create_directories(fs::path(pics.out_dir) / "videos", ec);
    // The record's plan has no geometry (it is not part of the result); the pictures
    // show it, from the same deterministic planner asked once more.
    std::optional<Plan> drawn;
    if (plan && !draws_geometry) {
      drawn = plan;  // nothing more to draw: the planner is not asked again
    } else if (plan) {
      std::string ignored;
      try {
        drawn = detail::make_plan(s, pe.method, overrides, true, ignored);
      } catch (const std::exception&) {
        drawn.reset();
      }
      if (!drawn) drawn = plan;
    }
    if (execution) {
      picture_execution(s, *drawn, *execution, pe.label, pics, still, video, problems);
    } else if (want_still) {
      Plan shown = drawn ? *drawn : Plan{};
      if (!drawn) {
        shown.scenario = s.name;
        shown.method = pe.method;
      }
      VisualOutputs v;
      v.still = still;
      v.width = pics.width;
      v.height = pics.height;
      std::ostringstream errs;
      if (!render_plan_still(s, shown, v, errs)) problems.push_back(errs.str());
    }
    if (want_still && fs::exists(still, ec)) rec.pictures.still = still_rel;
    if (want_video && fs::exists(video, ec)) rec.pictures.video = video_rel;
    if (!problems.empty()) rec.pictures.picture_problems = problems;
  }
  const double render_ms = ms_since(t2);
  rec.timings.plan_ms = plan_ms;
  rec.timings.sim_ms = sim_ms;
  rec.timings.render_ms = render_ms;
  rec.timings.total_ms = ms_since(t0);
  return rec;
}

}  // namespace freeway::harness
