#pragma once
/// Sweep results as OMPL benchmark log files (the format ompl::tools::Benchmark writes
/// and ompl_benchmark_statistics reads into an SQLite database): one experiment per
/// scenario, each planner configuration one planner, one run line per run.

#include <iosfwd>
#include <string>
#include <vector>

#include "freeway/harness/run_record.hpp"

namespace freeway::harness {

/// What the preamble of a log says about the machine and the sweep.
struct OmplLogInfo {
  std::string version = "0";           ///< "freeway version <version>"
  std::string hostname = "localhost";  ///< one word
  std::string date;                    ///< when the sweep started (ISO 8601)
  std::string cpuinfo;                 ///< free text
  double time_limit = 0.0;             ///< seconds per run (0 when there is none)
};

/// The per-run properties, in order, as "name TYPE" (TYPE is REAL, INTEGER, BOOLEAN or
/// ENUM): time, solved, approximate solution, solution length, solution clearance,
/// solution segments, status, verdict, simulated clearance, contacts, reached goal,
/// max tracking error, execution time, graph states, graph motions, seed.
const std::vector<std::string>& ompl_run_properties();

/// One log file: the experiment `experiment` (one word) with the records of one
/// scenario, one planner per planner label in order of first appearance. Every run
/// line's values end with "; "; values a run does not have are empty.
std::string ompl_log(const std::string& experiment, const std::vector<const RunRecord*>& records,
                     const OmplLogInfo& info);

/// Writes DIR/ompl/<scenario>.log for every scenario of the records (file names with
/// characters other than letters, digits, '.', '_' and '-' replaced by '_'). Returns
/// false (reason on `err`) when a file cannot be written.
bool write_ompl_logs(const std::string& dir, const std::vector<RunRecord>& records, const OmplLogInfo& info,
                     std::ostream& err);

/// The machine's host name (first word) and CPU model, for OmplLogInfo.
OmplLogInfo local_ompl_info();

}  // namespace freeway::harness
