#pragma once
// Pieces of `freeway serve` shared by its files (not installed, not for other modules).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace freeway::harness::detail {

/// A file shipped inside the executable: the page (web/) and the bundled scenarios
/// (scenarios/data/), generated at build time by cmake/embed_files.cmake.
struct EmbeddedFile {
  std::string_view name;  ///< "index.html", "app.js", "scenarios/maze.json"
  std::string_view body;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;

/// The embedded file of that name, or nullptr.
const EmbeddedFile* find_embedded(std::string_view name);

/// The Content-Type of a file by its extension ("application/octet-stream" when unknown).
std::string content_type(std::string_view name);

/// The file `relative` names inside the folder `root` (canonical), or nullopt with the
/// reason when it is not a regular file inside it: a `..` or `.` segment, an empty
/// segment (an absolute path), a backslash, a NUL byte or a symlink that leads out of
/// `root` are all refused. `relative` is the decoded path; `raw` the request target as
/// sent, refused when it encodes a slash, a backslash or a dot.
std::optional<std::filesystem::path> served_file(const std::filesystem::path& root, std::string_view relative,
                                                 std::string_view raw, std::string& reason);

}  // namespace freeway::harness::detail
