#pragma once
/// Sweeps on a Slurm cluster: `freeway slurm` writes a job-array script (array task i runs
/// shard i+1 of N into DIR/shards/i with --resume) and a merge job that runs after the
/// array (afterany), submits both with sbatch, and reads their progress back
/// (`--status`) and resubmits the unfinished tasks (`--resubmit`). Every program is run
/// from an argument array (no shell); the scripts quote every path they hold.

#include <cstddef>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace freeway::harness {

/// The sbatch options of both jobs, as given to `freeway slurm`. Each is checked before
/// it is written into a script's `#SBATCH` lines.
struct SlurmOptions {
  std::string partition;                 ///< --partition; "" leaves the cluster's default
  std::string time;                      ///< --time, Slurm's formats (MM, HH:MM:SS, D-HH, ...); "" the default
  int cpus_per_task = 1;                 ///< --cpus-per-task, also the sweep's --jobs
  std::string mem;                       ///< --mem (e.g. 4G); "" the default
  std::vector<std::string> sbatch_args;  ///< extra arguments for both sbatch calls, one argument each
};

/// What DIR/slurm.json records (format "freeway/slurm@1"): the sweep, the scripts'
/// options and every submission. to_json and from_json here are the one place that
/// knows its keys.
struct SlurmJob {
  struct Submission {
    std::string array_job;   ///< the array's job id
    std::vector<int> tasks;  ///< the array task ids submitted (0-based shards)
    std::string merge_job;   ///< the merge job's id
    std::string submitted;   ///< UTC, ISO 8601
  };
  std::string name;      ///< the sweep's name
  std::string sweep;     ///< the sweep file, absolute
  std::string freeway;   ///< the freeway executable the jobs run, absolute
  std::size_t runs = 0;  ///< runs of the whole sweep
  int tasks = 0;         ///< N: array tasks and shards
  SlurmOptions options;
  std::vector<Submission> submissions;

  /// Runs of shard `task` (0-based): the indices i with i mod N = task.
  std::size_t shard_runs(int task) const;
};

void to_json(nlohmann::json& j, const SlurmJob& job);
/// Throws std::invalid_argument "JSON/POINTER: reason" for a document that is not one.
void from_json(const nlohmann::json& j, SlurmJob& job);

/// `freeway slurm SWEEP --out DIR --tasks N ...`.
struct SlurmCommand {
  std::string sweep_path;
  std::string out_dir;
  int tasks = 0;
  SlurmOptions options;
  bool dry_run = false;  ///< write the scripts and print the sbatch commands, submit nothing
  /// The freeway executable the jobs run; "" means this program (/proc/self/exe).
  std::string freeway;
};

/// Checks the sweep file and the options, writes DIR/sweep.sbatch, DIR/merge.sbatch and
/// DIR/slurm.json (and the empty shard folders), submits the array and then the merge
/// with --dependency=afterany on it, and prints the job ids. Exit 0; 2 on bad input, a
/// folder already submitted, or an sbatch that fails (its message is shown).
int slurm_submit(const SlurmCommand& cmd, std::ostream& out, std::ostream& err);

/// `freeway slurm --status DIR`: per shard the runs recorded out of its runs and the
/// array task's state (sacct when accounting answers, else squeue for queued and running
/// tasks and the shard folders for the rest), the merged results, the unfinished tasks
/// and the command that resubmits them. Exit 0 when every shard is complete, 1 when
/// some is not, 2 when DIR holds no readable slurm.json.
int slurm_status(const std::string& dir, std::ostream& out, std::ostream& err);

/// `freeway slurm --resubmit DIR`: submits the array again for the tasks whose shard is
/// incomplete and that are neither queued nor running (--array=LIST; --resume makes each
/// continue where it stopped), then the merge after them. Exit 0 (also when nothing is
/// left to do), 2 on bad input or a failing sbatch.
int slurm_resubmit(const std::string& dir, bool dry_run, std::ostream& out, std::ostream& err);

/// `s` as one bash word: unchanged when it holds only safe characters, else in single
/// quotes (a quote inside written '\'').
std::string shell_quote(const std::string& s);

}  // namespace freeway::harness
