#pragma once
// Helpers shared by the sweep tests: fixture paths, temporary folders, the freeway
// executable, and results compared without their wall-clock fields.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "freeway/harness/sweep.hpp"

namespace sweep_test {

namespace fs = std::filesystem;
using nlohmann::json;

inline std::string fixture(const std::string& name) {
  return std::string(FREEWAY_FIXTURE_DIR) + "/sweeps/" + name;
}

inline std::string scenario_file(const std::string& name) {
  return std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json";
}

/// A fresh, empty folder under the temporary directory.
inline std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("freeway-sweep-test-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr
};

/// Runs the freeway executable with `args` (a shell command line tail).
inline Result run_cli(const std::string& args) {
  Result r;
  const std::string cmd = std::string(FREEWAY_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs a sweep in this process (child processes per run) without progress output.
inline int run_sweep(const std::string& sweep, const std::string& out, unsigned jobs = 2, int shard = 1, int shards = 1,
                     bool resume = false, std::string* log = nullptr) {
  freeway::harness::SweepCommand cmd;
  cmd.sweep_path = sweep;
  cmd.out_dir = out;
  cmd.jobs = jobs;
  cmd.shard_index = shard;
  cmd.shard_count = shards;
  cmd.resume = resume;
  cmd.progress = freeway::harness::SweepCommand::Progress::none;
  std::ostringstream o, e;
  const int code = freeway::harness::sweep(cmd, o, e);
  if (log) *log = o.str() + e.str();
  return code;
}

/// Every line of DIR/results.jsonl, parsed (a line that does not parse is a null).
inline std::vector<json> raw_lines(const std::string& dir) {
  std::vector<json> out;
  std::istringstream in(read_file(dir + "/results.jsonl"));
  std::string line;
  while (std::getline(in, line))
    out.push_back(json::parse(line, nullptr, false).is_discarded() ? json() : json::parse(line));
  return out;
}

/// The records of a sweep folder by id, without wall-clock fields.
inline std::map<std::string, json> by_id(const std::string& dir) {
  std::map<std::string, json> out;
  std::ostringstream ignored;
  for (const freeway::harness::RunRecord& r : freeway::harness::read_results(dir, ignored)) {
    out[r.run.id] = freeway::harness::strip_timings(r);
  }
  return out;
}

/// summary.csv without the columns that hold wall-clock times.
inline std::string csv_without_timings(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line, out;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    if (header) {
      for (const auto& c : cells) keep.push_back(c != "plan_ms" && c != "sim_ms" && c != "total_ms");
      header = false;
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i < keep.size() && keep[i]) out += cells[i] + ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace sweep_test
