// Box2D execution: the same world and controller stepped raw (no validation) and with
// every per-step check (contacts, exact clearance through the broadphase, continuity,
// tracking), on a generated 200-obstacle field, for a ~20 s run at 120 Hz. Also the
// world build alone and the exact motion check of the same plan. Prints the validated
// step rate as a fraction of the raw one at the end (target: >= 50%).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "freeway/core/motion_check.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/sim/execute.hpp"
#include "freeway/sim/world.hpp"

using namespace freeway;

namespace {

/// A 60 x 30 m world with 200 random convex obstacles (3 to 8 vertices, radius 0.4 to
/// 0.8 m), one per 3 m cell, and a 0.5 m square robot. The lanes between cell rows and
/// columns (x or y a multiple of 3) stay at least 0.4 m from every obstacle.
Scenario field_200() {
  Scenario s;
  s.name = "bench-field-200";
  s.bounds = {{0, 0}, {60, 30}};
  s.robot.polygon = rectangle(-0.25, -0.25, 0.5, 0.5);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), radius(0.4, 0.8), phase(0.0, 2 * std::numbers::pi);
  std::uniform_int_distribution<int> sides(3, 8);
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 20; ++i) {
      const Vec2 c{1.5 + 3 * i + jitter(rng), 1.5 + 3 * j + jitter(rng)};
      const double r = radius(rng), ph = phase(rng);
      const int n = sides(rng);
      Polygon p;
      for (int k = 0; k < n; ++k) {
        const double t = ph + 2 * std::numbers::pi * k / n;
        p.vertices.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
      }
      char name[32];
      std::snprintf(name, sizeof name, "o%d-%d", j, i);
      s.obstacles.push_back({name, p, {}});
    }
  }
  s.start = {3, 3, 0};
  s.goal = {21, 6, std::numbers::pi / 2};
  finalize(s);
  return s;
}

/// 18 m along a lane, a quarter turn at a lane crossing, 3 m up the next lane: about
/// 20 s of reference with the default limits for this robot.
Plan lane_plan(const Scenario& s) {
  Plan p;
  p.scenario = s.name;
  p.method = "hand";
  p.status = PlanStatus::found;
  p.waypoints = {{3, 3, 0}, {21, 3, 0}, {21, 3, std::numbers::pi / 2}, {21, 6, std::numbers::pi / 2}};
  p.motions = {Motion::translate, Motion::rotate, Motion::translate};
  p.margin = 0.1;
  return p;
}

const Scenario& scenario() {
  static const Scenario s = field_200();
  return s;
}

void run(benchmark::State& state, bool validate) {
  const Scenario& s = scenario();
  const Plan plan = lane_plan(s);
  sim::SimOptions o = sim::SimOptions::from_params(s.sim, s);
  o.validate = validate;
  std::size_t steps = 0;
  sim::Execution last;
  for (auto _ : state) {
    last = sim::execute(s, plan, o);
    steps += last.steps;
    benchmark::DoNotOptimize(last.final_pose);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["sim_s"] = last.sim_time;
  if (validate) {
    state.counters["min_clearance_m"] = last.min_clearance;
    state.counters["pass"] = last.pass ? 1 : 0;
  }
}

void BM_ExecuteRaw(benchmark::State& state) {
  run(state, false);
}
void BM_ExecuteValidated(benchmark::State& state) {
  run(state, true);
}

void BM_BuildWorld(benchmark::State& state) {
  const Scenario& s = scenario();
  for (auto _ : state) {
    sim::World w(s);
    benchmark::DoNotOptimize(w.static_fixture_count());
  }
}

void BM_MotionCheck(benchmark::State& state) {
  const Scenario& s = scenario();
  const Plan plan = lane_plan(s);
  MotionCheck m;
  for (auto _ : state) {
    m = check_motion(s, plan.waypoints, plan.motions);
    benchmark::DoNotOptimize(m);
  }
  state.counters["min_clearance_m"] = m.min_clearance;
}

BENCHMARK(BM_ExecuteRaw)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExecuteValidated)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildWorld)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MotionCheck)->Unit(benchmark::kMicrosecond);

/// The console output, plus the step rates kept for the closing comparison.
class Recorder : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> rate;
  std::map<std::string, double> cpu_ms;
  std::map<std::string, double> sim_s;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // Single runs, or the median when repeated.
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const std::string& name = r.run_name.function_name;
      const auto it = r.counters.find("steps_per_s");
      if (it != r.counters.end()) rate[name] = it->second.value;
      if (const auto t = r.counters.find("sim_s"); t != r.counters.end()) sim_s[name] = t->second.value;
      cpu_ms[name] = r.GetAdjustedCPUTime();
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Recorder rec;
  benchmark::RunSpecifiedBenchmarks(&rec);
  benchmark::Shutdown();
  const auto raw = rec.rate.find("BM_ExecuteRaw"), val = rec.rate.find("BM_ExecuteValidated");
  if (raw != rec.rate.end() && val != rec.rate.end() && raw->second > 0) {
    std::printf(
        "\n%zu obstacles: raw %.0f steps/s, validated %.0f steps/s: validated = %.0f%% of raw (target >= 50%%)\n",
        scenario().obstacles.size(), raw->second, val->second, 100.0 * val->second / raw->second);
    std::printf("validated %.1f s run at 120 Hz: %.2f ms CPU (target <= 50 ms)\n", rec.sim_s["BM_ExecuteValidated"],
                rec.cpu_ms["BM_ExecuteValidated"]);
  }
  return 0;
}
