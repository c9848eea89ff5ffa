// freeway: the command line over the harness, planners and scenario files.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "freeway/core/options.hpp"
#include "freeway/harness/commands.hpp"
#include "freeway/harness/movingai.hpp"
#include "freeway/harness/plugins.hpp"
#include "freeway/harness/report.hpp"
#include "freeway/harness/run.hpp"
#include "freeway/harness/serve.hpp"
#include "freeway/harness/slurm.hpp"
#include "freeway/harness/sweep.hpp"

namespace {

using freeway::ParamMap;

/// Command-line flags generated from the option table, one per option of a block the table
/// allows as a flag (`--` + name with '_' -> '-'). Values are read as text and checked by
/// the table's check, so a flag and the scenario file accept and reject the same values
/// with the same reason. Only flags the user gave become overrides, so scenario defaults
/// and declared defaults apply otherwise.
struct OptionFlags {
  struct Flag {
    const freeway::opts::OptionSpec* spec = nullptr;
    std::string text;      ///< the value as given
    bool present = false;  ///< for a boolean that defaults to false: the flag alone means true
    CLI::Option* opt = nullptr;
  };
  std::vector<Flag> flags;

  static bool presence_flag(const freeway::opts::OptionSpec& o) {
    return o.kind == freeway::opts::Kind::boolean && o.default_value && *o.default_value == freeway::ParamValue{false};
  }

  static std::string help(const freeway::opts::OptionSpec& o) {
    using freeway::opts::Kind;
    std::string h = o.doc;
    if (!o.unit.empty()) h += " (" + o.unit + ")";
    std::string what = o.kind == Kind::boolean ? (presence_flag(o) ? "" : "on|off") : std::string(json_type(o.kind));
    if (o.kind == Kind::choice) {
      what.clear();
      for (const std::string& c : o.choices) what += (what.empty() ? "" : "|") + c;
    }
    const std::string range = range_text(o);
    if (!range.empty()) what += " " + range;
    const std::string def = default_words(o);
    if (!def.empty()) what += (what.empty() ? "" : "; ") + std::string("default ") + def;
    std::string methods;
    for (const std::string& m : o.methods) methods += (methods.empty() ? "" : ", ") + m;
    return h + " [" + what + (methods.empty() ? "" : "; " + methods) + "]";
  }

  /// Adds the flags of `block`'s options, those `keep` accepts (all when empty).
  void add(CLI::App* app, freeway::opts::Block block, const std::vector<std::string>& keep = {}) {
    using namespace freeway::opts;
    const std::vector<const OptionSpec*> specs = block_options(block);
    flags.reserve(specs.size());  // CLI11 keeps references into the flags
    for (const OptionSpec* o : specs) {
      if (!o->allowed(as_flag)) continue;
      if (!keep.empty() && std::find(keep.begin(), keep.end(), o->name) == keep.end()) continue;
      Flag& f = flags.emplace_back();
      f.spec = o;
      f.opt = presence_flag(*o) ? app->add_flag(o->flag(), f.present, help(*o))
                                : app->add_option(o->flag(), f.text, help(*o));
    }
  }

  /// The overrides the user gave, each checked; on a bad value, "option --flag: reason".
  std::optional<ParamMap> overrides(std::string& error) const {
    ParamMap m;
    for (const Flag& f : flags) {
      if (!*f.opt) continue;
      freeway::ParamValue v = true;
      if (!presence_flag(*f.spec)) {
        const bool boolean = f.spec->kind == freeway::opts::Kind::boolean;
        if (boolean && (f.text == "on" || f.text == "off")) {
          v = f.text == "on";
        } else {
          v = freeway::opts::parse_text(f.text);
        }
      }
      const std::string reason = freeway::opts::check_option(*f.spec, v);
      if (!reason.empty()) {
        error = "option " + f.spec->flag() + ": " + reason;
        return std::nullopt;
      }
      m[f.spec->name] = std::move(v);
    }
    return m;
  }
};

/// The planner flags shared by `plan` and `run`, and --method, the planner.
struct PlannerFlags : OptionFlags {
  std::string method;
  CLI::Option* method_opt = nullptr;

