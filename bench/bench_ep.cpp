// EP planner benchmarks: the complete EP graph build (union, Voronoi, free-space
// selection, pruning, clearances, arc samples) next to Boost.Polygon's raw Voronoi
// construction on the same integer segments, for 1 000 and 10 000 obstacle segments; and
// the Voronoi input of the MovingAI maps as loaded at 1 m a cell (BM_EpSitesMap), with the
// rings' nesting from Clipper's PolyTree as the baseline (polytree:1).
//   ./build/bench/bench_ep                                   all
//   ./build/bench/bench_ep --benchmark_filter=/10000         the larger input
//   ./build/bench/bench_ep --benchmark_filter=EpSitesMap     the maps
#include <benchmark/benchmark.h>

#include <boost/polygon/voronoi.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/ep/ep.hpp"
#include "freeway/scenarios/generators.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

constexpr double kPi = std::numbers::pi;

/// `segments / 4` randomly turned squares (side 0.8–1.2 m), one per 2 m cell of a square
/// world, none overlapping.
fw::Scenario field(int segments) {
  const int squares = segments / 4;
  const int side = static_cast<int>(std::ceil(std::sqrt(double(squares))));
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  fw::Scenario s;
  s.name = "ep-field";
  s.bounds = {{0, 0}, {2.0 * side, 2.0 * side}};
  for (int i = 0; i < squares; ++i) {
    const fw::Vec2 c{2.0 * (i % side) + 1 + 0.2 * (u(rng) - 0.5), 2.0 * (i / side) + 1 + 0.2 * (u(rng) - 0.5)};
    const double h = 0.4 + 0.2 * u(rng), a = kPi / 2 * u(rng);
    fw::Polygon p;
    for (int k = 0; k < 4; ++k) p.vertices.push_back(c + fw::rotate({h, h}, a + k * kPi / 2));
    s.obstacles.push_back({"square", p, {}});
  }
  s.start = {0.5, 0.5, 0};
  s.goal = {2.0 * side - 0.5, 2.0 * side - 0.5, 0};
  fw::finalize(s);
  return s;
}

fp::EpRegion region_of(const fw::Scenario& s) {
  fp::EpRegion r;
  r.box = s.bounds;
  for (const fw::Obstacle& o : s.obstacles) r.obstacles.push_back(o.polygon);
  return r;
}

void BM_VoronoiRaw(benchmark::State& state) {
  const fp::detail::EpSites sites = fp::detail::ep_sites(region_of(field(static_cast<int>(state.range(0)))));
  for (auto _ : state) {
    boost::polygon::voronoi_diagram<double> vd;
    boost::polygon::voronoi_builder<int> builder;
    for (const auto& q : sites.segments) builder.insert_segment(q[0], q[1], q[2], q[3]);
    builder.construct(&vd);
    benchmark::DoNotOptimize(vd.num_edges());
  }
  state.counters["sites"] = double(sites.segments.size());
}
BENCHMARK(BM_VoronoiRaw)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_EpGraph(benchmark::State& state) {
  const fp::EpRegion region = region_of(field(static_cast<int>(state.range(0))));
  std::size_t samples = 0, edges = 0;
  for (auto _ : state) {
    const fp::EpGraph g(region, {0.0, 1e-3});
    samples = g.samples().size();
    edges = g.edges().size();
    benchmark::DoNotOptimize(samples);
  }
  state.counters["edges"] = double(edges);
  state.counters["samples"] = double(samples);
}
BENCHMARK(BM_EpGraph)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

/// The input step alone: Clipper union with the world, rounding, non-crossing check.
void BM_EpSites(benchmark::State& state) {
  const fp::EpRegion region = region_of(field(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(fp::detail::ep_sites(region).segments.size());
}
BENCHMARK(BM_EpSites)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

/// ep_sites on a MovingAI map's obstacles (map 0 arena, 1 AR0011SR, 2 16room_000), with
/// the rings ordered from Clipper's plain result (polytree 0) or from its PolyTree (1,
/// the baseline: the same sites).
void BM_EpSitesMap(benchmark::State& state) {
  const char* const maps[] = {"arena", "AR0011SR", "16room_000"};
  const std::filesystem::path dir = freeway::bench::movingai_dir();
  const std::filesystem::path path = dir / (std::string(maps[state.range(0)]) + ".map");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("MovingAI data not found in " + dir.string() + " (set FREEWAY_MOVINGAI_DIR)").c_str());
    return;
  }
  const fw::ParamMap params{
      {"map", path.string()}, {"cell", 1.0}, {"robot", std::string("triangle")}, {"robot_size", 0.36}, {"query", 1.0}};
  const fp::EpRegion region = region_of(freeway::scenarios::generate("movingai", params, 1).scenario);
  std::size_t segments = 0;
  for (auto _ : state) segments = fp::detail::ep_sites(region, state.range(1) != 0).segments.size();
  state.counters["obstacles"] = double(region.obstacles.size());
  state.counters["sites"] = double(segments);
}
BENCHMARK(BM_EpSitesMap)
    ->ArgNames({"map", "polytree"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

/// The planner's preprocessing: the graph plus the query indexes (R-trees of obstacle
/// edges, obstacles, graph edges and obstacle pieces).
void BM_EpSpace(benchmark::State& state) {
  const fw::Scenario s = field(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const fp::EpSpace space(s, fp::EpMode::rotate_anywhere, 0.0, 1e-3);
    benchmark::DoNotOptimize(space.graph().edges().size());
  }
}
BENCHMARK(BM_EpSpace)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

/// One corner-to-corner query on the prebuilt space, per objective.
void BM_EpQuery(benchmark::State& state) {
  const fw::Scenario s = field(static_cast<int>(state.range(0)));
  const fp::EpSpace space(s, fp::EpMode::rotate_anywhere, 0.0, 1e-3);
  fp::EpQueryOptions q;
  q.objective = static_cast<fp::EpObjective>(state.range(1));
  for (auto _ : state) {
    const fp::EpQueryResult r = space.query(s.start.position(), s.goal.position(), q);
    if (r.status != fw::PlanStatus::found) state.SkipWithError("no route");
    benchmark::DoNotOptimize(r.path.size());
  }
}
BENCHMARK(BM_EpQuery)->ArgsProduct({{1000, 10000}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
