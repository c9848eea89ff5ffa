// Sweep throughput: 1000 runs (plan + Box2D execution + one fsynced results line each,
// then the reports) of demo-size scenarios without pictures, on 2 workers; each run in
// its own child process (the default) and in the worker threads (--in-process).
// BM_MapSweep: the same at map size, the bundled scenarios/sweeps/maps.json: 3 MovingAI
// maps x 10 .scen queries x cso (rotation on), ep and grid = 90 runs (the maps from
// $FREEWAY_MOVINGAI_DIR or the folder CMake was given).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "freeway/harness/sweep.hpp"

namespace {

namespace fs = std::filesystem;

/// The demo's scenarios (bundled files and generated families) x cso(margin=0.05) x 50
/// seeds = 1000 runs.
std::string write_sweep(const fs::path& dir) {
  const std::string data = FREEWAY_SCENARIO_DIR;
  std::ostringstream s;
  s << R"({"format": "freeway/sweep@1", "name": "bench", "scenarios": [)";
  bool first = true;
  for (const char* name : {"triangle-field", "rooms-doors", "maze", "corridor-passage", "bug-trap", "figure1-triangle",
                           "narrow-gap", "open-space", "unreachable"}) {
    s << (first ? "" : ", ") << '"' << data << "/" << name << ".json\"";
    first = false;
  }
  s << R"(], "generators": [
    {"generator": "field", "params": {"obstacles": 12, "robot": ["octagon", "triangle"]}},
    {"generator": "rooms", "params": {"robot": "rectangle", "robot_size": 0.35}, "count": 2},
    {"generator": "maze", "params": {"cols": 6, "rows": 4}, "count": 2},
    {"generator": "corridor", "params": {"width": [0.6, 0.8, 1.2]}},
    {"generator": "bugtrap", "params": {"robot": ["octagon", "L"]}}],
  "planners": [{"method": "cso", "margin": 0.05}],
  "seeds": {"count": 50}, "video": "none", "stills": "none"})";
  const fs::path path = dir / "bench-sweep.json";
  std::ofstream(path) << s.str();
  return path.string();
}

/// Runs `sweep` (on 2 workers, isolated or in-process as the benchmark's argument says)
/// once per iteration into dir/out; counters: runs, passed and runs_per_s. Removes dir.
void time_sweep(benchmark::State& state, const fs::path& dir, const std::string& sweep) {
  const bool isolate = state.range(0) != 0;
  std::size_t runs = 0, passed = 0;
  for (auto _ : state) {
    const fs::path out = dir / "out";
    state.PauseTiming();
    fs::remove_all(out);
    state.ResumeTiming();
    freeway::harness::SweepCommand cmd;
    cmd.sweep_path = sweep;
    cmd.out_dir = out.string();
    cmd.jobs = 2;
    cmd.isolate = isolate;
    cmd.progress = freeway::harness::SweepCommand::Progress::none;
    std::ostringstream o, e;
    const int code = freeway::harness::sweep(cmd, o, e);
    if (code > 1) state.SkipWithError(e.str().c_str());
    std::ostringstream ignored;
    const auto records = freeway::harness::read_results(out.string(), ignored);
    runs += records.size();
    for (const auto& r : records) passed += r.passed();
  }
  state.counters["runs"] = static_cast<double>(runs) / static_cast<double>(state.iterations());
  state.counters["passed"] = static_cast<double>(passed) / static_cast<double>(state.iterations());
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
  fs::remove_all(dir);
}

void BM_Sweep1000(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / ("freeway-bench-sweep-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  time_sweep(state, dir, write_sweep(dir));
}

fs::path movingai_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env != nullptr && *env != '\0') return env;
  return FREEWAY_MOVINGAI_DIR;
}

/// The bundled scenarios/sweeps/maps.json, its maps read from movingai_dir(): a copy in
/// `dir` with the folder it names ("../../../shared/data/movingai/", beside the
/// checkout) replaced.
std::string write_map_sweep(const fs::path& dir) {
  const fs::path bundled = fs::path(FREEWAY_SCENARIO_DIR).parent_path() / "sweeps" / "maps.json";
  std::ifstream in(bundled);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "../../../shared/data/movingai/", to = fs::absolute(movingai_dir()).string() + "/";
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  const fs::path path = dir / "maps.json";
  std::ofstream(path) << text;
  return path.string();
}

void BM_MapSweep(benchmark::State& state) {
  if (!fs::exists(movingai_dir() / "AR0011SR.map")) {
    state.SkipWithError(("MovingAI data not found in " + movingai_dir().string()).c_str());
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("freeway-bench-maps-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  time_sweep(state, dir, write_map_sweep(dir));
}

}  // namespace

BENCHMARK(BM_MapSweep)->ArgName("isolated")->Arg(1)->Arg(0)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_Sweep1000)->ArgName("isolated")->Arg(1)->Arg(0)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

BENCHMARK_MAIN();
