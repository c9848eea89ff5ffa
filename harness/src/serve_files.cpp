// What `freeway serve` may send from the disk and from the executable: the embedded page
// and bundled scenarios, and files inside the folders named on the command line.
#include <algorithm>
#include <cctype>
#include <system_error>

#include "serve_detail.hpp"

namespace freeway::harness::detail {

namespace fs = std::filesystem;

const EmbeddedFile* find_embedded(std::string_view name) {
  const EmbeddedFile* end = kEmbeddedFiles + kEmbeddedFileCount;
  const EmbeddedFile* f = std::find_if(kEmbeddedFiles, end, [&](const EmbeddedFile& e) { return e.name == name; });
  return f == end ? nullptr : f;
}

std::string content_type(std::string_view name) {
  static constexpr std::pair<std::string_view, std::string_view> kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".jsonl", "application/x-ndjson"},
      {".csv", "text/csv; charset=utf-8"},
      {".txt", "text/plain; charset=utf-8"},
      {".log", "text/plain; charset=utf-8"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".mp4", "video/mp4"},
  };
  for (const auto& [ext, type] : kTypes) {
    if (name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext) return std::string(type);
  }
  return "application/octet-stream";
}

namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

bool inside(const fs::path& root, const fs::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}

}  // namespace

std::optional<fs::path> served_file(const fs::path& root, std::string_view relative, std::string_view raw,
                                    std::string& reason) {
  const std::string encoded = lower(raw);
  for (const char* bad : {"%2e", "%2f", "%5c", "%00"}) {
    if (encoded.find(bad) != std::string::npos) {
      reason = "encoded dots, slashes, backslashes and NUL bytes are refused";
      return std::nullopt;
    }
  }
  if (relative.empty()) {
    reason = "no file named";
    return std::nullopt;
  }
  if (relative.find('\\') != std::string_view::npos || relative.find('\0') != std::string_view::npos) {
    reason = "backslashes and NUL bytes are refused";
    return std::nullopt;
  }
  std::size_t at = 0;
  while (at <= relative.size()) {
    const std::size_t slash = std::min(relative.find('/', at), relative.size());
    const std::string_view segment = relative.substr(at, slash - at);
    if (segment.empty()) {
      reason = "absolute paths and empty path segments are refused";
      return std::nullopt;
    }
    if (segment == "." || segment == "..") {
      reason = "'.' and '..' path segments are refused";
      return std::nullopt;
    }
    at = slash + 1;
  }
  std::error_code ec;
  const fs::path file = fs::canonical(root / fs::path(std::string(relative)), ec);
  if (ec) {
    reason = "no such file";
    return std::nullopt;
  }
  if (!inside(root, file)) {
    reason = "the path leads out of the served folder";
    return std::nullopt;
  }
  if (!fs::is_regular_file(file, ec)) {
    reason = "not a file";
    return std::nullopt;
  }
  return file;
}

}  // namespace freeway::harness::detail
