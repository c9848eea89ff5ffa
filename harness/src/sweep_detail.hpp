#pragma once
// Pieces of the sweeps shared by their source files (not installed): the results file,
// one run in a child process, failed records and progress.

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "freeway/harness/run_record.hpp"
#include "freeway/harness/sweep.hpp"

namespace freeway::harness::detail {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// ---------------------------------------------------------------------------------------
// One run (sweep_one.cpp)

/// The record of a run that ended without a result: status "timeout" or "crashed".
RunRecord failed_record(const scenarios::SweepSpec& spec, const SweepRun& run, const std::string& status,
                        const std::string& message, double total_ms);

/// Puts `runs` in the order the workers take them (sweep.cpp): world by world (the
/// scenarios' bounds and obstacles), the world with the most estimated work first (a
/// run's estimate: its scenario's obstacle vertices + 1 times its start-goal distance
/// + 1 m), in a world the runs with the most first, ties in the order given.
void order_for_workers(const scenarios::SweepSpec& spec, std::vector<const SweepRun*>& runs);

/// A sweep worker's child process (sweep_isolate.cpp): forked when the first run is
/// sent, it runs the runs it is sent one at a time and sends each record back through a
/// pipe, keeping the planners' caches from run to run. A child that does not answer
/// within `timeout` seconds is killed; one that dies is recorded as crashed; either way
/// the next run gets a new child. Falls back to running in this thread when no process
/// can be made.
class IsolatedWorker {
 public:
  /// Blocks SIGPIPE in the calling thread, the worker's.
  IsolatedWorker();
  IsolatedWorker(const IsolatedWorker&) = delete;
  IsolatedWorker& operator=(const IsolatedWorker&) = delete;
  /// Closes the child's input, so that it exits, and waits for it.
  ~IsolatedWorker();

  /// `run` must stay where it is for the whole sweep: the child is sent its address.
  RunRecord run(const scenarios::SweepSpec& spec, const SweepRun& run, const RunPictures& pics,
                std::optional<double> timeout);

 private:
  bool start(const scenarios::SweepSpec& spec, const RunPictures& pics);
  /// Closes the pipes, kills the child when asked, waits for it; its wait status.
  int stop(bool kill);
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
};

// ---------------------------------------------------------------------------------------
// results.jsonl and manifest.json (results_file.cpp)

std::string results_path(const std::string& dir);
std::string manifest_path(const std::string& dir);

/// Appends whole lines: one write() each (continued only if the kernel takes less),
/// then fsync, under a lock so that lines of different workers never interleave.
class ResultsFile {
 public:
  ResultsFile() = default;
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;
  ~ResultsFile();

  /// Opens for appending and takes the file's lock (flock).
  bool open(const std::string& path, std::string& error);
  /// Appends the record as one line.
  bool append(const RunRecord& record);

 private:
  int fd_ = -1;
  std::mutex mutex_;
};

/// Cuts a torn last line (no newline) off the file; returns the bytes dropped.
std::size_t drop_torn_line(const std::string& path);

/// Every complete record line of a results file, in file order. A torn last line, a
/// line that is not a run record and a record with a bad value are reported on `err`
/// (file and line; the JSON pointer for a bad value) and skipped.
std::vector<RunRecord> parse_results(const std::string& path, std::ostream& err);

/// One record per id (the first), sorted by run index (then id).
std::vector<RunRecord> unique_sorted(std::vector<RunRecord> records);

/// DIR/manifest.json, or an empty object when there is none or it does not parse.
nlohmann::json read_manifest(const std::string& dir);

// ---------------------------------------------------------------------------------------
// Progress on stderr (sweep_progress.cpp)

struct Counts {
  std::size_t done = 0, pass = 0, fail = 0, errors = 0;
};

/// Counts a finished record: errors (any status but ok), else pass or fail.
void count(Counts& c, const RunRecord& rec);

/// "M:SS" or "H:MM:SS"; "?" when unknown.
std::string duration_text(double seconds);

class Progress {
 public:
  Progress(std::ostream& err, SweepCommand::Progress mode, std::size_t total, std::size_t already);

  /// Called from the main thread now and then, and once at the end.
  void show(const Counts& c, bool final);

 private:
  std::ostream& err_;
  SweepCommand::Progress mode_ = SweepCommand::Progress::lines;
  std::size_t total_, already_;
  Clock::time_point start_, last_line_;
  std::size_t next_line_at_ = 0;
};

}  // namespace freeway::harness::detail
