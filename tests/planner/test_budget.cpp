// Resource limits: every planner gives up with status timeout when its time limit or
// node budget runs out, and plans exactly as before when no limit is set.
#include <gtest/gtest.h>

#include <string>
#include <thread>

#include "freeway/planner/budget.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"

namespace {

using freeway::ParamMap;
using freeway::PlanStatus;
namespace planner = freeway::planner;

freeway::Scenario bundled(const std::string& name) {
  return freeway::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json");
}

freeway::Plan run(const std::string& method, const freeway::Scenario& s, const ParamMap& overrides) {
  const planner::PlannerInfo* info = planner::find_planner(method);
  EXPECT_NE(info, nullptr) << method;
  return planner::run_planner(*info, s, planner::resolve_options(*info, s.planner, overrides));
}

}  // namespace

TEST(Budget, EveryPlannerDeclaresTheLimits) {
  for (const planner::PlannerInfo& info : planner::registry()) {
    bool time = false, nodes = false;
    for (const planner::ParamSpec& p : info.params) {
      time = time || p.name == "time_limit";
      nodes = nodes || p.name == "node_budget";
    }
    EXPECT_TRUE(time) << info.name;
    EXPECT_TRUE(nodes) << info.name;
  }
}

TEST(Budget, WithoutLimitsPlansAreUnchanged) {
  const freeway::Scenario s = bundled("maze");
  for (const std::string method : {"cso", "ep", "grid"}) {
    const planner::PlannerInfo* info = planner::find_planner(method);
    const ParamMap options = planner::resolve_options(*info, s.planner, {});
    const freeway::Plan direct = info->make()->plan(s, options);
    const freeway::Plan limited = planner::run_planner(*info, s, options);
    EXPECT_EQ(direct.status, limited.status) << method;
    EXPECT_EQ(direct.length, limited.length) << method;
    EXPECT_EQ(direct.waypoints.size(), limited.waypoints.size()) << method;
  }
}

TEST(Budget, ATinyNodeBudgetGivesTimeoutForEveryGraphPlanner) {
  const freeway::Scenario s = bundled("maze");
  for (const std::string method : {"cso", "ep", "grid"}) {
    const freeway::Plan p = run(method, s, {{"node_budget", 5.0}});
    EXPECT_EQ(p.status, PlanStatus::timeout) << method;
    EXPECT_NE(p.message.find("node budget of 5"), std::string::npos) << method << ": " << p.message;
    EXPECT_TRUE(p.waypoints.empty()) << method;
    EXPECT_EQ(p.method, method);
  }
}

TEST(Budget, AGenerousNodeBudgetDoesNotChangeThePlan) {
  const freeway::Scenario s = bundled("maze");
  const freeway::Plan free = run("cso", s, {});
  const freeway::Plan budgeted = run("cso", s, {{"node_budget", 1e9}, {"time_limit", 1e6}});
  ASSERT_EQ(free.status, PlanStatus::found);
  EXPECT_EQ(budgeted.status, PlanStatus::found);
  EXPECT_EQ(free.length, budgeted.length);
}

TEST(Budget, AnExpiredTimeLimitGivesTimeoutOnALargeWorld) {
  // A field of many obstacles: building its roadmap takes far longer than a nanosecond.
  const freeway::ParamMap params{{"obstacles", 400.0}, {"width", 60.0}, {"height", 40.0}};
  const freeway::Scenario s = freeway::scenarios::generate("field", params, 7).scenario;
  for (const std::string method : {"cso", "ep", "grid"}) {
    const freeway::Plan p = run(method, s, {{"time_limit", 1e-9}});
    EXPECT_EQ(p.status, PlanStatus::timeout) << method << ": " << p.message;
    EXPECT_NE(p.message.find("time limit"), std::string::npos) << p.message;
  }
}

TEST(Budget, ChecksCountOnlyWhileABudgetIsInstalled) {
  EXPECT_NO_THROW(planner::check_budget(1000000));
  {
    planner::ScopedBudget outer(planner::BudgetLimits{0.0, 100});
    planner::check_budget(60);
    {
      planner::ScopedBudget inner(planner::BudgetLimits{0.0, 10});
      EXPECT_THROW(planner::check_budget(11), planner::BudgetExceeded);
    }
    planner::check_budget(40);  // the outer budget is back: 100 of 100
    EXPECT_EQ(outer.work(), 100u);
    try {
      planner::check_budget(1);
      ADD_FAILURE() << "the outer budget should be exhausted";
    } catch (const planner::BudgetExceeded& e) {
      EXPECT_EQ(e.kind(), planner::BudgetExceeded::Kind::nodes);
    }
  }
  EXPECT_NO_THROW(planner::check_budget(1000000));
}

TEST(Budget, ABudgetBelongsToItsThread) {
  planner::ScopedBudget mine(planner::BudgetLimits{0.0, 1});
  bool other_threw = false;
  std::thread t([&] {
    try {
      planner::check_budget(1000);
    } catch (const planner::BudgetExceeded&) {
      other_threw = true;
    }
  });
  t.join();
  EXPECT_FALSE(other_threw);
  EXPECT_THROW(planner::check_budget(2), planner::BudgetExceeded);
}
