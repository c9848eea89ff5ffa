// End-to-end tests of the freeway executable: exit codes, messages and outputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support_cli.hpp"

namespace {

using freeway::testing::Result;
using freeway::testing::run;

std::string scenario(const std::string& name) {
  return std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json";
}

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("freeway-cli-" + name)).string();
}

}  // namespace

using ::testing::HasSubstr;

TEST(Cli, VersionPrintsTheProjectVersion) {
  Result r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("freeway 0."));
}

TEST(Cli, ValidateSummarisesAValidScenario) {
  Result r = run("validate " + scenario("narrow-gap"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("narrow-gap: 3 obstacles (12 vertices"));
  EXPECT_THAT(r.out, HasSubstr("robot polygon (3 vertices"));
  EXPECT_THAT(r.out, HasSubstr("bounds [0, 0, 20, 10]"));
}

TEST(Cli, ValidateReportsFilePointerAndReasonWithExitCode2) {
  const std::string bad = temp_file("bad.json");
  std::ofstream(bad) << R"({"format": "freeway/scenario@1", "name": "x", "bounds": [0, 0, 10, 10],
  "obstacels": [], "start": [1, 1, 0], "goal": [2, 2, 0]})";
  Result r = run("validate " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr(bad + ": /obstacels: unknown key \"obstacels\"; did you mean \"obstacles\"?"));
}

TEST(Cli, MissingFileAndBadUsageExitWith2) {
  EXPECT_EQ(run("validate /nonexistent/scenario.json").code, 2);
  EXPECT_EQ(run("plan").code, 2);
  EXPECT_EQ(run("no-such-command").code, 2);
}

TEST(Cli, UnknownMethodSuggestsTheNearestName) {
  Result r = run("plan " + scenario("open-space") + " --method csoo");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("unknown method \"csoo\"; did you mean \"cso\"?"));
}

TEST(Cli, PlanWritesPlanJsonAndExits0WhenFound) {
  const std::string out = temp_file("corridor.plan.json");
  Result r = run("plan " + scenario("corridor-passage") + " --method cso -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json plan = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(plan["format"], "freeway/plan@1");
  EXPECT_EQ(plan["status"], "found");
  EXPECT_EQ(plan["method"], "cso");
  // The passage is exactly as wide as robot + margin: the straight line, 18 m.
  EXPECT_NEAR(plan["length"].get<double>(), 18.0, 1e-9);
  EXPECT_NEAR(plan["margin"].get<double>(), 0.05, 1e-12);
}

TEST(Cli, PlanPrintsToStdoutAndExits1WithoutAPath) {
  Result r = run("plan " + scenario("unreachable"));
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("\"status\": \"no_path\""));
}

TEST(Cli, AnExhaustedNodeBudgetOrTimeLimitIsStatusTimeoutWithExit1) {
  for (const std::string method : {"cso", "ep", "grid"}) {
    Result r = run("plan " + scenario("maze") + " --method " + method + " --node-budget 5");
    EXPECT_EQ(r.code, 1) << method;
    EXPECT_THAT(r.out, HasSubstr("\"status\": \"timeout\"")) << method;
    EXPECT_THAT(r.out, HasSubstr("node budget of 5 exhausted")) << method;
  }
  Result t = run("plan " + scenario("maze") + " --time-limit 1e-9");
  EXPECT_EQ(t.code, 1);
  EXPECT_THAT(t.out, HasSubstr("time limit of 1e-09 s reached"));
  // A generous limit changes nothing.
  Result ok = run("plan " + scenario("maze") + " --time-limit 60 --node-budget 100000000");
  EXPECT_EQ(ok.code, 0);
  EXPECT_EQ(run("plan " + scenario("maze") + " --time-limit -1").code, 2);
}

TEST(Cli, BadOptionValueIsBadInput) {
  Result r = run("plan " + scenario("open-space") + " --margin -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("margin"));
}

TEST(Cli, MethodsListsTheCsoPlanner) {
  Result r = run("methods");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("cso"));
  EXPECT_THAT(r.out, HasSubstr("margin"));
}

