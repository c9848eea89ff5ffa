// Child processes: fork() safe in the sanitizer build, and one external program run with
// piped standard streams, its own process group, a time limit and an output size limit.

#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <thread>

#ifdef __has_feature
#if __has_feature(address_sanitizer)
// AddressSanitizer before LLVM 18 takes no locks around fork(): a child forked while another
// thread holds one of its allocator or stack-depot locks deadlocks on its first allocation.
// The sanitizer build (scripts/sanitize) holds them across the fork, as LLVM 18 does itself.
namespace __asan {
void asan_mz_force_lock();
void asan_mz_force_unlock();
}  // namespace __asan
namespace __sanitizer {
void StackDepotLockAll();
void StackDepotUnlockAll();
}  // namespace __sanitizer
#define FREEWAY_SANITIZER_FORK_LOCKS 1
#endif
#endif

namespace freeway::harness::detail {

pid_t fork_process() {
#ifdef FREEWAY_SANITIZER_FORK_LOCKS
  __asan::asan_mz_force_lock();
  __sanitizer::StackDepotLockAll();
  const pid_t pid = ::fork();
  __sanitizer::StackDepotUnlockAll();
  __asan::asan_mz_force_unlock();
  return pid;
#else
  return ::fork();
#endif
}

std::string signal_text(int sig) {
  const char* name = ::strsignal(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : std::string());
}

std::string last_lines(const std::string& text, std::size_t lines) {
  std::size_t end = text.size();
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r')) --end;
  std::size_t start = end;
  std::size_t seen = 0;
  while (start > 0) {
    if (text[start - 1] == '\n' && ++seen == lines) break;
    --start;
  }
  return text.substr(start, end - start);
}

namespace {

using Clock = std::chrono::steady_clock;

/// The program's path: argv[0] itself when it names a path, else the first executable
/// file of that name on the PATH of `env` (or of this process when `env` has none).
std::optional<std::string> find_program(const std::string& name, const std::vector<std::string>& env) {
  if (name.find('/') != std::string::npos) return name;
  std::string path;
  bool have_path = false;
  for (const std::string& e : env) {
    if (e.rfind("PATH=", 0) == 0) {
      path = std::string(std::string_view(e).substr(5));
      have_path = true;
    }
  }
  if (!have_path) {
    const char* p = std::getenv("PATH");
    path = p ? p : "/usr/local/bin:/usr/bin:/bin";
  }
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t colon = std::min(path.find(':', start), path.size());
    std::string candidate(std::string_view(path).substr(start, colon - start));
    if (candidate.empty()) candidate.push_back('.');  // an empty PATH entry is the current folder
    candidate.push_back('/');
    candidate.append(name);
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
    start = colon + 1;
  }
  return std::nullopt;
}

void set_nonblocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

/// Blocks SIGPIPE in this thread while it lives (a write to a closed pipe fails with EPIPE
/// instead of killing freeway), and discards a pending one before it goes.
class PipeSignalBlock {
 public:
  PipeSignalBlock() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~PipeSignalBlock() {
    const timespec zero{0, 0};
    while (sigtimedwait(&set_, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  PipeSignalBlock(const PipeSignalBlock&) = delete;
  PipeSignalBlock& operator=(const PipeSignalBlock&) = delete;

 private:
  sigset_t set_{}, old_{};
};

}  // namespace

ProcessResult run_process(const ProcessSpec& spec) {
  ProcessResult result;
  const auto t0 = Clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  if (spec.argv.empty() || spec.argv[0].empty()) {
    result.error = "no program given";
    return result;
  }
  const std::optional<std::string> program = find_program(spec.argv[0], spec.env);
  if (!program) {
    result.error = "cannot start " + spec.argv[0] + ": no such program on PATH";
    return result;
  }
  // Everything the child needs, made before fork(): after it, only async-signal-safe calls.
  std::vector<std::string> args = spec.argv, env = spec.env;
  std::vector<char*> argv, envp;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  int in[2] = {-1, -1}, out[2] = {-1, -1}, err[2] = {-1, -1}, status_pipe[2] = {-1, -1};
  auto close_all = [&] {
    for (int* p : {in, out, err, status_pipe}) {
      close_fd(p[0]);
      close_fd(p[1]);
    }
  };
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0 ||
      ::pipe2(status_pipe, O_CLOEXEC) != 0) {
    result.error = std::string("cannot make pipes: ") + std::strerror(errno);
    close_all();
    return result;
  }
  PipeSignalBlock no_sigpipe;
  const pid_t parent = ::getpid();
  const pid_t pid = fork_process();
  if (pid < 0) {
    result.error = std::string("cannot start a process: ") + std::strerror(errno);
    close_all();
    return result;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the line above
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    const unsigned keep = static_cast<unsigned>(status_pipe[1]);
    if (keep > 3) ::close_range(3, keep - 1, 0);
    ::close_range(keep + 1, ~0u, 0);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    ::execve(program->c_str(), argv.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] const ssize_t n = ::write(status_pipe[1], &e, sizeof e);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that the group exists whichever runs first
  close_fd(in[0]);
  close_fd(out[1]);
  close_fd(err[1]);
  close_fd(status_pipe[1]);
  int exec_errno = 0;
  ssize_t got = 0;
  do {
    got = ::read(status_pipe[0], &exec_errno, sizeof exec_errno);
  } while (got < 0 && errno == EINTR);
  close_fd(status_pipe[0]);
  int status = 0;
  auto reap = [&] {
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  };
  if (got == static_cast<ssize_t>(sizeof exec_errno)) {
    reap();
    close_all();
    result.error = "cannot start " + spec.argv[0] + ": " + std::strerror(exec_errno);
    result.seconds = seconds();
    return result;
  }

  set_nonblocking(in[1]);
  set_nonblocking(out[0]);
  set_nonblocking(err[0]);
  std::size_t written = 0;
  if (spec.input.empty()) close_fd(in[1]);
  bool reaped = false;
  std::optional<ProcessResult::End> stopped;  // timed_out or output_limit
  char buf[1 << 16];
  auto keep_tail = [&] {
    if (result.stderr_.size() > spec.stderr_tail) {
      result.stderr_.erase(0, result.stderr_.size() - spec.stderr_tail);
    }
  };
  // Reads what `fd` has now; false at end of file (or a read error).
  auto drain = [&](int& fd, bool is_out) {
    while (fd >= 0) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (n <= 0) {
        close_fd(fd);
        return;
      }
      if (is_out) {
        const std::size_t room = spec.output_limit - std::min(spec.output_limit, result.output.size());
        const std::size_t take = std::min(room, static_cast<std::size_t>(n));
        result.output.append(buf, take);
        if (take < static_cast<std::size_t>(n)) {
          stopped = ProcessResult::End::output_limit;
          return;
        }
      } else {
        result.stderr_.append(buf, static_cast<std::size_t>(n));
        keep_tail();
      }
    }
  };
  while (!stopped && (out[0] >= 0 || err[0] >= 0 || !reaped)) {
    int wait_ms = 50;  // also the period at which an exited child is noticed
    if (spec.time_limit) {
      const double left_ms = (*spec.time_limit - seconds()) * 1000.0;
      if (left_ms <= 0) {
        stopped = ProcessResult::End::timed_out;
        drain(err[0], false);  // what it said before, for the message
        break;
      }
      wait_ms = static_cast<int>(std::ceil(std::min(left_ms, 50.0)));
    }
    pollfd fds[3];
    nfds_t nfds = 0;
    int* order[3];
    for (int* fd : {&in[1], &out[0], &err[0]}) {
      if (*fd < 0) continue;
      fds[nfds] = pollfd{*fd, static_cast<short>(fd == &in[1] ? POLLOUT : POLLIN), 0};
      order[nfds++] = fd;
    }
    const int r = nfds ? ::poll(fds, nfds, wait_ms) : 0;
    if (nfds == 0) std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
    if (r < 0 && errno != EINTR) break;
    for (nfds_t i = 0; r > 0 && i < nfds; ++i) {
      if (fds[i].revents == 0) continue;
      if (order[i] == &in[1]) {
        const ssize_t n = ::write(in[1], spec.input.data() + written, spec.input.size() - written);
        if (n > 0) written += static_cast<std::size_t>(n);
        if ((n < 0 && errno != EAGAIN && errno != EINTR) || written == spec.input.size()) close_fd(in[1]);
      } else {
        drain(*order[i], order[i] == &out[0]);
      }
    }
    if (!reaped && ::waitpid(pid, &status, WNOHANG) == pid) {
      reaped = true;
      // The program is done; what it wrote is in the pipes. A process it left behind
      // may hold them open: read what is there and stop.
      drain(out[0], true);
      drain(err[0], false);
      break;
    }
  }
  ::kill(-pid, SIGKILL);
  if (!reaped) reap();
  close_all();
  result.seconds = seconds();
  if (stopped) {
    result.end = *stopped;
  } else if (WIFSIGNALED(status)) {
    result.end = ProcessResult::End::signaled;
    result.code = WTERMSIG(status);
  } else {
    result.end = ProcessResult::End::exited;
    result.code = WEXITSTATUS(status);
  }
  return result;
}

}  // namespace freeway::harness::detail
