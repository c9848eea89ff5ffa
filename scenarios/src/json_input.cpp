// Reading input text: files, JSON with the position (line, column, JSON pointer) of a
// syntax error, and the InputIssue / InputError that every reader reports with.

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/options.hpp"
#include "freeway/scenarios/load.hpp"
#include "json_issues.hpp"

namespace freeway::scenarios {

using json = nlohmann::json;
using detail::child;

// ---------------------------------------------------------------------------------------
// InputIssue / InputError

std::string InputIssue::to_string() const {
  if (line > 0) {
    return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  }
  if (!pointer.empty()) return file + ": " + pointer + ": " + message;
  return file + ": " + message;
}

namespace {

std::string join_issues(const std::vector<InputIssue>& issues) {
  std::string out;
  for (const auto& issue : issues) {
    if (!out.empty()) out += '\n';
    out += issue.to_string();
  }
  return out;
}

}  // namespace

InputError::InputError(std::vector<InputIssue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

// ---------------------------------------------------------------------------------------
// Suggestions

std::string nearest_name(const std::string& word, const std::vector<std::string>& known) {
  return opts::nearest_name(word, known);
}

// ---------------------------------------------------------------------------------------
// Reading files and JSON text

namespace {

[[noreturn]] void throw_unreadable(const std::string& path, int err) {
  throw InputError({InputIssue{path, "", std::string("cannot read file: ") + std::strerror(err)}});
}

}  // namespace

std::string read_text_file(const std::string& path) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw_unreadable(path, errno != 0 ? errno : ENOENT);
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const std::size_t got = std::fread(buffer, 1, sizeof buffer, f);
    text.append(buffer, got);
    if (got < sizeof buffer) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw_unreadable(path, err != 0 ? err : EIO);  // e.g. EISDIR for a folder
  return text;
}

namespace {

/// Builds the document like nlohmann's own DOM parser, but knows the JSON pointer of the
/// value being read, so that duplicate keys and overflowing numbers can be located.
class TrackingSax : public nlohmann::json_sax<json> {
 public:
  explicit TrackingSax(json& root) : root_(root) {}

  bool null() override { return put(json(nullptr)); }
  bool boolean(bool v) override { return put(json(v)); }
  bool number_integer(number_integer_t v) override { return put(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return put(json(v)); }
  bool number_float(number_float_t v, const string_t&) override { return put(json(v)); }
  bool string(string_t& v) override { return put(json(std::move(v))); }
  bool binary(binary_t& v) override { return put(json::binary(std::move(v))); }

  bool start_object(std::size_t) override { return open(json::object()); }
  bool key(string_t& k) override {
    Frame& f = stack_.back();
    f.key = k;
    if (f.value->contains(k)) duplicates_.emplace_back(child(f.pointer, k), k);
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_array() override { return close(); }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    error_id_ = ex.id;
    error_position_ = position;
    error_token_ = last_token;
    error_what_ = ex.what();
    error_pointer_ = next_pointer();
    return false;
  }

  int error_id() const { return error_id_; }
  std::size_t error_position() const { return error_position_; }
  const std::string& error_token() const { return error_token_; }
  const std::string& error_what() const { return error_what_; }
  const std::string& error_pointer() const { return error_pointer_; }
  /// (pointer, key) of every key that appeared twice in one object.
  const std::vector<std::pair<std::string, std::string>>& duplicates() const { return duplicates_; }

 private:
  struct Frame {
    json* value;
    std::string pointer;
    std::string key;  // for objects: the key whose value comes next
  };

  std::string next_pointer() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (f.value->is_object()) return child(f.pointer, f.key);
    return child(f.pointer, f.value->size());
  }

  json* place(json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& f = stack_.back();
    if (f.value->is_object()) {
      json& slot = (*f.value)[f.key];
      slot = std::move(v);
      return &slot;
    }
    f.value->push_back(std::move(v));
    return &f.value->back();
  }

  bool put(json v) {
    place(std::move(v));
    return true;
  }

