// OMPL plans (built with FREEWAY_WITH_OMPL) flow through the same run job as every
// planner: planned, executed in Box2D and judged, with the exact check's clearance.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "freeway/harness/run.hpp"

TEST(OmplRuns, RrtConnectOnPianoMoverPassesInBox2D) {
  freeway::harness::RunCommand cmd;
  cmd.scenario_path = std::string(FREEWAY_SCENARIO_DIR) + "/piano-mover.json";
  cmd.method = "ompl-rrtconnect";
  cmd.overrides = {{"time_limit", 10.0}, {"seed", 1.0}};  // margin 0.05 from the scenario
  std::ostringstream out, err;
  const int code = freeway::harness::run(cmd, out, err);
  const nlohmann::json rec = nlohmann::json::parse(out.str());
  EXPECT_EQ(code, 0) << rec["reasons"].dump() << err.str();
  EXPECT_EQ(rec["verdict"], "pass");
  EXPECT_EQ(rec["plan"]["method"], "ompl-rrtconnect");
  EXPECT_EQ(rec["plan"]["status"], "found");
  ASSERT_FALSE(rec["sim"].is_null());
  EXPECT_EQ(rec["sim"]["contacts"], 0);
  const double planned = rec["plan"]["min_clearance"].get<double>();
  EXPECT_GE(planned, 0.05 - 1e-9);
  const double allowed = rec["sim"]["allowed_tracking_error"].get<double>();
  EXPECT_GE(rec["sim"]["min_clearance"].get<double>(), planned - allowed - 1e-9);
}
