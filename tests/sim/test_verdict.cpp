// The verdict applies the required clearance: a clean run (no contact, goal reached)
// whose smallest clearance lies between 0 and the required clearance fails with that
// reason alone; the same run with a requirement below its clearance passes.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>

#include "freeway/sim/execute.hpp"

using namespace freeway;
using namespace freeway::sim;

namespace {

/// A square (half side 0.2) driven along y = 5 under a wall whose face is at y = 5.5:
/// its top passes 0.3 m below the face, touching nothing.
struct WallPass {
  Scenario scenario;
  Plan plan;

  explicit WallPass(double margin) {
    scenario.name = "verdict";
    scenario.bounds = {{0, 0}, {20, 10}};
    scenario.robot.polygon = rectangle(-0.2, -0.2, 0.4, 0.4);
    scenario.obstacles = {{"wall", rectangle(6, 5.5, 2, 1), {}}};
    scenario.start = {2, 5, 0};
    scenario.goal = {12, 5, 0};
    finalize(scenario);
    plan.scenario = scenario.name;
    plan.method = "hand";
    plan.status = PlanStatus::found;
    plan.waypoints = {scenario.start, scenario.goal};
    plan.motions = {Motion::translate};
    plan.margin = margin;
  }

  Execution run(std::optional<double> required) const {
    SimOptions o = SimOptions::from_params({}, scenario);
    o.limits = {1.0, 2.0, 1.5, 3.0};
    o.required_clearance = required;
    return execute(scenario, plan, o);
  }
};

bool clean(const Execution& ex) {
  return ex.contacts == 0 && ex.reached_goal && ex.min_clearance > 0.29 && ex.min_clearance < 0.31;
}

}  // namespace

TEST(Verdict, AClearanceBelowTheRequiredOneFailsWithThatReasonAlone) {
  const Execution ex = WallPass(0.0).run(0.35);
  ASSERT_TRUE(clean(ex));
  EXPECT_EQ(ex.required_clearance, 0.35);
  EXPECT_FALSE(ex.pass);
  EXPECT_EQ(ex.verdict, "fail");
  ASSERT_EQ(ex.reasons.size(), 1u);
  EXPECT_EQ(ex.reasons[0].rfind("min clearance 0.3 m (at t=", 0), 0u) << ex.reasons[0];
  EXPECT_NE(ex.reasons[0].find(", \"wall\") is below the required 0.35 m"), std::string::npos) << ex.reasons[0];
}

TEST(Verdict, AClearanceAboveTheRequiredOnePasses) {
  for (double required : {0.0, 0.1, 0.29}) {
    const Execution ex = WallPass(0.0).run(required);
    ASSERT_TRUE(clean(ex));
    EXPECT_EQ(ex.required_clearance, required);
    EXPECT_TRUE(ex.pass) << required;
    EXPECT_EQ(ex.verdict, "pass");
    EXPECT_TRUE(ex.reasons.empty()) << ex.reasons[0];
  }
}

TEST(Verdict, TheDefaultRequirementComesFromThePlansMargin) {
  // Unset: max(0, margin - allowed tracking error), the error being the position
  // tolerance 0.02 k m, k = radius / 0.3 m = 0.2 sqrt(2) / 0.3: 0.01886 m. A 0.4 m margin
  // asks for 0.3811 m.
  const Execution strict = WallPass(0.4).run(std::nullopt);
  ASSERT_TRUE(clean(strict));
  EXPECT_NEAR(strict.allowed_tracking_error, 0.02 * 0.2 * std::sqrt(2.0) / 0.3, 1e-15);
  EXPECT_NEAR(strict.required_clearance, 0.4 - strict.allowed_tracking_error, 1e-15);
  EXPECT_FALSE(strict.pass);
  ASSERT_EQ(strict.reasons.size(), 1u);
  EXPECT_NE(strict.reasons[0].find("is below the required 0.3811 m"), std::string::npos) << strict.reasons[0];
  // A 0.3 m margin asks for 0.2811 m, which the run's 0.3 m meets.
  const Execution met = WallPass(0.3).run(std::nullopt);
  ASSERT_TRUE(clean(met));
  EXPECT_TRUE(met.pass) << (met.reasons.empty() ? "" : met.reasons[0]);
}
