// Scenario generators: deterministic, valid, named by family, parameters and seed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "freeway/core/distance.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace {

using namespace freeway;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::vector<std::string> kFamilies = {"field", "rooms", "maze", "corridor", "bugtrap"};

double min_distance(const std::vector<Polygon>& a, const std::vector<Polygon>& b) {
  double best = 1e300;
  for (const Polygon& p : a) {
    for (const Polygon& q : b) best = std::min(best, convex_distance(p, q).distance);
  }
  return best;
}

std::vector<Polygon> robot_at(const Scenario& s, const Pose& pose) {
  std::vector<Polygon> out;
  for (const Polygon& p : s.robot.pieces) out.push_back(transformed(p, pose));
  return out;
}

Plan plan_cso(const Scenario& s, double margin = 0.05) {
  const planner::PlannerInfo* info = planner::find_planner("cso");
  return info->make()->plan(s, planner::resolve_options(*info, {}, {{"margin", margin}}));
}

}  // namespace

TEST(Generators, RegistryListsEveryFamilyInOrder) {
  std::vector<std::string> names;
  for (const auto& g : scenarios::generators()) names.push_back(g.name);
  EXPECT_THAT(names,
              ::testing::ElementsAre("field", "rooms", "maze", "corridor", "bugtrap", "movingai", "traffic", "doors"));
  for (const auto& g : scenarios::generators()) {
    EXPECT_FALSE(g.summary.empty()) << g.name;
    for (const auto& p : g.params) EXPECT_FALSE(p.help.empty()) << g.name << "." << p.name;
  }
}

TEST(Generators, SameSeedGivesIdenticalJsonAndOtherSeedsDiffer) {
  for (const std::string& family : kFamilies) {
    SCOPED_TRACE(family);
    const auto a = scenarios::generate(family, {}, 3);
    const auto b = scenarios::generate(family, {}, 3);
    const auto c = scenarios::generate(family, {}, 4);
    EXPECT_EQ(a.document.dump(), b.document.dump());
    EXPECT_NE(a.document.dump(), c.document.dump());
    EXPECT_EQ(a.family, family);
    EXPECT_EQ(a.scenario.name, family + "-s3");
  }
}

TEST(Generators, NamesCarryTheGivenParametersAndTheSeed) {
  const auto g = scenarios::generate("corridor", {{"width", 0.8}, {"length", 12.0}}, 5);
  EXPECT_EQ(g.scenario.name, "corridor-length12-width0.8-s5");
  EXPECT_EQ(scenarios::generate("field", {{"robot", std::string("L")}}, 1).scenario.name, "field-robotL-s1");
  // Parameters change the scenario even with the same seed.
  EXPECT_NE(scenarios::generate("corridor", {{"width", 0.8}}, 1).document["obstacles"],
            scenarios::generate("corridor", {{"width", 0.9}}, 1).document["obstacles"]);
}

TEST(Generators, DocumentsPassTheScenarioLoaderAndRoundTrip) {
  for (const std::string& family : kFamilies) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(family + " seed " + std::to_string(seed));
      const auto g = scenarios::generate(family, {}, seed);
      EXPECT_EQ(g.document["format"], "freeway/scenario@1");
      const Scenario again = scenarios::parse_scenario(g.document.dump(), "again", "");
      ASSERT_EQ(again.obstacles.size(), g.scenario.obstacles.size());
      for (std::size_t i = 0; i < again.obstacles.size(); ++i) {
        EXPECT_EQ(again.obstacles[i].polygon, g.scenario.obstacles[i].polygon);
        EXPECT_FALSE(again.obstacles[i].pieces.empty());
      }
      EXPECT_EQ(again.start, g.scenario.start);
      EXPECT_EQ(again.goal, g.scenario.goal);
      EXPECT_TRUE(g.scenario.bounds.contains(g.scenario.start.position()));
      EXPECT_TRUE(g.scenario.bounds.contains(g.scenario.goal.position()));
    }
  }
}

