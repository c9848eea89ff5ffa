// SE(2) planning: freeway's cso planner with rotation against OMPL's RRT* and PRM* (1 s
// budget each; RRT-Connect and BIT* at 1 s for reference) on the bundled scenarios that
// need turning: the goal orientation differs from the start's, or translation alone
// finds no path. One cost for all: translation + w * rotation, w the robot's radius (or
// the scenario's planner.rotation_weight). `cso-slices` is the cso planner without its
// shortcut pass (translations and rotations in place only: the baseline, in the same
// run); `cso` turns while it moves where that is shorter (translate_rotate motions).
// `bar-corner-margin0` is bar-corner at margin 0 for every planner (the margin of the
// issue's figures: RRT* 12.45, freeway 12.51).
//   ./build/bench/bench_se2                              all (about a minute)
//   ./build/bench/bench_se2 --benchmark_filter=piano     one scenario
// Every run is one plan from scratch: the cso planner's process-wide preprocessing cache
// is emptied before each run (by planning another world, untimed); `cso-warm` repeats the
// same request so the cache is reused. OMPL runs use seeds 1..N (N = iterations). Times
// are wall clock (the OMPL budgets are wall clock) and process CPU time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

constexpr int kRuns = 5;

struct Method {
  std::string label;    ///< benchmark name part
  std::string planner;  ///< registry name
  fw::ParamMap overrides;
  bool evict = false;        ///< empty the planner's cache before each run
  bool slices_only = false;  ///< cso's SE(2) planner without the shortcut pass (plan_se2 itself)
};

/// The cso planner's SE(2) request for resolved options, as the cso planner makes it.
fp::Se2Options se2_options(const fw::ParamMap& o) {
  fp::Se2Options se2;
  se2.margin = std::max(0.0, fw::param_number(o, "margin", 0.0));
  se2.theta_slices = static_cast<std::size_t>(std::max(1.0, fw::param_number(o, "theta_slices", 32.0)));
  se2.rotation_weight = fw::param_number(o, "rotation_weight", -1.0);
  return se2;
}

struct Outcome {
  int runs = 0, found = 0, sound = 0;
  double length_sum = 0.0, ms_sum = 0.0, cpu_ms_sum = 0.0;
  std::string last_status, last_message;
  double mean_length() const { return found ? length_sum / found : NAN; }
  double mean_ms() const { return runs ? ms_sum / runs : NAN; }
  double mean_cpu_ms() const { return runs ? cpu_ms_sum / runs : NAN; }
};

std::map<std::string, std::map<std::string, Outcome>>& outcomes() {
  static std::map<std::string, std::map<std::string, Outcome>> o;
  return o;
}

/// ms of CPU time used by the whole process (PRM* checks for solutions in a second thread).
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

bool declares(const fp::PlannerInfo& info, const std::string& name) {
  for (const fp::ParamSpec& p : info.params) {
    if (p.name == name) return true;
  }
  return false;
}

fw::Scenario bundled(const std::string& name) {
  return fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json");
}

