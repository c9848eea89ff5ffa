#pragma once
/// Sweeps: many runs (scenario x planner configuration x seed x repetition) planned,
/// executed in Box2D and recorded one JSON line each in DIR/results.jsonl, by a pool of
/// workers; resumable after any interruption, shardable across machines, and summarised
/// in reports (see report.hpp).

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "freeway/harness/run_record.hpp"
#include "freeway/scenarios/sweep.hpp"

namespace freeway::harness {

/// One run of a sweep.
struct SweepRun {
  std::size_t index = 0;     ///< position in the sweep's run list (scenario, planner, seed, repeat order)
  std::string id;            ///< 16 hex digits: FNV-1a 64 of the run's canonical JSON
  std::size_t scenario = 0;  ///< index into SweepSpec::scenarios
  std::size_t planner = 0;   ///< index into SweepSpec::planners
  std::int64_t seed = 0;
  int repeat = 0;  ///< 0-based repetition
};

/// A sweep file with its run list.
struct Sweep {
  scenarios::SweepSpec spec;
  std::vector<SweepRun> runs;
};

/// Checks a planner entry against the planner registry: the method (unknown names get
/// the nearest registered one) and each option (name, kind, choice, range), with the
/// entry's JSON pointer. Empty when the entry is fine.
std::vector<std::pair<std::string, std::string>> check_planner_entry(const scenarios::SweepPlanner& entry);

/// Reads a sweep file (scenarios::load_sweep with check_planner_entry) and lists its
/// runs. Throws scenarios::InputError listing every problem.
Sweep load_sweep(const std::string& path);

/// The runs of a sweep: for each scenario, each planner, each seed, each repetition.
/// The id of a run hashes the scenario's content, the planner entry, the sweep's sim
/// block, the seed and the repetition, so it does not depend on the order or the shard.
std::vector<SweepRun> list_runs(const scenarios::SweepSpec& spec);

/// Which pictures run_one writes, and where.
struct RunPictures {
  std::string out_dir;                                           ///< the sweep folder; "" writes no pictures
  scenarios::PictureMode stills = scenarios::PictureMode::none;  ///< PNG under stills/<id>.png
  scenarios::PictureMode video = scenarios::PictureMode::none;   ///< MP4 under videos/<id>.mp4
  double video_sample = 0.0;  ///< fraction of the other runs, chosen by id, that get a video too
  int width = 640;            ///< pixels
  int height = 360;           ///< pixels
  double fps = 30.0;          ///< frames per simulated second
};

/// The pictures the sweep file asks for, written under `out_dir`.
RunPictures pictures_of(const scenarios::SweepSpec& spec, const std::string& out_dir);

/// Plans one run (the planner entry's options over the scenario's planner block; the
/// run seed as the planner's `seed` option when it declares one), executes a found plan
/// in Box2D (the sweep's sim block over the scenario's; the run seed as
/// `disturbance_seed` unless the sweep's sim block sets it) and returns its record (a
/// sweep record: see run_record.hpp), with the still and video paths when written.
/// Never throws: a planner or simulator error is the record's status "error" with the
/// message.
RunRecord run_one(const scenarios::SweepSpec& spec, const SweepRun& run, const RunPictures& pictures);

/// `freeway sweep`.
struct SweepCommand {
  std::string sweep_path;
  std::string out_dir;
  unsigned jobs = 0;              ///< workers; 0: the hardware's concurrency
  bool resume = false;            ///< continue an interrupted sweep in out_dir
  int shard_index = 1;            ///< K of --shard K/N (1-based)
  int shard_count = 1;            ///< N of --shard K/N
  std::optional<double> timeout;  ///< seconds per run; overrides the sweep file's
  /// Run each run in its own child process (fork), so that a crash is recorded and a
  /// run over the timeout is stopped. false: in the worker thread; a run over the
  /// timeout is then recorded as a timeout only once it has finished.
  bool isolate = true;
  /// How progress is shown on stderr.
  enum class Progress { automatic, bar, lines, none };
  Progress progress = Progress::automatic;  ///< automatic: a bar on a terminal, else lines
  bool reports = true;                      ///< write the reports at the end
  std::string version = "";                 ///< the program's version, for the reports
};

/// Runs a sweep: loads and checks the file, lists the runs of the shard, skips those
/// already in DIR/results.jsonl (with --resume), runs the rest on the worker pool, each
/// appended as one line (a single write, then fsync) as soon as it finishes, and writes
/// the reports. Exit 0 when every run was recorded with status "ok", 1 when some run
/// ended in an error, a crash or a timeout, 2 on bad input.
int sweep(const SweepCommand& cmd, std::ostream& out, std::ostream& err);

/// `freeway merge DIR... --out DIR`: joins the results of shards (one record per id, the
/// first one found; ordered by run index), copies their pictures and writes the reports.
/// Exit 0, or 2 on bad input.
int merge(const std::vector<std::string>& dirs, const std::string& out_dir, std::ostream& out, std::ostream& err);

/// The records of DIR/results.jsonl: complete, parseable lines only, one per id (the
/// first), sorted by run index. Problems (a torn last line, bad lines) go to `err`.
std::vector<RunRecord> read_results(const std::string& dir, std::ostream& err);

/// Parses "K/N" with 1 <= K <= N.
std::optional<std::pair<int, int>> parse_shard(const std::string& text);

}  // namespace freeway::harness
