// freeway: the command line over the harness, planners and scenario files.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "freeway/harness/commands.hpp"
#include "freeway/harness/movingai.hpp"
#include "freeway/harness/report.hpp"
#include "freeway/harness/run.hpp"
#include "freeway/harness/sweep.hpp"

namespace {

using freeway::ParamMap;

/// The planner flags shared by `plan` and `run`; only flags the user gave become
/// overrides, so scenario defaults and declared defaults apply otherwise.
struct PlannerFlags {
  std::string method, search, objective, mode, rotation;
  double margin = 0, clearance_weight = 0, arc_tolerance = 0, resolution = 0, time_limit = 0, rotation_weight = 0;
  int alternatives = 0, theta_slices = 0;
  long long node_budget = 0, seed = 0;
  bool geometry = false;
  CLI::Option *method_opt, *search_opt, *objective_opt, *margin_opt, *cw_opt, *arc_opt, *res_opt, *alt_opt, *geom_opt,
      *mode_opt, *time_opt, *budget_opt, *seed_opt, *rotation_opt, *slices_opt, *rw_opt;

  void add(CLI::App* app) {
    method_opt = app->add_option("--method", method, "Planner (see `freeway methods`; default cso)");
    search_opt = app->add_option("--search", search, "Graph search: astar, dijkstra, bfs, best-first");
    margin_opt = app->add_option("--margin", margin, "Safety margin in metres (>= 0)");
    alt_opt = app->add_option("--alternatives", alternatives, "Up to K further distinct routes");
    objective_opt = app->add_option("--objective", objective, "EP route objective: shortest, max-clearance, weighted");
    cw_opt = app->add_option("--clearance-weight", clearance_weight, "EP weighted objective: lambda");
    arc_opt = app->add_option("--arc-tolerance", arc_tolerance, "EP parabolic arc sampling deviation, metres");
    res_opt = app->add_option("--resolution", resolution, "Grid cell size, metres");
    mode_opt = app->add_option("--mode", mode, "EP mode: rotate-anywhere or fixed (orientation)");
    geom_opt = app->add_flag("--geometry", geometry, "Include C-obstacles and roadmap in the plan");
    time_opt = app->add_option("--time-limit", time_limit, "Seconds before the planner gives up with status timeout");
    budget_opt = app->add_option("--node-budget", node_budget,
                                 "Graph nodes built plus expanded before the planner gives up with status timeout");
    seed_opt = app->add_option("--seed", seed, "Random seed of a sampling planner");
    rotation_opt =
        app->add_option("--rotation", rotation, "CSO: plan with rotations in place (on) or translate only (off)")
            ->check(CLI::IsMember({"on", "off"}));
    slices_opt = app->add_option("--theta-slices", theta_slices, "CSO with rotation: orientations K (default 32)");
    rw_opt = app->add_option("--rotation-weight", rotation_weight,
                             "Metres of cost per radian turned (default: the robot's radius)");
  }
  ParamMap overrides() const {
    ParamMap m;
    if (*search_opt) m["search"] = search;
    if (*margin_opt) m["margin"] = margin;
    if (*alt_opt) m["alternatives"] = static_cast<double>(alternatives);
    if (*objective_opt) m["objective"] = objective;
    if (*cw_opt) m["clearance_weight"] = clearance_weight;
    if (*arc_opt) m["arc_tolerance"] = arc_tolerance;
    if (*res_opt) m["resolution"] = resolution;
    if (*mode_opt) m["mode"] = mode;
    if (*geom_opt) m["geometry"] = geometry;
    if (*time_opt) m["time_limit"] = time_limit;
    if (*budget_opt) m["node_budget"] = static_cast<double>(node_budget);
    if (*seed_opt) m["seed"] = static_cast<double>(seed);
    if (*rotation_opt) m["rotation"] = rotation == "on";
    if (*slices_opt) m["theta_slices"] = static_cast<double>(theta_slices);
    if (*rw_opt) m["rotation_weight"] = rotation_weight;
    return m;
  }
  std::optional<std::string> chosen_method() const {
    return *method_opt ? std::optional<std::string>(method) : std::nullopt;
  }
};

void add_size_flags(CLI::App* app, freeway::harness::VisualOutputs& v) {
  app->add_option("--width", v.width, "Image width, pixels (default 1280)");
  app->add_option("--height", v.height, "Image height, pixels (default 720)");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace freeway;
  CLI::App app{"freeway: plan paths for polygon robots in 2D worlds and verify them in Box2D"};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "Print the version and exit");

  std::vector<std::string> validate_files;
  auto* validate = app.add_subcommand("validate", "Check scenario files and summarise them");
  validate->add_option("scenario", validate_files, "Scenario JSON files")->required();

  harness::PlanCommand plan_cmd;
  PlannerFlags plan_flags;
  auto* plan = app.add_subcommand("plan", "Plan a path for a scenario and print the plan JSON");
  plan->add_option("scenario", plan_cmd.scenario_path, "Scenario JSON file")->required();
  plan_flags.add(plan);
  plan->add_option("-o,--output", plan_cmd.output, "Write the plan JSON here instead of stdout");
  plan->add_option("--still", plan_cmd.visuals.still, "Write a PNG of the plan with every layer");
  add_size_flags(plan, plan_cmd.visuals);

