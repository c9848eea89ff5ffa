// The degenerate-input corpus (scenarios/degenerate/): hand-made nasty scenarios, each
// with its expected outcome in `expect`. Every case runs with the cso, ep and grid
// planners: none may crash or throw, each answers the status the file expects (per
// method where `expect.methods` says so), and every plan it finds runs from start to
// goal without entering an obstacle under the exact motion check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"

using namespace freeway;

namespace {

/// m: overlap accepted as the rounding of a plan that touches an obstacle exactly.
constexpr double kGraze = 1e-9;

std::string corpus_dir() {
  return (std::filesystem::path(FREEWAY_SCENARIO_DIR).parent_path() / "degenerate").string();
}

std::vector<std::string> corpus_files() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(corpus_dir()))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string stem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

using Case = std::tuple<std::string, std::string>;  // file, method

}  // namespace

TEST(DegenerateCorpus, HoldsEveryKindOfCase) {
  std::set<std::string> names;
  for (const std::string& f : corpus_files()) names.insert(stem(f));
  for (const char* name : {"shared-edge-wall",
                           "shared-edge-detour",
                           "nested",
                           "overlapping",
                           "pinch-point-robot",
                           "pinch-square-robot",
                           "pinch-hourglass",
                           "collinear-repeated",
                           "sliver-wall",
                           "sliver-needle",
                           "huge-coordinates",
                           "huge-world",
                           "tiny-scale",
                           "tiny-at-huge",
                           "robot-larger-than-world",
                           "start-on-boundary",
                           "start-on-edge-point-robot",
                           "start-equals-goal",
                           "goal-enclosed",
                           "goal-enclosed-shared-edges",
                           "exact-fit"}) {
    EXPECT_TRUE(names.count(name)) << name << ".json is missing from " << corpus_dir();
  }
}

TEST(DegenerateCorpus, EveryCaseLoadsAndStatesItsStatus) {
  for (const std::string& f : corpus_files()) {
    const Scenario s = scenarios::load_scenario(f);
    EXPECT_EQ(s.name, stem(f)) << f;
    for (const char* method : {"cso", "ep", "grid"}) {
      EXPECT_TRUE(s.expect.for_method(method).status.has_value()) << f << " gives no expected status for " << method;
    }
  }
}

class DegenerateCase : public ::testing::TestWithParam<Case> {};

TEST_P(DegenerateCase, SoundPlanOrExpectedStatus) {
  const auto& [file, method] = GetParam();
  const Scenario s = scenarios::load_scenario(file);
  const Expectation& e = s.expect.for_method(method);
  ASSERT_TRUE(e.status.has_value());
  const planner::PlannerInfo* info = planner::find_planner(method);
  ASSERT_NE(info, nullptr);
  // A deterministic backstop against a run that never ends: a pathological case answers
  // timeout (and fails the status check) instead of hanging the suite.
  const ParamMap options = planner::resolve_options(*info, s.planner, {{"node_budget", 5e7}});
  Plan plan;
  ASSERT_NO_THROW(plan = planner::run_planner(*info, s, options));
  ASSERT_EQ(std::string(to_string(plan.status)), *e.status) << plan.message;
  if (!plan.found()) return;

  ASSERT_FALSE(plan.waypoints.empty());
  std::vector<Motion> motions = plan.motions;
  if (motions.empty()) motions.assign(plan.waypoints.size() - 1, Motion::translate);
  ASSERT_EQ(motions.size() + 1, plan.waypoints.size());
  const double extent = std::max(s.bounds.width(), s.bounds.height());
  EXPECT_LE(distance(plan.waypoints.front().position(), s.start.position()), 1e-12 * extent);
  EXPECT_LE(distance(plan.waypoints.back().position(), s.goal.position()), 1e-12 * extent);
  MotionCheck c = check_motion(s, plan.waypoints, motions);
  // Rotations are bounded conservatively: look closer before calling a turn a collision.
  if (!c.collision_free && c.penetration > kGraze) c = check_motion(s, plan.waypoints, motions, 1e-9 * extent);
  EXPECT_TRUE(c.collision_free || c.penetration <= kGraze)
      << "enters obstacle " << c.collision_obstacle << " by " << c.penetration << " m on motion "
      << c.collision_segment.value_or(0);
  if (e.length) {
    EXPECT_NEAR(plan.length, *e.length, e.tol);
  }
  if (e.min_clearance && plan.min_clearance) {
    EXPECT_GE(*plan.min_clearance, *e.min_clearance - 1e-12);
  }
}

namespace {

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const std::string& f : corpus_files())
    for (const char* method : {"cso", "ep", "grid"}) out.emplace_back(f, method);
  return out;
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = stem(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Corpus, DegenerateCase, ::testing::ValuesIn(all_cases()), case_name);
