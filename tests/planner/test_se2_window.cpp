// The SE(2) planner's costs only where it is used: the edges of the combined graph are
// built one node at a time (the same graph, so the same plans as building each slice's
// edges at once), and large worlds are searched in a window round a guide path. Small
// worlds (every bundled one) plan exactly as a search of the whole world does, and on a
// MovingAI map a query that needs no turn gives the translation planner's plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "freeway/core/motion_check.hpp"
#include "freeway/core/moving_check.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

std::vector<std::string> bundled_files() {
  std::vector<std::string> files;
  for (const char* dir : {"", "/moving"}) {
    for (const auto& e : std::filesystem::directory_iterator(std::string(FREEWAY_SCENARIO_DIR) + dir)) {
      if (e.path().extension() != ".json" || e.path().filename().string().find("schema") != std::string::npos) continue;
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// The cso planner's SE(2) options for a scenario (its planner block, as the registry
/// resolves it).
fp::Se2Options options_of(const fw::Scenario& s) {
  const fp::PlannerInfo* info = fp::find_planner("cso");
  const fw::ParamMap m = fp::resolve_options(*info, s.planner, {});
  fp::Se2Options o;
  o.margin = std::get<double>(m.at("margin"));
  o.theta_slices = static_cast<std::size_t>(std::get<double>(m.at("theta_slices")));
  o.rotation_weight = std::get<double>(m.at("rotation_weight"));
  return o;
}

void expect_same(const fw::Plan& a, const fw::Plan& b, const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.message, b.message) << what;
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size()) << what;
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]) << what << " " << i;
  EXPECT_EQ(a.motions, b.motions) << what;
  EXPECT_EQ(a.length, b.length) << what;
  EXPECT_EQ(a.min_clearance, b.min_clearance) << what;
  ASSERT_EQ(a.alternatives.size(), b.alternatives.size()) << what;
  for (std::size_t k = 0; k < a.alternatives.size(); ++k) EXPECT_EQ(a.alternatives[k], b.alternatives[k]) << what;
}

/// The earlier planner: every reached slice's edges at once, the whole world.
fw::Plan whole_world(const fw::Scenario& s, fp::Se2Options o) {
  o.window = false;
  fp::Se2ExtraPoints eager;
  eager.eager_graph = true;
  return fp::plan_se2(s, o, eager);
}

std::filesystem::path movingai_dir() {
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env != nullptr && *env != '\0') return env;
  return FREEWAY_MOVINGAI_DIR;
}

/// AR0011SR at 0.5 m a cell with the bundled triangle robot, margin 0.05, between the
/// centres of the cells of line `line` (1-based, after the version line) of its .scen.
fw::Scenario ar0011sr(int line, double goal_theta = 0.0) {
  const std::filesystem::path map = movingai_dir() / "AR0011SR.map";
  const fw::scenarios::MovingAIQuery q = fw::scenarios::read_movingai_scen(map.string() + ".scen").at(line - 1);
  const double sx = q.sx, sy = q.sy, gx = q.gx, gy = q.gy;
  std::ostringstream json;
  json.precision(17);
  json << R"({"format": "freeway/scenario@1", "name": "ar0011sr-)" << line << R"(", "bounds": [0, 0, 256, 256],)"
       << R"( "robot": {"polygon": [[-0.3, -0.2], [0.3, -0.2], [0.0, 0.3]]},)"
       << R"( "map": {"movingai": ")" << map.string() << R"(", "cell": 0.5}, "obstacles": [],)"
       << R"( "start": [)" << (sx + 0.5) * 0.5 << ", " << (sy + 0.5) * 0.5 << R"(, 0], "goal": [)" << (gx + 0.5) * 0.5
       << ", " << (gy + 0.5) * 0.5 << ", " << goal_theta << R"(], "planner": {"margin": 0.05}})";
  return fw::scenarios::parse_scenario(json.str(), "ar0011sr.json", ".");
}

fw::Plan cso(const fw::Scenario& s, fw::ParamMap overrides = {}) {
  const fp::PlannerInfo* info = fp::find_planner("cso");
  return info->make()->plan(s, fp::resolve_options(*info, s.planner, overrides));
}

void expect_sound(const fw::Scenario& s, const fw::Plan& p, const std::string& what) {
  const fw::MotionCheck c = fw::check_motion(s, p.waypoints, p.motions);
  EXPECT_TRUE(c.collision_free || c.penetration <= 1e-9) << what << ": enters " << c.collision_obstacle;
  ASSERT_TRUE(p.min_clearance.has_value()) << what;
  EXPECT_LE(*p.min_clearance, c.min_clearance + 1e-12) << what;
  EXPECT_GE(c.min_clearance, p.margin - 1e-9) << what;
}

