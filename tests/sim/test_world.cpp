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
