// SE(2) planning with the CSO planner: the piano mover turns round its corner, a quarter
// turn in open space is one rotation, finer slicing never loses a solution on the bundled
// scenarios, results repeat exactly, and every plan passes the exact continuous check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

fw::Scenario bundled(const std::string& name) {
  return fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json");
}

std::vector<std::string> bundled_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    const std::string file = e.path().filename().string();
    if (e.path().extension() != ".json" || file.find("schema") != std::string::npos) continue;
    names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

fw::Plan run(const fw::Scenario& s, fw::ParamMap overrides = {}) {
  const fp::PlannerInfo* info = fp::find_planner("cso");
  EXPECT_NE(info, nullptr);
  return info->make()->plan(s, fp::resolve_options(*info, s.planner, overrides));
}

/// The plan passes the exact continuous check (a graze of at most 1e-9 m allowed), keeps
/// its margin, and its reported clearance is a lower bound of the check's.
void expect_sound(const fw::Scenario& s, const fw::Plan& p, const std::string& what) {
  ASSERT_EQ(p.motions.size() + 1, p.waypoints.size()) << what;
  EXPECT_EQ(p.waypoints.front(), s.start) << what;
  EXPECT_EQ(p.waypoints.back(), s.goal) << what;
  for (std::size_t i = 0; i < p.motions.size(); ++i) {
    const fw::Pose& a = p.waypoints[i];
    const fw::Pose& b = p.waypoints[i + 1];
    if (p.motions[i] == fw::Motion::translate) {
      EXPECT_EQ(std::remainder(b.theta - a.theta, 2 * M_PI), 0.0) << what << " segment " << i;
    } else if (p.motions[i] == fw::Motion::rotate) {
      EXPECT_EQ(a.position(), b.position()) << what << " segment " << i;
      EXPECT_LT(std::abs(std::remainder(b.theta - a.theta, 2 * M_PI)), M_PI) << what << " segment " << i;
    } else {  // translate_rotate: both move
      EXPECT_NE(a.position(), b.position()) << what << " segment " << i;
      EXPECT_NE(std::remainder(b.theta - a.theta, 2 * M_PI), 0.0) << what << " segment " << i;
      EXPECT_LT(std::abs(std::remainder(b.theta - a.theta, 2 * M_PI)), M_PI) << what << " segment " << i;
    }
  }
  // Consecutive translations are merged when collinear and in one direction.
  for (std::size_t i = 1; i < p.motions.size(); ++i) {
    if (p.motions[i - 1] != fw::Motion::translate || p.motions[i] != fw::Motion::translate) continue;
    const fw::Vec2 a = p.waypoints[i - 1].position(), b = p.waypoints[i].position(), c = p.waypoints[i + 1].position();
    EXPECT_FALSE(fw::orient2d(a, b, c) == 0 && fw::dot(b - a, c - b) > 0) << what << " segments " << i - 1 << ", " << i;
  }
  const fw::MotionCheck c = fw::check_motion(s, p.waypoints, p.motions);
  EXPECT_TRUE(c.collision_free || c.penetration <= 1e-9)
      << what << ": segment " << c.collision_segment.value_or(0) << " enters " << c.collision_obstacle << " by "
      << c.penetration;
  ASSERT_TRUE(p.min_clearance.has_value()) << what;
  EXPECT_LE(*p.min_clearance, c.min_clearance + 1e-12) << what;
  EXPECT_GE(c.min_clearance, p.margin - 1e-9) << what;
}

double rotation_cost(const fw::Plan& p, double w) {
  double L = 0;
  for (std::size_t i = 0; i < p.motions.size(); ++i) {
    const fw::Pose& a = p.waypoints[i];
    const fw::Pose& b = p.waypoints[i + 1];
    if (p.motions[i] != fw::Motion::rotate) L += fw::distance(a.position(), b.position());
    if (p.motions[i] != fw::Motion::translate) L += w * std::abs(std::remainder(b.theta - a.theta, 2 * M_PI));
  }
  return L;
}

fw::Scenario scene(fw::Box bounds, fw::Polygon robot, std::vector<fw::Polygon> obstacles, fw::Pose start,
                   fw::Pose goal) {
  fw::Scenario s;
  s.name = "test";
  s.bounds = bounds;
  s.robot.polygon = std::move(robot);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    std::string name = "o";  // appended, not concatenated: GCC 12 warns (-Wrestrict) on "o" + string
    name += std::to_string(i);
    s.obstacles.push_back({name, obstacles[i], {}});
  }
  s.start = start;
  s.goal = goal;
  fw::finalize(s);
  return s;
}

}  // namespace