/// Bundled scenarios whose goal turns the robot, or that translation alone cannot solve.
std::vector<std::string> turning_scenarios() {
  std::vector<std::string> names;
  const fp::PlannerInfo* cso = fp::find_planner("cso");
  for (const auto& e : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    const std::string file = e.path().filename().string();
    if (e.path().extension() != ".json" || file.find("schema") != std::string::npos) continue;
    const fw::Scenario s = fw::scenarios::load_scenario(e.path().string());
    if (s.expect.status.value_or("found") != "found") continue;
    bool turning = std::remainder(s.goal.theta - s.start.theta, 2.0 * M_PI) != 0.0;
    if (!turning && cso) {
      fw::ParamMap translation_only;
      if (declares(*cso, "rotation")) translation_only["rotation"] = false;
      const fw::Plan p = cso->make()->plan(s, fp::resolve_options(*cso, s.planner, translation_only));
      turning = p.status == fw::PlanStatus::no_path;
    }
    if (turning) names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// A bundled scenario run with every planner's margin set (the benchmark's name for it).
struct MarginCase {
  const char* label;
  const char* scenario;
  double margin;
};
constexpr MarginCase kMarginCases[] = {{"bar-corner-margin0", "bar-corner", 0.0}};

/// scenario: the benchmark's name for the case; file: the bundled scenario; margin: every
/// planner's margin (NaN: the scenario's).
void BM_SE2(benchmark::State& state, std::string scenario, std::string file, double margin, Method method) {
  const fw::Scenario s = bundled(file);
  const fw::Scenario other = bundled("figure1-triangle");
  const fp::PlannerInfo* info = fp::find_planner(method.planner);
  Outcome& out = outcomes()[scenario][method.label];
  out = Outcome{};
  double rotation_weight = s.robot.radius();
  for (auto _ : state) {
    fw::ParamMap overrides = method.overrides;
    if (!std::isnan(margin)) overrides["margin"] = margin;
    if (declares(*info, "seed")) overrides["seed"] = static_cast<double>(out.runs + 1);
    const fw::ParamMap options = fp::resolve_options(*info, s.planner, overrides);
    if (const auto it = options.find("rotation_weight"); it != options.end()) {
      if (const double* w = std::get_if<double>(&it->second); w && *w >= 0.0) rotation_weight = *w;
    }
    if (method.evict) {
      state.PauseTiming();
      benchmark::DoNotOptimize(info->make()->plan(other, fp::resolve_options(*info, other.planner, {})));
      state.ResumeTiming();
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_ms();
    fp::Se2Options slices = se2_options(options);
    slices.shortcut = false;
    const fw::Plan p = method.slices_only ? fp::plan_se2(s, slices) : info->make()->plan(s, options);
    const double cpu_ms = process_cpu_ms() - cpu0;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    ++out.runs;
    out.ms_sum += ms;
    out.cpu_ms_sum += cpu_ms;
    out.last_status = std::string(fw::to_string(p.status));
    out.last_message = p.message;
    if (p.found()) {
      ++out.found;
      out.length_sum += p.length;
      const fw::MotionCheck c = fw::check_motion(s, p.waypoints, p.motions);
      if (c.collision_free || c.penetration <= 1e-9) ++out.sound;
    }
    state.ResumeTiming();
  }
  state.counters["success"] = out.runs ? static_cast<double>(out.found) / out.runs : 0.0;
  state.counters["length_m"] = out.found ? out.mean_length() : 0.0;
  state.counters["plan_ms"] = out.mean_ms();
  state.counters["plan_cpu_ms"] = out.mean_cpu_ms();
  state.counters["sound"] = out.found ? static_cast<double>(out.sound) / out.found : 0.0;
  state.counters["w"] = rotation_weight;
  state.SetLabel(out.last_status + (out.last_message.empty() ? "" : ": " + out.last_message.substr(0, 60)));
}

std::vector<Method> methods() {
  std::vector<Method> m;
  if (const fp::PlannerInfo* cso = fp::find_planner("cso")) {
    fw::ParamMap o;
    if (declares(*cso, "rotation")) o["rotation"] = true;
    m.push_back({"cso-slices", "cso", o, true, true});
    m.push_back({"cso", "cso", o, true});
    m.push_back({"cso-warm", "cso", o, false});
  }
  for (const char* name : {"ompl-rrtstar", "ompl-prmstar", "ompl-rrtconnect", "ompl-bitstar"}) {
    if (fp::find_planner(name)) m.push_back({name, name, {{"time_limit", 1.0}}, false});
  }
  return m;
}

void print_summary() {
  std::printf("\nSE(2) target: cso's cost no more than the better of RRT*'s and BIT*'s 1 s results, in <= 100 ms\n");
  for (const auto& entry : outcomes()) {  // not a structured binding: clang 15 cannot capture one
    const std::string& scenario = entry.first;
    const auto& by_method = entry.second;
    auto get = [&](const char* label) {
      const auto it = by_method.find(label);
      return it == by_method.end() ? nullptr : &it->second;
    };
    const Outcome* c = get("cso");
    const Outcome* base = get("cso-slices");
    const Outcome* rrt = get("ompl-rrtstar");
    const Outcome* bit = get("ompl-bitstar");
    if (!c || !rrt || !bit) continue;
    if (c->found < c->runs) {
      std::printf("  %-16s cso %s (%s): target not met\n", scenario.c_str(), c->last_status.c_str(),
                  c->last_message.c_str());
      continue;
    }
    double best = INFINITY;
    if (rrt->found) best = std::min(best, rrt->mean_length());
    if (bit->found) best = std::min(best, bit->mean_length());
    const bool cheaper = c->mean_length() <= best + 1e-9;
    const bool fast = c->mean_ms() <= 100.0;
    std::printf(
        "  %-16s cso %.4f (slices only %.4f) vs RRT* %.4f, BIT* %.4f: %+.4f m; time %.1f ms (CPU %.1f), slices "
        "only %.1f ms: %s\n",
        scenario.c_str(), c->mean_length(), base ? base->mean_length() : NAN, rrt->mean_length(), bit->mean_length(),
        c->mean_length() - best, c->mean_ms(), c->mean_cpu_ms(), base ? base->mean_ms() : NAN,
        cheaper && fast ? "met" : "not met");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<MarginCase> cases;
  const std::vector<std::string> names = turning_scenarios();
  for (const std::string& scenario : names) cases.push_back({scenario.c_str(), scenario.c_str(), NAN});
  for (const MarginCase& c : kMarginCases) cases.push_back(c);
  for (const MarginCase& c : cases) {
    for (const Method& m : methods()) {
      benchmark::RegisterBenchmark((std::string("BM_SE2/") + c.label + "/" + m.label).c_str(), BM_SE2, c.label,
                                   c.scenario, c.margin, m)
          ->Iterations(kRuns)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MeasureProcessCPUTime();
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
