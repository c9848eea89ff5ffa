// `freeway check` in space-time: a timed plan in a world with moving obstacles, an untimed
// one (checked at t = 0 with a warning), a schedule beyond the limits, bad times.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support_cli.hpp"

namespace freeway::testing {
namespace {

using ::testing::HasSubstr;

const std::string kDoor = std::string(FREEWAY_SCENARIO_DIR) + "/moving/sliding-door.json";

/// A plan file (in the test's temporary folder) with these waypoints and, unless empty, times.
std::string plan_file(const std::string& name, const std::string& waypoints, const std::string& times) {
  const auto dir = std::filesystem::temp_directory_path() / "freeway-test-check-moving";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << R"({"format": "freeway/plan@1", "status": "found", "waypoints": )" << waypoints
                      << (times.empty() ? "" : ", \"times\": " + times) << "}\n";
  return path;
}

const std::string kWaitAtTheDoor = "[[1, 2, 0], [4.75, 2, 0], [4.75, 2, 0], [9, 2, 0]]";

/// The check's JSON among its messages (stderr and stdout share the pipe, in either order).
nlohmann::json first_json(const std::string& out) {
  const std::size_t a = out.find('{'), b = out.rfind('}');
  return nlohmann::json::parse(out.substr(a, b - a + 1));
}

TEST(CheckMoving, TheAnalyticScheduleOfTheSlidingDoorPasses) {
  const Result r = run("check " + kDoor + " " +
                       plan_file("wait.json", kWaitAtTheDoor, "[0, 3.75, 5.285714285714286, 9.535714285714286]"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = first_json(r.out);
  EXPECT_TRUE(j["collision_free"].get<bool>());
  EXPECT_TRUE(j["timed"].get<bool>());
  EXPECT_TRUE(j["schedule"]["within_limits"].get<bool>());
  EXPECT_DOUBLE_EQ(j["schedule"]["arrival_time"].get<double>(), 9.535714285714286);
  ASSERT_EQ(j["moving"].size(), 1u);
  EXPECT_EQ(j["moving"][0]["name"], "door");
  EXPECT_NEAR(j["moving"][0]["distance"].get<double>(), 0.05, 1e-9);
  EXPECT_TRUE(j["first_contact"].is_null());
}

TEST(CheckMoving, LeavingEarlyMeetsTheDoorAtThePredictedTime) {
  const Result r = run("check " + kDoor + " " + plan_file("early.json", kWaitAtTheDoor, "[0, 3.75, 4.5, 8.75]"));
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json j = first_json(r.out);
  EXPECT_FALSE(j["collision_free"].get<bool>());
  EXPECT_EQ(j["first_contact"]["obstacle"], "door");
  EXPECT_NEAR(j["first_contact"]["time"].get<double>(), 4.55, 1e-9);
  EXPECT_NEAR(j["first_contact"]["pose"][0].get<double>(), 4.8, 1e-9);
  EXPECT_THAT(r.out, HasSubstr("contact with moving obstacle \"door\" at t = 4.55 s"));
}

TEST(CheckMoving, AnUntimedPlanIsCheckedAtTimeZeroWithAWarning) {
  const Result r = run("check " + kDoor + " " + plan_file("untimed.json", kWaitAtTheDoor, ""));
  // At t = 0 the door is closed: the straight run goes through it.
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("warning: the plan is untimed: checked against the obstacles at t = 0 only"));
  EXPECT_THAT(r.out, HasSubstr("\"door\""));
  EXPECT_FALSE(first_json(r.out)["timed"].get<bool>());
}

TEST(CheckMoving, TooFastIsBeyondTheLimits) {
  const Result r = run("check " + kDoor + " " + plan_file("fast.json", "[[1, 2, 0], [1.5, 2, 0]]", "[0, 0.25]"));
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json j = first_json(r.out);
  EXPECT_TRUE(j["collision_free"].get<bool>());
  EXPECT_FALSE(j["schedule"]["within_limits"].get<bool>());
  EXPECT_EQ(j["schedule"]["first_violation"], 0);
  EXPECT_DOUBLE_EQ(j["schedule"]["max_speed"].get<double>(), 2.0);
  EXPECT_THAT(r.out, HasSubstr("beyond the robot's limits from segment 0"));
}

TEST(CheckMoving, BadTimesAreReportedWithTheirPointer) {
  const Result r = run("check " + kDoor + " " + plan_file("bad.json", kWaitAtTheDoor, "[0, 3.75, 3, 9]"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("bad.json: /times/2: times must not decrease: 3 follows 3.75"));
}

}  // namespace
}  // namespace freeway::testing
