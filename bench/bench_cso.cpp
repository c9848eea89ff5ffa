// CSO planner benchmarks: Minkowski sums, roadmap builds and queries, each next to a
// baseline measured in the same run.
//   ./build/bench/bench_cso                                  all
//   ./build/bench/bench_cso --benchmark_filter=Minkowski     one family
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/testing/baselines.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

constexpr double kPi = std::numbers::pi;

fw::Polygon regular_jittered(std::mt19937& rng, int n, double r) {
  std::uniform_real_distribution<double> j(-0.2, 0.2), s(0.9, 1.0);
  fw::Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + j(rng)) / n;
    p.vertices.push_back({r * s(rng) * std::cos(a), r * s(rng) * std::sin(a)});
  }
  return fp::convex_hull(p.vertices);
}

fw::Polygon star(std::mt19937& rng, int n, double r) {
  std::uniform_real_distribution<double> jitter(0.1, 0.9), rad(0.5 * r, r);
  fw::Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + jitter(rng)) / n;
    const double q = rad(rng);
    p.vertices.push_back({q * std::cos(a), q * std::sin(a)});
  }
  return p;
}

// ---- Minkowski sums ---------------------------------------------------------------------

void BM_MinkowskiConvex8x8(benchmark::State& state) {
  std::mt19937 rng(1);
  const fw::Polygon a = regular_jittered(rng, 8, 1.0), b = regular_jittered(rng, 8, 0.3);
  for (auto _ : state) benchmark::DoNotOptimize(fp::minkowski_sum_convex(a, b));
}
BENCHMARK(BM_MinkowskiConvex8x8);

void BM_MinkowskiConvex8x8_HullBaseline(benchmark::State& state) {
  std::mt19937 rng(1);
  const fw::Polygon a = regular_jittered(rng, 8, 1.0), b = regular_jittered(rng, 8, 0.3);
  for (auto _ : state) {
    std::vector<fw::Vec2> sums;
    sums.reserve(a.size() * b.size());
    for (const auto& p : a.vertices)
      for (const auto& q : b.vertices) sums.push_back(p + q);
    benchmark::DoNotOptimize(fp::convex_hull(std::move(sums)));
  }
}
BENCHMARK(BM_MinkowskiConvex8x8_HullBaseline);

/// Star obstacle of `n` vertices against a robot: 8-vertex convex (m == 8) or an m-star.
void star_operands(int n, int m, fw::Polygon& obstacle, fw::Polygon& robot) {
  std::mt19937 rng(2);
  obstacle = star(rng, n, 5.0);
  robot = m == 8 ? regular_jittered(rng, 8, 0.5) : star(rng, m, 1.0);
}

void BM_MinkowskiStar(benchmark::State& state) {
  fw::Polygon o, r;
  star_operands(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), o, r);
  std::size_t vertices = 0;
  for (auto _ : state) {
    const auto rings = fp::cso(o, r, 0.0);
    vertices = 0;
    for (const auto& ring : rings) vertices += ring.size();
    benchmark::DoNotOptimize(rings);
  }
  state.counters["result_vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_MinkowskiStar)->Args({200, 8})->Args({200, 200})->Unit(benchmark::kMillisecond);

/// The two methods behind cso(): union of pairwise convex-piece sums, reduced convolution.
void BM_MinkowskiStar_Pieces(benchmark::State& state) {
  fw::Polygon o, r;
  star_operands(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), o, r);
  const auto po = fw::convex_decomposition(fw::normalize(o));
  const auto pr = fw::convex_decomposition(fw::normalize(fp::reflected_robot(r, 0.0)));
  for (auto _ : state) benchmark::DoNotOptimize(fp::minkowski_sum_pieces(po, pr));
}
BENCHMARK(BM_MinkowskiStar_Pieces)->Args({200, 8})->Args({50, 50})->Args({200, 200})->Unit(benchmark::kMillisecond);

void BM_MinkowskiStar_Reduced(benchmark::State& state) {
  fw::Polygon o, r;
  star_operands(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), o, r);
  const fw::Polygon reflected = fp::reflected_robot(r, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(fp::minkowski_sum_reduced(o, reflected));
}
BENCHMARK(BM_MinkowskiStar_Reduced)->Args({200, 8})->Args({50, 50})->Args({200, 200})->Unit(benchmark::kMillisecond);

void BM_MinkowskiStar_ClipperBaseline(benchmark::State& state) {
  fw::Polygon o, r;
  star_operands(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), o, r);
  const fw::Polygon reflected = fp::reflected_robot(r, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(fp::minkowski_sum_clipper(o, reflected));
}
BENCHMARK(BM_MinkowskiStar_ClipperBaseline)->Args({200, 8})->Args({200, 200})->Unit(benchmark::kMillisecond);

// ---- roadmap --------------------------------------------------------------------------------

