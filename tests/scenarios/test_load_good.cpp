// Valid scenario files: parsed values, defaults and normalisation.

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "support_files.hpp"

namespace freeway::scenarios {
namespace {

using testing::fixture;
using testing::issues_of;

std::set<std::pair<double, double>> vertex_set(const Polygon& p) {
  std::set<std::pair<double, double>> out;
  for (const auto& v : p.vertices) out.emplace(v.x, v.y);
  return out;
}

class FullScenario : public ::testing::Test {
 protected:
  static const Scenario& s() {
    static const Scenario scenario = load_scenario(fixture("good/full.json"));
    return scenario;
  }
};

TEST_F(FullScenario, NameSourceAndBounds) {
  EXPECT_EQ(s().name, "full-example");
  EXPECT_EQ(s().source, fixture("good/full.json"));
  EXPECT_EQ(s().bounds, (Box{{0, 0}, {20, 10}}));
}

TEST_F(FullScenario, RobotIsNormalisedCounterClockwise) {
  ASSERT_FALSE(s().robot.is_point());
  const Polygon& p = s().robot.polygon;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_GT(signed_area(p), 0.0);
  EXPECT_EQ(vertex_set(p), (std::set<std::pair<double, double>>{{0.0, 0.3}, {0.3, -0.2}, {-0.3, -0.2}}));
  EXPECT_FALSE(s().robot.pieces.empty());
}

TEST_F(FullScenario, Obstacles) {
  // Four from the file, then the blocked cells of tiny.map merged into rectangles.
  ASSERT_EQ(s().obstacles.size(), 6u);
  EXPECT_EQ(s().obstacles[4].name, "map-0");
  EXPECT_EQ(s().obstacles[5].name, "map-1");
  EXPECT_EQ(s().obstacles[0].name, "wall-a");
  EXPECT_EQ(s().obstacles[1].name, "box");
  EXPECT_EQ(s().obstacles[2].name, "obstacle-2");  // default name from the index
  EXPECT_EQ(s().obstacles[3].name, "outside");     // outside the bounds is allowed

  // Given clockwise in the file.
  EXPECT_GT(signed_area(s().obstacles[0].polygon), 0.0);
  EXPECT_EQ(vertex_set(s().obstacles[0].polygon),
            (std::set<std::pair<double, double>>{{5, 0}, {6, 0}, {6, 4.4}, {5, 4.4}}));

  // rect [x, y, w, h] -> 4 vertices.
  const Polygon& box = s().obstacles[1].polygon;
  ASSERT_EQ(box.size(), 4u);
  EXPECT_GT(signed_area(box), 0.0);
  EXPECT_EQ(vertex_set(box), (std::set<std::pair<double, double>>{{12, 3}, {14, 3}, {14, 5}, {12, 5}}));

  // A non-convex U shape.
  EXPECT_EQ(s().obstacles[2].polygon.size(), 8u);
  EXPECT_DOUBLE_EQ(area(s().obstacles[2].polygon), 7.0);

  for (const auto& o : s().obstacles) {
    EXPECT_FALSE(o.pieces.empty()) << o.name;
    double sum = 0.0;
    for (const auto& piece : o.pieces) sum += area(piece);
    EXPECT_NEAR(sum, area(o.polygon), 1e-9) << o.name;
  }
}

TEST_F(FullScenario, Poses) {
  EXPECT_EQ(s().start, (Pose{1, 1, 0}));  // [x, y] means theta = 0
  EXPECT_EQ(s().goal, (Pose{19, 9, 1.5708}));
}

TEST_F(FullScenario, MapPathIsResolvedAgainstTheScenarioFolder) {
  ASSERT_TRUE(s().map.has_value());
  EXPECT_EQ(s().map->path, fixture("good/tiny.map"));
  EXPECT_TRUE(std::filesystem::exists(s().map->path));
  EXPECT_EQ(s().map->cell, 0.5);
}

TEST_F(FullScenario, PlannerSimRenderOptions) {
  const ParamMap& p = s().planner;
  EXPECT_EQ(p.size(), 6u);
  EXPECT_EQ(std::get<std::string>(p.at("method")), "cso");
  EXPECT_EQ(std::get<std::string>(p.at("search")), "astar");
  EXPECT_EQ(std::get<double>(p.at("margin")), 0.05);
  EXPECT_EQ(std::get<double>(p.at("alternatives")), 2.0);  // integers are stored as numbers
  EXPECT_EQ(std::get<bool>(p.at("rotation")), true);
  EXPECT_EQ(std::get<double>(p.at("theta_slices")), 16.0);

  const ParamMap& sim = s().sim;
  EXPECT_EQ(sim.size(), 6u);
  EXPECT_EQ(std::get<double>(sim.at("dt")), 0.01);
  EXPECT_EQ(std::get<std::string>(sim.at("control")), "velocity");
  EXPECT_EQ(std::get<double>(sim.at("max_speed")), 1.5);
  EXPECT_EQ(std::get<std::string>(sim.at("disturbance")), "noise");
  EXPECT_EQ(std::get<double>(sim.at("disturbance_noise")), 0.2);
  EXPECT_EQ(std::get<double>(sim.at("disturbance_seed")), 7.0);

  const ParamMap& r = s().render;
  EXPECT_EQ(r.size(), 4u);
  EXPECT_EQ(std::get<double>(r.at("width")), 640.0);
  EXPECT_EQ(std::get<double>(r.at("height")), 320.0);
  EXPECT_EQ(std::get<double>(r.at("fps")), 30.0);
  EXPECT_EQ(std::get<bool>(r.at("names")), false);
}

TEST_F(FullScenario, ExpectBlock) {
  const Expectation& e = s().expect;
  EXPECT_EQ(e.status, "found");
  EXPECT_EQ(e.length, 23.5);
  EXPECT_EQ(e.tol, 0.01);
  EXPECT_EQ(e.min_clearance, 0.05);
  EXPECT_EQ(e.verdict, "pass");
  ASSERT_EQ(e.methods.size(), 2u);

  // A method's block starts from the top-level expectation and replaces what it names.
  const Expectation& grid = e.methods.at("grid");
  EXPECT_EQ(grid.length, 24.0);
  EXPECT_EQ(grid.tol, 0.5);
  EXPECT_EQ(grid.status, "found");
  EXPECT_EQ(grid.min_clearance, 0.05);
  EXPECT_EQ(grid.verdict, "pass");
  EXPECT_TRUE(grid.methods.empty());

  const Expectation& prm = e.methods.at("prm");
  EXPECT_EQ(prm.status, "timeout");
  EXPECT_EQ(prm.length, 23.5);
  EXPECT_EQ(prm.tol, 0.01);
}

TEST(LoadGood, MinimalScenarioDefaults) {
  const Scenario s = load_scenario(fixture("good/minimal.json"));
  EXPECT_EQ(s.name, "minimal");
  EXPECT_TRUE(s.robot.is_point());
  EXPECT_TRUE(s.robot.pieces.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.start, (Pose{-5, -5, 0}));  // on the closed boundary
  EXPECT_EQ(s.goal, (Pose{5, 5, 0}));
  EXPECT_FALSE(s.map.has_value());
  EXPECT_TRUE(s.planner.empty());
  EXPECT_TRUE(s.sim.empty());
  EXPECT_TRUE(s.render.empty());
  EXPECT_FALSE(s.expect.status.has_value());
  EXPECT_FALSE(s.expect.length.has_value());
  EXPECT_FALSE(s.expect.min_clearance.has_value());
  EXPECT_FALSE(s.expect.verdict.has_value());
  EXPECT_EQ(s.expect.tol, 1e-6);
  EXPECT_TRUE(s.expect.methods.empty());
}

TEST(LoadGood, StartInsideOverlappingObstaclesIsNotAFileError) {
  const Scenario s = load_scenario(fixture("good/start-in-obstacle.json"));
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.obstacles[0].name, "obstacle-0");
  EXPECT_EQ(s.obstacles[2].name, "obstacle-2");
}

TEST(LoadGood, ParseScenarioResolvesMapAgainstBaseDir) {
  const std::string text = R"({"format": "freeway/scenario@1", "name": "m", "bounds": [0, 0, 6, 4],
                               "start": [0, 0], "goal": [6, 4], "map": {"movingai": "tiny.map"}})";
  const Scenario s = parse_scenario(text, "inline.json", fixture("good"));
  ASSERT_TRUE(s.map.has_value());
  EXPECT_EQ(s.map->path, fixture("good/tiny.map"));
  EXPECT_EQ(s.map->cell, 1.0);  // default cell size
  EXPECT_EQ(s.source, "inline.json");

  // The same text against another folder names the path it looked for.
  const auto issues = issues_of([&] { parse_scenario(text, "inline.json", fixture("bad")); });
  testing::expect_issue(issues, "/map/movingai", "map file not found: " + fixture("bad/tiny.map"));
}

TEST(LoadGood, AbsoluteMapPathIsKept) {
  const std::string map = fixture("good/tiny.map");
  const std::string text = R"({"format": "freeway/scenario@1", "name": "m", "bounds": [0, 0, 6, 4],
                               "start": [0, 0], "goal": [6, 4], "map": {"movingai": ")" +
                           map + R"(", "cell": 2}})";
  const Scenario s = parse_scenario(text, "inline.json", "/nowhere");
  ASSERT_TRUE(s.map.has_value());
  EXPECT_EQ(s.map->path, map);
  EXPECT_EQ(s.map->cell, 2.0);
}

TEST(LoadGood, IntegralFloatsAreIntegers) {
  const Scenario s = parse_scenario(R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
                                        "start": [0, 0], "goal": [1, 1], "render": {"every": 2.0}})",
                                    "inline.json", "");
  EXPECT_EQ(std::get<double>(s.render.at("every")), 2.0);
}

}  // namespace
}  // namespace freeway::scenarios
