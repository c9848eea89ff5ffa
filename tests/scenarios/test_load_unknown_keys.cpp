// Unknown keys inside the obstacle, robot and map objects, one at a time: each is the
// load's only issue, at its own JSON pointer, and the same text without it loads.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "support_files.hpp"

using namespace freeway;
using namespace freeway::scenarios;
using namespace freeway::scenarios::testing;

namespace {

/// A valid scenario with `obstacles`, `robot` and `map` spliced in as JSON text.
std::string scenario_text(const std::string& obstacles, const std::string& robot, const std::string& map = "") {
  return R"({"format": "freeway/scenario@1", "name": "keys", "bounds": [0, 0, 10, 10],
    "robot": )" +
         robot + R"(, "obstacles": )" + obstacles + (map.empty() ? "" : R"(, "map": )" + map) +
         R"(, "start": [1, 1, 0], "goal": [9, 9, 0]})";
}

const std::string kRobot = R"({"polygon": [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]})";
const std::string kObstacles =
    R"([{"name": "a", "rect": [4, 4, 1, 1]}, {"name": "b", "polygon": [[6, 6], [7, 6], [6.5, 7]]}])";

Scenario parse(const std::string& text) {
  return parse_scenario(text, "keys.json", std::string(FREEWAY_FIXTURE_DIR) + "/good");
}

/// The issues of `text`, which must fail to load with exactly one issue.
InputIssue only_issue(const std::string& text) {
  const std::vector<InputIssue> issues = issues_of([&] { parse(text); });
  EXPECT_EQ(issues.size(), 1u) << dump(issues);
  return issues.empty() ? InputIssue{} : issues.front();
}

}  // namespace

TEST(LoadUnknownKeys, TheValidTextsLoad) {
  EXPECT_EQ(parse(scenario_text(kObstacles, kRobot)).obstacles.size(), 2u);
  // tiny.map adds its blocked cells as obstacles.
  EXPECT_GT(parse(scenario_text(kObstacles, kRobot, R"({"movingai": "tiny.map", "cell": 0.25})")).obstacles.size(), 2u);
}

TEST(LoadUnknownKeys, AnUnknownKeyInARectObstacleIsReportedAtItsPointer) {
  const InputIssue i = only_issue(scenario_text(
      R"([{"name": "a", "rect": [4, 4, 1, 1], "colour": 1}, {"name": "b", "rect": [6, 6, 1, 1]}])", kRobot));
  EXPECT_EQ(i.pointer, "/obstacles/0/colour");
  EXPECT_THAT(i.message, ::testing::HasSubstr("unknown key \"colour\""));
  EXPECT_EQ(i.file, "keys.json");
  EXPECT_EQ(i.to_string().rfind("keys.json: /obstacles/0/colour: unknown key \"colour\"", 0), 0u) << i.to_string();
}

TEST(LoadUnknownKeys, AnUnknownKeyInALaterPolygonObstacleNamesItsIndex) {
  const InputIssue i = only_issue(scenario_text(
      R"([{"name": "a", "rect": [4, 4, 1, 1]}, {"name": "b", "polygon": [[6, 6], [7, 6], [6.5, 7]], "colour": "red"}])",
      kRobot));
  EXPECT_EQ(i.pointer, "/obstacles/1/colour");
  EXPECT_THAT(i.message, ::testing::HasSubstr("unknown key \"colour\""));
}

TEST(LoadUnknownKeys, AMisspeltObstacleKeyIsReportedWithTheNearestKnownOne) {
  // "nmae" is not read as the name: the obstacle keeps its default one, and the key is
  // reported with the suggestion.
  const InputIssue i = only_issue(scenario_text(R"([{"nmae": "a", "rect": [4, 4, 1, 1]}])", kRobot));
  EXPECT_EQ(i.pointer, "/obstacles/0/nmae");
  EXPECT_THAT(i.message, ::testing::HasSubstr("unknown key \"nmae\"; did you mean \"name\"?"));
}

TEST(LoadUnknownKeys, AnUnknownKeyInTheRobotIsReportedAtItsPointer) {
  const InputIssue i = only_issue(
      scenario_text(kObstacles, R"({"polygon": [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]], "colour": 1})"));
  EXPECT_EQ(i.pointer, "/robot/colour");
  EXPECT_THAT(i.message, ::testing::HasSubstr("unknown key \"colour\""));
}

TEST(LoadUnknownKeys, AnUnknownKeyInTheMapIsReportedAtItsPointer) {
  const InputIssue i =
      only_issue(scenario_text(kObstacles, kRobot, R"({"movingai": "tiny.map", "cell": 0.25, "colour": 1})"));
  EXPECT_EQ(i.pointer, "/map/colour");
  EXPECT_THAT(i.message, ::testing::HasSubstr("unknown key \"colour\""));
}
