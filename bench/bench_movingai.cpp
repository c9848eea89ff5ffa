// MovingAI benchmarks for the grid and CSO planners on arena, AR0011SR and 16room_000:
// every query of each map's .scen file, timed one by one, plus the preprocessing.
//   ./build/bench/bench_movingai                                   all
//   ./build/bench/bench_movingai --benchmark_filter=Cso            CSO only
//   ./build/bench/bench_movingai --benchmark_filter='/1$'          AR0011SR only
// The maps are read from $FREEWAY_MOVINGAI_DIR, else the folder configured at build time.
//
// Counters, per query (microseconds): mean_us, p50_us, p99_us, max_us from this thread's
// CPU time (robust to other load on the machine), wall_mean_us and wall_p99_us from the
// wall clock; target_us, the target for the mean (0: none); expanded nodes per
// query; BM_CsoQuery also polyanya_us (the reference below, the middle of its range; 0:
// none) and vs_polyanya, mean_us / polyanya_us. Preprocessing (milliseconds, CPU and wall)
// in the *_Preprocess benchmarks.
//
// Baselines, measured in the same run:
//   BM_GridAStarPlain_Baseline   plain A* of the search family over every grid cell (the
//                                grid planner's A* before jump points), same graph
//   BM_CsoQueryFullSweep_Baseline  the earlier CSO query: every connection of the start
//                                and of the goal found and tested exactly by unbounded
//                                visibility sweeps, then A* of the search family over the
//                                roadmap with the Euclidean heuristic
//                                (query_all_connections); same roadmap
//   BM_CsoQueryFreshRounds_Baseline  the query before a later round carried the earlier
//                                round's bounded sweeps on (every round sweeps from
//                                nothing: shortest_path_fresh_rounds), with the same
//                                start and goal checks as CsoSpace::query; same roadmap,
//                                same paths and expansions
//
// Reference (not run here): Polyanya (Cui, Harabor and Grastien, IJCAI 2017) answers the
// AR0011SR queries in about 15-18 us on average on this kind of machine; kPolyanyaUs.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/grid/grid.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;
namespace fs = freeway::scenarios;

namespace {

using freeway::bench::movingai_dir;
using freeway::bench::percentile;
using freeway::bench::thread_cpu_us;
using freeway::bench::to_grid;

const char* const kMaps[] = {"arena", "AR0011SR", "16room_000"};
// The targets for the mean query time, microseconds (0: none).
constexpr double kGridTargetUs[] = {0, 2000, 2000};
constexpr double kCsoTargetUs[] = {0, 100, 200};
constexpr double kCsoPreprocessTargetMs[] = {0, 200, 200};
// Polyanya's published mean query time where the issue gives one, microseconds (0: none).
constexpr double kPolyanyaUs[] = {0, 16.5, 0};

struct MapData {
  fs::GridMap map;
  std::vector<fs::MovingAIQuery> queries;
  std::unique_ptr<fp::GridGraph> graph;
  std::unique_ptr<fp::CsoSpace> space;  // built on first use
};

/// The map's data, loaded once; nullptr when the files are missing.
MapData* load(int index) {
  static std::map<int, std::unique_ptr<MapData>> cache;
  auto it = cache.find(index);
  if (it != cache.end()) return it->second.get();
  std::unique_ptr<MapData> d;
  const auto dir = movingai_dir();
  const std::string name = kMaps[index];
  if (std::filesystem::is_regular_file(dir / (name + ".map")) &&
      std::filesystem::is_regular_file(dir / (name + ".map.scen"))) {
    d = std::make_unique<MapData>();
    d->map = fs::read_movingai_map((dir / (name + ".map")).string());
    d->queries = fs::read_movingai_scen((dir / (name + ".map.scen")).string());
    d->graph = std::make_unique<fp::GridGraph>(to_grid(d->map));
  }
  return (cache[index] = std::move(d)).get();
}

const fp::CsoSpace& space_of(MapData& d) {
  if (!d.space) d.space = std::make_unique<fp::CsoSpace>(fs::movingai_scenario(d.map, "movingai"), 0.0, 0.0);
  return *d.space;
}

/// Times `run(query)` (returning the expanded count) on every query once per
/// iteration and sets the per-query counters.
template <class F>
void time_queries(benchmark::State& state, const MapData& d, double target_us, F&& run) {
  std::vector<double> cpu, wall;
  double expanded = 0;
  run(d.queries.front());  // warm-up: first use allocates the per-query buffers
  for (auto _ : state) {
    for (const fs::MovingAIQuery& q : d.queries) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_us();
      expanded += static_cast<double>(run(q));
      cpu.push_back(thread_cpu_us() - c0);
      wall.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  double cpu_sum = 0, wall_sum = 0;
  for (double v : cpu) cpu_sum += v;
  for (double v : wall) wall_sum += v;
  const auto n = static_cast<double>(cpu.size());
  state.counters["mean_us"] = cpu_sum / n;
  state.counters["p50_us"] = percentile(cpu, 0.50);
  state.counters["p99_us"] = percentile(cpu, 0.99);
  state.counters["max_us"] = percentile(cpu, 1.0);
  state.counters["wall_mean_us"] = wall_sum / n;
  state.counters["wall_p99_us"] = percentile(wall, 0.99);
  state.counters["target_us"] = target_us;
  state.counters["expanded"] = expanded / n;
}

MapData* require(benchmark::State& state) {
  MapData* d = load(static_cast<int>(state.range(0)));
  if (d == nullptr) {
    state.SkipWithError(("MovingAI data not found in " + movingai_dir().string()).c_str());
    return nullptr;
  }
  state.SetLabel(std::string(kMaps[state.range(0)]) + ", " + std::to_string(d->queries.size()) + " queries");
  return d;
}

// ---- grid -----------------------------------------------------------------------------

void BM_GridAStar(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  fp::SearchWorkspace ws;
  time_queries(state, *d, kGridTargetUs[state.range(0)], [&](const fs::MovingAIQuery& q) {
    const fp::GridPath p = fp::find_grid_path(*d->graph, {q.sx, q.sy}, {q.gx, q.gy}, fp::SearchAlgorithm::astar, ws);
    benchmark::DoNotOptimize(p.length);
    return p.expanded;
  });
}

void BM_GridAStarPlain_Baseline(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  fp::SearchWorkspace ws;
  const auto w = static_cast<std::size_t>(d->map.width);
  time_queries(state, *d, kGridTargetUs[state.range(0)], [&](const fs::MovingAIQuery& q) {
    const fp::SearchResult r =
        fp::search(*d->graph, static_cast<std::size_t>(q.sy) * w + static_cast<std::size_t>(q.sx),
                   static_cast<std::size_t>(q.gy) * w + static_cast<std::size_t>(q.gx), fp::SearchAlgorithm::astar, ws);
    benchmark::DoNotOptimize(r.cost);
    return r.expanded;
  });
}

/// Grid preprocessing: the occupancy grid and the grid graph (as `freeway movingai
/// --method grid`), from the map already in memory.
void BM_GridPreprocess(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  for (auto _ : state) {
    const fp::GridGraph graph(to_grid(d->map));
    benchmark::DoNotOptimize(graph.edge_count());
  }
}

BENCHMARK(BM_GridAStar)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridAStarPlain_Baseline)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridPreprocess)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// ---- CSO ------------------------------------------------------------------------------