namespace {

nlohmann::json read_json(const std::string& path) {
  return nlohmann::json::parse(std::ifstream(path));
}

/// The run record without wall-clock timings.
nlohmann::json without_timings(nlohmann::json run) {
  run["plan"]["stats"].erase("preprocess_ms");
  run["plan"]["stats"].erase("query_ms");
  return run;
}

}  // namespace

TEST(Cli, RunExecutesThePlanInBox2DAndPasses) {
  const std::string out = temp_file("corridor.run.json");
  const std::string traj = temp_file("corridor.traj.csv");
  Result r = run("run " + scenario("corridor-passage") + " -o " + out + " --trajectory " + traj);
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json rec = read_json(out);
  EXPECT_EQ(rec["format"], "freeway/run@1");
  EXPECT_EQ(rec["verdict"], "pass");
  EXPECT_EQ(rec["sim"]["contacts"], 0);
  EXPECT_TRUE(rec["sim"]["reached_goal"].get<bool>());
  EXPECT_NEAR(rec["sim"]["skin"].get<double>(), 0.01, 1e-6);
  // The straight path through the 0.7 m passage keeps 0.1 m on both sides.
  EXPECT_NEAR(rec["sim"]["min_clearance"].get<double>(), 0.1, 1e-3);
  std::ifstream csv(traj);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,x,y,theta,clearance,contacts");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, rec["sim"]["steps"].get<std::size_t>() + 1);
}

TEST(Cli, RunOfAPlanThroughAnObstacleFailsWithAContact) {
  const std::string plan = temp_file("through.plan.json");
  std::ofstream(plan) << R"({"format": "freeway/plan@1", "scenario": "figure1-triangle",
    "method": "file", "status": "found", "length": 8,
    "waypoints": [[1, 3, 0], [9, 3, 0]], "motions": ["translate"]})";
  const std::string out = temp_file("through.run.json");
  Result r = run("run " + scenario("figure1-triangle") + " --plan " + plan + " -o " + out);
  EXPECT_EQ(r.code, 1) << r.out;
  nlohmann::json rec = read_json(out);
  EXPECT_EQ(rec["verdict"], "fail");
  EXPECT_GT(rec["sim"]["contacts"].get<int>(), 0);
  EXPECT_EQ(rec["sim"]["first_contact"]["name"], "block");
  Result c = run("check " + scenario("figure1-triangle") + " " + plan);
  EXPECT_EQ(c.code, 1);
  EXPECT_THAT(c.out, HasSubstr("\"collision_free\": false"));
}

TEST(Cli, CheckAgreesWithThePlannersClearance) {
  const std::string plan = temp_file("gap.plan.json");
  ASSERT_EQ(run("plan " + scenario("narrow-gap") + " -o " + plan).code, 0);
  Result c = run("check " + scenario("narrow-gap") + " " + plan);
  EXPECT_EQ(c.code, 0) << c.out;
  EXPECT_THAT(c.out, HasSubstr("\"agrees\": true"));
  EXPECT_THAT(c.out, HasSubstr("\"collision_free\": true"));
}

TEST(Cli, TwoRunsGiveIdenticalRecordsApartFromTimings) {
  const std::string a = temp_file("det-a.json"), b = temp_file("det-b.json");
  ASSERT_EQ(run("run " + scenario("maze") + " --margin 0.05 -o " + a).code, 0);
  ASSERT_EQ(run("run " + scenario("maze") + " --margin 0.05 -o " + b).code, 0);
  EXPECT_EQ(without_timings(read_json(a)), without_timings(read_json(b)));
}

