#pragma once
// Child processes of the harness (not installed): fork() that is safe in the sanitizer
// build, and one external program run to completion with its standard streams piped,
// in its own process group, under a time limit and an output size limit.

#include <sys/types.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace freeway::harness::detail {

/// fork(), with the sanitizer runtime's locks held across it in the sanitizer build (a
/// child forked while another thread holds one of them would deadlock).
pid_t fork_process();

/// "signal 11 (Segmentation fault)".
std::string signal_text(int sig);

struct ProcessSpec {
  std::vector<std::string> argv;     ///< argv[0] is the program: a path, or a name looked up on PATH
  std::vector<std::string> env;      ///< the whole environment, "NAME=value" each
  std::string input;                 ///< written to the standard input, which is then closed
  std::optional<double> time_limit;  ///< seconds from the start; then the process group is killed
  std::size_t output_limit = 0;      ///< bytes of standard output; beyond them the group is killed
  std::size_t stderr_tail = 4096;    ///< bytes of standard error kept (the last ones)
};

struct ProcessResult {
  enum class End { exited, signaled, timed_out, output_limit, not_started };
  End end = End::not_started;
  int code = 0;         ///< exit status (exited) or signal number (signaled)
  std::string output;   ///< standard output (at most output_limit bytes)
  std::string stderr_;  ///< the last stderr_tail bytes of standard error
  std::string error;    ///< why it did not start (not_started)
  double seconds = 0;   ///< wall-clock time from start to end
};

/// Starts `spec.argv` (no shell) in a new process group with `spec.env`, in the current
/// working directory, writes `spec.input` to it and collects its output until it exits,
/// the time limit passes or the output exceeds its limit. Whatever the end, every process
/// left in the group is killed before this returns. The child also dies with the thread
/// that started it (PR_SET_PDEATHSIG). Never throws for what the program does.
ProcessResult run_process(const ProcessSpec& spec);

/// The last `lines` lines of `text` (without a trailing newline).
std::string last_lines(const std::string& text, std::size_t lines);

}  // namespace freeway::harness::detail
