#include <gtest/gtest.h>

#include <filesystem>

#include "freeway/core/decomposition.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/sim/world.hpp"

using namespace freeway;

TEST(SimWorld, SkinIsBox2DPolygonRadius) {
  EXPECT_NEAR(sim::polygon_skin(), 0.01, 1e-9);
}

TEST(SimWorld, PieceProblemNamesWhatBox2DWouldReject) {
  EXPECT_EQ(sim::piece_problem(rectangle(0, 0, 1, 1)), "");
  Polygon nine;
  for (int i = 0; i < 9; ++i) nine.vertices.push_back(rotate({1, 0}, i * 2 * M_PI / 9));
  EXPECT_NE(sim::piece_problem(nine).find("more than Box2D's 8"), std::string::npos);
  EXPECT_NE(sim::piece_problem(rectangle(0, 0, 0.001, 0.001)).find("weld"), std::string::npos);
  Polygon sliver{{{0, 0}, {1, 0}, {2, 1e-9}}};
  EXPECT_FALSE(sim::piece_problem(sliver).empty());
}

TEST(SimWorld, EveryBundledScenarioBuildsAWorldBox2DAccepts) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    if (entry.path().extension() != ".json" || entry.path().filename().string().find("schema") != std::string::npos)
      continue;
    Scenario s = scenarios::load_scenario(entry.path().string());
    sim::World world(s);
    std::size_t pieces = 0;
    for (const Obstacle& o : s.obstacles) pieces += o.pieces.size();
    EXPECT_EQ(world.static_fixture_count(), pieces + 4) << s.name;
    EXPECT_EQ(world.robot_fixture_count(), s.robot.pieces.size()) << s.name;
    ++count;
  }
  EXPECT_GE(count, 8);
}

TEST(SimWorld, OverlapTestFindsTheObstacleUnderTheRobot) {
  Scenario s;
  s.name = "overlap";
  s.bounds = {{0, 0}, {10, 10}};
  s.robot.polygon = rectangle(-0.5, -0.5, 1, 1);
  s.obstacles.push_back({"block", rectangle(4, 4, 2, 2), {}});
  s.start = {1, 1, 0};
  s.goal = {9, 9, 0};
  finalize(s);
  sim::World world(s);
  EXPECT_TRUE(world.overlapping_obstacles({1, 1, 0}).empty());
  auto hit = world.overlapping_obstacles({5, 5, 0.3});
  ASSERT_EQ(hit.size(), 1u);
  EXPECT_EQ(hit[0], "block");
  // 0.3 m from the block's face: clear even with both skins (0.02 m).
  EXPECT_TRUE(world.overlapping_obstacles({3.2, 5, 0}).empty());
  // 0.005 m gap: inside the two skins, Box2D reports an overlap.
  EXPECT_FALSE(world.overlapping_obstacles({3.495, 5, 0}).empty());
  // Walls are obstacles too.
  EXPECT_EQ(world.overlapping_obstacles({0.2, 5, 0}), std::vector<std::string>{"wall-west"});
}

TEST(SimWorld, MapSizedWorldsShareStaticBodiesByTileAndKeepNamesAndPrecision) {
  // 1600 named blocks over 200 m x 200 m: a few dozen tile bodies, not 1600, and every
  // overlap still names the block under the robot, far from the origin included.
  Scenario s;
  s.name = "lattice";
  s.bounds = {{0, 0}, {200, 200}};
  s.robot.polygon = rectangle(-0.5, -0.5, 1, 1);
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      std::string name = "b";
      name += std::to_string(i);
      name += '-';
      name += std::to_string(j);
      s.obstacles.push_back({name, rectangle(5.0 * i + 2, 5.0 * j + 2, 2, 2), {}});
    }
  }
  s.start = {1, 1, 0};
  s.goal = {199, 199, 0};
  finalize(s);
  sim::World world(s);
  EXPECT_EQ(world.static_fixture_count(), 1600u + 4u);
  EXPECT_LE(world.static_body_count(), 7u * 7u + 4u);
  EXPECT_TRUE(world.overlapping_obstacles({1, 1, 0}).empty());
  EXPECT_EQ(world.overlapping_obstacles({3, 3, 0.3}), std::vector<std::string>{"b0-0"});
  EXPECT_EQ(world.overlapping_obstacles({5.0 * 37 + 3, 5.0 * 38 + 3, 0}), std::vector<std::string>{"b37-38"});
  // Between b39-39 (x from 197) and b38-39: 0.3 m clear, then a 0.005 m gap inside the
  // two skins, as near the origin.
  EXPECT_TRUE(world.overlapping_obstacles({196.5 - 0.3, 198, 0}).empty());
  EXPECT_EQ(world.overlapping_obstacles({196.495, 198, 0}), std::vector<std::string>{"b39-39"});
}
