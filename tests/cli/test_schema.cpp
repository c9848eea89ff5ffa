// The bundled scenario JSON Schema is exactly what `freeway schema` generates from the
// option table, and the scenario format's documentation lists every declared option.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "freeway/core/options.hpp"

namespace {

namespace fs = std::filesystem;
namespace fo = freeway::opts;

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The standard output of `freeway ARGS` and its exit code.
std::pair<std::string, int> stdout_of(const std::string& args) {
  std::string out;
  FILE* p = popen((std::string(FREEWAY_BINARY) + " " + args).c_str(), "r");
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

}  // namespace

TEST(Schema, TheBundledScenarioSchemaIsTheGeneratedOne) {
  const auto [generated, code] = stdout_of("schema");
  ASSERT_EQ(code, 0);
  const fs::path bundled = fs::path(FREEWAY_SCENARIO_DIR) / "scenario.schema.json";
  EXPECT_TRUE(generated == read_file(bundled))
      << "scenarios/data/scenario.schema.json differs from `freeway schema`; regenerate it with\n"
         "  build/apps/freeway schema > scenarios/data/scenario.schema.json";
}

TEST(Schema, TheSweepSchemaTakesItsOptionBlocksFromTheScenarioSchema) {
  const fs::path sweep = fs::path(FREEWAY_SCENARIO_DIR).parent_path() / "sweeps" / "sweep.schema.json";
  const std::string text = read_file(sweep);
  EXPECT_NE(text.find("\"$ref\": \"scenario@1.json#/$defs/sim\""), std::string::npos);
  for (const char* key : {"width", "height", "fps"}) {
    EXPECT_NE(text.find(std::string("\"$ref\": \"scenario@1.json#/$defs/render/properties/") + key + "\""),
              std::string::npos)
        << key;
  }
  // No sim option is declared there a second time.
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_FALSE(j.at("$defs").at("sim").contains("properties"));
  for (const char* key : {"width", "height", "fps"}) {
    const nlohmann::json& p = j.at("properties").at("output").at("properties").at(key);
    EXPECT_FALSE(p.contains("minimum") || p.contains("maximum") || p.contains("exclusiveMinimum")) << key;
  }
}

TEST(Schema, TheScenarioFormatDocumentsEveryOption) {
  const fs::path doc = fs::path(FREEWAY_SCENARIO_DIR).parent_path().parent_path() / "docs" / "scenario-format.md";
  const std::string text = read_file(doc);
  for (const fo::Block b : {fo::Block::planner, fo::Block::sim, fo::Block::render}) {
    const std::string heading = "## `" + std::string(fo::to_string(b)) + "`";
    const auto start = text.find(heading);
    ASSERT_NE(start, std::string::npos) << heading;
    const auto end = text.find("\n## ", start + heading.size());
    const std::string section = text.substr(start, end - start);
    for (const fo::OptionSpec* o : fo::block_options(b)) {
      const std::string row = "| `" + o->name + "` | " + std::string(fo::json_type(o->kind)) + " |";
      EXPECT_NE(section.find(row), std::string::npos) << heading << ": no row " << row;
    }
  }
}
