#include "freeway/render/video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "freeway/core/fd_io.hpp"

extern char** environ;

namespace freeway::render {
namespace {

bool is_executable_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::optional<std::string> find_executable(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    if (is_executable_file(name)) return name;
    return std::nullopt;
  }
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find(':', begin);
    if (end == std::string::npos) end = path.size();
    const std::string dir = end > begin ? path.substr(begin, end - begin) : std::string(".");
    const std::string candidate = dir + "/" + name;
    if (is_executable_file(candidate)) return candidate;
    begin = end + 1;
  }
  return std::nullopt;
}

struct VideoWriter::Impl {
  std::string path;
  int width = 0, height = 0;
  VideoOptions opt;
  pid_t pid = -1;
  int pipe_fd = -1;  // write end of ffmpeg's stdin
  int log_fd = -1;   // ffmpeg's stderr (an unlinked temporary file)
  std::size_t frames = 0;
  bool closed = false;

  // The frame queue drained by the writer thread.
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::vector<std::uint8_t>> queue;
  std::vector<std::vector<std::uint8_t>> spare;
  bool stop = false;
  bool broken = false;  // a write to ffmpeg failed
  std::string broken_reason;
  std::thread worker;
  static constexpr std::size_t kQueueDepth = 2;
  // vmsplice lends a frame's pages to the pipe instead of copying them: such a buffer is
  // kept in `lent` (with the byte count sent up to its end) until ffmpeg has read it, and
  // only then reused. Buffers are freed after ffmpeg has exited.
  bool lend = true;        // false once vmsplice turned out unavailable: write() instead
  std::uint64_t sent = 0;  // bytes handed to the pipe
  std::deque<std::pair<std::vector<std::uint8_t>, std::uint64_t>> lent;

  std::string prefix() const { return "cannot write video " + path + ": "; }

  /// A buffer of an earlier frame to copy the next one into (empty when there is none).
  std::vector<std::uint8_t> take_spare() {
    std::lock_guard lock(m);
    if (spare.empty()) return {};
    std::vector<std::uint8_t> b = std::move(spare.back());
    spare.pop_back();
    return b;
  }

  ~Impl() { finish(); }

  void start() {
    const auto exe = find_executable(opt.ffmpeg);
    if (!exe) {
      if (opt.ffmpeg.find('/') != std::string::npos) {
        throw VideoError(prefix() + "ffmpeg executable '" + opt.ffmpeg +
                         "' not found or not executable; install the Debian package 'ffmpeg' "
                         "(apt-get install ffmpeg) or pass its path");
      }
      throw VideoError(prefix() + "'" + opt.ffmpeg +
                       "' not found on PATH; install the Debian package 'ffmpeg' "
                       "(apt-get install ffmpeg)");
    }

    std::vector<std::string> args = {*exe,        "-y",
                                     "-loglevel", "error",
                                     "-f",        "rawvideo",
                                     "-pix_fmt",  "rgb24",
                                     "-s",        std::to_string(width) + "x" + std::to_string(height),
                                     "-r",        number(opt.fps),
                                     "-i",        "-"};
    if (width % 2 || height % 2) {
      // yuv420p needs even sizes: pad by one pixel on the right/bottom.
      args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
    }
    args.insert(args.end(), {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", opt.preset, "file:" + path});

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      throw VideoError(prefix() + "pipe: " + std::strerror(errno));
    }
#ifdef F_SETPIPE_SZ
    ::fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);  // fewer wake-ups per frame; best effort
#endif
    std::string log_name = (std::filesystem::temp_directory_path() / "freeway-ffmpeg-XXXXXX").string();
    log_fd = ::mkostemp(log_name.data(), O_CLOEXEC);
    if (log_fd >= 0) ::unlink(log_name.c_str());

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    if (log_fd >= 0) posix_spawn_file_actions_adddup2(&fa, log_fd, 2);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = ::posix_spawn(&pid, exe->c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[0]);
    if (rc != 0) {
      ::close(fds[1]);
      pid = -1;
      throw VideoError(prefix() + "cannot start " + *exe + ": " + std::strerror(rc));
    }
    pipe_fd = fds[1];
    worker = std::thread([this] { run(); });
  }

