// translate_rotate motions end to end: the bar carried round the corner turns while it
// moves, and Box2D follows that plan without a contact, keeping the promised clearance.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "freeway/harness/run.hpp"

TEST(TurningRuns, BarCornerTurnsWhileItMovesAndPassesInBox2D) {
  freeway::harness::RunCommand cmd;
  cmd.scenario_path = std::string(FREEWAY_SCENARIO_DIR) + "/bar-corner.json";
  cmd.method = "cso";
  std::ostringstream out, err;
  const int code = freeway::harness::run(cmd, out, err);
  const nlohmann::json rec = nlohmann::json::parse(out.str());
  EXPECT_EQ(code, 0) << rec["reasons"].dump();
  EXPECT_EQ(rec["verdict"], "pass");
  ASSERT_EQ(rec["plan"]["status"], "found");
  const auto& motions = rec["plan"]["motions"];
  EXPECT_NE(std::find(motions.begin(), motions.end(), "translate-rotate"), motions.end()) << motions.dump();
  ASSERT_FALSE(rec["sim"].is_null());
  EXPECT_EQ(rec["sim"]["contacts"], 0);
  EXPECT_TRUE(rec["sim"]["reached_goal"].get<bool>());
  const double planned = rec["plan"]["min_clearance"].get<double>();
  const double allowed = rec["sim"]["allowed_tracking_error"].get<double>();
  EXPECT_GE(rec["sim"]["min_clearance"].get<double>(), planned - allowed - 1e-9);
}
