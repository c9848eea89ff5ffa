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
// query. Preprocessing (milliseconds, CPU and wall) in the *_Preprocess benchmarks.
//
// Baselines, measured in the same run:
//   BM_GridAStarPlain_Baseline   plain A* of the search family over every grid cell (the
//                                grid planner's A* before jump points), same graph
//   BM_CsoQueryFullSweep_Baseline  the earlier CSO query: every connection of the start
//                                and of the goal found and tested exactly by unbounded
//                                visibility sweeps, then A* of the search family over the
//                                roadmap with the Euclidean heuristic, a fresh workspace per
//                                query; same roadmap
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

#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso.hpp"
#include "freeway/planner/grid.hpp"
#include "freeway/planner/roadmap.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;
namespace fs = freeway::scenarios;

namespace {

std::filesystem::path movingai_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env != nullptr && *env != '\0') return env;
  return FREEWAY_MOVINGAI_DIR;
}

const char* const kMaps[] = {"arena", "AR0011SR", "16room_000"};
// The targets for the mean query time, microseconds (0: none).
constexpr double kGridTargetUs[] = {0, 2000, 2000};
constexpr double kCsoTargetUs[] = {0, 100, 200};
constexpr double kCsoPreprocessTargetMs[] = {0, 200, 200};

double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

fp::OccupancyGrid to_grid(const fs::GridMap& m) {
  fp::OccupancyGrid g(m.width, m.height, 1.0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (!m.is_passable(x, y)) g.set_blocked(x, y);
  return g;
}

/// The map as the CSO planner sees it (as `freeway movingai --method cso`): a point
/// robot, the blocked cells as merged rectangles, world bounds = the map.
fw::Scenario map_scenario(const fs::GridMap& map) {
  fw::Scenario s;
  s.name = "movingai";
  s.bounds = {{0, 0}, {double(map.width), double(map.height)}};
  std::size_t i = 0;
  for (fw::Polygon& p : fs::blocked_cells_as_polygons(map, 1.0)) {
    s.obstacles.push_back({"cells-" + std::to_string(i++), std::move(p), {}});
  }
  fw::finalize(s);
  return s;
}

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
  if (!d.space) d.space = std::make_unique<fp::CsoSpace>(map_scenario(d.map), 0.0, 0.0);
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
    const fp::SearchResult r = fp::search(*d->graph, static_cast<std::size_t>(q.sy) * w + static_cast<std::size_t>(q.sx),
                                          static_cast<std::size_t>(q.gy) * w + static_cast<std::size_t>(q.gx),
                                          fp::SearchAlgorithm::astar, ws);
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
fw::Vec2 corner(int x, int y) { return {static_cast<double>(x), static_cast<double>(y)}; }

void BM_CsoQuery(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  const fp::CsoSpace& space = space_of(*d);
  time_queries(state, *d, kCsoTargetUs[state.range(0)], [&](const fs::MovingAIQuery& q) {
    const fp::CsoQueryResult r = space.query(corner(q.sx, q.sy), corner(q.gx, q.gy), fp::SearchAlgorithm::astar);
    benchmark::DoNotOptimize(r.length);
    return r.expanded;
  });
}

/// The roadmap plus a start and a goal node with all their connections, for the search
/// family (the earlier CsoSpace::query's graph).
class FullQueryGraph {
 public:
  FullQueryGraph(const fp::VisibilityRoadmap& roadmap, fw::Vec2 start, fw::Vec2 goal)
      : base_(roadmap.graph()), n_(base_.node_count()), start_(start), goal_(goal), to_start_(n_, -1.0),
        to_goal_(n_, -1.0) {
    for (const auto& [u, w] : roadmap.connections(start)) {
      from_start_.emplace_back(u, w);
      to_start_[u] = w;
    }
    for (const auto& [u, w] : roadmap.connections(goal)) {
      from_goal_.emplace_back(u, w);
      to_goal_[u] = w;
    }
    if (roadmap.segment_free(start, goal)) direct_ = fw::distance(start, goal);
  }
  std::size_t node_count() const { return n_ + 2; }
  fw::Vec2 position(std::size_t u) const { return u < n_ ? base_.position(u) : (u == n_ ? start_ : goal_); }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    if (u < n_) {
      base_.for_each_neighbor(u, f);
      if (to_start_[u] >= 0) f(n_, to_start_[u]);
      if (to_goal_[u] >= 0) f(n_ + 1, to_goal_[u]);
      return;
    }
    for (const auto& [v, w] : u == n_ ? from_start_ : from_goal_) f(v, w);
    if (direct_ >= 0) f(u == n_ ? n_ + 1 : n_, direct_);
  }
  double heuristic(std::size_t u, std::size_t goal) const { return fw::distance(position(u), position(goal)); }

 private:
  const fp::AdjacencyGraph& base_;
  std::size_t n_;
  fw::Vec2 start_, goal_;
  std::vector<double> to_start_, to_goal_;
  std::vector<std::pair<std::size_t, double>> from_start_, from_goal_;
  double direct_ = -1.0;
};

void BM_CsoQueryFullSweep_Baseline(benchmark::State& state) {
  MapData* d = require(state);
  if (d == nullptr) return;
  const fp::CsoSpace& space = space_of(*d);
  time_queries(state, *d, kCsoTargetUs[state.range(0)], [&](const fs::MovingAIQuery& q) {
    const fw::Vec2 s = corner(q.sx, q.sy), g = corner(q.gx, q.gy);
    if (!space.region().is_free(s) || !space.region().is_free(g)) return std::size_t{0};
    const FullQueryGraph graph(space.roadmap(), s, g);
    const std::size_t n = space.roadmap().node_count();
    const fp::SearchResult r = fp::search(graph, n, n + 1, fp::SearchAlgorithm::astar);
    benchmark::DoNotOptimize(r.cost);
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
    const fp::CsoSpace space(map_scenario(d->map), 0.0, 0.0);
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
BENCHMARK(BM_CsoQueryFullSweep_Baseline)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CsoPreprocess)->DenseRange(0, 2)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
