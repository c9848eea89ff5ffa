// results.jsonl: appended one record line at a time, read back (torn and bad lines
// reported and skipped), one record per id; and the sweep folder's manifest.json.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <set>
#include <thread>

#include "freeway/core/fd_io.hpp"
#include "freeway/scenarios/load.hpp"
#include "sweep_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace detail {

std::string results_path(const std::string& dir) {
  return (fs::path(dir) / "results.jsonl").string();
}
std::string manifest_path(const std::string& dir) {
  return (fs::path(dir) / "manifest.json").string();
}

ResultsFile::~ResultsFile() {
  if (fd_ >= 0) ::close(fd_);
}

bool ResultsFile::open(const std::string& path, std::string& error) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  // A run's child process of a sweep that was just killed may hold the file for a
  // moment after its parent is gone: wait a little before giving up.
  for (int attempt = 0; ::flock(fd_, LOCK_EX | LOCK_NB) != 0; ++attempt) {
    if (errno != EWOULDBLOCK || attempt == 50) {
      error = "another sweep is writing to " + path;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return true;
}

bool ResultsFile::append(const RunRecord& record) {
  const std::string line = json(record).dump() + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  return write_all(fd_, line.data(), line.size()) && ::fsync(fd_) == 0;
}

std::size_t drop_torn_line(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size == 0) return 0;
  const std::string text = scenarios::read_text_file(path);
  if (text.back() == '\n') return 0;
  const auto last = text.rfind('\n');
  const std::size_t keep = last == std::string::npos ? 0 : last + 1;
  if (::truncate(path.c_str(), static_cast<off_t>(keep)) != 0) return 0;
  return text.size() - keep;
}

std::vector<RunRecord> parse_results(const std::string& path, std::ostream& err) {
  std::vector<RunRecord> out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  std::string text;
  try {
    text = scenarios::read_text_file(path);
  } catch (const std::exception& e) {
    err << e.what() << "\n";
    return out;
  }
  std::size_t start = 0, line_no = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    ++line_no;
    if (end == std::string::npos) {
      err << path << ":" << line_no << ": torn last line (no newline) ignored\n";
      break;
    }
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    try {
      std::optional<RunRecord> r = record_from_line(line, path, line_no);
      if (!r) {
        err << path << ":" << line_no << ": not a run record; skipped\n";
        continue;
      }
      out.push_back(std::move(*r));
    } catch (const BadRecord& e) {
      err << e.what() << "; skipped\n";
    }
  }
  return out;
}

std::vector<RunRecord> unique_sorted(std::vector<RunRecord> records) {
  std::set<std::string> seen;
  std::vector<RunRecord> out;
  for (RunRecord& r : records) {
    if (seen.insert(r.run.id).second) out.push_back(std::move(r));
  }
  std::stable_sort(out.begin(), out.end(), [](const RunRecord& a, const RunRecord& b) {
    if (a.run.index != b.run.index) return a.run.index < b.run.index;
    return a.run.id < b.run.id;
  });
  return out;
}

json read_manifest(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(manifest_path(dir), ec)) return json::object();
  try {
    json j = json::parse(scenarios::read_text_file(manifest_path(dir)));
    return j.is_object() ? j : json::object();
  } catch (const std::exception&) {
    return json::object();
  }
}

}  // namespace detail

std::vector<RunRecord> read_results(const std::string& dir, std::ostream& err) {
  return detail::unique_sorted(detail::parse_results(detail::results_path(dir), err));
}

}  // namespace freeway::harness