/// Trial `trial` of the generated worlds: generator and robot shape in turn, a random
/// seed and goal orientation, margin 0 or 0.05, 16 slices (into `o`).
fw::Scenario generated_world(int trial, std::mt19937& rng, fp::Se2Options& o) {
  const char* generators[] = {"field", "rooms", "maze", "corridor", "bugtrap"};
  const char* robots[] = {"octagon", "triangle", "rectangle", "L"};
  fw::ParamMap params{{"robot", std::string(robots[trial % 4])}};
  fw::Scenario s = fw::scenarios::generate(generators[trial % 5], params, 1 + rng() % 1000).scenario;
  s.goal.theta = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
  o = options_of(s);
  o.margin = trial % 2 ? 0.05 : 0.0;
  o.theta_slices = 16;
  return s;
}

/// The worlds of the bound tests: every bundled scenario and the map case.
void bound_worlds(std::vector<fw::Scenario>& worlds) {
  for (const std::string& f : bundled_files()) worlds.push_back(fw::scenarios::load_scenario(f));
  ASSERT_TRUE(std::filesystem::exists(movingai_dir() / "AR0011SR.map"))
      << "MovingAI data not found in " << movingai_dir() << " (set FREEWAY_MOVINGAI_DIR to ../shared/data/movingai)";
  worlds.push_back(ar0011sr(101));
}

}  // namespace

TEST(Se2Window, BundledScenariosPlanAsTheWholeWorldSearchDoes) {
  // Some bundled worlds are searched in a window (the tiles near the translation plan
  // leave some of the world out), the others whole; either way the plan is the one the
  // earlier search of the whole world made, alternatives and geometry included.
  for (const std::string& file : bundled_files()) {
    const fw::Scenario s = fw::without_moving_obstacles(fw::scenarios::load_scenario(file));
    fp::Se2Options o = options_of(s);
    o.alternatives = 2;
    o.geometry = true;
    const fw::Plan now = fp::plan_se2(s, o), before = whole_world(s, o);
    expect_same(now, before, file);
    ASSERT_EQ(now.geometry.has_value(), before.geometry.has_value()) << file;
    if (now.geometry) {
      EXPECT_EQ(now.geometry->cso, before.geometry->cso) << file;
      EXPECT_EQ(now.geometry->roadmap, before.geometry->roadmap) << file;
    }
  }
}

TEST(Se2Window, EdgesBuiltNodeByNodeGiveTheSlicesGraphsPlans) {
  // The whole-world search with edges built one node at a time against all of a slice's
  // edges at once: the piano mover at every K, and generated worlds to random goal
  // orientations with every robot shape.
  fw::Scenario piano = fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/piano-mover.json");
  for (std::size_t K : {4, 16, 64}) {
    fp::Se2Options o = options_of(piano);
    o.theta_slices = K;
    o.window = false;
    const fw::Plan lazy = fp::plan_se2(piano, o);
    expect_same(lazy, whole_world(piano, o), "piano-mover K = " + std::to_string(K));
    EXPECT_TRUE(lazy.found()) << K;
  }
  std::mt19937 rng(5);
  int turned = 0;
  for (int trial = 0; trial < 6; ++trial) {
    fp::Se2Options o;
    const fw::Scenario s = generated_world(trial, rng, o);
    o.window = false;
    const fw::Plan lazy = fp::plan_se2(s, o);
    expect_same(lazy, whole_world(s, o), s.name + " trial " + std::to_string(trial));
    turned += lazy.found();
    // ... and the window (where these worlds get one) plans soundly.
    o.window = true;
    const fw::Plan windowed = fp::plan_se2(s, o);
    if (windowed.found()) expect_sound(s, windowed, s.name + " windowed, trial " + std::to_string(trial));
    EXPECT_EQ(windowed.found(), lazy.found()) << s.name << " trial " << trial;
  }
  EXPECT_GE(turned, 4);
}