  void run() {
    // A broken pipe must not kill the process: block SIGPIPE in this thread, so write()
    // fails with EPIPE instead, and discard the pending signal before leaving.
    sigset_t pipe_set;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_set, nullptr);
    for (;;) {
      std::vector<std::uint8_t> frame;
      {
        std::unique_lock lock(m);
        cv.wait(lock, [&] { return stop || !queue.empty(); });
        if (queue.empty()) break;
        frame = std::move(queue.front());
        queue.pop_front();
      }
      cv.notify_all();
      const bool ok = !broken && send(frame);
      const int err = errno;
      // What ffmpeg has read so far: the bytes sent less those still in the pipe.
      int unread = 0;
      const bool known = lend && ::ioctl(pipe_fd, FIONREAD, &unread) == 0;
      std::lock_guard lock(m);
      if (!ok && !broken) {
        broken = true;
        broken_reason = std::strerror(err);
      }
      if (lend && ok) {
        lent.emplace_back(std::move(frame), sent);
      } else {
        spare.push_back(std::move(frame));
      }
      if (!known) lend = false;  // keep what is lent until the end, copy from now on
      while (known && !lent.empty() && lent.front().second + std::uint64_t(unread) <= sent) {
        spare.push_back(std::move(lent.front().first));
        lent.pop_front();
      }
    }
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
    }
  }

  /// Puts all of `f` into the pipe, lending its pages with vmsplice where the kernel
  /// allows it (from the first frame on), else writing it; false (errno set) on errors.
  bool send(const std::vector<std::uint8_t>& f) {
    std::size_t done = 0;
    while (lend && done < f.size()) {
      iovec iov{const_cast<std::uint8_t*>(f.data()) + done, f.size() - done};
      const ssize_t n = ::vmsplice(pipe_fd, &iov, 1, 0);
      if (n > 0) {
        done += std::size_t(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && sent == 0 && done == 0 && (errno == EINVAL || errno == ENOSYS || errno == EPERM)) {
        lend = false;  // not on this pipe or kernel: write instead
      } else {
        return false;
      }
    }
    if (!lend && !write_all(pipe_fd, f.data() + done, f.size() - done)) return false;
    sent += f.size();
    return true;
  }

  /// Stops the writer, closes the pipe and reaps ffmpeg; an empty string when all went
  /// well, else what went wrong.
  std::string finish() {
    if (closed) return {};
    closed = true;
    {
      std::lock_guard lock(m);
      stop = true;
    }
    cv.notify_all();
    if (worker.joinable()) worker.join();
    if (pipe_fd >= 0) ::close(pipe_fd);
    pipe_fd = -1;
    int status = 0;
    if (pid > 0) {
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    pid = -1;
    std::string log;
    if (log_fd >= 0) {
      ::lseek(log_fd, 0, SEEK_SET);
      char buf[4096];
      ssize_t n;
      while ((n = ::read(log_fd, buf, sizeof buf)) > 0 && log.size() < 16384) log.append(buf, n);
      ::close(log_fd);
      log_fd = -1;
    }
    while (!log.empty() && (log.back() == '\n' || log.back() == '\r')) log.pop_back();
    const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (exited_ok && !broken) return {};
    std::string what = prefix() + "ffmpeg ";
    if (WIFEXITED(status)) {
      what += "exited with status " + std::to_string(WEXITSTATUS(status));
    } else if (WIFSIGNALED(status)) {
      what += "was killed by signal " + std::to_string(WTERMSIG(status));
    } else {
      what += "stopped accepting frames (" + broken_reason + ")";
    }
    if (!log.empty()) what += ": " + log;
    return what;
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->width = width;
  impl_->height = height;
  impl_->opt = options;
  if (width < 1 || height < 1) {
    throw VideoError(impl_->prefix() + "invalid frame size " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(options.fps > 0.0) || !std::isfinite(options.fps)) {
    throw VideoError(impl_->prefix() + "invalid fps " + number(options.fps));
  }
  impl_->start();
}

VideoWriter::~VideoWriter() = default;  // Impl's destructor finishes the video
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;

void VideoWriter::write(const Image& frame) {
  Image copy;
  copy.width = frame.width;
  copy.height = frame.height;
  copy.pixels = impl_ ? impl_->take_spare() : std::vector<std::uint8_t>{};
  copy.pixels.assign(frame.pixels.begin(), frame.pixels.end());
  write(std::move(copy));
}

void VideoWriter::write(Image&& frame) {
  if (!impl_) throw VideoError("cannot write video: moved-from writer");
  Impl& d = *impl_;
  if (d.closed) throw VideoError(d.prefix() + "writer already closed");
  if (frame.width != d.width || frame.height != d.height ||
      frame.pixels.size() != std::size_t(d.width) * d.height * 3) {
    throw VideoError(d.prefix() + "frame is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     ", video is " + std::to_string(d.width) + "x" + std::to_string(d.height));
  }
  std::vector<std::uint8_t> back;
  {
    std::unique_lock lock(d.m);
    d.cv.wait(lock, [&] { return d.broken || d.queue.size() < Impl::kQueueDepth; });
    if (!d.broken) {
      if (!d.spare.empty()) {
        back = std::move(d.spare.back());
        d.spare.pop_back();
      }
      d.queue.push_back(std::move(frame.pixels));
    }
  }
  if (d.broken) {
    const std::string what = d.finish();
    throw VideoError(what.empty() ? d.prefix() + "ffmpeg stopped accepting frames" : what);
  }
  frame.pixels = std::move(back);
  d.cv.notify_all();
  ++d.frames;
}

void VideoWriter::close() {
  if (!impl_) return;
  const std::string what = impl_->finish();
  if (!what.empty()) throw VideoError(what);
}

std::size_t VideoWriter::frames() const {
  return impl_ ? impl_->frames : 0;
}
const std::string& VideoWriter::path() const {
  static const std::string none;
  return impl_ ? impl_->path : none;
}

std::size_t video_frame_count(double duration, double fps) {
  if (!(duration >= 0.0) || !(fps > 0.0)) return 0;
  return std::size_t(std::floor(duration * fps + 1e-9)) + 1;
}

std::vector<FrameSample> frame_schedule(std::size_t samples, double dt, double fps) {
  if (!(dt > 0.0)) throw std::invalid_argument("frame_schedule: dt must be positive");
  if (!(fps > 0.0)) throw std::invalid_argument("frame_schedule: fps must be positive");
  std::vector<FrameSample> out;
  if (samples == 0) return out;
  const double duration = double(samples - 1) * dt;
  const std::size_t n = video_frame_count(duration, fps);
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = double(k) / fps;
    const auto nearest = std::size_t(std::llround(t / dt));
    out.push_back({k, t, std::min(nearest, samples - 1)});
  }
  return out;
}

std::string frame_path(const std::string& dir, std::size_t index) {
  char name[48];
  std::snprintf(name, sizeof name, "frame_%06zu.png", index);
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace freeway::render
