// Bad scenario files: every problem is reported with its file, JSON pointer and reason.

#include <cmath>
#include <string>

#include "support_files.hpp"

namespace freeway::scenarios {
namespace {

using testing::bad_fixture_issues;
using testing::expect_issue;
using testing::fixture;
using testing::issues_of;

TEST(LoadErrors, InvalidJsonReportsLineAndColumn) {
  const auto issues = bad_fixture_issues("invalid-json.json");
  ASSERT_EQ(issues.size(), 1u);
  // The missing comma after line 4 shows as an unexpected string on line 5; the position
  // is that of the last character read, the closing quote of "start".
  EXPECT_EQ(issues[0].line, 5);
  EXPECT_EQ(issues[0].column, 9);
  EXPECT_EQ(issues[0].pointer, "");
  EXPECT_THAT(issues[0].message, ::testing::HasSubstr("invalid JSON"));
  EXPECT_THAT(issues[0].message, ::testing::HasSubstr("unexpected string literal"));
  EXPECT_EQ(issues[0].to_string().rfind(fixture("bad/invalid-json.json") + ":5:9: invalid JSON", 0), 0u)
      << issues[0].to_string();
}

TEST(LoadErrors, NanLiteralIsInvalidJson) {
  const auto issues = bad_fixture_issues("nan.json");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].line, 5);
  EXPECT_EQ(issues[0].column, 16);
  EXPECT_THAT(issues[0].message, ::testing::HasSubstr("invalid JSON"));
  EXPECT_THAT(issues[0].message, ::testing::HasSubstr("NaN and Infinity are not JSON numbers"));
}

TEST(LoadErrors, LineAndColumnCountCharactersNotBytes) {
  const std::string text = "{\n  \"name\": \"gr\xc3\xbcn\" x}";
  const auto issues = issues_of([&] { parse_scenario(text, "inline.json", ""); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].line, 2);
  EXPECT_EQ(issues[0].column, 18);
  EXPECT_EQ(issues[0].file, "inline.json");
}

TEST(LoadErrors, EmptyTextIsInvalidJson) {
  const auto issues = issues_of([] { parse_scenario("", "empty.json", ""); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].line, 1);
  EXPECT_EQ(issues[0].column, 1);
  EXPECT_THAT(issues[0].message, ::testing::HasSubstr("unexpected end of input"));
}

TEST(LoadErrors, TrailingCommaGetsAHint) {
  const auto issues = issues_of([] { parse_scenario("{\"a\": [1, 2,]}", "t.json", ""); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].line, 1);
  EXPECT_EQ(issues[0].column, 13);
  EXPECT_THAT(issues[0].message, ::testing::HasSubstr("trailing comma"));
}

TEST(LoadErrors, MissingRequiredKey) {
  const auto issues = bad_fixture_issues("missing-goal.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "", "missing required key \"goal\"");
  EXPECT_EQ(issues[0].to_string(), fixture("bad/missing-goal.json") + ": missing required key \"goal\"");
}

TEST(LoadErrors, WrongType) {
  const auto issues = bad_fixture_issues("wrong-type.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/bounds", "expected an array of 4 numbers, got string");
  EXPECT_EQ(issues[0].to_string(),
            fixture("bad/wrong-type.json") + ": /bounds: expected an array of 4 numbers, got string");
}

TEST(LoadErrors, UnknownKeySuggestsTheNearest) {
  const auto issues = bad_fixture_issues("unknown-key.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/obstacels", "unknown key \"obstacels\"; did you mean \"obstacles\"?");
}

TEST(LoadErrors, UnknownKeysInNestedObjects) {
  const auto issues = bad_fixture_issues("unknown-nested-keys.json");
  expect_issue(issues, "/robot/polgon", "unknown key \"polgon\"; did you mean \"polygon\"?");
  expect_issue(issues, "/obstacles/0/colour", "unknown key \"colour\"");
  expect_issue(issues, "/map/cel", "unknown key \"cel\"; did you mean \"cell\"?");
  expect_issue(issues, "/planner/serch", "unknown key \"serch\"; did you mean \"search\"?");
  expect_issue(issues, "/sim/max_sped", "unknown key \"max_sped\"; did you mean \"max_speed\"?");
  expect_issue(issues, "/render/widht", "unknown key \"widht\"; did you mean \"width\"?");
  expect_issue(issues, "/expect/stauts", "unknown key \"stauts\"; did you mean \"status\"?");
  expect_issue(issues, "/expect/methods/grid/lenght", "unknown key \"lenght\"; did you mean \"length\"?");
  EXPECT_EQ(issues.size(), 8u) << testing::dump(issues);
}