TEST(Se2Window, MapQueryThatNeedsNoTurnGivesTheTranslationPlan) {
  const std::filesystem::path dir = movingai_dir();
  ASSERT_TRUE(std::filesystem::exists(dir / "AR0011SR.map"))
      << "MovingAI data not found in " << dir << " (set FREEWAY_MOVINGAI_DIR to ../shared/data/movingai)";
  int found = 0;
  for (int line : {101, 1003}) {
    const fw::Scenario s = ar0011sr(line);
    const fw::Plan on = cso(s), off = cso(s, {{"rotation", false}});
    const std::string what = s.name;
    ASSERT_EQ(on.status, off.status) << what;
    if (!on.found()) continue;
    ++found;
    // The window's plan is the translation plan, point for point.
    ASSERT_EQ(on.waypoints.size(), off.waypoints.size()) << what;
    for (std::size_t i = 0; i < on.waypoints.size(); ++i) EXPECT_EQ(on.waypoints[i], off.waypoints[i]) << what;
    EXPECT_EQ(on.length, off.length) << what;
    EXPECT_EQ(on.min_clearance, off.min_clearance) << what;
    // The window holds a small part of the map: far fewer nodes than one slice of it.
    EXPECT_LT(on.stats.nodes, off.stats.nodes * 4) << what;
  }
  EXPECT_GE(found, 2);
  // To a goal a quarter turn round, the window's plan turns once and is sound.
  const fw::Scenario turn = ar0011sr(101, M_PI / 2);
  const fw::Plan p = cso(turn);
  ASSERT_TRUE(p.found()) << p.message;
  expect_sound(turn, p, "quarter turn");
  EXPECT_EQ(p.waypoints.back(), turn.goal);
}

TEST(Se2Window, BoundToGoalIsThatOfEveryConnection) {
  // The search's bound of the translation to go, from sweeps bounded by ellipses round
  // the point and the goal first, against one unbounded sweep per point: equal, bit for
  // bit, at random points of the bundled scenarios and of the map.
  std::vector<fw::Scenario> worlds;
  ASSERT_NO_FATAL_FAILURE(bound_worlds(worlds));
  std::mt19937 rng(23);
  std::size_t compared = 0, detours = 0;
  for (const fw::Scenario& s : worlds) {
    std::uniform_real_distribution<double> x(s.bounds.min.x, s.bounds.max.x), y(s.bounds.min.y, s.bounds.max.y);
    std::vector<fw::Vec2> points;
    for (int k = 0; k < (s.obstacles.size() > 100 ? 400 : 60); ++k) points.push_back({x(rng), y(rng)});
    const double margin = options_of(s).margin;
    const fw::Vec2 goal = s.goal.position();
    const std::vector<double> got = fp::rotation_bound_to_goal(s, margin, goal, points, false);
    const std::vector<double> want = fp::rotation_bound_to_goal(s, margin, goal, points, true);
    ASSERT_EQ(got.size(), want.size()) << s.name;
    for (std::size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k], want[k]) << s.name << " point " << k;
      detours += want[k] > fw::distance(points[k], goal) * (1 + 1e-9);
    }
    compared += got.size();
  }
  EXPECT_GT(compared, 1000u);
  EXPECT_GT(detours, 200u);  // points whose bound goes round obstacles, not the straight line
}

