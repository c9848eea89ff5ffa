// The scenario format's `map` key: a MovingAI grid's blocked cells become obstacles.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "freeway/core/polygon.hpp"
#include "freeway/scenarios/load.hpp"

using namespace freeway;

TEST(ScenarioMapKey, BlockedCellsBecomeMergedRectangleObstacles) {
  const auto dir = std::filesystem::temp_directory_path() / "freeway-map-key";
  std::filesystem::create_directories(dir);
  // Row 0 is the first row: cells (1,0), (2,0), (1,1), (2,1) form one 2x2 block, (4,2) a
  // single cell; 5 blocked cells in all.
  std::ofstream(dir / "tiny.map") << "type octile\nheight 3\nwidth 5\nmap\n.@@..\n.@@..\n....T\n";
  const std::string text = R"({"format": "freeway/scenario@1", "name": "tiny",
    "bounds": [0, 0, 2.5, 1.5], "map": {"movingai": "tiny.map", "cell": 0.5},
    "obstacles": [{"name": "box", "rect": [0, 1, 0.25, 0.25]}],
    "start": [0.25, 0.25, 0], "goal": [2.25, 0.25, 0]})";
  Scenario s = scenarios::parse_scenario(text, "tiny.json", dir.string());
  ASSERT_EQ(s.obstacles.size(), 3u);  // the box, the 2x2 block, the single cell
  EXPECT_EQ(s.obstacles[0].name, "box");
  double map_area = 0;
  for (std::size_t i = 1; i < s.obstacles.size(); ++i) {
    EXPECT_EQ(s.obstacles[i].name.rfind("map-", 0), 0u);
    EXPECT_FALSE(s.obstacles[i].pieces.empty());
    map_area += area(s.obstacles[i].polygon);
  }
  EXPECT_NEAR(map_area, 5 * 0.25, 1e-12);
  EXPECT_EQ(bounding_box(s.obstacles[1].polygon), (Box{{0.5, 0.0}, {1.5, 1.0}}));
}

TEST(ScenarioMapKey, AMalformedMapFileIsReportedWithItsLine) {
  const auto dir = std::filesystem::temp_directory_path() / "freeway-map-key-bad";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.map") << "type octile\nheight 2\nwidth 3\nmap\n...\n..\n";
  const std::string text = R"({"format": "freeway/scenario@1", "name": "bad",
    "bounds": [0, 0, 3, 2], "map": {"movingai": "bad.map"},
    "start": [0.5, 0.5, 0], "goal": [2.5, 0.5, 0]})";
  try {
    scenarios::parse_scenario(text, "bad.json", dir.string());
    FAIL() << "expected an InputError";
  } catch (const scenarios::InputError& e) {
    ASSERT_FALSE(e.issues().empty());
    EXPECT_NE(e.issues()[0].file.find("bad.map"), std::string::npos) << e.what();
    EXPECT_EQ(e.issues()[0].line, 6) << e.what();
  }
}
