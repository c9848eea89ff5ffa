// The SE(2) shortcut pass: turning plans become translate_rotate motions where that is
// cheaper and check_motion agrees; plans that do not turn stay exactly as they were; the
// piano mover stays solved at every K, no dearer than before.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

fw::Scenario bundled(const std::string& name) {
  return fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json");
}

fp::Se2Options options(const fw::Scenario& s, double K = 32, bool shortcut = true) {
  fp::Se2Options o;
  if (const auto it = s.planner.find("margin"); it != s.planner.end()) o.margin = std::get<double>(it->second);
  o.theta_slices = static_cast<std::size_t>(K);
  o.shortcut = shortcut;
  return o;
}

bool has(const fw::Plan& p, fw::Motion m) {
  return std::find(p.motions.begin(), p.motions.end(), m) != p.motions.end();
}

/// The plan passes check_motion with its margin, its clearance is a lower bound of the
/// check's, its length is its motion cost, and it joins the start to the goal.
void expect_checked(const fw::Scenario& s, const fw::Plan& p, double w, const std::string& what) {
  ASSERT_TRUE(p.found()) << what << ": " << p.message;
  EXPECT_EQ(p.waypoints.front(), s.start) << what;
  EXPECT_EQ(p.waypoints.back(), s.goal) << what;
  const fw::MotionCheck c = fw::check_motion(s, p.waypoints, p.motions);
  EXPECT_TRUE(c.collision_free || c.penetration <= 1e-9) << what << ": segment " << c.collision_segment.value_or(0);
  EXPECT_GE(c.min_clearance, p.margin - 1e-9) << what;
  ASSERT_TRUE(p.min_clearance.has_value()) << what;
  EXPECT_LE(*p.min_clearance, c.min_clearance + 1e-12) << what;
  EXPECT_EQ(p.length, fw::motion_cost(p.waypoints, p.motions, w)) << what;
  for (std::size_t i = 0; i < p.motions.size(); ++i) {
    if (p.motions[i] != fw::Motion::translate_rotate) continue;
    EXPECT_GE(c.segment_clearance[i], p.margin + fp::kRotationSlack) << what << " segment " << i;
    EXPECT_LT(std::abs(fw::wrap_angle(p.waypoints[i + 1].theta - p.waypoints[i].theta)), M_PI) << what;
  }
}

}  // namespace

TEST(Se2Shortcut, BarCarriedRoundTheCornerTurnsWhileItMoves) {
  const fw::Scenario s = bundled("bar-corner");
  const fw::Plan before = fp::plan_se2(s, options(s, 32, false));
  const fw::Plan after = fp::plan_se2(s, options(s));
  ASSERT_TRUE(before.found()) << before.message;
  expect_checked(s, after, s.robot.radius(), "bar-corner");
  EXPECT_FALSE(has(before, fw::Motion::translate_rotate));
  EXPECT_TRUE(has(after, fw::Motion::translate_rotate));
  EXPECT_LT(after.length, before.length - 0.02);
  // Deterministic.
  const fw::Plan again = fp::plan_se2(s, options(s));
  EXPECT_EQ(again.waypoints, after.waypoints);
  EXPECT_EQ(again.motions, after.motions);
  EXPECT_EQ(again.length, after.length);
}

TEST(Se2Shortcut, PianoMoverStaysSolvedAtEveryKNoDearerThanBefore) {
  const fw::Scenario s = bundled("piano-mover");
  // docs/performance.md: the lengths before translate_rotate motions, to 3 decimals.
  const std::vector<std::pair<double, double>> today{
      {4, 12.916}, {8, 12.916}, {16, 12.875}, {32, 12.851}, {64, 12.849}};
  for (const auto& [K, length] : today) {
    const std::string what = "piano-mover K=" + std::to_string(static_cast<int>(K));
    const fw::Plan before = fp::plan_se2(s, options(s, K, false));
    const fw::Plan after = fp::plan_se2(s, options(s, K));
    ASSERT_TRUE(before.found()) << what;
    expect_checked(s, after, s.robot.radius(), what);
    EXPECT_NEAR(before.length, length, 5e-4) << what;
    EXPECT_LE(after.length, before.length) << what;
  }
}

TEST(Se2Shortcut, PlansThatDoNotTurnAreUnchanged) {
  std::vector<fw::Scenario> worlds;
  for (const auto& e : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    const std::string file = e.path().filename().string();
    if (e.path().extension() != ".json" || file.find("schema") != std::string::npos) continue;
    worlds.push_back(fw::scenarios::load_scenario(e.path().string()));
  }
  std::mt19937 rng(7);
  const char* generators[] = {"field", "rooms", "maze", "corridor"};
  for (int trial = 0; trial < 8; ++trial) {
    worlds.push_back(fw::scenarios::generate(generators[trial % 4], {}, 1 + rng() % 1000).scenario);
  }
  int unturned = 0;
  for (const fw::Scenario& s : worlds) {
    const fw::Plan before = fp::plan_se2(s, options(s, 16, false));
    const fw::Plan after = fp::plan_se2(s, options(s, 16));
    EXPECT_EQ(before.status, after.status) << s.name;
    if (has(before, fw::Motion::rotate)) continue;
    ++unturned;
    EXPECT_EQ(before.waypoints, after.waypoints) << s.name;
    EXPECT_EQ(before.motions, after.motions) << s.name;
    EXPECT_EQ(before.length, after.length) << s.name;
    EXPECT_EQ(before.min_clearance, after.min_clearance) << s.name;
  }
  EXPECT_GE(unturned, 10);
}

TEST(Se2Shortcut, TurningPlansOnGeneratedScenesPassTheCheckAndCostNoMore) {
  std::mt19937 rng(3);
  const char* generators[] = {"field", "rooms", "corridor", "bugtrap"};
  const char* robots[] = {"rectangle", "L", "triangle"};
  int shortened = 0, found = 0;
  for (int trial = 0; trial < 6; ++trial) {
    fw::ParamMap params{{"robot", std::string(robots[trial % 3])}};
    fw::Scenario s = fw::scenarios::generate(generators[trial % 4], params, 1 + rng() % 1000).scenario;
    s.goal.theta = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    fp::Se2Options o = options(s, 16);
    o.margin = trial % 2 ? 0.05 : 0.0;
    const fw::Plan after = fp::plan_se2(s, o);
    o.shortcut = false;
    const fw::Plan before = fp::plan_se2(s, o);
    ASSERT_EQ(before.found(), after.found()) << trial;
    if (!after.found()) continue;
    ++found;
    expect_checked(s, after, s.robot.radius(), s.name + " trial " + std::to_string(trial));
    EXPECT_LE(after.length, before.length) << trial;
    if (has(after, fw::Motion::translate_rotate)) ++shortened;
  }
  EXPECT_GE(found, 4);
  EXPECT_GE(shortened, 1);
}
