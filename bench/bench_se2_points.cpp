// Where the cso planner's SE(2) search rotates: the sources of rotation points compared
// on the piano mover narrowed step by step (corridor width 1.4 m down to 1.1 m, the same
// 2.0 x 0.4 m robot and margin 0.05 m) at K = 16, 32 and 64 slices, and on every bundled
// scenario at K = 32. Counters: found (1/0), length_m, and for the bundled set the number
// found. Every plan found is checked with check_motion (sound = 1 when all pass).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/scenarios/load.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

struct Source {
  const char* name;
  fp::Se2Options options;
  fp::Se2ExtraPoints extra;
};

std::vector<Source> sources() {
  fp::Se2Options cspace;            // the default: the Voronoi diagram of every slice's free space
  fp::Se2Options without = cspace;  // roadmap nodes pushed off and the workspace diagram only
  without.cspace_gvd = false;
  const fp::Se2ExtraPoints pushed{{0.125, 0.25, 0.5}, false};
  const fp::Se2ExtraPoints workspace{{}, true};
  const fp::Se2ExtraPoints both{{0.125, 0.25, 0.5}, true};
  return {{"cspace-gvd", cspace, {}},
          {"cspace-gvd+pushed", cspace, pushed},
          {"cspace-gvd+workspace-gvd", cspace, workspace},
          {"pushed+workspace-gvd", without, both}};
}

/// The bundled piano mover with its corridor `width` metres wide.
fw::Scenario piano(double width) {
  fw::Scenario s = fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/piano-mover.json");
  s.obstacles = {{"below-corridor", fw::rectangle(0, 0, 10, 1), {}},
                 {"inner-block", fw::rectangle(0, 1 + width, 9 - width, 9 - width), {}},
                 {"right-of-corridor", fw::rectangle(9, 1, 1, 9), {}}};
  s.start = {2.5, 1 + width / 2, 0};
  s.goal = {9 - width / 2, 8.0, M_PI / 2};
  fw::finalize(s);
  return s;
}

bool sound(const fw::Scenario& s, const fw::Plan& p) {
  const fw::MotionCheck c = fw::check_motion(s, p.waypoints, p.motions);
  return (c.collision_free || c.penetration <= 1e-9) && c.min_clearance >= p.margin - 1e-9;
}

void BM_PianoWidth(benchmark::State& state, Source source, double width, std::size_t K) {
  const fw::Scenario s = piano(width);
  fp::Se2Options o = source.options;
  o.margin = 0.05;
  o.theta_slices = K;
  fw::Plan p;
  for (auto _ : state) {
    p = fp::plan_se2(s, o, source.extra);
    state.PauseTiming();
    fp::plan_se2(piano(width + 0.001), o, source.extra);  // another world: the next run starts cold
    state.ResumeTiming();
  }
  state.counters["found"] = p.found();
  state.counters["length_m"] = p.length;
  state.counters["sound"] = !p.found() || sound(s, p);
}

void BM_Bundled(benchmark::State& state, Source source) {
  std::vector<fw::Scenario> all;
  for (const auto& e : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    if (e.path().extension() == ".json" && e.path().filename().string().find("schema") == std::string::npos) {
      all.push_back(fw::scenarios::load_scenario(e.path().string()));
    }
  }
  int found = 0, ok = 1;
  for (auto _ : state) {
    found = 0;
    for (const fw::Scenario& s : all) {
      fp::Se2Options o = source.options;
      o.margin = fw::param_number(s.planner, "margin", 0.0);
      o.rotation_weight = fw::param_number(s.planner, "rotation_weight", -1.0);
      const fw::Plan p = fp::plan_se2(s, o, source.extra);
      found += p.found();
      if (p.found() && !sound(s, p)) ok = 0;
    }
  }
  state.counters["found"] = found;
  state.counters["sound"] = ok;
}

const bool registered = [] {
  for (const Source& src : sources()) {
    for (double width : {1.4, 1.3, 1.25, 1.2, 1.15, 1.1}) {
      for (std::size_t K : {16, 32, 64}) {
        const std::string name = std::string("BM_PianoWidth/") + src.name + "/" + std::to_string(width).substr(0, 4) +
                                 "m/K" + std::to_string(K);
        benchmark::RegisterBenchmark(name.c_str(), BM_PianoWidth, src, width, K)
            ->Iterations(1)
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime();
      }
    }
    benchmark::RegisterBenchmark((std::string("BM_Bundled/") + src.name + "/K32").c_str(), BM_Bundled, src)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime();
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
