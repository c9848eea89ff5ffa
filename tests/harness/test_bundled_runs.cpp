// Every bundled solvable scenario: a CSO plan with margin 0.05 m (turning where the
// scenario needs it) and an EP plan both survive execution in Box2D, and the exact motion
// check confirms their clearance; the piano mover turns round its corner in Box2D.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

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

nlohmann::json run_json(const std::string& file, const std::string& method, freeway::ParamMap overrides, int& code) {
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
      // narrow to turn in), the fixed-orientation EP mode must get through, unless the
      // robot must turn on the way (the piano mover): then EP answers as expected.
      freeway::Scenario s = freeway::scenarios::load_scenario(f);
      const std::string ep_status = s.expect.for_method("ep").status.value_or("found");
      if (method == "ep" && ep_status != "found") {
        if (std::remainder(s.goal.theta - s.start.theta, 2 * M_PI) != 0.0) {
          int code = -1;
          nlohmann::json rec = run_json(f, method, overrides, code);
          EXPECT_EQ(code, 1) << f;
          EXPECT_EQ(rec["plan"]["status"], ep_status) << f;
          continue;
        }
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
      EXPECT_GE(rec["sim"]["min_clearance"].get<double>(), planned - allowed - 1e-9) << method << " on " << f;
    }
  }
}

TEST(BundledRuns, PianoMoverTurnsRoundTheCornerInBox2D) {
  const std::string f = std::string(FREEWAY_SCENARIO_DIR) + "/piano-mover.json";
  int code = -1;
  nlohmann::json rec = run_json(f, "cso", {}, code);  // the scenario's margin, 0.05 m
  EXPECT_EQ(code, 0) << rec["reasons"].dump();
  EXPECT_EQ(rec["verdict"], "pass");
  ASSERT_EQ(rec["plan"]["status"], "found");
  const auto& motions = rec["plan"]["motions"];
  EXPECT_NE(std::find(motions.begin(), motions.end(), "rotate"), motions.end());
  EXPECT_EQ(rec["sim"]["contacts"], 0);
  // Translation alone cannot turn the robot: no plan, exit code 1.
  rec = run_json(f, "cso", {{"rotation", false}}, code);
  EXPECT_EQ(code, 1);
  EXPECT_EQ(rec["plan"]["status"], "no_path");
}