  void add(CLI::App* app) {
    method_opt = app->add_option("--method", method, "Planner (see `freeway methods`; default cso)");
    OptionFlags::add(app, freeway::opts::Block::planner);
  }
  std::optional<std::string> chosen_method() const {
    return *method_opt ? std::optional<std::string>(method) : std::nullopt;
  }
};

/// The picture flags of `plan` (a still's size) and `run` (also the video's rate and the
/// frames kept), from the render options; applied to the command's visual outputs.
struct RenderFlags : OptionFlags {
  void add(CLI::App* app, bool still_only) {
    if (still_only) {
      OptionFlags::add(app, freeway::opts::Block::render, {"width", "height"});
    } else {
      OptionFlags::add(app, freeway::opts::Block::render);
    }
  }
  bool apply(freeway::harness::VisualOutputs& v, std::string& error) const {
    const std::optional<ParamMap> m = overrides(error);
    if (!m) return false;
    for (const auto& [name, value] : *m) {
      const double* x = std::get_if<double>(&value);
      if (name == "width")
        v.width = static_cast<int>(*x);
      else if (name == "height")
        v.height = static_cast<int>(*x);
      else if (name == "fps")
        v.fps = *x;
      else if (name == "every")
        v.every = static_cast<int>(*x);
      else
        v.render[name] = value;
    }
    return true;
  }
};

/// `plan|run ... --command PROGRAM [ARG ...]`: the rest of the line is the exec planner's
/// argument vector (its arguments may look like flags). It becomes the one value
/// `--command=["PROGRAM", "ARG", ...]` (JSON text, the option's form everywhere), which the
/// flag generated from the option table then reads and checks like any other.
std::vector<std::string> command_rest(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  const auto subcommand = std::find_if(args.begin() + std::min<std::ptrdiff_t>(1, argc), args.end(),
                                       [](const std::string& a) { return a == "plan" || a == "run"; });
  const auto at = std::find(subcommand, args.end(), std::string("--command"));
  if (subcommand == args.end() || at == args.end() || at + 1 == args.end()) return args;
  nlohmann::json vector = nlohmann::json::array();
  for (auto it = at + 1; it != args.end(); ++it) vector.push_back(*it);
  args.erase(at, args.end());
  args.push_back("--command=" + vector.dump());
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace freeway;
  std::vector<std::string> args = command_rest(argc, argv);
  std::vector<char*> arg_pointers;
  for (std::string& a : args) arg_pointers.push_back(a.data());
  argc = static_cast<int>(arg_pointers.size());
  arg_pointers.push_back(nullptr);
  argv = arg_pointers.data();
  CLI::App app{"freeway: plan paths for polygon robots in 2D worlds and verify them in Box2D"};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "Print the version and exit");
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "Load a planner plugin (a shared library built against freeway::plugin) before the command; may be "
                 "repeated")
      ->type_name("FILE");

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
  RenderFlags plan_render;
  plan_render.add(plan, true);

  harness::RunCommand run_cmd;
  PlannerFlags run_flags;
  auto* run = app.add_subcommand("run", "Plan (or take --plan) and execute in Box2D; print the run JSON");
  run->add_option("scenario", run_cmd.scenario_path, "Scenario JSON file")->required();
  run_flags.add(run);
  run->add_option("--plan", run_cmd.plan_path, "Execute this plan JSON instead of planning");
  run->add_option("-o,--output", run_cmd.output, "Write the run JSON here instead of stdout");
  run->add_option("--trajectory", run_cmd.trajectory_csv, "Write t,x,y,theta,clearance,contacts per step");
  run->add_option("--frames", run_cmd.visuals.frames_dir, "Write PNG frames into this folder");
  run->add_option("--video", run_cmd.visuals.video, "Write an mp4 video (needs ffmpeg)");
  run->add_option("--still", run_cmd.visuals.still, "Write a PNG of the whole run");
  RenderFlags run_render;
  run_render.add(run, false);

  std::string check_scenario, check_plan;
  auto* check = app.add_subcommand("check", "Exact continuous collision check of a plan, no physics");
  check->add_option("scenario", check_scenario, "Scenario JSON file")->required();
  check->add_option("plan", check_plan, "Plan JSON file")->required();

  auto* methods = app.add_subcommand("methods", "List the planners and their parameters");

  auto* schema = app.add_subcommand("schema", "Print the scenario JSON Schema generated from the option table");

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

  harness::SlurmCommand slurm_cmd;
  std::string slurm_status_dir, slurm_resubmit_dir;
  auto* slurm = app.add_subcommand(
      "slurm", "Run a sweep on a Slurm cluster: a job array of shards, then a merge job (see docs/sweeps.md)");
  auto* slurm_sweep = slurm->add_option("sweep", slurm_cmd.sweep_path, "Sweep JSON file (freeway/sweep@1)");
  auto* slurm_out = slurm->add_option("--out", slurm_cmd.out_dir,
                                      "Folder for the scripts, the shards, the merged results, the reports");
  auto* slurm_tasks =
      slurm->add_option("--tasks", slurm_cmd.tasks, "Array tasks, one shard each")->check(CLI::PositiveNumber);
  auto* slurm_partition = slurm->add_option("--partition", slurm_cmd.options.partition, "sbatch --partition");
  auto* slurm_time = slurm->add_option("--time", slurm_cmd.options.time, "sbatch --time of each job (e.g. 02:00:00)");
  auto* slurm_cpus = slurm
                         ->add_option("--cpus-per-task", slurm_cmd.options.cpus_per_task,
                                      "sbatch --cpus-per-task, and the workers of each shard (default 1)")
                         ->check(CLI::PositiveNumber);
  auto* slurm_mem = slurm->add_option("--mem", slurm_cmd.options.mem, "sbatch --mem of each job (e.g. 4G)");
  auto* slurm_arg = slurm
                        ->add_option("--sbatch-arg", slurm_cmd.options.sbatch_args,
                                     "One more sbatch argument for both jobs, as --sbatch-arg=--account=A (repeatable)")
                        ->allow_extra_args(false);
  auto* slurm_dry =
      slurm->add_flag("--dry-run", slurm_cmd.dry_run, "Write the scripts, print the sbatch commands, submit nothing");
  auto* slurm_status =
      slurm->add_option("--status", slurm_status_dir, "Show the progress of the sweep submitted into this folder");
  auto* slurm_resubmit = slurm->add_option("--resubmit", slurm_resubmit_dir,
                                           "Submit the unfinished array tasks of this folder again, then the merge");

  std::string report_dir;
  auto* report = app.add_subcommand("report", "Rebuild the reports of a sweep folder from its results.jsonl");
  report->add_option("dir", report_dir, "Sweep folder")->required();

  harness::ServeCommand serve_cmd;
  auto* serve = app.add_subcommand(
      "serve", "Serve the interactive page (editor, live planning, Box2D replay, sweep browser) and its JSON API");
  serve->add_option("paths", serve_cmd.paths, "Scenario JSON files to open and sweep output folders to browse");
  serve->add_option("--host", serve_cmd.host, "Address to listen on (default 127.0.0.1: this machine only)");
  serve->add_option("--port", serve_cmd.port, "Port (default 8080; 0: a free one)")->check(CLI::Range(0, 65535));
  serve->add_option("--jobs", serve_cmd.jobs, "Plan, run and picture requests served at once; more answer 503")
      ->check(CLI::PositiveNumber);
  serve
      ->add_option("--time-limit", serve_cmd.time_limit,
                   "Seconds of planning for a request that sets no shorter time_limit (default 10)")
      ->check(CLI::PositiveNumber);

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
  for (const std::string& file : plugins) {
    const std::string error = harness::load_plugin(file);
    if (!error.empty()) {
      std::cerr << "freeway: --plugin " << error << "\n";
      return harness::exit_bad_input;
    }
  }
  if (*validate) return harness::validate(validate_files, std::cout, std::cerr);
  if (*plan || *run) {
    const PlannerFlags& flags = *plan ? plan_flags : run_flags;
    std::string error;
    const std::optional<ParamMap> overrides = flags.overrides(error);
    const bool visuals_ok =
        overrides && (*plan ? plan_render.apply(plan_cmd.visuals, error) : run_render.apply(run_cmd.visuals, error));
    if (!visuals_ok) {
      std::cerr << "freeway " << (*plan ? "plan" : "run") << ": " << error << "\n";
      return harness::exit_bad_input;
    }
    if (*plan) {
      plan_cmd.method = flags.chosen_method();
      plan_cmd.overrides = *overrides;
      return harness::plan(plan_cmd, std::cout, std::cerr);
    }
    run_cmd.method = flags.chosen_method();
    run_cmd.overrides = *overrides;
    return harness::run(run_cmd, std::cout, std::cerr);
  }
  if (*check) return harness::check(check_scenario, check_plan, std::cout, std::cerr);
  if (*methods) return harness::list_methods(std::cout);
  if (*schema) return harness::print_schema(std::cout);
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
  if (*slurm) {
    const std::vector<CLI::Option*> submit_only = {slurm_sweep, slurm_out,  slurm_tasks, slurm_partition,
                                                   slurm_time,  slurm_cpus, slurm_mem,   slurm_arg};
    const bool submit_given =
        std::any_of(submit_only.begin(), submit_only.end(), [](CLI::Option* o) { return o->count() > 0; });
    if (*slurm_status || *slurm_resubmit) {
      if (submit_given || (*slurm_status && *slurm_resubmit) || (*slurm_status && *slurm_dry)) {
        std::cerr << "freeway slurm: --status DIR and --resubmit DIR [--dry-run] take no other option\n";
        return harness::exit_bad_input;
      }
      if (*slurm_status) return harness::slurm_status(slurm_status_dir, std::cout, std::cerr);
      return harness::slurm_resubmit(slurm_resubmit_dir, slurm_cmd.dry_run, std::cout, std::cerr);
    }
    if (!*slurm_sweep || !*slurm_out || !*slurm_tasks) {
      std::cerr << "freeway slurm: give SWEEP.json --out DIR --tasks N (or --status DIR, or --resubmit DIR)\n";
      return harness::exit_bad_input;
    }
    return harness::slurm_submit(slurm_cmd, std::cout, std::cerr);
  }
  if (*report) return harness::report(report_dir, std::cout, std::cerr);
  if (*serve) return harness::serve(serve_cmd, std::cout, std::cerr);
  std::cout << app.help();
  return harness::exit_bad_input;
}
