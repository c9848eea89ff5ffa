#pragma once
// A real single-node Slurm cluster for the tests: munged, slurmctld and slurmd from
// Debian's packages, configured in a temporary folder (its own slurm.conf, ports, state
// and spool folders, munge key and socket), started by the test process and stopped,
// with every job cancelled, whatever the tests' outcome. SLURM_CONF is set in this
// process, so the freeway and Slurm commands the tests run talk to this cluster.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace slurm_test {

namespace fs = std::filesystem;

struct Output {
  int code = -1;
  std::string text;  // stdout and stderr
};

/// Runs a shell command line (of fixed words and paths the tests made) and collects
/// everything it prints.
inline Output shell(const std::string& command) {
  Output r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.text.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The last `lines` lines of a file, for failure messages.
inline std::string tail(const fs::path& p, std::size_t lines = 15) {
  const std::string t = read_text(p);
  std::size_t pos = t.size(), seen = 0;
  while (pos > 0 && seen <= lines) {
    pos = t.rfind('\n', pos - 1);
    if (pos == std::string::npos) {
      pos = 0;
      break;
    }
    ++seen;
  }
  return "--- " + p.filename().string() + ":\n" + t.substr(pos);
}

/// A TCP port on 127.0.0.1 that nothing listens on now.
inline int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  ::close(fd);
  return port;
}

class Cluster {
 public:
  Cluster() = default;
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;
  ~Cluster() { stop(); }

  /// Starts the daemons; "" when the node is up and idle, else why it is not (with the
  /// daemons' logs).
  std::string start() {
    for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo"}) {
      if (shell(std::string("command -v ") + tool).code != 0) {
        return std::string(tool) +
               " is not installed: the Slurm tests need Debian's slurm-wlm and munge "
               "(scripts/deps installs them)";
      }
    }
    root_ = fs::temp_directory_path() / ("freeway-slurm-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    for (const char* d : {"munge/key", "munge/run", "state", "spool", "log"}) fs::create_directories(root_ / d);
    fs::permissions(root_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                               fs::perms::others_read | fs::perms::others_exec);
    ::chmod((root_ / "munge").c_str(), 0755);
    ::chmod((root_ / "munge/run").c_str(), 0755);
    ::chmod((root_ / "munge/key").c_str(), 0700);
    const fs::path key = root_ / "munge/key/munge.key";
    {
      std::ifstream random("/dev/urandom", std::ios::binary);
      std::array<char, 1024> bytes{};
      random.read(bytes.data(), bytes.size());
      std::ofstream(key, std::ios::binary).write(bytes.data(), bytes.size());
    }
    ::chmod(key.c_str(), 0400);
    socket_ = root_ / "munge/run/munge.socket";
    pids_.push_back(spawn(
        {"munged", "--foreground", "--key-file=" + key.string(), "--socket=" + socket_.string(),
         "--pid-file=" + (root_ / "munge/run/munged.pid").string(), "--log-file=" + (root_ / "log/munged.log").string(),
         "--seed-file=" + (root_ / "munge/key/munged.seed").string()},
        root_ / "log/munged.out"));
    if (!wait_for([&] { return fs::exists(socket_); }, 10)) {
      return "munged did not create its socket within 10 s\n" + logs();
    }

    // The node as slurmd sees it: "NodeName=HOST CPUs=... RealMemory=...", then UpTime.
    const Output node = shell("slurmd -C");
    const std::string line = node.text.substr(0, node.text.find('\n'));
    if (node.code != 0 || line.rfind("NodeName=", 0) != 0) return "slurmd -C failed: " + node.text;
    host_ = line.substr(9, line.find(' ') - 9);
    const int ctld_port = free_port(), slurmd_port = free_port();
    std::ostringstream conf;
    const std::string user = shell("id -un").text.substr(0, shell("id -un").text.find('\n'));
    conf << "ClusterName=freeway-test\n"
         << "SlurmctldHost=" << host_ << "(127.0.0.1)\n"
         << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << slurmd_port << "\n"
         << "SlurmUser=" << user << "\nSlurmdUser=" << user << "\n"
         << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket_.string() << "\n"
         << "StateSaveLocation=" << (root_ / "state").string() << "\n"
         << "SlurmdSpoolDir=" << (root_ / "spool").string() << "\n"
         << "SlurmctldPidFile=" << (root_ / "state/slurmctld.pid").string() << "\n"
         << "SlurmdPidFile=" << (root_ / "spool/slurmd.pid").string() << "\n"
         << "SlurmctldLogFile=" << (root_ / "log/slurmctld.log").string() << "\n"
         << "SlurmdLogFile=" << (root_ / "log/slurmd.log").string() << "\n"
         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n"
         << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\n"
         << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\nSchedulerType=sched/builtin\n"
         << "MpiDefault=none\nMailProg=/bin/true\nReturnToService=2\nMinJobAge=600\nKillWait=2\n"
         << "SlurmctldTimeout=30\nSlurmdTimeout=30\nInactiveLimit=0\n"
         << line.substr(0, line.find(" UpTime")) << " NodeAddr=127.0.0.1 State=UNKNOWN\n"
         << "PartitionName=test Nodes=" << host_ << " Default=YES MaxTime=30:00 State=UP\n";
    conf_ = root_ / "slurm.conf";
    std::ofstream(conf_) << conf.str();
    ::setenv("SLURM_CONF", conf_.c_str(), 1);

    pids_.push_back(spawn({"slurmctld", "-D", "-i", "-f", conf_.string()}, root_ / "log/slurmctld.out"));
    pids_.push_back(spawn({"slurmd", "-D", "-f", conf_.string()}, root_ / "log/slurmd.out"));
    const bool idle = wait_for(
        [&] {
          const Output o = shell("sinfo --noheader --format=%T");
          return o.code == 0 && o.text.rfind("idle", 0) == 0;
        },
        30);
    if (!idle) return "the node did not come up idle within 30 s (sinfo: " + shell("sinfo").text + ")\n" + logs();
    return "";
  }