TEST(Se2, PianoMoverNeedsRotationAndTurnsRoundTheCorner) {
  const fw::Scenario s = bundled("piano-mover");
  const fw::Plan off = run(s, {{"rotation", false}});
  EXPECT_EQ(off.status, fw::PlanStatus::no_path);
  EXPECT_NE(off.message.find("translation alone cannot turn"), std::string::npos) << off.message;
  EXPECT_TRUE(off.waypoints.empty());

  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found) << p.message;
  EXPECT_EQ(p.method, "cso");
  EXPECT_EQ(p.margin, 0.05);  // the scenario's margin
  expect_sound(s, p, "piano-mover");
  EXPECT_NE(std::find(p.motions.begin(), p.motions.end(), fw::Motion::rotate), p.motions.end());
  // The cost is translation + radius-weighted rotation, at least the quarter turn.
  EXPECT_NEAR(p.length, rotation_cost(p, s.robot.radius()), 1e-9);
  EXPECT_GE(p.length, fw::distance(s.start.position(), s.goal.position()) + s.robot.radius() * M_PI / 2 - 1e-9);
  EXPECT_GT(p.stats.nodes, 0u);
  EXPECT_GT(p.stats.expanded, 0u);
}

TEST(Se2, RotateInPlaceIsOneRotation) {
  const fw::Scenario s = bundled("rotate-in-place");
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found) << p.message;
  ASSERT_EQ(p.motions.size(), 1u);
  EXPECT_EQ(p.motions[0], fw::Motion::rotate);
  EXPECT_EQ(p.waypoints.front(), s.start);
  EXPECT_EQ(p.waypoints.back(), s.goal);
  EXPECT_NEAR(p.length, M_PI / 4, 1e-9);  // rotation_weight 0.5 m/rad times a quarter turn
  expect_sound(s, p, "rotate-in-place");
  // Without the scenario's weight the robot's radius is the weight.
  fw::Scenario unweighted = s;
  unweighted.planner.erase("rotation_weight");
  EXPECT_NEAR(run(unweighted).length, s.robot.radius() * M_PI / 2, 1e-9);
  EXPECT_NEAR(run(s, {{"rotation_weight", 2.0}}).length, M_PI, 1e-9);
  EXPECT_NEAR(run(s, {{"rotation_weight", -1.0}}).length, s.robot.radius() * M_PI / 2, 1e-9);
  // Translation alone cannot turn.
  EXPECT_EQ(run(s, {{"rotation", false}}).status, fw::PlanStatus::no_path);
}

TEST(Se2, FinerSlicingNeverLosesASolutionAndRunsRepeat) {
  const std::vector<double> slices{4, 8, 16, 32, 64};
  int found = 0;
  for (const std::string& name : bundled_names()) {
    const fw::Scenario s = bundled(name);
    bool was_found = false;
    for (double K : slices) {
      const std::string what = name + " K=" + std::to_string(static_cast<int>(K));
      const fw::Plan p = run(s, {{"theta_slices", K}});
      const fw::Plan again = run(s, {{"theta_slices", K}});
      EXPECT_EQ(p.status, again.status) << what;
      EXPECT_EQ(p.waypoints, again.waypoints) << what;
      EXPECT_EQ(p.motions, again.motions) << what;
      EXPECT_EQ(p.length, again.length) << what;
      EXPECT_EQ(p.min_clearance, again.min_clearance) << what;
      if (was_found) {
        EXPECT_EQ(p.status, fw::PlanStatus::found) << what << ": found with fewer slices";
      }
      if (!p.found()) continue;
      was_found = true;
      ++found;
      expect_sound(s, p, what);
    }
    if (s.expect.status) {
      EXPECT_EQ(*s.expect.status, std::string(fw::to_string(run(s).status))) << name;
    }
  }
  EXPECT_GE(found, 40);
}

TEST(Se2, TurningNeverCostsMoreThanTranslatingWhenTheOrientationIsKept) {
  for (const std::string& name : bundled_names()) {
    const fw::Scenario s = bundled(name);
    if (s.goal.theta != s.start.theta) continue;
    const fw::Plan fixed = run(s, {{"rotation", false}});
    const fw::Plan se2 = run(s);
    ASSERT_EQ(se2.status, fixed.status) << name;
    if (!se2.found()) continue;
    // The start slice holds the translation roadmap and its start and goal edges.
    EXPECT_LE(se2.length, fixed.length + 1e-9) << name;
    if (s.expect.length) {
      EXPECT_NEAR(se2.length, *s.expect.length, s.expect.tol) << name;
    }
  }
}