TEST(Se2Window, NodeBoundIsNoMoreThanTheBoundOfItsOwnSweep) {
  // The looser bound the search gives the slices' roadmap nodes (from the lower-bound
  // roadmap's nearest nodes) never exceeds the point's own sweep's: at points a few
  // centimetres off the obstacles' corners, where the slices' nodes lie (the nodes'
  // roadmap distance, in its place, exceeds it there), and at random points. It is not
  // far below either: within a metre at nine points in ten.
  std::vector<fw::Scenario> worlds;
  ASSERT_NO_FATAL_FAILURE(bound_worlds(worlds));
  std::mt19937 rng(29);
  std::size_t compared = 0, below = 0, close = 0;
  for (const fw::Scenario& s : worlds) {
    std::uniform_real_distribution<double> x(s.bounds.min.x, s.bounds.max.x), y(s.bounds.min.y, s.bounds.max.y);
    std::uniform_real_distribution<double> turn(-M_PI, M_PI), off(0.02, 0.5);
    std::vector<fw::Vec2> points;
    std::vector<fw::Vec2> corners;
    for (const fw::Obstacle& o : s.obstacles) {
      for (const fw::Vec2& v : o.polygon.vertices) corners.push_back(v);
    }
    const int n = s.obstacles.size() > 100 ? 600 : 80;
    for (int k = 0; k < n; ++k) {
      if (k % 4 == 0 || corners.empty()) {
        points.push_back({x(rng), y(rng)});
      } else {
        const fw::Vec2 c = corners[rng() % corners.size()];
        const double a = turn(rng), r = off(rng);
        points.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
      }
    }
    const double margin = options_of(s).margin;
    const fw::Vec2 goal = s.goal.position();
    const std::vector<double> near = fp::rotation_bound_to_goal(s, margin, goal, points, false, true);
    const std::vector<double> own = fp::rotation_bound_to_goal(s, margin, goal, points, false);
    ASSERT_EQ(near.size(), own.size()) << s.name;
    for (std::size_t k = 0; k < near.size(); ++k) {
      if (!std::isfinite(own[k])) {
        EXPECT_EQ(near[k], own[k]) << s.name << " point " << k;  // separated from the goal
        continue;
      }
      EXPECT_LE(near[k], own[k] * (1 + 1e-12) + 1e-12) << s.name << " point " << k;
      below += near[k] < own[k] * (1 - 1e-9);
      close += near[k] >= own[k] - 1.0;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000u);
  EXPECT_GT(below, 100u);               // looser where it comes from the nodes
  EXPECT_GT(close * 10, compared * 9);  // but within a metre at nine points in ten
}

TEST(Se2Window, NodeBoundGivesThePlansOfTheOwnSweepsBound) {
  // Plans with the slices' nodes bounded from the lower-bound roadmap's nodes against
  // each node bounded by a sweep of its own: the same plans on every bundled scenario,
  // the piano mover at every K, generated worlds to random goal orientations and the map
  // cases (no turn, a quarter turn, the 4 m bar).
  auto both = [&](const fw::Scenario& s, const fp::Se2Options& o, const std::string& what) {
    const fw::Plan now = fp::plan_se2(s, o), before = fp::plan_se2_own_node_bounds(s, o);
    expect_same(now, before, what);
    return now.found();
  };
  for (const std::string& file : bundled_files()) {
    const fw::Scenario s = fw::without_moving_obstacles(fw::scenarios::load_scenario(file));
    fp::Se2Options o = options_of(s);
    o.alternatives = 2;
    both(s, o, file);
  }
  const fw::Scenario piano = fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/piano-mover.json");
  for (std::size_t K : {4, 8, 16, 32, 64}) {
    fp::Se2Options o = options_of(piano);
    o.theta_slices = K;
    EXPECT_TRUE(both(piano, o, "piano-mover K = " + std::to_string(K))) << K;
  }
  std::mt19937 rng(31);
  int found = 0;
  for (int trial = 0; trial < 10; ++trial) {
    fp::Se2Options o;
    const fw::Scenario s = generated_world(trial, rng, o);
    found += both(s, o, s.name + " trial " + std::to_string(trial));
  }
  EXPECT_GE(found, 6);
  ASSERT_TRUE(std::filesystem::exists(movingai_dir() / "AR0011SR.map"))
      << "MovingAI data not found in " << movingai_dir() << " (set FREEWAY_MOVINGAI_DIR to ../shared/data/movingai)";
  fw::Scenario bar = ar0011sr(101, M_PI / 2);
  bar.robot.polygon = fw::Polygon{{{-2, -0.1}, {2, -0.1}, {2, 0.1}, {-2, 0.1}}};
  for (const fw::Scenario& s : {ar0011sr(101), ar0011sr(101, M_PI / 2), bar}) {
    EXPECT_TRUE(both(s, options_of(s), s.name + " to " + std::to_string(s.goal.theta))) << s.goal.theta;
  }
}

TEST(Se2Window, PlansAndCountsDoNotDependOnWhatEarlierPlansBuilt) {
  // Slices and their roadmaps are kept between plans of a world, and a roadmap sweeps a
  // node's edges when a search first expands it: a plan after other plans in the same
  // world, which swept other nodes, has the same waypoints and the same node, edge and
  // expansion counts as the same plan first.
  const fw::Scenario other = fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/piano-mover.json");
  for (const char* name : {"figure1-triangle", "maze", "triangle-field"}) {
    const fw::Scenario s = fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json");
    (void)cso(other);  // the caches hold another world
    const fw::Plan first = cso(s);
    fw::Scenario elsewhere = s;
    std::swap(elsewhere.start, elsewhere.goal);
    elsewhere.goal.theta += 1.0;
    (void)cso(elsewhere);
    const fw::Plan again = cso(s);
    expect_same(again, first, name);
    EXPECT_EQ(again.stats.nodes, first.stats.nodes) << name;
    EXPECT_EQ(again.stats.edges, first.stats.edges) << name;
    EXPECT_EQ(again.stats.expanded, first.stats.expanded) << name;
    EXPECT_GT(first.stats.edges, 0u) << name;
  }
}