/// A cluttered world with about `vertices` obstacle vertices: rotated rectangles on a
/// jittered grid of 4 m cells, a small triangle robot.
fw::Scenario clutter(int vertices, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int count = std::max(1, vertices / 4);
  const int side = static_cast<int>(std::ceil(std::sqrt(count)));
  fw::Scenario s;
  s.name = "clutter";
  s.bounds = {{0, 0}, {4.0 * side, 4.0 * side}};
  s.robot.polygon = fw::Polygon{{{-0.3, -0.2}, {0.3, -0.2}, {0.0, 0.3}}};
  for (int i = 0; i < count; ++i) {
    const double cx = 4.0 * (i % side) + 2 + (u(rng) - 0.5), cy = 4.0 * (i / side) + 2 + (u(rng) - 0.5);
    const double w = 0.5 + 1.5 * u(rng), h = 0.5 + 1.5 * u(rng), a = kPi * u(rng);
    fw::Polygon p;
    for (const fw::Vec2 c : {fw::Vec2{-w, -h}, fw::Vec2{w, -h}, fw::Vec2{w, h}, fw::Vec2{-w, h}}) {
      p.vertices.push_back(fw::rotate(c * 0.5, a) + fw::Vec2{cx, cy});
    }
    s.obstacles.push_back({"box", p, {}});
  }
  s.start = {0.5, 0.5, 0};
  s.goal = {s.bounds.max.x - 0.5, s.bounds.max.y - 0.5, 0};
  fw::finalize(s);
  return s;
}

void BM_RoadmapBuild(benchmark::State& state) {
  const fw::Scenario s = clutter(static_cast<int>(state.range(0)));
  const fp::CObstacleRegion region = fp::c_obstacle_region(s, 0.0, 0.0);
  std::size_t nodes = 0, edges = 0;
  for (auto _ : state) {
    fp::VisibilityRoadmap rm(region);
    nodes = rm.node_count();
    edges = rm.edge_count();
    benchmark::DoNotOptimize(rm);
  }
  state.counters["region_vertices"] = static_cast<double>(region.vertex_count());
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["edges"] = static_cast<double>(edges);
}
BENCHMARK(BM_RoadmapBuild)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_RoadmapBuild_NaiveBaseline(benchmark::State& state) {
  const fw::Scenario s = clutter(static_cast<int>(state.range(0)));
  const fp::VisibilityRoadmap rm(fp::c_obstacle_region(s, 0.0, 0.0));
  for (auto _ : state) benchmark::DoNotOptimize(fp::naive_graph(rm));
}
BENCHMARK(BM_RoadmapBuild_NaiveBaseline)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

/// The whole preprocessing: C-obstacle pieces, union and roadmap.
void BM_Preprocess(benchmark::State& state) {
  const fw::Scenario s = clutter(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    fp::CsoSpace space(s, 0.0, 0.0);
    benchmark::DoNotOptimize(space);
  }
}
BENCHMARK(BM_Preprocess)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// ---- queries ---------------------------------------------------------------------------------

std::vector<std::pair<fw::Vec2, fw::Vec2>> free_pairs(const fp::CsoSpace& space, const fw::Box& b, int count) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> x(b.min.x, b.max.x), y(b.min.y, b.max.y);
  std::vector<std::pair<fw::Vec2, fw::Vec2>> out;
  while (static_cast<int>(out.size()) < count) {
    const fw::Vec2 p{x(rng), y(rng)}, q{x(rng), y(rng)};
    if (space.region().is_free(p) && space.region().is_free(q)) out.emplace_back(p, q);
  }
  return out;
}

void BM_Query1000(benchmark::State& state) {
  const fw::Scenario s = clutter(1000);
  const fp::CsoSpace space(s, 0.0, 0.0);
  const auto pairs = free_pairs(space, s.bounds, 64);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [p, q] = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(space.query(p, q, fp::SearchAlgorithm::astar));
  }
}
BENCHMARK(BM_Query1000)->Unit(benchmark::kMicrosecond);

/// Baseline: connect start and goal by testing every node (no occlusion sweep, no
/// tangency filter), then Dijkstra on a copy of the roadmap.
void BM_Query1000_NaiveBaseline(benchmark::State& state) {
  const fw::Scenario s = clutter(1000);
  const fp::CsoSpace space(s, 0.0, 0.0);
  const auto pairs = free_pairs(space, s.bounds, 64);
  const fp::VisibilityRoadmap& rm = space.roadmap();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [p, q] = pairs[i++ % pairs.size()];
    fp::AdjacencyGraph g = rm.graph();
    const std::size_t a = g.add_node(p), b = g.add_node(q);
    for (std::size_t u = 0; u < rm.node_count(); ++u) {
      if (rm.segment_free(p, rm.graph().position(u))) g.add_edge(a, u, fw::distance(p, rm.graph().position(u)));
      if (rm.segment_free(q, rm.graph().position(u))) g.add_edge(b, u, fw::distance(q, rm.graph().position(u)));
    }
    if (rm.segment_free(p, q)) g.add_edge(a, b, fw::distance(p, q));
    benchmark::DoNotOptimize(fp::search(g, a, b, fp::SearchAlgorithm::dijkstra));
  }
}
BENCHMARK(BM_Query1000_NaiveBaseline)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
