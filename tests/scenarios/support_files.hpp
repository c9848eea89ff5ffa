#pragma once
// Helpers shared by the scenario-loader tests.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "freeway/scenarios/load.hpp"

namespace freeway::scenarios::testing {

inline std::string fixture(const std::string& name) {
  return std::string(FREEWAY_FIXTURE_DIR) + "/" + name;
}

/// The issues of a load that must fail; an empty list (and a test failure) when it does not.
inline std::vector<InputIssue> issues_of(const std::function<void()>& load) {
  try {
    load();
  } catch (const InputError& e) {
    EXPECT_FALSE(e.issues().empty());
    return e.issues();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

inline std::vector<InputIssue> bad_fixture_issues(const std::string& name) {
  const std::string path = fixture("bad/" + name);
  return issues_of([&] { load_scenario(path); });
}

inline std::string dump(const std::vector<InputIssue>& issues) {
  std::string out;
  for (const auto& i : issues) out += "  [" + i.pointer + "] " + i.message + "\n";
  return out;
}

/// Asserts an issue at exactly `pointer` whose message contains `text`.
inline void expect_issue(const std::vector<InputIssue>& issues, const std::string& pointer, const std::string& text) {
  for (const auto& i : issues) {
    if (i.pointer == pointer && i.message.find(text) != std::string::npos) return;
  }
  ADD_FAILURE() << "no issue at \"" << pointer << "\" containing \"" << text << "\"; issues:\n" << dump(issues);
}

}  // namespace freeway::scenarios::testing
