// Sweep throughput: 1000 runs (plan + Box2D execution + one fsynced results line each,
// then the reports) of demo-size scenarios without pictures, on 2 workers; each run in
// its own child process (the default) and in the worker threads (--in-process).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

void BM_Sweep1000(benchmark::State& state) {
  const bool isolate = state.range(0) != 0;
  const fs::path dir = fs::temp_directory_path() / ("freeway-bench-sweep-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string sweep = write_sweep(dir);
  std::size_t runs = 0;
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
    runs += freeway::harness::read_results(out.string(), ignored).size();
  }
  state.counters["runs"] = static_cast<double>(runs) / static_cast<double>(state.iterations());
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
  fs::remove_all(dir);
}

}  // namespace

BENCHMARK(BM_Sweep1000)->ArgName("isolated")->Arg(1)->Arg(0)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

BENCHMARK_MAIN();
