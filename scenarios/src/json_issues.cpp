#include "json_issues.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "freeway/core/options.hpp"

namespace freeway::scenarios::detail {

std::string in_quotes(std::string_view s) {
  return json(std::string(s)).dump();
}

std::string child(const std::string& pointer, std::string_view key) {
  std::string out = pointer + "/";
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string child(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "number";
    case json::value_t::string:
      return "string";
    case json::value_t::object:
      return "object";
    case json::value_t::binary:
      return "binary";
    case json::value_t::discarded:
      return "nothing";
    case json::value_t::array:
      break;
  }
  if (j.empty()) return "an empty array";
  if (j.size() == 1) return "an array of 1 element";
  return "an array of " + std::to_string(j.size()) + " elements";
}

std::string format_number(double v) {
  return opts::format_number(v);
}

std::string join_quoted(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + in_quotes(n);
  return out;
}

void JsonIssues::add(const std::string& pointer, std::string message) {
  issues_.push_back(InputIssue{file_, pointer, std::move(message)});
}

void JsonIssues::throw_if_any() {
  if (!issues_.empty()) throw InputError(std::move(issues_));
}

bool JsonIssues::object(const json& j, const std::string& pointer) {
  if (j.is_object()) return true;
  add(pointer, "expected an object, got " + describe(j));
  return false;
}

bool JsonIssues::array(const json& j, const std::string& pointer) {
  if (j.is_array()) return true;
  add(pointer, "expected an array, got " + describe(j));
  return false;
}

const json* JsonIssues::required(const json& obj, const std::string& pointer, const std::string& key) {
  auto it = obj.find(key);
  if (it != obj.end()) return &*it;
  add(pointer, "missing required key " + in_quotes(key));
  return nullptr;
}

const json* JsonIssues::optional(const json& obj, const std::string& key) {
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

std::optional<double> JsonIssues::number(const json& j, const std::string& pointer) {
  if (!j.is_number()) {
    add(pointer, "expected a number, got " + describe(j));
    return std::nullopt;
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) {
    add(pointer, "number is not finite");
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> JsonIssues::string(const json& j, const std::string& pointer, bool nonempty) {
  if (!j.is_string()) {
    add(pointer, "expected a string, got " + describe(j));
    return std::nullopt;
  }
  std::string s = j.get<std::string>();
  if (nonempty && s.empty()) {
    add(pointer, "must not be empty");
    return std::nullopt;
  }
  return s;
}

void JsonIssues::keys(const json& obj, const std::string& pointer, const std::vector<std::string>& known,
                      std::string_view what, const std::function<std::string(const std::string&)>& hint) {
  for (const auto& [key, value] : obj.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string message = "unknown " + std::string(what) + " " + in_quotes(key);
    const std::string extra = hint ? hint(key) : std::string();
    const std::string near = nearest_name(key, known);
    if (!extra.empty()) {
      message += "; " + extra;
    } else if (!near.empty()) {
      message += "; did you mean " + in_quotes(near) + "?";
    } else {
      message += "; known " + std::string(what) + "s: " + join_quoted(known);
    }
    add(child(pointer, key), std::move(message));
  }
}

}  // namespace freeway::scenarios::detail