/// Corner point (x, y) of the any-angle convention: the grid point, not the cell centre.
fw::Vec2 corner(int x, int y) {
  return {static_cast<double>(x), static_cast<double>(y)};
}

void BM_CsoQuery(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  const fp::CsoSpace& space = space_of(*d);
  time_queries(state, *d, kCsoTargetUs[state.range(0)], [&](const fs::MovingAIQuery& q) {
    const fp::CsoQueryResult r = space.query(corner(q.sx, q.sy), corner(q.gx, q.gy), fp::SearchAlgorithm::astar);
    benchmark::DoNotOptimize(r.length);
    return r.expanded;
  });
  state.counters["polyanya_us"] = kPolyanyaUs[state.range(0)];
  if (kPolyanyaUs[state.range(0)] > 0)
    state.counters["vs_polyanya"] = state.counters["mean_us"] / kPolyanyaUs[state.range(0)];
}

void BM_CsoQueryFreshRounds_Baseline(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  const fp::VisibilityRoadmap& roadmap = space_of(*d).roadmap();
  time_queries(state, *d, kCsoTargetUs[state.range(0)], [&](const fs::MovingAIQuery& q) {
    const fw::Vec2 s = corner(q.sx, q.sy), g = corner(q.gx, q.gy);
    if (!roadmap.is_free(s) || !roadmap.is_free(g)) return std::size_t{0};
    const fp::RoadmapPath p = fp::shortest_path_fresh_rounds(roadmap, s, g);
    benchmark::DoNotOptimize(p.length);
    return p.expanded;
  });
}

void BM_CsoQueryFullSweep_Baseline(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  const fp::CsoSpace& space = space_of(*d);
  time_queries(state, *d, kCsoTargetUs[state.range(0)], [&](const fs::MovingAIQuery& q) {
    const fp::CsoQueryResult r =
        fp::query_all_connections(space, corner(q.sx, q.sy), corner(q.gx, q.gy), fp::SearchAlgorithm::astar);
    benchmark::DoNotOptimize(r.length);
    return r.expanded;
  });
}

/// CSO preprocessing: the map's obstacles as a scenario, the C-obstacle region and the
/// roadmap (as `freeway movingai --method cso`), from the map already in memory.
void BM_CsoPreprocess(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  double cpu = 0, wall = 0, nodes = 0, edges = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_us();
    const fp::CsoSpace space(fs::movingai_scenario(d->map, "movingai"), 0.0, 0.0);
    cpu += (thread_cpu_us() - c0) / 1000.0;
    wall += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    nodes = static_cast<double>(space.roadmap().node_count());
    edges = static_cast<double>(space.roadmap().edge_count());
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["cpu_ms"] = cpu / n;
  state.counters["wall_ms"] = wall / n;
  state.counters["target_ms"] = kCsoPreprocessTargetMs[state.range(0)];
  state.counters["nodes"] = nodes;
  state.counters["edges"] = edges;
}

BENCHMARK(BM_CsoQuery)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CsoQueryFreshRounds_Baseline)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CsoQueryFullSweep_Baseline)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CsoPreprocess)->DenseRange(0, 2)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
