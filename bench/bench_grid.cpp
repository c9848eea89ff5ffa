// Grid search benchmarks on the MovingAI maps: A* (find_grid_path, over jump points) over
// every query of each map (mean, p50, p99 and max per query), the Dijkstra baseline on the
// same queries, preprocessing (map load + grid + graph build) and the rasterisation of a
// map's C-obstacle pieces against a cell-by-cell baseline. bench_movingai
// compares with plain A* over every cell and covers the CSO planner.
//   ./build/bench/bench_grid                                  all
//   ./build/bench/bench_grid --benchmark_filter=AStar         A* only
// The maps are read from $FREEWAY_MOVINGAI_DIR, else the folder configured at build time.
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
#include "freeway/planner/cspace/cspace.hpp"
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

/// Rasterising a map-sized world's C-obstacle pieces: AR0011SR at 1 m per cell with the
/// triangle robot of scenarios/sweeps/maps.json, on a grid of 0.09 m cells.
/// BM_GridRasterize is rasterize_convex (the exact test at each row's ends);
/// BM_GridRasterizeEveryCell_Baseline tests every cell of each piece's box; both block the
/// same cells (the `blocked` counter).
struct RasterCase {
  std::vector<freeway::Polygon> pieces;
  freeway::Box bounds;
  double cell = 0;
};
const RasterCase* raster_case() {
  static std::unique_ptr<RasterCase> c;
  if (c) return c.get();
  const auto map = movingai_dir() / "AR0011SR.map";
  if (!std::filesystem::is_regular_file(map)) return nullptr;
  freeway::Scenario s = fs::movingai_scenario(fs::read_movingai_map(map.string()), "AR0011SR");
  for (int i = 0; i < 3; ++i) {
    const double t = i * 2 * M_PI / 3;
    s.robot.polygon.vertices.push_back({0.36 * std::cos(t), 0.36 * std::sin(t)});
  }
  freeway::finalize(s);
  c = std::make_unique<RasterCase>();
  c->pieces = fp::c_obstacle_pieces(s, 0.0, 0.05);
  c->bounds = s.bounds;
  c->cell = 0.09;
  return c.get();
}
template <bool kEveryCell>
void rasterize_map(benchmark::State& state) {
  const RasterCase* c = raster_case();
  if (c == nullptr) {
    state.SkipWithError(("MovingAI data not found in " + movingai_dir().string()).c_str());
    return;
  }
  std::size_t blocked = 0;
  for (auto _ : state) {
    fp::OccupancyGrid g(static_cast<int>(std::ceil(c->bounds.width() / c->cell)),
                        static_cast<int>(std::ceil(c->bounds.height() / c->cell)), c->cell, c->bounds.min);
    for (const freeway::Polygon& p : c->pieces) {
      if constexpr (kEveryCell) {
        // rasterize_convex before the row ends: the same candidate range, every cell tested.
        const freeway::Box b = freeway::bounding_box(p);
        auto range = [&](double lo, double hi, double origin, int n) {
          const double a = std::floor((lo - origin) / c->cell) - 1.0, z = std::floor((hi - origin) / c->cell) + 1.0;
          return std::pair{static_cast<int>(std::clamp(a, 0.0, double(n - 1))),
                           static_cast<int>(std::clamp(z, 0.0, double(n - 1)))};
        };
        const auto [x0, x1] = range(b.min.x, b.max.x, g.origin().x, g.width());
        const auto [y0, y1] = range(b.min.y, b.max.y, g.origin().y, g.height());
        for (int y = y0; y <= y1; ++y) {
          for (int x = x0; x <= x1; ++x) {
            if (!g.blocked(x, y) && fp::convex_overlaps_open_box(p, g.cell_box(x, y))) g.set_blocked(x, y);
          }
        }
      } else {
        fp::rasterize_convex(g, p);
      }
    }
    blocked = g.blocked_count();
  }
  state.counters["pieces"] = static_cast<double>(c->pieces.size());
  state.counters["blocked"] = static_cast<double>(blocked);
}
void BM_GridRasterize(benchmark::State& state) {
  rasterize_map<false>(state);
}
void BM_GridRasterizeEveryCell_Baseline(benchmark::State& state) {
  rasterize_map<true>(state);
}
BENCHMARK(BM_GridRasterize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridRasterizeEveryCell_Baseline)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
