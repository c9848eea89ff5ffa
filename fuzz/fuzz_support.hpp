#pragma once
// Shared pieces of the fuzz targets: a scratch folder with a few files that fuzzed inputs
// may name by relative path, a filter that keeps inputs away from the rest of the file
// system, and a failure report that aborts (libFuzzer then saves the input).

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>

namespace freeway::fuzz {

/// Prints the broken property and aborts, so libFuzzer records the input as a crash.
[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz property violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// A number with every digit, for failure messages.
inline std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

inline void write_file(const std::filesystem::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// A folder (made once per process, removed at exit) holding `tiny.map`, `s.json` (a
/// small valid scenario) and `maps/tiny.map`, so that fuzzed scenario and sweep files can
/// refer to files that exist.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "freeway-fuzz-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) fail("cannot create a scratch folder");
    const std::filesystem::path d(tmpl);
    const char* map = "type octile\nheight 4\nwidth 6\nmap\n......\n.@@...\n...@@.\n......\n";
    write_file(d / "tiny.map", map);
    std::filesystem::create_directories(d / "maps");
    write_file(d / "maps" / "tiny.map", map);
    write_file(d / "s.json", R"({"format": "freeway/scenario@1", "name": "s", "bounds": [0, 0, 10, 5],)"
                             R"( "obstacles": [{"rect": [4, 1, 2, 3]}], "start": [1, 1], "goal": [9, 4]})");
    static const std::string keep = d.string();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return d.string();
  }();
  return dir;
}

/// True when some string in the document could name a file outside the scratch folder
/// (an absolute path, a "..", a home folder): such inputs are skipped, so that a fuzzed
/// sweep never reads /dev/zero or walks the whole disk with a glob.
inline bool names_outside_files(const nlohmann::json& j) {
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    return s.empty() ? false : (s.front() == '/' || s.front() == '~' || s.find("..") != std::string::npos);
  }
  if (j.is_array() || j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      if (names_outside_files(value)) return true;
    }
  }
  return false;
}

}  // namespace freeway::fuzz