  harness::RunCommand run_cmd;
  PlannerFlags run_flags;
  auto* run = app.add_subcommand("run", "Plan (or take --plan) and execute in Box2D; print the run JSON");
  run->add_option("scenario", run_cmd.scenario_path, "Scenario JSON file")->required();
  run_flags.add(run);
  run->add_option("--plan", run_cmd.plan_path, "Execute this plan JSON instead of planning");
  run->add_option("-o,--output", run_cmd.output, "Write the run JSON here instead of stdout");
  run->add_option("--trajectory", run_cmd.trajectory_csv, "Write t,x,y,theta,clearance,contacts per step");
  run->add_option("--frames", run_cmd.visuals.frames_dir, "Write PNG frames into this folder");
  run->add_option("--every", run_cmd.visuals.every, "Keep every N-th frame as PNG")->check(CLI::PositiveNumber);
  run->add_option("--video", run_cmd.visuals.video, "Write an mp4 video (needs ffmpeg)");
  run->add_option("--fps", run_cmd.visuals.fps, "Video frames per simulated second (default 30)")
      ->check(CLI::PositiveNumber);
  run->add_option("--still", run_cmd.visuals.still, "Write a PNG of the whole run");
  add_size_flags(run, run_cmd.visuals);

  std::string check_scenario, check_plan;
  auto* check = app.add_subcommand("check", "Exact continuous collision check of a plan, no physics");
  check->add_option("scenario", check_scenario, "Scenario JSON file")->required();
  check->add_option("plan", check_plan, "Plan JSON file")->required();

  auto* methods = app.add_subcommand("methods", "List the planners and their parameters");

  harness::MovingAICommand mai_cmd;
  auto* mai = app.add_subcommand("movingai", "Run every query of a MovingAI .scen file against its published optimum");
  mai->add_option("map", mai_cmd.map_path, "MovingAI .map file")->required();
  mai->add_option("scen", mai_cmd.scen_path, "MovingAI .scen file")->required();
  mai->add_option("--method", mai_cmd.method, "grid (cells, octile optimum) or cso (corner points, any-angle)")
      ->check(CLI::IsMember({"grid", "cso"}));
  mai->add_option("--limit", mai_cmd.limit, "Only the first N queries");
  mai->add_option("-o,--output", mai_cmd.output, "Write the CSV here instead of stdout");

  harness::SweepCommand sweep_cmd;
  std::string sweep_shard;
  double sweep_timeout = 0;
  bool sweep_in_process = false;
  auto* sweep =
      app.add_subcommand("sweep", "Run a sweep file: many runs on a worker pool, results and reports in --out");
  sweep->add_option("sweep", sweep_cmd.sweep_path, "Sweep JSON file (freeway/sweep@1)")->required();
  sweep->add_option("--out", sweep_cmd.out_dir, "Folder for results.jsonl and the reports")->required();
  sweep->add_option("--jobs", sweep_cmd.jobs, "Workers (default: the number of cores)")->check(CLI::PositiveNumber);
  sweep->add_flag("--resume", sweep_cmd.resume, "Continue an interrupted sweep: skip the runs already in --out");
  auto* shard_opt = sweep->add_option("--shard", sweep_shard, "Run only the K-th of N shards (K/N, 1-based)");
  auto* timeout_opt =
      sweep->add_option("--timeout", sweep_timeout, "Seconds per run before it is stopped")->check(CLI::PositiveNumber);
  sweep->add_flag("--in-process", sweep_in_process,
                  "Run in worker threads instead of child processes (no crash isolation)");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  auto* merge = app.add_subcommand("merge", "Join the results of sweep shards and write their reports");
  merge->add_option("dirs", merge_dirs, "Sweep folders (shards)")->required();
  merge->add_option("--out", merge_out, "Folder for the merged results and reports")->required();

  std::string report_dir;
  auto* report = app.add_subcommand("report", "Rebuild the reports of a sweep folder from its results.jsonl");
  report->add_option("dir", report_dir, "Sweep folder")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : harness::exit_bad_input;
  }
  if (version) {
    std::cout << "freeway " << FREEWAY_VERSION << "\n";
    return 0;
  }
  if (*validate) return harness::validate(validate_files, std::cout, std::cerr);
  if (*plan) {
    plan_cmd.method = plan_flags.chosen_method();
    plan_cmd.overrides = plan_flags.overrides();
    return harness::plan(plan_cmd, std::cout, std::cerr);
  }
  if (*run) {
    run_cmd.method = run_flags.chosen_method();
    run_cmd.overrides = run_flags.overrides();
    return harness::run(run_cmd, std::cout, std::cerr);
  }
  if (*check) return harness::check(check_scenario, check_plan, std::cout, std::cerr);
  if (*methods) return harness::list_methods(std::cout);
  if (*mai) return harness::movingai(mai_cmd, std::cout, std::cerr);
  if (*sweep) {
    if (*shard_opt) {
      const auto shard = harness::parse_shard(sweep_shard);
      if (!shard) {
        std::cerr << "freeway sweep: --shard expects K/N with 1 <= K <= N, got " << sweep_shard << "\n";
        return harness::exit_bad_input;
      }
      sweep_cmd.shard_index = shard->first;
      sweep_cmd.shard_count = shard->second;
    }
    if (*timeout_opt) sweep_cmd.timeout = sweep_timeout;
    sweep_cmd.isolate = !sweep_in_process;
    sweep_cmd.version = FREEWAY_VERSION;
    return harness::sweep(sweep_cmd, std::cout, std::cerr);
  }
  if (*merge) return harness::merge(merge_dirs, merge_out, std::cout, std::cerr);
  if (*report) return harness::report(report_dir, std::cout, std::cerr);
  std::cout << app.help();
  return harness::exit_bad_input;
}