  bool open(json v) {
    std::string pointer = next_pointer();
    json* slot = place(std::move(v));
    stack_.push_back(Frame{slot, std::move(pointer), {}});
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  json& root_;
  std::vector<Frame> stack_;
  std::vector<std::pair<std::string, std::string>> duplicates_;
  int error_id_ = 0;
  std::size_t error_position_ = 0;
  std::string error_token_;
  std::string error_what_;
  std::string error_pointer_;
};

/// 1-based line and column (in characters, not bytes) of a 0-based byte offset.
std::pair<int, int> line_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {  // not a UTF-8 continuation byte
      ++column;
    }
  }
  return {line, column};
}

/// nlohmann's reason without its "[json.exception...] parse error at line L, column C: "
/// prefix (we compute and report the position ourselves).
std::string syntax_reason(const std::string& what) {
  std::string reason = what;
  if (auto p = reason.find("] "); p != std::string::npos && reason.rfind("[json.", 0) == 0) {
    reason = reason.substr(p + 2);
  }
  if (reason.rfind("parse error", 0) == 0) {
    if (auto p = reason.find(": "); p != std::string::npos) reason = reason.substr(p + 2);
  }
  return reason;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string syntax_hint(const std::string& reason, const std::string& token) {
  std::string compact;
  for (char c : token) {
    if (!std::isspace(static_cast<unsigned char>(c))) compact += c;
  }
  auto ends_with = [&](std::string_view s) {
    return compact.size() >= s.size() && compact.compare(compact.size() - s.size(), s.size(), s) == 0;
  };
  if (reason.find("invalid literal") != std::string::npos || reason.find("invalid number") != std::string::npos) {
    // The letters the parser stopped in: "N", "Na", "Inf", "nan", ...
    std::size_t start = compact.size();
    while (start > 0 && std::isalpha(static_cast<unsigned char>(compact[start - 1]))) --start;
    const std::string word = lower(std::string_view(compact).substr(start));
    if (!word.empty() &&
        (std::string_view("nan").starts_with(word) || std::string_view("infinity").starts_with(word))) {
      return " (NaN and Infinity are not JSON numbers)";
    }
  }
  if (ends_with(",}") || ends_with(",]")) return " (JSON does not allow a trailing comma)";
  if (ends_with("'")) return " (JSON strings use double quotes)";
  if (ends_with("/")) return " (JSON does not allow comments)";
  return "";
}

}  // namespace

json parse_json(std::string_view text_in, const std::string& file) {
  std::string text(text_in);
  std::vector<std::string> overflowing;  // pointers of numbers beyond the double range
  std::vector<bool> negative;
  while (true) {
    json root;
    TrackingSax sax(root);
    const bool ok = json::sax_parse(text, &sax, json::input_format_t::json, true, false);
    if (ok) {
      if (!sax.duplicates().empty()) {
        std::vector<InputIssue> issues;
        for (const auto& [pointer, key] : sax.duplicates()) {
          issues.push_back(InputIssue{file, pointer, "duplicate key " + json(key).dump()});
        }
        throw InputError(std::move(issues));
      }
      for (std::size_t i = 0; i < overflowing.size(); ++i) {
        const double inf = std::numeric_limits<double>::infinity();
        root[json::json_pointer(overflowing[i])] = negative[i] ? -inf : inf;
      }
      return root;
    }
    if (sax.error_id() == 406) {
      // A number that does not fit in a double. Blank it out (same length, so that later
      // positions do not move), parse again, and put an infinity in its place.
      const std::string& token = sax.error_token();
      const std::size_t end = std::min(sax.error_position(), text.size());
      std::size_t start = text.rfind(token, end);
      if (token.size() >= 4 && start != std::string::npos) {
        overflowing.push_back(sax.error_pointer());
        negative.push_back(!token.empty() && token[0] == '-');
        text.replace(start, token.size(), "null" + std::string(token.size() - 4, ' '));
        continue;
      }
    }
    InputIssue issue;
    issue.file = file;
    const auto [line, column] = line_column(text, sax.error_position() > 0 ? sax.error_position() - 1 : 0);
    issue.line = line;
    issue.column = column;
    const std::string reason = syntax_reason(sax.error_what());
    issue.message = "invalid JSON: " + reason + syntax_hint(reason, sax.error_token());
    throw InputError({issue});
  }
}

}  // namespace freeway::scenarios
