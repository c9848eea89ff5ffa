// Every scenario shipped in scenarios/data loads without error, and the bundled
// JSON Schema agrees with the loader on the keys it accepts.

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "freeway/core/options.hpp"
#include "support_files.hpp"

namespace freeway::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSchemaName = "scenario.schema.json";

std::vector<fs::path> bundled_scenarios() {
  std::vector<fs::path> out;
  const fs::path dir(FREEWAY_SCENARIO_DIR);
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".json") continue;
    if (entry.path().filename() == kSchemaName) continue;
    out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Bundled, EveryScenarioLoads) {
  const auto files = bundled_scenarios();
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    try {
      const Scenario s = load_scenario(path.string());
      EXPECT_FALSE(s.name.empty());
      EXPECT_EQ(s.source, path.string());
    } catch (const InputError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  RecordProperty("scenarios", static_cast<int>(files.size()));
}

TEST(Bundled, ScenarioNamesAreUnique) {
  std::set<std::string> names;
  for (const auto& path : bundled_scenarios()) {
    try {
      const Scenario s = load_scenario(path.string());
      EXPECT_TRUE(names.insert(s.name).second) << "duplicate scenario name \"" << s.name << "\" in " << path;
    } catch (const InputError&) {
      // reported by EveryScenarioLoads
    }
  }
}

json schema() {
  return parse_json(read_text_file(std::string(FREEWAY_SCENARIO_DIR) + "/" + kSchemaName), kSchemaName);
}

std::set<std::string> property_names(const json& object_schema) {
  std::set<std::string> out;
  for (const auto& [key, value] : object_schema.at("properties").items()) out.insert(key);
  return out;
}

TEST(Bundled, SchemaIsStrictDraft2020) {
  const json s = schema();
  EXPECT_EQ(s.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(s.at("additionalProperties"), false);
  EXPECT_EQ(s.at("properties").at("format").at("const"), "freeway/scenario@1");
  EXPECT_EQ(property_names(s), (std::set<std::string>{"format", "name", "description", "bounds", "robot", "obstacles",
                                                      "start", "goal", "map", "planner", "sim", "render", "expect"}));
  std::set<std::string> required;
  for (const auto& r : s.at("required")) required.insert(r.get<std::string>());
  EXPECT_EQ(required, (std::set<std::string>{"format", "name", "bounds", "start", "goal"}));
}

/// The schema's option keys are exactly the option table's, which is what the loader
/// checks: each is accepted (its bad value is not reported as an unknown key), and an
/// unknown key's message lists every one of them.
TEST(Bundled, SchemaOptionKeysMatchTheLoader) {
  const json s = schema();
  const json& defs = s.at("$defs");
  for (const opts::Block b : {opts::Block::planner, opts::Block::sim, opts::Block::render}) {
    const std::string block(opts::to_string(b));
    SCOPED_TRACE(block);
    const json& def = defs.at(block);
    EXPECT_EQ(def.at("additionalProperties"), false);
    const std::vector<std::string> names = opts::block_option_names(b);
    EXPECT_EQ(property_names(def), std::set<std::string>(names.begin(), names.end()));
    for (const auto& key : names) {
      const std::string text = R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
          "start": [0, 0], "goal": [1, 1], ")" +
                               block + R"(": {")" + key + R"(": null}})";
      const auto issues = testing::issues_of([&] { parse_scenario(text, "inline.json", ""); });
      ASSERT_EQ(issues.size(), 1u) << key;
      EXPECT_EQ(issues[0].pointer, "/" + block + "/" + key);
      EXPECT_EQ(issues[0].message.find("unknown key"), std::string::npos) << block << "." << key;
    }
    // A key nobody would mistype gets the full list of keys in its message.
    const std::string text = R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
        "start": [0, 0], "goal": [1, 1], ")" +
                             block + R"(": {"zzzzzzzzzzzz": 1}})";
    const auto issues = testing::issues_of([&] { parse_scenario(text, "inline.json", ""); });
    ASSERT_EQ(issues.size(), 1u);
    const std::string& message = issues[0].message;
    EXPECT_NE(message.find("known keys: "), std::string::npos) << message;
    for (const auto& key : names) EXPECT_NE(message.find("\"" + key + "\""), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace freeway::scenarios