TEST(LoadErrors, UnknownKeyWithoutNearNameListsTheKnownOnes) {
  const auto issues = issues_of([] {
    parse_scenario(R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
                       "start": [0, 0], "goal": [1, 1], "robot": {"polygon": [[0, 0], [1, 0], [0, 1]],
                       "zzzzzz": 1}})",
                   "inline.json", "");
  });
  expect_issue(issues, "/robot/zzzzzz", "unknown key \"zzzzzz\"; known keys: \"polygon\"");
}

TEST(LoadErrors, OptionInTheWrongBlockNamesItsBlock) {
  const auto issues = issues_of([] {
    parse_scenario(R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
                       "start": [0, 0], "goal": [1, 1], "dt": 0.01,
                       "sim": {"margin": 0.1, "time_limit": 5}, "render": {"time_limit": 5}})",
                   "inline.json", "");
  });
  expect_issue(issues, "/dt", "unknown key \"dt\"; it is an option of \"sim\"");
  expect_issue(issues, "/sim/margin", "unknown key \"margin\"; it is an option of \"planner\"");
  expect_issue(issues, "/render/time_limit", "it is an option of \"planner\" and \"sim\"");
  EXPECT_EQ(issues.size(), 3u) << testing::dump(issues);
}

TEST(LoadErrors, IntegersAndImageSizesHaveUpperBounds) {
  const auto issues = issues_of([] {
    parse_scenario(R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
                       "start": [0, 0], "goal": [1, 1], "planner": {"theta_slices": 1e12},
                       "sim": {"disturbance_seed": 1e12}, "render": {"width": 16384, "height": 20000}})",
                   "inline.json", "");
  });
  // theta_slices is at most 4096 wherever it is given (file, flag, sweep entry).
  expect_issue(issues, "/planner/theta_slices", "must be <= 4096, got 1e12");
  expect_issue(issues, "/sim/disturbance_seed", "must be <= 2.147483647e9, got 1e12");
  expect_issue(issues, "/render/height", "must be <= 16384, got 20000");
  EXPECT_EQ(issues.size(), 3u) << testing::dump(issues);
}

TEST(LoadErrors, SyntaxHints) {
  auto message = [](const std::string& text) {
    const auto issues = issues_of([&] { parse_json(text, "t.json"); });
    return issues.empty() ? std::string() : issues[0].message;
  };
  EXPECT_THAT(message(R"({"a": Infinity})"), ::testing::HasSubstr("NaN and Infinity are not JSON numbers"));
  EXPECT_THAT(message(R"({"a": -Infinity})"), ::testing::HasSubstr("NaN and Infinity are not JSON numbers"));
  EXPECT_THAT(message(R"({"a": nan})"), ::testing::HasSubstr("NaN and Infinity are not JSON numbers"));
  EXPECT_THAT(message(R"({'a': 1})"), ::testing::HasSubstr("JSON strings use double quotes"));
  EXPECT_THAT(message("{\"a\": 1 // note\n}"), ::testing::HasSubstr("JSON does not allow comments"));
  EXPECT_THAT(message(R"({"a": 1,})"), ::testing::HasSubstr("JSON does not allow a trailing comma"));
  EXPECT_EQ(message(R"({"a": nul})").find("NaN"), std::string::npos);
}

TEST(LoadErrors, PolygonWithFewerThanThreeDistinctVertices) {
  const auto issues = bad_fixture_issues("polygon-too-few-vertices.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/obstacles/1/polygon", "polygon has fewer than 3 distinct vertices");
}

TEST(LoadErrors, PolygonWithZeroArea) {
  const auto issues = bad_fixture_issues("polygon-zero-area.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/obstacles/0/polygon", "polygon has zero area");
}

TEST(LoadErrors, SelfIntersectingPolygon) {
  const auto issues = bad_fixture_issues("polygon-self-intersecting.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/robot/polygon", "polygon is self-intersecting");
}

TEST(LoadErrors, OverflowingNumbersAreNotFinite) {
  const auto issues = bad_fixture_issues("non-finite.json");
  expect_issue(issues, "/obstacles/1/polygon/2/0", "number is not finite");
  expect_issue(issues, "/start/2", "number is not finite");
  EXPECT_EQ(issues.size(), 2u) << testing::dump(issues);
}

TEST(LoadErrors, ParseJsonKeepsOverflowAsInfinity) {
  const auto j = parse_json(R"({"a": [1, -1e999, 2e400]})", "inline.json");
  EXPECT_EQ(j["a"][0].get<double>(), 1.0);
  EXPECT_TRUE(std::isinf(j["a"][1].get<double>()));
  EXPECT_LT(j["a"][1].get<double>(), 0.0);
  EXPECT_TRUE(std::isinf(j["a"][2].get<double>()));
  EXPECT_GT(j["a"][2].get<double>(), 0.0);
}

