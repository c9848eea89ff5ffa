#pragma once
/// What the strict JSON readers of the scenarios module (scenario, plan and sweep files)
/// share: JSON pointers, descriptions of values for messages, and a collector of input
/// issues with the checks every reader makes. Internal to the module.

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "freeway/scenarios/load.hpp"

namespace freeway::scenarios::detail {

using json = nlohmann::json;

/// `s` as a JSON string literal, for messages: "margin" with its quotes.
std::string in_quotes(std::string_view s);
/// The JSON pointer (RFC 6901) of member `key` or element `index` below `pointer`.
std::string child(const std::string& pointer, std::string_view key);
std::string child(const std::string& pointer, std::size_t index);
/// "string", "number", "an empty array", "an array of 3 elements", ...
std::string describe(const json& j);
/// A number for a message: fixed notation for 1e-4 <= |v| < 1e6, else "2e6", "1.5e-7";
/// "NaN", "infinity", "-infinity".
std::string format_number(double v);
/// "\"a\", \"b\", \"c\"".
std::string join_quoted(const std::vector<std::string>& names);

/// Collects every problem of one file (each with its JSON pointer) and throws them
/// together as an InputError.
class JsonIssues {
 public:
  explicit JsonIssues(std::string file) : file_(std::move(file)) {}

  void add(const std::string& pointer, std::string message);
  void add(InputIssue issue) { issues_.push_back(std::move(issue)); }
  bool empty() const { return issues_.empty(); }
  std::size_t count() const { return issues_.size(); }
  const std::string& file() const { return file_; }
  /// Throws InputError with every issue collected, if any.
  void throw_if_any();

  bool object(const json& j, const std::string& pointer);
  bool array(const json& j, const std::string& pointer);
  /// The value of a required key, or nullptr (reported) when it is missing.
  const json* required(const json& obj, const std::string& pointer, const std::string& key);
  static const json* optional(const json& obj, const std::string& key);
  /// A finite number, or nullopt (reported).
  std::optional<double> number(const json& j, const std::string& pointer);
  /// A string (non-empty when asked), or nullopt (reported).
  std::optional<std::string> string(const json& j, const std::string& pointer, bool nonempty = false);
  /// Reports every key of `obj` not in `known` as "unknown <what> K", followed by
  /// `hint(K)` when it returns text, else by the nearest known key, else by the list.
  void keys(const json& obj, const std::string& pointer, const std::vector<std::string>& known,
            std::string_view what = "key", const std::function<std::string(const std::string&)>& hint = {});

 private:
  std::string file_;
  std::vector<InputIssue> issues_;
};

}  // namespace freeway::scenarios::detail
