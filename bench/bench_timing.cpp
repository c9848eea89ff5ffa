// Planning in time: timing a 30-waypoint path past 20 moving obstacles (path-velocity
// decomposition), the space-time grid A* on a 256 x 256 map with 20 moving obstacles, and
// the static planners on the same worlds as baselines (moving: ignore, the world frozen at
// t = 0). The worlds are built in memory from a fixed seed.
//   ./build/bench/bench_timing                                 all
//   ./build/bench/bench_timing --benchmark_filter=SpaceTime    the space-time grid only
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/scenario.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

/// A keyframed back-and-forth (ping-pong) or round trip (loop) between two offsets.
fw::ObstacleMotion shuttle(std::mt19937& rng, double reach, fw::Vec2 pivot) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), speed(0.5, 2.0);
  fw::ObstacleMotion m;
  const fw::Vec2 d{reach * u(rng), reach * u(rng)};
  const double t = norm(d) / speed(rng);
  m.keyframes = {{0, 0, 0, 0}, {t, d.x, d.y, 0}};
  m.repeat = rng() % 2 ? fw::Repeat::ping_pong : fw::Repeat::loop;
  if (m.repeat == fw::Repeat::loop) m.keyframes.push_back({2.0 * t, 0, 0, 0});
  m.pivot = pivot;
  return m;
}

/// World A: 40 x 40 m, a few static pillars, 20 boxes shuttling across the middle, and a
/// zigzag path of 30 waypoints from (2, 2) to (38, 38) clear of the pillars.
struct TimingWorld {
  fw::Scenario scenario;
  std::vector<fw::Pose> path;
  std::vector<fw::Motion> motions;
};

const TimingWorld& timing_world() {
  static const TimingWorld w = [] {
    TimingWorld t;
    fw::Scenario& s = t.scenario;
    s.name = "bench-timing";
    s.bounds = {{0, 0}, {40, 40}};
    s.robot.polygon = fw::rectangle(-0.3, -0.3, 0.6, 0.6);
    s.start = {2, 2, 0};
    s.goal = {38, 38, 0};
    s.sim["max_speed"] = 1.5;
    for (int i = 0; i < 4; ++i)
      s.obstacles.push_back({"pillar-" + std::to_string(i), fw::rectangle(8.0 + 7.0 * i, 26.0 - 6.0 * i, 2, 2), {}});
    std::mt19937 rng(16);
    std::uniform_real_distribution<double> pos(6.0, 34.0), size(0.4, 1.0);
    for (int i = 0; i < 20; ++i) {
      const fw::Polygon box = fw::rectangle(pos(rng), pos(rng), size(rng), size(rng));
      fw::Obstacle o{"mover-" + std::to_string(i), box, {}};
      o.motion = shuttle(rng, 8.0, fw::centroid(box));
      s.obstacles.push_back(std::move(o));
    }
    fw::finalize(s);
    for (int i = 0; i < 30; ++i) {
      const double f = i / 29.0;
      const double side = i % 2 ? 1.5 : -1.5;
      t.path.push_back({2 + 36 * f - side, 2 + 36 * f + side, 0});
    }
    t.path.front() = s.start;
    t.path.back() = s.goal;
    t.motions.assign(t.path.size() - 1, fw::Motion::translate);
    return t;
  }();
  return w;
}

