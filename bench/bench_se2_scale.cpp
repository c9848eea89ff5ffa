// SE(2) at map size: the cso planner with rotation on (the default) against rotation off
// on ../shared/data/movingai/AR0011SR.map as a scenario (0.5 m a cell, 737 obstacles,
// margin 0.05), and against the earlier whole-world search (window off, every reached
// slice joined at once) as the baseline, all in one program. Cases: the bundled
// triangle robot on a .scen query that needs no turn, the same query to a goal a quarter
// turn round, and a 4 m x 0.2 m bar to that goal; and a long route that needs no turn,
// 16room_000.map's .scen query 1767 (668 m through 16 rooms at 1 m a cell, the triangle
// robot of scenarios/sweeps/maps.json), without the whole-world search. Mode
// window-own-bound is the window with every slice node's A* bound from a sweep of its
// own (plan_se2_own_node_bounds), the baseline of the bound derived from the
// lower-bound roadmap's nodes. Every run is one plan from scratch: the planner's caches
// are emptied before each (by planning another world, untimed).
//   ./build/bench/bench_se2_scale                          all (about two minutes)
//   ./build/bench/bench_se2_scale --benchmark_filter=window  without the slow baseline
// Counters: plan_ms (wall), plan_cpu_ms, length_m, rotations, nodes; the table printed
// at the end gives rotation on / rotation off per case, wall clock and CPU time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <variant>

#include "bench_support.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

using freeway::bench::movingai_dir;

struct Case {
  const char* name;
  const char* robot;  ///< JSON polygon; null: the long route on 16room_000
  double goal_theta;
};
const Case kCases[] = {
    {"no-turn", "[[-0.3, -0.2], [0.3, -0.2], [0.0, 0.3]]", 0.0},
    {"quarter-turn", "[[-0.3, -0.2], [0.3, -0.2], [0.0, 0.3]]", M_PI / 2},
    {"bar-quarter-turn", "[[-2, -0.1], [2, -0.1], [2, 0.1], [-2, 0.1]]", M_PI / 2},
    {"16room-long-route", nullptr, 0.0},
};

/// AR0011SR between the cell centres of .scen line 101, or the long route.
fw::Scenario map_case(const Case& c) {
  const std::filesystem::path map = movingai_dir() / (c.robot ? "AR0011SR.map" : "16room_000.map");
  if (!std::filesystem::exists(map.string() + ".scen")) {
    std::fprintf(stderr, "MovingAI data not found in %s (set FREEWAY_MOVINGAI_DIR)\n", movingai_dir().c_str());
    std::exit(2);
  }
  if (!c.robot) {
    const fw::ParamMap params{{"map", map.string()},
                              {"cell", 1.0},
                              {"robot", std::string("triangle")},
                              {"robot_size", 0.36},
                              {"query", 1767.0}};
    fw::Scenario s = fw::scenarios::generate("movingai", params, 1).scenario;
    s.planner["margin"] = 0.05;
    return s;
  }
  const fw::scenarios::MovingAIQuery q = fw::scenarios::read_movingai_scen(map.string() + ".scen").at(100);
  const double sx = q.sx, sy = q.sy, gx = q.gx, gy = q.gy;
  std::ostringstream json;
  json.precision(17);
  json << R"({"format": "freeway/scenario@1", "name": "ar0011sr-)" << c.name << R"(", "bounds": [0, 0, 256, 256],)"
       << R"( "robot": {"polygon": )" << c.robot << "},"
       << R"( "map": {"movingai": ")" << map.string() << R"(", "cell": 0.5}, "obstacles": [],)"
       << R"( "start": [)" << (sx + 0.5) * 0.5 << ", " << (sy + 0.5) * 0.5 << R"(, 0], "goal": [)" << (gx + 0.5) * 0.5
       << ", " << (gy + 0.5) * 0.5 << ", " << c.goal_theta << R"(], "planner": {"margin": 0.05}})";
  return fw::scenarios::parse_scenario(json.str(), "ar0011sr.json", ".");
}

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

