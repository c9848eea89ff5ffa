#pragma once
/// Reading scenario files (format "freeway/scenario@1") with strict validation.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "freeway/core/scenario.hpp"

namespace freeway::scenarios {

/// One problem with a user's input file.
struct InputIssue {
  std::string file;     ///< the file as the user named it
  std::string pointer;  ///< JSON pointer (RFC 6901) of the offending value; "" for the whole file
  std::string message;  ///< the reason, with a suggestion where there is one
  int line = 0;         ///< 1-based line for syntax errors, 0 when not known
  int column = 0;       ///< 1-based column for syntax errors, 0 when not known

  /// "file:line:column: message" for syntax errors, "file: /pointer: message" otherwise.
  std::string to_string() const;
};

/// Thrown by the loaders when the input is not a valid file; carries every issue found.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<InputIssue> issues);
  const std::vector<InputIssue>& issues() const { return issues_; }

 private:
  std::vector<InputIssue> issues_;
};

/// Reads and validates a scenario file. Relative paths inside it (the `map` key) are
/// resolved against the file's folder. Throws InputError listing every problem found.
Scenario load_scenario(const std::string& path);

/// Parses scenario JSON text. `file` names the source in messages; `base_dir` resolves
/// relative paths. Throws InputError.
Scenario parse_scenario(std::string_view text, const std::string& file, const std::string& base_dir);

/// The nearest of `known` to `word` by edit distance, or "" when none is close.
std::string nearest_name(const std::string& word, const std::vector<std::string>& known);

/// The whole content of a file; throws InputError ("cannot read file: <reason>").
std::string read_text_file(const std::string& path);

/// Parses strict JSON text (no NaN, no comments, no duplicate keys). A syntax error
/// throws InputError with the 1-based line and column; a number too large for a
/// double (e.g. 1e999) is kept as an infinity so that validation can name its pointer.
nlohmann::json parse_json(std::string_view text, const std::string& file);

}  // namespace freeway::scenarios