/// World B: a 256 x 256 m map of 1 m cells with 300 random blocks and 20 boxes shuttling
/// near the diagonal, from (4, 4) to (252, 252).
const fw::Scenario& map_world() {
  static const fw::Scenario w = [] {
    fw::Scenario s;
    s.name = "bench-spacetime";
    s.bounds = {{0, 0}, {256, 256}};
    s.robot.polygon = fw::rectangle(-0.3, -0.3, 0.6, 0.6);
    s.start = {4.5, 4.5, 0};
    s.goal = {251.5, 251.5, 0};
    s.sim["max_speed"] = 2.0;
    std::mt19937 rng(256);
    std::uniform_real_distribution<double> pos(10.0, 240.0), size(1.0, 6.0), off(-20.0, 20.0);
    for (int i = 0; i < 300; ++i) {
      const double x = std::floor(pos(rng)), y = std::floor(pos(rng));
      if (std::abs(x - y) < 8) continue;  // keep the diagonal open
      s.obstacles.push_back({"block-" + std::to_string(i), fw::rectangle(x, y, std::floor(size(rng)), 2), {}});
    }
    for (int i = 0; i < 20; ++i) {
      const double c = 20.0 + 11.0 * i, e = off(rng);
      const fw::Polygon box = fw::rectangle(c + e, c - e, 3, 3);
      fw::Obstacle o{"mover-" + std::to_string(i), box, {}};
      o.motion = shuttle(rng, 12.0, fw::centroid(box));
      s.obstacles.push_back(std::move(o));
    }
    fw::finalize(s);
    return s;
  }();
  return w;
}

fw::Plan plan(const std::string& method, const fw::Scenario& s, const fw::ParamMap& overrides) {
  const fp::PlannerInfo* info = fp::find_planner(method);
  return fp::run_planner(*info, s, fp::resolve_options(*info, s.planner, overrides));
}

void report(benchmark::State& state, const fw::Plan& p) {
  state.counters["found"] = p.found() ? 1 : 0;
  state.counters["arrival_s"] = p.timed() ? p.times.back() : 0.0;
  state.counters["waypoints"] = static_cast<double>(p.waypoints.size());
}

/// The decomposition alone: regions and schedule of the 30-waypoint path.
void BM_TimePath30Waypoints20Movers(benchmark::State& state) {
  const TimingWorld& w = timing_world();
  fp::TimingOptions o;
  o.margin = 0.05;
  o.limits = fw::motion_limits(w.scenario.sim, w.scenario.robot);
  fp::TimingResult r;
  for (auto _ : state) {
    r = fp::time_path(w.scenario, w.path, w.motions, o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["found"] = r.status == fw::PlanStatus::found ? 1 : 0;
  state.counters["arrival_s"] = r.arrival;
  state.counters["regions"] = static_cast<double>(r.regions);
  state.counters["nodes"] = static_cast<double>(r.nodes);
  state.SetLabel(r.message);
}
BENCHMARK(BM_TimePath30Waypoints20Movers)->Unit(benchmark::kMillisecond);

/// cso in world A: baseline (motion ignored) and planned in time.
void BM_CsoWorldA(benchmark::State& state, std::string moving) {
  const fw::Scenario& s = timing_world().scenario;
  fw::Plan p;
  for (auto _ : state) {
    p = plan("cso", s, {{"margin", 0.05}, {"moving", moving}, {"alternatives", 3.0}});
    benchmark::DoNotOptimize(p);
  }
  report(state, p);
}
BENCHMARK_CAPTURE(BM_CsoWorldA, static_baseline, std::string("ignore"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CsoWorldA, planned_in_time, std::string("plan"))->Unit(benchmark::kMillisecond);

/// grid in world B: the static grid (baseline), the grid path timed, the space-time A*.
void BM_GridWorldB(benchmark::State& state, std::string moving, std::string timing) {
  const fw::Scenario& s = map_world();
  fw::Plan p;
  for (auto _ : state) {
    p = plan("grid", s, {{"resolution", 1.0}, {"margin", 0.05}, {"moving", moving}, {"timing", timing}});
    benchmark::DoNotOptimize(p);
  }
  report(state, p);
}
BENCHMARK_CAPTURE(BM_GridWorldB, static_baseline, std::string("ignore"), std::string("decomposition"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GridWorldB, decomposition, std::string("plan"), std::string("decomposition"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GridWorldB, SpaceTime, std::string("plan"), std::string("spacetime"))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