TEST(LoadErrors, CoordinatesBeyondTheLimit) {
  const auto issues = bad_fixture_issues("coordinate-too-large.json");
  expect_issue(issues, "/bounds/2", "coordinate 2e6 is beyond ±1e6");
  expect_issue(issues, "/obstacles/0/polygon/2/1", "coordinate -3e6 is beyond ±1e6");
  expect_issue(issues, "/obstacles/1/rect", "coordinate 1.000001e6 (x + w) is beyond ±1e6");
  EXPECT_EQ(issues.size(), 3u) << testing::dump(issues);
}

TEST(LoadErrors, CoordinateLimitAppliesToPosesAndRobot) {
  const auto issues = issues_of([] {
    parse_scenario(R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
                       "robot": {"polygon": [[0, 0], [1000001, 0], [0, 1]]},
                       "start": [0, -1e7], "goal": [1, 1]})",
                   "inline.json", "");
  });
  expect_issue(issues, "/robot/polygon/1/0", "coordinate 1.000001e6 is beyond ±1e6");
  expect_issue(issues, "/start/1", "coordinate -1e7 is beyond ±1e6");
  EXPECT_EQ(issues.size(), 2u) << testing::dump(issues);
}

TEST(LoadErrors, BoundsWithMinNotBelowMax) {
  const auto issues = bad_fixture_issues("bounds-empty.json");
  expect_issue(issues, "/bounds", "xmin 10 must be less than xmax 10");
  expect_issue(issues, "/bounds", "ymin 0 must be less than ymax -5");
  EXPECT_EQ(issues.size(), 2u) << testing::dump(issues);
}

TEST(LoadErrors, StartOutsideTheBounds) {
  const auto issues = bad_fixture_issues("start-outside.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);  // the goal on the boundary is inside
  expect_issue(issues, "/start", "start (25, 1) is outside the bounds [0, 0, 20, 10]");
}

TEST(LoadErrors, MissingMapFile) {
  const auto issues = bad_fixture_issues("missing-map.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/map/movingai", "map file not found: " + fixture("bad/maps/does-not-exist.map"));
}

TEST(LoadErrors, WrongFormatString) {
  const auto issues = bad_fixture_issues("wrong-format.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/format", "unsupported format \"freeway/scenario@2\"; expected \"freeway/scenario@1\"");
}

TEST(LoadErrors, RectWithNonPositiveSize) {
  const auto issues = bad_fixture_issues("rect-non-positive.json");
  expect_issue(issues, "/obstacles/0/rect/2", "rect width must be > 0, got 0");
  expect_issue(issues, "/obstacles/1/rect/3", "rect height must be > 0, got -1");
  EXPECT_EQ(issues.size(), 2u) << testing::dump(issues);
}

TEST(LoadErrors, DuplicateObstacleName) {
  const auto issues = bad_fixture_issues("duplicate-obstacle-name.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/obstacles/2/name", "duplicate obstacle name \"box\" (first used at /obstacles/0/name)");
}

TEST(LoadErrors, DefaultObstacleNamesCanClash) {
  const auto issues = issues_of([] {
    parse_scenario(R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 9, 9],
                       "obstacles": [{"rect": [1, 1, 1, 1]}, {"name": "obstacle-0", "rect": [3, 3, 1, 1]}],
                       "start": [0, 0], "goal": [9, 9]})",
                   "inline.json", "");
  });
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/obstacles/1/name", "duplicate obstacle name \"obstacle-0\"");
}

TEST(LoadErrors, BadEnumValuesListTheAllowedOnes) {
  const auto issues = bad_fixture_issues("bad-enum-values.json");
  expect_issue(issues, "/planner/search",
               "invalid value \"astr\"; expected one of \"astar\", \"dijkstra\", \"bfs\", \"best-first\"; "
               "did you mean \"astar\"?");
  expect_issue(issues, "/planner/objective",
               "invalid value \"fastest\"; expected one of \"shortest\", \"max-clearance\", \"weighted\"");
  expect_issue(issues, "/sim/control", "expected one of \"velocity\", \"force\"");
  expect_issue(issues, "/sim/disturbance", "expected one of \"none\", \"constant\", \"noise\"");
  expect_issue(issues, "/expect/status",
               "expected one of \"found\", \"no_path\", \"invalid_start\", \"invalid_goal\", \"timeout\"");
  expect_issue(issues, "/expect/verdict", "expected one of \"pass\", \"fail\"");
  EXPECT_EQ(issues.size(), 6u) << testing::dump(issues);
}