TEST(Se2, SearchAlgorithmsGiveSoundPlans) {
  const fw::Scenario s = bundled("piano-mover");
  // The searches' own paths (before the shortcut pass): Dijkstra's and A*'s are the
  // cheapest over the slices.
  auto slice_path = [&](const char* alg) {
    fp::Se2Options o;
    o.margin = 0.05;  // the scenario's
    o.search = *fp::parse_search(alg);
    o.shortcut = false;
    return fp::plan_se2(s, o);
  };
  const double best = slice_path("dijkstra").length;
  EXPECT_NEAR(slice_path("astar").length, best, 1e-9);
  EXPECT_NEAR(run(s, {{"search", std::string("dijkstra")}}).length, run(s, {{"search", std::string("astar")}}).length,
              1e-9);
  for (const char* alg : {"dijkstra", "astar", "bfs", "best-first"}) {
    const fw::Plan p = run(s, {{"search", std::string(alg)}});
    ASSERT_EQ(p.status, fw::PlanStatus::found) << alg;
    EXPECT_EQ(p.search, alg);
    const fw::Plan slices = slice_path(alg);
    EXPECT_GE(slices.length, best - 1e-9) << alg;
    EXPECT_LE(p.length, slices.length) << alg;
    expect_sound(s, p, alg);
  }
}

TEST(Se2, ValidityIsJudgedAtEachPosesOwnOrientation) {
  // A 2 x 0.4 m bar; the slot at the goal only fits it upright.
  const fw::Polygon bar = fw::rectangle(-1, -0.2, 2, 0.4);
  const std::vector<fw::Polygon> slot{fw::rectangle(7, 0, 0.7, 3), fw::rectangle(8.3, 0, 0.7, 3)};
  const fw::Scenario upright = scene({{0, 0}, {10, 10}}, bar, slot, {3, 5, 0}, {8, 1.5, M_PI / 2});
  const fw::Plan p = run(upright);
  ASSERT_EQ(p.status, fw::PlanStatus::found) << p.message;
  expect_sound(upright, p, "slot");
  // Lying flat the goal overlaps the slot's walls: invalid whether or not it may turn.
  const fw::Scenario flat = scene({{0, 0}, {10, 10}}, bar, slot, {3, 5, 0}, {8, 1.5, 0.0});
  EXPECT_EQ(run(flat).status, fw::PlanStatus::invalid_goal);
  EXPECT_EQ(run(flat, {{"rotation", false}}).status, fw::PlanStatus::invalid_goal);
  // With rotation off an upright goal is valid but cannot be reached by translation.
  EXPECT_EQ(run(upright, {{"rotation", false}}).status, fw::PlanStatus::no_path);
  // A start overlapping at its own orientation.
  const fw::Scenario bad_start = scene({{0, 0}, {10, 10}}, bar, slot, {7.5, 1.5, 0}, {3, 5, 0});
  EXPECT_EQ(run(bad_start).status, fw::PlanStatus::invalid_start);
  EXPECT_EQ(run(bad_start, {{"rotation", false}}).status, fw::PlanStatus::invalid_start);
}

TEST(Se2, PointRobotTranslatesAndTurnsAtTheGoal) {
  const fw::Scenario s = scene({{0, 0}, {10, 10}}, {}, {fw::rectangle(4, 4, 2, 2)}, {2, 5, 0}, {8, 5, 1.0});
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_NEAR(p.length, 2 * std::sqrt(5.0) + 2, 1e-9);  // a point's radius, the default weight, is 0
  ASSERT_GE(p.motions.size(), 2u);
  EXPECT_EQ(p.motions.back(), fw::Motion::rotate);
  EXPECT_EQ(p.waypoints.back(), s.goal);
  expect_sound(s, p, "point");
  // Only the start orientation's roadmap: the same graph as a translation plan.
  fw::Scenario kept = s;
  kept.goal.theta = 0;
  EXPECT_EQ(p.stats.nodes, run(kept, {{"rotation", false}}).stats.nodes);
  EXPECT_NEAR(run(s, {{"rotation_weight", 1.0}}).length, 2 * std::sqrt(5.0) + 3, 1e-9);
}