TEST(Generators, StartAndGoalAreClearOfObstacles) {
  for (const std::string& family : kFamilies) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      SCOPED_TRACE(family + " seed " + std::to_string(seed));
      const Scenario s = scenarios::generate(family, {}, seed).scenario;
      std::vector<Polygon> pieces;
      for (const Obstacle& o : s.obstacles) pieces.insert(pieces.end(), o.pieces.begin(), o.pieces.end());
      if (pieces.empty()) continue;
      EXPECT_GT(min_distance(robot_at(s, s.start), pieces), 0.05);
      EXPECT_GT(min_distance(robot_at(s, s.goal), pieces), 0.05);
    }
  }
}

TEST(Generators, FieldObstaclesDoNotOverlapAndMixConvexAndStarShapes) {
  std::size_t convex = 0, star = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Scenario s = scenarios::generate("field", {{"nonconvex", 0.5}}, seed).scenario;
    ASSERT_GE(s.obstacles.size(), 5u);
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      (is_convex(s.obstacles[i].polygon) ? convex : star) += 1;
      for (std::size_t j = i + 1; j < s.obstacles.size(); ++j) {
        EXPECT_GT(min_distance(s.obstacles[i].pieces, s.obstacles[j].pieces), 0.0) << s.name << " " << i << " " << j;
      }
    }
  }
  EXPECT_GT(convex, 0u);
  EXPECT_GT(star, 0u);
}

TEST(Generators, FieldStopsAtTheTargetDensity) {
  const Scenario s = scenarios::generate("field", {{"obstacles", 500.0}, {"density", 0.1}}, 2).scenario;
  double covered = 0;
  for (const Obstacle& o : s.obstacles) covered += area(o.polygon);
  const double world = s.bounds.width() * s.bounds.height();
  EXPECT_GE(covered, 0.1 * world);
  EXPECT_LT(covered, 0.1 * world + std::numbers::pi * 1.2 * 1.2);  // at most one obstacle beyond the target
  EXPECT_LT(s.obstacles.size(), 500u);
}

TEST(Generators, PlannableFamiliesHaveAPathForACsoPlannerWithMargin) {
  for (const std::string& family : kFamilies) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(family + " seed " + std::to_string(seed));
      const ParamMap params = family == "field" ? ParamMap{{"obstacles", 10.0}} : ParamMap{};
      const Scenario s = scenarios::generate(family, params, seed).scenario;
      EXPECT_EQ(plan_cso(s).status, PlanStatus::found);
    }
  }
}

TEST(Generators, CorridorNarrowerThanTheRobotHasNoPath) {
  // The octagon of circumradius 0.3 is 0.554 m wide; with a 0.05 m margin it needs 0.654 m.
  EXPECT_EQ(plan_cso(scenarios::generate("corridor", {{"width", 0.6}}, 1).scenario).status, PlanStatus::no_path);
  EXPECT_EQ(plan_cso(scenarios::generate("corridor", {{"width", 0.7}}, 1).scenario).status, PlanStatus::found);
}

TEST(Generators, MazeIsPerfect) {
  // A perfect maze on c x r cells is a spanning tree: (c - 1) r + c (r - 1) inner walls
  // minus (c r - 1) passages remain, merged into runs; every cell is reachable.
  const auto g = scenarios::generate("maze", {{"cols", 5.0}, {"rows", 4.0}}, 9);
  EXPECT_EQ(g.scenario.bounds, (Box{{0, 0}, {7.5, 6.0}}));
  EXPECT_FALSE(g.scenario.obstacles.empty());
  for (const Obstacle& o : g.scenario.obstacles) EXPECT_THAT(o.name, StartsWith("wall-"));
  EXPECT_EQ(plan_cso(g.scenario).status, PlanStatus::found);
}

