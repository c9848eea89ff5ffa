#pragma once
// Running Slurm's programs for `freeway slurm` (not installed).

#include <string>
#include <vector>

namespace freeway::harness::detail {

/// What a program printed and how it ended.
struct ProgramResult {
  bool started = false;  ///< false: it could not be run (`error` says why)
  int code = -1;         ///< exit code; -1 when killed by a signal
  std::string out, err;  ///< its stdout and stderr
  std::string error;
};

/// Runs argv[0] (looked up in PATH) with the arguments as given, no shell, stdin from
/// /dev/null, and waits for it.
ProgramResult run_program(const std::vector<std::string>& argv);

}  // namespace freeway::harness::detail