TEST(Cli, ValidateOfAMissingFileNamesItAndExits2) {
  Result r = run("validate /nonexistent/scenario.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("/nonexistent/scenario.json: cannot read file"));
}

TEST(Cli, GridPlanCarriesItsFreemanChainCode) {
  const std::string out = temp_file("grid.plan.json");
  Result r = run("plan " + scenario("open-space") + " --method grid --resolution 0.5 -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json plan = read_json(out);
  EXPECT_EQ(plan["method"], "grid");
  const std::string code = plan["chain_code"].get<std::string>();
  ASSERT_FALSE(code.empty());
  std::size_t even = 0, odd = 0;
  for (char c : code) {
    ASSERT_TRUE(c >= '0' && c <= '7') << code;
    ((c - '0') % 2 ? odd : even) += 1;
  }
  EXPECT_EQ(plan["cells"].get<std::size_t>(), code.size() + 1);
  // Start (1, 2) and goal (7, 9.3) lie in cells (2, 4) and (14, 18): 12 diagonal and 2
  // straight moves at 0.5 m.
  EXPECT_EQ(odd, 12u);
  EXPECT_EQ(even, 2u);
}

TEST(Cli, EpRunPassesInBox2D) {
  const std::string out = temp_file("ep.run.json");
  Result r = run("run " + scenario("rooms-doors") + " --method ep -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json rec = read_json(out);
  EXPECT_EQ(rec["plan"]["method"], "ep");
  EXPECT_EQ(rec["verdict"], "pass");
  EXPECT_FALSE(rec["plan"]["clearance_profile"].empty());
}

TEST(Cli, APlannerThatCannotServeTheRequestIsBadInputNotACrash) {
  Result r = run("plan " + scenario("open-space") + " --method grid --resolution 0.0001");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("grid cannot plan this request"));
}

TEST(Cli, MissingFfmpegIsReportedAndTheRunRecordIsStillWritten) {
  const std::string out = temp_file("noffmpeg.run.json");
  std::filesystem::remove(out);
  const std::string empty_dir = temp_file("empty-path");
  std::filesystem::create_directories(empty_dir);
  const std::string cmd = "env PATH=" + empty_dir + " " + std::string(FREEWAY_BINARY) + " run " +
                          scenario("open-space") + " --margin 0.05 -o " + out + " --video " +
                          temp_file("noffmpeg.mp4") + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) text.append(buf.data(), n);
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  EXPECT_THAT(text, HasSubstr("ffmpeg"));
  EXPECT_THAT(text, HasSubstr("no video written"));
  ASSERT_TRUE(std::filesystem::exists(out));
  EXPECT_EQ(read_json(out)["verdict"], "pass");
}

namespace {

/// PNG frames `freeway run` writes for open-space with the given render block and flags.
std::size_t frames_written(const std::string& tag, const nlohmann::json& render_block, const std::string& flags) {
  nlohmann::json s;
  std::ifstream(scenario("open-space")) >> s;
  if (!render_block.is_null()) s["render"] = render_block;
  const std::string file = temp_file("frames-" + tag + ".json");
  std::ofstream(file) << s.dump();
  const std::filesystem::path dir = temp_file("frames-" + tag);
  std::filesystem::remove_all(dir);
  Result r = run("run " + file + " --width 64 --height 48 --frames " + dir.string() + " " + flags + " -o /dev/null");
  EXPECT_EQ(r.code, 0) << r.out;
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().extension() == ".png";
  std::filesystem::remove_all(dir);
  std::filesystem::remove(file);
  return n;
}

}  // namespace

TEST(Cli, RunTakesFramesPerSecondAndEveryFromTheScenarioUnlessFlagsSayOtherwise) {
  const std::size_t from_file = frames_written("file", {{"fps", 2}, {"every", 2}}, "");
  const std::size_t from_flags = frames_written("flags", nullptr, "--fps 2 --every 2");
  EXPECT_GT(from_file, 1u);
  EXPECT_EQ(from_file, from_flags);
  // every: the file's 1 keeps about twice as many of the same 2 frames per second.
  const std::size_t every_one = frames_written("every1", {{"fps", 2}, {"every", 1}}, "");
  EXPECT_GE(every_one, 2 * from_file - 1);
  EXPECT_LE(every_one, 2 * from_file);
  // The flags win over the file.
  EXPECT_EQ(frames_written("both", {{"fps", 30}, {"every", 7}}, "--fps 2 --every 2"), from_file);
}
