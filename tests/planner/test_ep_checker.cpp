// Every EP plan on the bundled scenarios, run through the exact continuous motion
// checker, keeps at least the clearance the planner reports.
#include <gtest/gtest.h>

#include <filesystem>

#include "freeway/core/motion_check.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"

using namespace freeway;

TEST(EpChecker, EveryBundledEpPlanKeepsItsReportedClearanceUnderTheExactCheck) {
  const planner::PlannerInfo* info = planner::find_planner("ep");
  ASSERT_NE(info, nullptr);
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    if (e.path().extension() != ".json" || e.path().filename().string().find("schema") != std::string::npos) continue;
    const Scenario s = scenarios::load_scenario(e.path().string());
    for (const std::string objective : {"shortest", "max-clearance", "weighted"}) {
      ParamMap overrides{{"objective", objective}};
      const Plan p = info->make()->plan(s, planner::resolve_options(*info, s.planner, overrides));
      if (!p.found()) {
        EXPECT_EQ(s.expect.for_method("ep").status.value_or("found"), to_string(p.status)) << s.name;
        continue;
      }
      ASSERT_TRUE(p.min_clearance.has_value()) << s.name;
      const MotionCheck c = check_motion(s, p.waypoints, p.motions);
      EXPECT_TRUE(c.collision_free) << s.name << " " << objective;
      // Rotations are bounded conservatively by at most the arc tolerance (1e-3 m).
      EXPECT_GE(c.min_clearance, *p.min_clearance - (c.exact ? 1e-9 : 1e-3))
          << s.name << " " << objective << ": check " << c.min_clearance << " vs reported " << *p.min_clearance;
      ++checked;
    }
  }
  EXPECT_GE(checked, 21);
}
