// Every bundled solvable scenario: a CSO plan with margin 0.05 m and an EP plan both
// survive execution in Box2D, and the exact motion check confirms their clearance.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "freeway/harness/run.hpp"
#include "freeway/scenarios/load.hpp"

namespace {

std::vector<std::string> solvable_bundled_scenarios() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".json" || name.find("schema") != std::string::npos) continue;
    freeway::Scenario s = freeway::scenarios::load_scenario(e.path().string());
    if (s.expect.status.value_or("found") == "found") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

nlohmann::json run_json(const std::string& file, const std::string& method,
                        freeway::ParamMap overrides, int& code) {
  freeway::harness::RunCommand cmd;
  cmd.scenario_path = file;
  cmd.method = method;
  cmd.overrides = std::move(overrides);
  std::ostringstream out, err;
  code = freeway::harness::run(cmd, out, err);
  return nlohmann::json::parse(out.str());
}

}  // namespace

TEST(BundledRuns, CsoWithMargin005AndEpBothPassInBox2D) {
  const auto files = solvable_bundled_scenarios();
  ASSERT_GE(files.size(), 7u);
  for (const std::string& f : files) {
    for (const std::string method : {"cso", "ep"}) {
      freeway::ParamMap overrides;
      if (method == "cso") overrides["margin"] = 0.05;
      // Where the scenario says the rotate-anywhere freeways are cut (a passage too
      // narrow to turn in), the fixed-orientation EP mode must get through.
      freeway::Scenario s = freeway::scenarios::load_scenario(f);
      if (method == "ep" && s.expect.for_method("ep").status.value_or("found") != "found") {
        overrides["mode"] = std::string("fixed");
      }
      int code = -1;
      nlohmann::json rec = run_json(f, method, overrides, code);
      EXPECT_EQ(code, 0) << method << " on " << f << ": " << rec["reasons"].dump();
      EXPECT_EQ(rec["verdict"], "pass") << method << " on " << f;
      ASSERT_FALSE(rec["sim"].is_null()) << method << " on " << f;
      EXPECT_EQ(rec["sim"]["contacts"], 0) << method << " on " << f;
      // The simulated robot keeps at least the clearance the plan promised, less the
      // tracking error the verdict allows.
      const double planned = rec["plan"]["min_clearance"].get<double>();
      const double allowed = rec["sim"]["allowed_tracking_error"].get<double>();
      EXPECT_GE(rec["sim"]["min_clearance"].get<double>(), planned - allowed - 1e-9)
          << method << " on " << f;
    }
  }
}