enum class Mode { rotation_off, window, own_bound, whole_world };
const char* label(Mode m) {
  switch (m) {
    case Mode::rotation_off:
      return "rotation-off";
    case Mode::window:
      return "window";
    case Mode::own_bound:
      return "window-own-bound";
    case Mode::whole_world:
      return "whole-world";
  }
  return "";
}

std::map<std::string, std::map<std::string, double>>& mean_ms() {
  static std::map<std::string, std::map<std::string, double>> m;
  return m;
}

void BM_Se2Map(benchmark::State& state, Case c, Mode mode) {
  const fw::Scenario s = map_case(c);
  const fw::Scenario other = fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/figure1-triangle.json");
  const fp::PlannerInfo* info = fp::find_planner("cso");
  const fw::ParamMap options = fp::resolve_options(*info, s.planner, {{"rotation", mode != Mode::rotation_off}});
  fp::Se2Options whole;
  whole.margin = 0.05;
  whole.window = false;
  fp::Se2ExtraPoints eager;
  eager.eager_graph = true;
  // The window's options as the registry resolves them, for the baseline's bound.
  fp::Se2Options window;
  window.margin = std::get<double>(options.at("margin"));
  window.theta_slices = static_cast<std::size_t>(std::get<double>(options.at("theta_slices")));
  window.rotation_weight = std::get<double>(options.at("rotation_weight"));
  double ms_sum = 0, cpu_sum = 0;
  int runs = 0;
  fw::Plan p;
  for (auto _ : state) {
    state.PauseTiming();  // empty the caches
    benchmark::DoNotOptimize(info->make()->plan(other, fp::resolve_options(*info, other.planner, {})));
    benchmark::DoNotOptimize(
        info->make()->plan(other, fp::resolve_options(*info, other.planner, {{"rotation", false}})));
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = process_cpu_ms();
    p = mode == Mode::whole_world ? fp::plan_se2(s, whole, eager)
        : mode == Mode::own_bound ? fp::plan_se2_own_node_bounds(s, window)
                                  : info->make()->plan(s, options);
    cpu_sum += process_cpu_ms() - cpu0;
    ms_sum += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++runs;
  }
  int rotations = 0;
  for (fw::Motion m : p.motions) rotations += m == fw::Motion::rotate;
  state.counters["plan_ms"] = ms_sum / runs;
  state.counters["plan_cpu_ms"] = cpu_sum / runs;
  state.counters["length_m"] = p.found() ? p.length : 0.0;
  state.counters["rotations"] = rotations;
  state.counters["nodes"] = static_cast<double>(p.stats.nodes);
  state.counters["found"] = p.found() ? 1 : 0;
  mean_ms()[c.name][label(mode)] = ms_sum / runs;
  mean_ms()[c.name][std::string(label(mode)) + " cpu"] = cpu_sum / runs;
}

const bool registered = [] {
  for (const Case& c : kCases) {
    for (Mode m : {Mode::rotation_off, Mode::window, Mode::own_bound, Mode::whole_world}) {
      if (!c.robot && m == Mode::whole_world) continue;
      benchmark::RegisterBenchmark((std::string("Se2Map/") + c.name + "/" + label(m)).c_str(), BM_Se2Map, c, m)
          ->Iterations(m == Mode::whole_world || !c.robot ? 1 : 3)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  return true;
}();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\n%-18s %14s %14s %17s %14s %10s %10s %10s\n", "case", "rotation-off", "window", "window-own-bound",
              "whole-world", "on/off", "cpu on/off", "own/now");
  for (const auto& entry : mean_ms()) {  // not a structured binding: clang 15 cannot capture one
    const std::string& name = entry.first;
    const auto& m = entry.second;
    auto get = [&](const char* k) { return m.count(k) ? m.at(k) : NAN; };
    std::printf("%-18s %11.1f ms %11.1f ms %14.1f ms %11.1f ms %9.2fx %9.2fx %9.2fx\n", name.c_str(),
                get("rotation-off"), get("window"), get("window-own-bound"), get("whole-world"),
                get("window") / get("rotation-off"), get("window cpu") / get("rotation-off cpu"),
                get("window-own-bound") / get("window"));
  }
  return 0;
}