TEST(Generators, RobotLibraryShapes) {
  const Polygon oct = scenarios::robot_shape("octagon", 0.5);
  ASSERT_EQ(oct.size(), 8u);
  for (const Vec2& v : oct.vertices) EXPECT_NEAR(norm(v), 0.5, 1e-6);
  const Polygon tri = scenarios::robot_shape("triangle", 0.3);
  ASSERT_EQ(tri.size(), 3u);
  EXPECT_NEAR(tri[0].x, 0.3, 1e-9);
  const Polygon rect = scenarios::robot_shape("rectangle", 1.0, 3.0);
  const Box b = bounding_box(rect);
  EXPECT_NEAR(b.width() / b.height(), 3.0, 1e-5);
  EXPECT_NEAR(std::hypot(b.width(), b.height()) / 2, 1.0, 1e-6);
  const Polygon l = scenarios::robot_shape("L", 0.4, 2.0);
  EXPECT_EQ(l.size(), 6u);
  EXPECT_FALSE(is_convex(l));
  EXPECT_TRUE(polygon_problem(l).empty());
  EXPECT_THROW(scenarios::robot_shape("hexagon", 0.3), std::invalid_argument);
  for (const char* robot : {"octagon", "triangle", "rectangle", "L"}) {
    const auto g = scenarios::generate("rooms", {{"robot", std::string(robot)}}, 2);
    EXPECT_EQ(g.scenario.robot.polygon.size(), scenarios::robot_shape(robot, 0.3).size()) << robot;
  }
}

TEST(Generators, BadParametersAreRejected) {
  EXPECT_THROW(scenarios::generate("feild", {}, 1), std::invalid_argument);
  EXPECT_THROW(scenarios::generate("field", {{"sizemax", 1.0}}, 1), std::invalid_argument);
  EXPECT_THROW(scenarios::generate("field", {{"obstacles", -1.0}}, 1), std::invalid_argument);
  EXPECT_THROW(scenarios::generate("field", {{"size_min", 2.0}, {"size_max", 1.0}}, 1), std::invalid_argument);
  EXPECT_THROW(scenarios::generate("movingai", {}, 1), std::invalid_argument);
  const auto* field = scenarios::find_generator("field");
  ASSERT_NE(field, nullptr);
  const auto& robot =
      *std::find_if(field->params.begin(), field->params.end(), [](const auto& p) { return p.name == "robot"; });
  EXPECT_THAT(scenarios::check_generator_value(robot, std::string("octogon")), HasSubstr("did you mean \"octagon\"?"));
  const auto& obstacles =
      *std::find_if(field->params.begin(), field->params.end(), [](const auto& p) { return p.name == "obstacles"; });
  EXPECT_EQ(scenarios::check_generator_value(obstacles, 2.5), "expected an integer, got 2.5");
  EXPECT_EQ(scenarios::check_generator_value(obstacles, 3.0), "");
}

TEST(Generators, MovingAiMapWithStartAndGoalInOneComponent) {
  const std::filesystem::path map = std::filesystem::path(FREEWAY_MOVINGAI_DIR) / "arena.map";
  if (!std::filesystem::exists(map)) GTEST_SKIP() << "MovingAI maps not found in " << FREEWAY_MOVINGAI_DIR;
  const ParamMap params = {{"map", map.string()}};
  const auto a = scenarios::generate("movingai", params, 1);
  EXPECT_EQ(a.document.dump(), scenarios::generate("movingai", params, 1).document.dump());
  EXPECT_EQ(a.scenario.name, "movingai-arena-s1");
  const scenarios::GridMap grid = scenarios::read_movingai_map(map.string());
  EXPECT_EQ(a.scenario.bounds, (Box{{0, 0}, {49, 49}}));
  auto cell = [](const Pose& p) { return std::make_pair(static_cast<int>(p.x), static_cast<int>(p.y)); };
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Scenario s = scenarios::generate("movingai", params, seed).scenario;
    EXPECT_TRUE(grid.is_passable(cell(s.start).first, cell(s.start).second));
    EXPECT_TRUE(grid.is_passable(cell(s.goal).first, cell(s.goal).second));
    EXPECT_GE(distance(s.start.position(), s.goal.position()), 0.25 * std::hypot(49, 49));
    EXPECT_EQ(plan_cso(s).status, PlanStatus::found) << s.name;
  }
}