TEST(Se2, OneSliceStillJoinsTheGoalOrientation) {
  // K = 1: the start slice and the goal's, joined by rotations both ways round.
  const fw::Scenario s = bundled("rotate-in-place");
  const fw::Plan p = run(s, {{"theta_slices", 1.0}});
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  ASSERT_EQ(p.motions.size(), 1u);
  EXPECT_NEAR(p.length, M_PI / 4, 1e-9);
  // A goal orientation a whole turn away from the start's is the start's.
  fw::Scenario turn = s;
  turn.goal.theta = s.start.theta + 2 * M_PI;
  const fw::Plan q = run(turn);
  ASSERT_EQ(q.status, fw::PlanStatus::found);
  EXPECT_EQ(q.length, 0.0);
  EXPECT_EQ(q.waypoints.back(), turn.goal);
}

TEST(Se2, RotationClearanceBoundsTheSweptRobot) {
  // The bound is never above the clearance of the robot at any heading along the turn.
  const fw::Scenario s = bundled("piano-mover");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(6.5, 9.0), y(1.2, 3.5), a(-M_PI, M_PI), t(-1.5, 1.5);
  int measured = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const fw::Vec2 p{x(rng), y(rng)};
    const double theta0 = a(rng), turn = t(rng);
    const double bound = fp::rotation_clearance(s, p, theta0, turn);
    for (int k = 0; k <= 40; ++k) {
      const fw::Pose pose{p.x, p.y, theta0 + turn * k / 40.0};
      const fw::MotionCheck c = fw::check_motion(s, {pose}, {});
      if (c.collision_free) {
        EXPECT_LE(bound, c.min_clearance + 1e-12) << trial << " " << k;
      } else {
        EXPECT_EQ(bound, 0.0) << trial << " " << k;
      }
    }
    measured += bound > 0;
  }
  EXPECT_GT(measured, 5);
  EXPECT_THROW(fp::rotation_clearance(s, {8, 2}, 0, 4.0), std::invalid_argument);
}

TEST(Se2, DeclaredParameters) {
  const fp::PlannerInfo* info = fp::find_planner("cso");
  ASSERT_NE(info, nullptr);
  const fw::ParamMap d = fp::resolve_options(*info, {}, {});
  EXPECT_EQ(std::get<bool>(d.at("rotation")), true);
  EXPECT_EQ(std::get<double>(d.at("theta_slices")), 32.0);
  EXPECT_EQ(std::get<double>(d.at("rotation_weight")), -1.0);
  EXPECT_THROW(fp::resolve_options(*info, {}, {{"theta_slices", 0.0}}), std::invalid_argument);
  EXPECT_THROW(fp::resolve_options(*info, {}, {{"theta_slices", 2.5}}), std::invalid_argument);
  EXPECT_THROW(fp::resolve_options(*info, {}, {{"rotation_weight", -2.0}}), std::invalid_argument);
  EXPECT_THROW(fp::resolve_options(*info, {}, {{"rotation", std::string("yes")}}), std::invalid_argument);
  // Strings from command lines and sweep files.
  const fw::ParamMap m =
      fp::resolve_options(*info, {}, {{"rotation", std::string("false")}, {"theta_slices", std::string("16")}});
  EXPECT_EQ(std::get<bool>(m.at("rotation")), false);
  EXPECT_EQ(std::get<double>(m.at("theta_slices")), 16.0);
}

TEST(Se2, GeneratedScenesWithRandomGoalOrientationsGiveSoundPlans) {
  // Fields, rooms, mazes, corridors and bug traps with every robot shape, some with the
  // reference point moved outside the robot, to random goal orientations.
  std::mt19937 rng(2);
  const char* generators[] = {"field", "rooms", "maze", "corridor", "bugtrap"};
  const char* robots[] = {"octagon", "triangle", "rectangle", "L"};
  int found = 0;
  for (int trial = 0; trial < 20; ++trial) {
    fw::ParamMap params{{"robot", std::string(robots[trial % 4])}};
    fw::Scenario s = fw::scenarios::generate(generators[trial % 5], params, 1 + rng() % 1000).scenario;
    if (trial % 3 == 2) {
      const double r = s.robot.radius();
      for (fw::Vec2& v : s.robot.polygon.vertices) v = v + fw::Vec2{1.2 * r, 0.3 * r};
      s.robot.pieces.clear();
      fw::finalize(s);
    }
    s.goal.theta = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    const double margin = trial % 2 ? 0.05 : 0.0;
    const fw::Plan p = run(s, {{"margin", margin}, {"theta_slices", 16.0}});
    if (!p.found()) continue;
    ++found;
    expect_sound(s, p, s.name + " trial " + std::to_string(trial));
  }
  EXPECT_GE(found, 12);
}
