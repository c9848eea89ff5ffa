// Grid search benchmarks on the MovingAI maps: A* (find_grid_path, over jump points) over
// every query of each map (mean, p50, p99 and max per query), the Dijkstra baseline on the
// same queries, and preprocessing (map load + grid + graph build). bench_movingai
// compares with plain A* over every cell and covers the CSO planner.
//   ./build/bench/bench_grid                                  all
//   ./build/bench/bench_grid --benchmark_filter=AStar         A* only
// The maps are read from $FREEWAY_MOVINGAI_DIR, else the folder configured at build time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "freeway/planner/grid/grid.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace fp = freeway::planner;
namespace fs = freeway::scenarios;

namespace {

using freeway::bench::movingai_dir;
using freeway::bench::percentile;
using freeway::bench::to_grid;

struct MapData {
  std::vector<fs::MovingAIQuery> queries;
  std::unique_ptr<fp::GridGraph> graph;
};

/// The map's graph and queries, loaded once; nullptr when the files are missing.
const MapData* load(const std::string& name) {
  static std::map<std::string, std::unique_ptr<MapData>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second.get();
  std::unique_ptr<MapData> d;
  const auto dir = movingai_dir();
  if (std::filesystem::is_regular_file(dir / (name + ".map")) &&
      std::filesystem::is_regular_file(dir / (name + ".map.scen"))) {
    d = std::make_unique<MapData>();
    d->queries = fs::read_movingai_scen((dir / (name + ".map.scen")).string());
    d->graph = std::make_unique<fp::GridGraph>(to_grid(fs::read_movingai_map((dir / (name + ".map")).string())));
  }
  return (cache[name] = std::move(d)).get();
}

const char* const kMaps[] = {"arena", "AR0011SR", "16room_000"};

double thread_cpu_ms() {
  return freeway::bench::thread_cpu_us() / 1000.0;
}

/// Every query of the map once per iteration, each timed on its own. Counters, in ms
/// per query: mean_ms / p50_ms / p99_ms / max_ms from this thread's CPU time (robust to
/// other load on the machine), wall_mean_ms / wall_p99_ms from the wall clock; and
/// expanded nodes per query.
void all_queries(benchmark::State& state, fp::SearchAlgorithm algorithm) {
  const std::string name = kMaps[state.range(0)];
  const MapData* d = load(name);
  if (d == nullptr) {
    state.SkipWithError(("MovingAI data not found in " + movingai_dir().string()).c_str());
    return;
  }
  state.SetLabel(name + ", " + std::to_string(d->queries.size()) + " queries");
  fp::SearchWorkspace ws;
  // Warm-up: the workspace's first use allocates and faults in O(cells) memory.
  fp::find_grid_path(*d->graph, {d->queries[0].sx, d->queries[0].sy}, {d->queries[0].gx, d->queries[0].gy}, algorithm,
                     ws);
  std::vector<double> cpu, wall;
  double expanded = 0;
  for (auto _ : state) {
    for (const fs::MovingAIQuery& q : d->queries) {
      const double c0 = thread_cpu_ms();
      const auto t0 = std::chrono::steady_clock::now();
      const fp::GridPath p = fp::find_grid_path(*d->graph, {q.sx, q.sy}, {q.gx, q.gy}, algorithm, ws);
      wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      cpu.push_back(thread_cpu_ms() - c0);
      benchmark::DoNotOptimize(p.length);
      expanded += static_cast<double>(p.expanded);
    }
  }
  double cpu_sum = 0, wall_sum = 0;
  for (double v : cpu) cpu_sum += v;
  for (double v : wall) wall_sum += v;
  const auto n = static_cast<double>(cpu.size());
  state.counters["mean_ms"] = cpu_sum / n;
  state.counters["p50_ms"] = percentile(cpu, 0.50);
  state.counters["p99_ms"] = percentile(cpu, 0.99);
  state.counters["max_ms"] = percentile(cpu, 1.0);
  state.counters["wall_mean_ms"] = wall_sum / n;
  state.counters["wall_p99_ms"] = percentile(wall, 0.99);
  state.counters["expanded"] = expanded / n;
}

void BM_GridAStar(benchmark::State& state) {
  all_queries(state, fp::SearchAlgorithm::astar);
}
void BM_GridDijkstra_Baseline(benchmark::State& state) {
  all_queries(state, fp::SearchAlgorithm::dijkstra);
}
BENCHMARK(BM_GridAStar)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridDijkstra_Baseline)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);

/// Preprocessing: read the .map, build the occupancy grid and the grid graph.
void BM_GridPreprocess(benchmark::State& state) {
  const std::string name = kMaps[state.range(0)];
  const auto path = movingai_dir() / (name + ".map");
  if (!std::filesystem::is_regular_file(path)) {
    state.SkipWithError(("MovingAI data not found in " + movingai_dir().string()).c_str());
    return;
  }
  state.SetLabel(name);
  for (auto _ : state) {
    const fp::GridGraph graph(to_grid(fs::read_movingai_map(path.string())));
    benchmark::DoNotOptimize(graph.edge_count());
  }
}
BENCHMARK(BM_GridPreprocess)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