  /// Cancels every job, waits until none is left, then stops the daemons and removes the
  /// folder.
  void stop() {
    if (pids_.empty()) return;
    if (pids_.size() == 3) {
      shell("scancel --user=\"$(id -un)\"");
      wait_for([] { return shell("squeue --noheader").text.empty(); }, 30);
    }
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) {
      ::kill(*it, SIGTERM);
      const bool ended = wait_for([&] { return ::waitpid(*it, nullptr, WNOHANG) == *it; }, 10);
      if (!ended) {
        ::kill(*it, SIGKILL);
        ::waitpid(*it, nullptr, 0);
      }
    }
    pids_.clear();
    ::unsetenv("SLURM_CONF");
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  /// The daemons' logs, for failure messages.
  std::string logs() const {
    std::string t;
    for (const char* f : {"munged.out", "munged.log", "slurmctld.out", "slurmctld.log", "slurmd.out", "slurmd.log"}) {
      if (fs::exists(root_ / "log" / f)) t += tail(root_ / "log" / f);
    }
    return t;
  }

  const fs::path& root() const { return root_; }

  /// Polls `done` every 50 ms for up to `seconds`.
  template <class F>
  static bool wait_for(F done, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return done();
  }

 private:
  /// Starts a daemon in the foreground as a child of this process, which it does not
  /// outlive (PR_SET_PDEATHSIG), its output in `log`.
  static pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      std::FILE* f = std::fopen(log.c_str(), "w");
      if (f) {
        ::dup2(::fileno(f), 1);
        ::dup2(::fileno(f), 2);
      }
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    return pid;
  }

  fs::path root_, socket_, conf_;
  std::string host_;
  std::vector<pid_t> pids_;
};

}  // namespace slurm_test