TEST(Generators, MovingAiQueryTakesStartAndGoalFromTheScenFile) {
  const std::filesystem::path map = std::filesystem::path(FREEWAY_MOVINGAI_DIR) / "arena.map";
  ASSERT_TRUE(std::filesystem::exists(map)) << "MovingAI maps not found in " << FREEWAY_MOVINGAI_DIR;
  const auto queries = scenarios::read_movingai_scen(map.string() + ".scen");
  ASSERT_GT(queries.size(), 24u);
  const ParamMap params = {{"map", map.string()}, {"cell", 2.0}, {"query", 24.0}};
  const Scenario s = scenarios::generate("movingai", params, 7).scenario;
  const auto& q = queries[24];
  EXPECT_EQ(s.start, (Pose{(q.sx + 0.5) * 2, (q.sy + 0.5) * 2, 0}));
  EXPECT_EQ(s.goal, (Pose{(q.gx + 0.5) * 2, (q.gy + 0.5) * 2, 0}));
  // The map by reference, its cells as the loader names them (no names drawn).
  ASSERT_TRUE(s.map.has_value());
  EXPECT_EQ(s.map->cell, 2.0);
  const auto cells = scenarios::blocked_cells_as_polygons(scenarios::read_movingai_map(map.string()), 2.0);
  EXPECT_EQ(s.obstacles.size(), cells.size());
  EXPECT_EQ(s.obstacles.front().name, "map-0");
  EXPECT_TRUE(s.obstacles.front().generated_name);
  // The same seed or another: the query decides.
  EXPECT_EQ(scenarios::generate("movingai", params, 8).scenario.start, s.start);
  try {
    scenarios::generate("movingai", {{"map", map.string()}, {"query", 100000.0}}, 1);
    ADD_FAILURE() << "a query past the end of the .scen file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("query 100000 is not in " + map.lexically_normal().string() + ".scen, which has " +
                                    std::to_string(queries.size()) + " queries"));
  }
}

TEST(Generators, ScenarioToJsonRoundTripsTheBundledScenarios) {
  for (const auto& entry : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    if (entry.path().extension() != ".json" || entry.path().filename().string().find("schema") != std::string::npos)
      continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = scenarios::load_scenario(entry.path().string());
    const Scenario t =
        scenarios::parse_scenario(scenarios::scenario_to_json(s).dump(), "copy", entry.path().parent_path().string());
    EXPECT_EQ(t.name, s.name);
    EXPECT_EQ(t.bounds, s.bounds);
    EXPECT_EQ(t.start, s.start);
    EXPECT_EQ(t.goal, s.goal);
    ASSERT_EQ(t.obstacles.size(), s.obstacles.size());
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) EXPECT_EQ(t.obstacles[i].polygon, s.obstacles[i].polygon);
    EXPECT_EQ(t.planner, s.planner);
    EXPECT_EQ(t.sim, s.sim);
    EXPECT_EQ(t.expect.status, s.expect.status);
    EXPECT_EQ(t.expect.length, s.expect.length);
    EXPECT_EQ(t.expect.methods.size(), s.expect.methods.size());
  }
}

TEST(Generators, HashAndHex) {
  EXPECT_EQ(scenarios::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(scenarios::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(scenarios::hex64(0xaf63dc4c8601ec8cull), "af63dc4c8601ec8c");
  EXPECT_EQ(scenarios::hex64(1), "0000000000000001");
}
