// Sweep runs in child processes (fork): each worker keeps one child that runs the runs it
// is sent one after the other, so that a crash is recorded and a run over the timeout is
// stopped, while the planners' caches of a world (its C-space, Voronoi diagram or grid)
// serve every run of that world the child is given.

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "freeway/core/fd_io.hpp"
#include "process.hpp"
#include "sweep_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
using scenarios::SweepSpec;

namespace detail {

namespace {

/// The child: reads the address of a SweepRun (valid here: the child is a copy of the
/// sweep's memory when it was forked), runs it and answers with the record as one line
/// of JSON (a compact dump has no newline of its own); exits when the sweep closes the
/// pipe.
[[noreturn]] void child_loop(const SweepSpec& spec, const RunPictures& pics, int in, int out) {
  while (true) {
    std::uintptr_t address = 0;
    if (!read_all(in, &address, sizeof address)) ::_exit(0);
    const SweepRun& run = *reinterpret_cast<const SweepRun*>(address);
    const std::string line = json(run_one(spec, run, pics)).dump() + "\n";
    if (!write_all(out, line.data(), line.size())) ::_exit(3);
  }
}

/// Blocks (SIG_BLOCK) or unblocks (SIG_UNBLOCK) SIGPIPE in the calling thread.
void mask_sigpipe(int how) {
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  ::pthread_sigmask(how, &pipe_signal, nullptr);
}

}  // namespace

IsolatedWorker::IsolatedWorker() {
  // A write to a child that has just died must fail with EPIPE, not end the sweep: the
  // signal is blocked in this worker's thread (the only writer of its pipe).
  mask_sigpipe(SIG_BLOCK);
}

IsolatedWorker::~IsolatedWorker() {
  stop(false);
}

int IsolatedWorker::stop(bool kill) {
  if (pid_ <= 0) return 0;
  ::close(to_child_);
  ::close(from_child_);
  if (kill) ::kill(pid_, SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return status;
}

bool IsolatedWorker::start(const SweepSpec& spec, const RunPictures& pics) {
  int down[2], up[2];
  if (::pipe2(down, O_CLOEXEC) != 0) return false;
  if (::pipe2(up, O_CLOEXEC) != 0) {
    ::close(down[0]);
    ::close(down[1]);
    return false;
  }
  const pid_t pid = fork_process();
  if (pid < 0) {
    for (int fd : {down[0], down[1], up[0], up[1]}) ::close(fd);
    return false;
  }
  if (pid == 0) {
    // Keep only the standard streams and this child's two pipe ends: the results file
    // (and its lock) stays with the sweep, and the pipes of other workers' children must
    // not stay open here, or those children would not see their end of input.
    const unsigned lo = static_cast<unsigned>(std::min(down[0], up[1]));
    const unsigned hi = static_cast<unsigned>(std::max(down[0], up[1]));
    if (lo > 3) ::close_range(3, lo - 1, 0);
    if (hi > lo + 1) ::close_range(lo + 1, hi - 1, 0);
    ::close_range(hi + 1, ~0u, 0);
    mask_sigpipe(SIG_UNBLOCK);
    ::signal(SIGPIPE, SIG_DFL);
    child_loop(spec, pics, down[0], up[1]);
  }
  ::close(down[0]);
  ::close(up[1]);
  pid_ = pid;
  to_child_ = down[1];
  from_child_ = up[0];
  return true;
}

RunRecord IsolatedWorker::run(const SweepSpec& spec, const SweepRun& run, const RunPictures& pics,
                              std::optional<double> timeout) {
  const auto t0 = Clock::now();
  if (pid_ <= 0 && !start(spec, pics)) return run_one(spec, run, pics);
  const std::uintptr_t address = reinterpret_cast<std::uintptr_t>(&run);
  bool sent = write_all(to_child_, &address, sizeof address);
  if (!sent) {
    // The child ended while it waited for this run (killed from outside, say): the run
    // gets a new one.
    stop(true);
    sent = start(spec, pics) && write_all(to_child_, &address, sizeof address);
    if (pid_ <= 0) return run_one(spec, run, pics);
  }

  // The answer: one line, within the deadline. The child writes nothing more until it
  // is sent the next run, so the line ends what there is to read.
  std::string text;
  bool timed_out = false, closed = !sent;
  char buf[1 << 16];
  while (!closed && (text.empty() || text.back() != '\n')) {
    int wait_ms = -1;
    if (timeout) {
      const double left = *timeout * 1000.0 - ms_since(t0);
      if (left <= 0) {
        timed_out = true;
        break;
      }
      wait_ms = static_cast<int>(std::ceil(std::min(left, 1e9)));
    }
    pollfd pfd{from_child_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, wait_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) continue;  // the deadline check above ends the wait
    const ssize_t n = r < 0 ? -1 : ::read(from_child_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      closed = true;
      break;
    }
    text.append(buf, static_cast<std::size_t>(n));
  }
  const double total = ms_since(t0);
  if (timed_out) {
    stop(true);
    std::ostringstream m;
    m << "no result within " << *timeout << " s; the run was stopped";
    return failed_record(spec, run, "timeout", m.str(), total);
  }
  if (closed) {
    // The child died (or closed its pipe) during this run.
    const int status = stop(false);
    if (WIFSIGNALED(status)) {
      return failed_record(spec, run, "crashed", "the run's process was killed by " + signal_text(WTERMSIG(status)),
                           total);
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
      return failed_record(spec, run, "crashed",
                           "the run's process exited with code " + std::to_string(WEXITSTATUS(status)), total);
    }
    return failed_record(spec, run, "crashed", "the run's process sent no record", total);
  }
  const json rec = json::parse(text, nullptr, false);
  if (rec.is_discarded() || !rec.is_object()) {
    stop(true);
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
