// One sweep run in a child process of its own (fork), so that a crash is recorded and a
// run over the timeout is stopped.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "process.hpp"
#include "sweep_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
using scenarios::SweepSpec;

namespace detail {

RunRecord run_isolated(const SweepSpec& spec, const SweepRun& run, const RunPictures& pics,
                       std::optional<double> timeout) {
  const auto t0 = Clock::now();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return run_one(spec, run, pics);
  const pid_t pid = fork_process();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return run_one(spec, run, pics);
  }
  if (pid == 0) {
    // Keep only the standard streams and this run's pipe: the results file (and its
    // lock) stays with the sweep, and the pipes of runs that other workers started at
    // the same time must not stay open here, or their readers would wait for this run.
    const unsigned keep = static_cast<unsigned>(fds[1]);
    if (keep > 3) ::close_range(3, keep - 1, 0);
    ::close_range(keep + 1, ~0u, 0);
    ::signal(SIGPIPE, SIG_DFL);
    std::string text = json(run_one(spec, run, pics)).dump();
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
      const ssize_t n = ::write(fds[1], p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        ::_exit(3);
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string text;
  bool timed_out = false;
  char buf[1 << 16];
  while (true) {
    int wait_ms = -1;
    if (timeout) {
      const double left = *timeout * 1000.0 - ms_since(t0);
      if (left <= 0) {
        timed_out = true;
        break;
      }
      wait_ms = static_cast<int>(std::ceil(std::min(left, 1e9)));
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int r = ::poll(&pfd, 1, wait_ms);
    if (r < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (r == 0) continue;  // the deadline check above ends the wait
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const double total = ms_since(t0);
  if (timed_out) {
    std::ostringstream m;
    m << "no result within " << *timeout << " s; the run was stopped";
    return failed_record(spec, run, "timeout", m.str(), total);
  }
  if (WIFSIGNALED(status)) {
    return failed_record(spec, run, "crashed", "the run's process was killed by " + signal_text(WTERMSIG(status)),
                         total);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return failed_record(spec, run, "crashed",
                         "the run's process exited with code " + std::to_string(WEXITSTATUS(status)), total);
  }
  const json rec = json::parse(text, nullptr, false);
  if (rec.is_discarded() || !rec.is_object()) {
    return failed_record(spec, run, "crashed", "the run's process sent no record", total);
  }
  try {
    return rec.get<RunRecord>();
  } catch (const BadRecord& e) {
    return failed_record(spec, run, "crashed", std::string("the run's process sent a bad record: ") + e.what(), total);
  }
}

}  // namespace detail

}  // namespace freeway::harness