TEST(LoadErrors, BadOptionValues) {
  const auto issues = bad_fixture_issues("bad-option-values.json");
  expect_issue(issues, "/planner/margin", "must be >= 0, got -0.1");
  expect_issue(issues, "/planner/alternatives", "expected an integer, got 2.5");
  expect_issue(issues, "/planner/rotation", "expected a boolean, got string");
  expect_issue(issues, "/planner/theta_slices", "must be >= 1, got 0");
  expect_issue(issues, "/sim/dt", "must be > 0, got 0");
  expect_issue(issues, "/sim/disturbance_seed", "must be >= 0, got -1");
  expect_issue(issues, "/render/width", "must be >= 16, got 8");
  expect_issue(issues, "/render/names", "expected a boolean, got number");
  expect_issue(issues, "/expect/tol", "must be > 0, got 0");
  expect_issue(issues, "/expect/length", "must be >= 0, got -1");
  expect_issue(issues, "/expect/methods/grid/methods", "cannot be nested");
  EXPECT_EQ(issues.size(), 11u) << testing::dump(issues);
}

TEST(LoadErrors, AllProblemsAreCollectedInOnePass) {
  const auto issues = bad_fixture_issues("many-problems.json");
  expect_issue(issues, "/name", "name must not be empty");
  expect_issue(issues, "/robot/polygon", "fewer than 3 distinct vertices");
  expect_issue(issues, "/obstacles/0/polygon/1/1", "expected a number, got string");
  expect_issue(issues, "/obstacles/1", "missing required key \"polygon\" or \"rect\"");
  expect_issue(issues, "/obstacles/2", "exactly one of \"polygon\" or \"rect\"");
  expect_issue(issues, "/obstacles/3", "expected an object, got string");
  expect_issue(issues, "/start", "expected a pose [x, y] or [x, y, theta], got an array of 4 elements");
  expect_issue(issues, "/goal", "expected a pose [x, y] or [x, y, theta], got object");
  EXPECT_EQ(issues.size(), 8u) << testing::dump(issues);
}

TEST(LoadErrors, ErrorTextListsEveryIssueOnItsOwnLine) {
  const std::string path = fixture("bad/many-problems.json");
  try {
    load_scenario(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    std::string expected;
    for (const auto& i : e.issues()) expected += (expected.empty() ? "" : "\n") + i.to_string();
    EXPECT_EQ(std::string(e.what()), expected);
    EXPECT_THAT(e.what(), ::testing::HasSubstr(path + ": /obstacles/3: expected an object, got string\n"));
  }
}

TEST(LoadErrors, DuplicateKeyInAnObject) {
  const auto issues = bad_fixture_issues("duplicate-key.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/start", "duplicate key \"start\"");
}

TEST(LoadErrors, TopLevelMustBeAnObject) {
  const auto issues = bad_fixture_issues("not-an-object.json");
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "", "expected an object, got an array of 3 elements");
}

TEST(LoadErrors, PointerTokensAreEscaped) {
  const auto issues = issues_of([] {
    parse_scenario(R"({"format": "freeway/scenario@1", "name": "n", "bounds": [0, 0, 1, 1],
                       "start": [0, 0], "goal": [1, 1], "sim": {"a/b~c": 1}})",
                   "inline.json", "");
  });
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  EXPECT_EQ(issues[0].pointer, "/sim/a~1b~0c");
}

TEST(LoadErrors, UnreadableFile) {
  const std::string path = fixture("bad/there-is-no-such-file.json");
  const auto issues = issues_of([&] { load_scenario(path); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].file, path);
  EXPECT_EQ(issues[0].pointer, "");
  EXPECT_EQ(issues[0].message, "cannot read file: No such file or directory");
  EXPECT_EQ(issues[0].to_string(), path + ": cannot read file: No such file or directory");
}

TEST(LoadErrors, DirectoryIsNotReadable) {
  const std::string path = fixture("bad");
  const auto issues = issues_of([&] { load_scenario(path); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_THAT(issues[0].message, ::testing::HasSubstr("cannot read file: "));
}

TEST(LoadErrors, NearestName) {
  const std::vector<std::string> known = {"obstacles", "start", "goal", "bounds", "robot"};
  EXPECT_EQ(nearest_name("obstacels", known), "obstacles");
  EXPECT_EQ(nearest_name("Goal", known), "goal");
  EXPECT_EQ(nearest_name("strat", known), "start");
  EXPECT_EQ(nearest_name("bound", known), "bounds");
  EXPECT_EQ(nearest_name("robot", known), "robot");
  EXPECT_EQ(nearest_name("xyz", known), "");
  EXPECT_EQ(nearest_name("colour", known), "");
  EXPECT_EQ(nearest_name("anything", {}), "");
}

TEST(LoadErrors, IssueToString) {
  EXPECT_EQ((InputIssue{"f.json", "", "bad", 3, 7}).to_string(), "f.json:3:7: bad");
  EXPECT_EQ((InputIssue{"f.json", "/a/0", "bad"}).to_string(), "f.json: /a/0: bad");
  EXPECT_EQ((InputIssue{"f.json", "", "bad"}).to_string(), "f.json: bad");
}

}  // namespace
}  // namespace freeway::scenarios
