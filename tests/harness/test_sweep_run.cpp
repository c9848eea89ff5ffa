// Running sweeps: one run's record, determinism across --jobs and shards, resume after
// kill -9, recorded errors and timeouts.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <thread>

#include "freeway/harness/commands.hpp"
#include "freeway/harness/run.hpp"
#include "freeway/harness/sweep.hpp"
#include "support_sweep.hpp"

namespace {

using namespace freeway;
using namespace sweep_test;
using ::testing::HasSubstr;

std::size_t complete_lines(const std::string& path) {
  const std::string text = read_file(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

TEST(SweepRun, RunOneRecordsTheRunJsonOfFreewayRun) {
  const harness::Sweep sw = harness::load_sweep(fixture("small.json"));
  const harness::SweepRun& run = sw.runs[2 * 2];  // corridor-passage, cso(margin=0.05), seed 7
  ASSERT_EQ(sw.spec.scenarios[run.scenario].scenario.name, "corridor-passage");
  const json rec = harness::run_one(sw.spec, run, {});
  EXPECT_EQ(rec["format"], "freeway/run@1");
  EXPECT_EQ(rec["id"], run.id);
  EXPECT_EQ(rec["index"], run.index);
  EXPECT_EQ(rec["scenario"], "corridor-passage");
  EXPECT_EQ(rec["family"], "bundled");
  EXPECT_EQ(rec["planner"], "cso(margin=0.05)");
  EXPECT_EQ(rec["method"], "cso");
  EXPECT_EQ(rec["options"], json({{"margin", 0.05}}));
  EXPECT_EQ(rec["seed"], 7);
  EXPECT_EQ(rec["status"], "ok");
  EXPECT_EQ(rec["verdict"], "pass");
  EXPECT_TRUE(rec["expect"]["checked"].get<bool>());
  EXPECT_TRUE(rec["expect"]["met"].get<bool>()) << rec["expect"].dump();
  EXPECT_EQ(rec["world"]["obstacles"], 2);
  EXPECT_EQ(rec["world"]["obstacle_vertices"], 8);
  for (const char* t : {"plan_ms", "sim_ms", "render_ms", "total_ms"}) EXPECT_TRUE(rec["timings"][t].is_number()) << t;
  EXPECT_FALSE(rec.contains("still"));

  // The same plan and execution as `freeway run`.
  harness::RunCommand cmd;
  cmd.scenario_path = scenario_file("corridor-passage");
  cmd.method = "cso";
  cmd.overrides = {{"margin", 0.05}};
  std::ostringstream out, err;
  EXPECT_EQ(harness::run(cmd, out, err), 0) << err.str();
  const json direct = json::parse(out.str());
  EXPECT_EQ(harness::strip_timings(rec)["plan"], harness::strip_timings(direct)["plan"]);
  EXPECT_EQ(rec["sim"], direct["sim"]);
  EXPECT_EQ(rec["verdict"], direct["verdict"]);
  EXPECT_EQ(rec["reasons"], direct["reasons"]);
}

TEST(SweepRun, AScenarioBox2DCannotSimulateIsRecordedAndTheSweepCompletes) {
  const std::string dir = fresh_dir("crash");
  std::string log;
  EXPECT_EQ(run_sweep(fixture("crash.json"), dir, 2, 1, 1, false, &log), harness::exit_negative) << log;
  const auto records = by_id(dir);
  ASSERT_EQ(records.size(), 2u);
  std::map<std::string, json> by_name;
  for (const auto& [id, r] : records) by_name[r["scenario"].get<std::string>()] = r;
  const json& bad = by_name.at("thin-wall");
  EXPECT_EQ(bad["status"], "error");
  EXPECT_EQ(bad["verdict"], "fail");
  EXPECT_THAT(bad["message"].get<std::string>(), HasSubstr("cannot execute: obstacle \"thin-post\" piece 0"));
  EXPECT_THAT(bad["message"].get<std::string>(), HasSubstr("weld distance"));
  EXPECT_EQ(bad["plan"]["status"], "found");
  EXPECT_TRUE(bad["sim"].is_null());
  EXPECT_EQ(by_name.at("open-space")["status"], "ok");
  EXPECT_EQ(by_name.at("open-space")["verdict"], "pass");
  // The failing run has its still (of the plan), linked from the report.
  ASSERT_TRUE(bad.contains("still"));
  EXPECT_TRUE(fs::exists(dir + "/" + bad["still"].get<std::string>()));
  EXPECT_FALSE(by_name.at("open-space").contains("still"));
  const std::string html = read_file(dir + "/report.html");
  EXPECT_THAT(html, HasSubstr("src='" + bad["still"].get<std::string>() + "'"));
  EXPECT_THAT(html, HasSubstr("weld distance"));
}

TEST(SweepRun, JobsDoNotChangeTheResults) {
  const std::string one = fresh_dir("jobs1"), two = fresh_dir("jobs2");
  ASSERT_EQ(run_sweep(fixture("small.json"), one, 1), 0);
  ASSERT_EQ(run_sweep(fixture("small.json"), two, 2), 0);
  const auto a = by_id(one), b = by_id(two);
  ASSERT_EQ(a.size(), 20u);
  EXPECT_EQ(a, b);
  // Reports are ordered by run index, so they agree too (wall-clock columns aside).
  EXPECT_EQ(csv_without_timings(one + "/summary.csv"), csv_without_timings(two + "/summary.csv"));
  // Some runs of the small sweep fail (a corridor narrower than the robot): recorded as
  // results, not errors.
  std::size_t fails = 0;
  for (const auto& [id, r] : a) fails += r["verdict"] == "fail" ? 1 : 0;
  EXPECT_EQ(fails, 4u);
}

TEST(SweepRun, AChildKeepsItsCachesFromRunToRunWithTheRecordsOfColdStarts) {
  // One worker: one child plans all 20 runs, the scenarios' later seeds finding their
  // worlds preprocessed; 20 one-run shards: each run in a fresh child, cold.
  const std::string warm = fresh_dir("warm");
  ASSERT_EQ(run_sweep(fixture("small.json"), warm, 1), 0);
  std::map<std::string, json> cold;
  for (int k = 1; k <= 20; ++k) {
    const std::string dir = fresh_dir("cold" + std::to_string(k));
    ASSERT_EQ(run_sweep(fixture("small.json"), dir, 1, k, 20), 0);
    const auto one = by_id(dir);
    ASSERT_EQ(one.size(), 1u);
    cold.insert(one.begin(), one.end());
  }
  EXPECT_EQ(by_id(warm), cold);
  // And in the worker threads, which share the caches too.
  const std::string threads = fresh_dir("threads");
  freeway::harness::SweepCommand cmd;
  cmd.sweep_path = fixture("small.json");
  cmd.out_dir = threads;
  cmd.jobs = 2;
  cmd.isolate = false;
  cmd.progress = freeway::harness::SweepCommand::Progress::none;
  std::ostringstream o, e;
  ASSERT_EQ(freeway::harness::sweep(cmd, o, e), 0) << e.str();
  EXPECT_EQ(by_id(threads), cold);
}

TEST(SweepRun, WorkersTakeTheLargestWorldFirstItsLongestRunsFirst) {
  // Listed small world first, then the large world's short route, then its long one; one
  // worker records them largest world first, long route first.
  const std::string dir = fresh_dir("order");
  auto scenario = [&](const std::string& name, const std::string& obstacles, const std::string& start,
                      const std::string& goal) {
    std::ofstream(dir + "/" + name + ".json")
        << R"({"format": "freeway/scenario@1", "name": ")" << name << R"(", "bounds": [0, 0, 20, 10],)"
        << R"( "robot": {"polygon": [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]}, "obstacles": [)" << obstacles
        << R"(], "start": [)" << start << R"(], "goal": [)" << goal << "]}";
  };
  const std::string one = R"({"name": "a", "polygon": [[5, 2], [6, 2], [6, 8], [5, 8]]})";
  const std::string three = one + R"(, {"name": "b", "polygon": [[10, 2], [11, 2], [11, 8], [10, 8]]},)" +
                            R"( {"name": "c", "polygon": [[15, 2], [16, 2], [16, 8], [15, 8]]})";
  scenario("small", one, "1, 5, 0", "19, 5, 0");
  scenario("large-short", three, "1, 5, 0", "3, 5, 0");
  scenario("large-long", three, "1, 5, 0", "19, 5, 0");
  std::ofstream(dir + "/order.json") << R"({"format": "freeway/sweep@1", "name": "order",)"
                                     << R"( "scenarios": ["small.json", "large-short.json", "large-long.json"],)"
                                     << R"( "planners": [{"method": "cso", "margin": 0.05}], "stills": "none"})";
  const std::string out = fresh_dir("order-out");
  ASSERT_EQ(run_sweep(dir + "/order.json", out, 1), 0);
  std::vector<std::string> order;
  for (const json& line : raw_lines(out)) order.push_back(line["scenario"].get<std::string>());
  EXPECT_EQ(order, (std::vector<std::string>{"large-long", "large-short", "small"}));
}

TEST(SweepRun, ShardsMergedEqualTheWholeSweep) {
  const std::string whole = fresh_dir("whole");
  ASSERT_EQ(run_sweep(fixture("small.json"), whole, 2), 0);
  std::vector<std::string> shards;
  std::size_t total = 0;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(fresh_dir("shard" + std::to_string(k)));
    ASSERT_EQ(run_sweep(fixture("small.json"), shards.back(), 1, k, 3), 0);
    const auto part = by_id(shards.back());
    for (const auto& [id, r] : part) EXPECT_EQ(r["index"].get<std::size_t>() % 3, static_cast<std::size_t>(k - 1));
    total += part.size();
  }
  EXPECT_EQ(total, 20u);
  const std::string merged = fresh_dir("merged");
  std::ostringstream out, err;
  // A shard given twice changes nothing: one record per id.
  std::vector<std::string> inputs = shards;
  inputs.push_back(shards[0]);
  ASSERT_EQ(harness::merge(inputs, merged, out, err), 0) << err.str();
  EXPECT_EQ(by_id(merged), by_id(whole));
  // The merged file is in run order.
  const auto lines = raw_lines(merged);
  ASSERT_EQ(lines.size(), 20u);
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i]["index"], i);
  EXPECT_EQ(csv_without_timings(merged + "/summary.csv"), csv_without_timings(whole + "/summary.csv"));

  const auto r = run_cli("merge " + shards[0] + " " + shards[1] + " " + shards[2] + " --out " + merged);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("20 runs of 20"));
}

TEST(SweepRun, KilledSweepResumesWithEveryRunExactlyOnce) {
  const std::string reference = fresh_dir("uninterrupted");
  ASSERT_EQ(run_sweep(fixture("kill.json"), reference, 2), 0);
  const std::size_t total = by_id(reference).size();
  ASSERT_EQ(total, 32u);

  const std::string dir = fresh_dir("killed");
  const std::string results = dir + "/results.jsonl";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(FREEWAY_BINARY, FREEWAY_BINARY, "sweep", fixture("kill.json").c_str(), "--out", dir.c_str(), "--jobs", "2",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t seen = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() < deadline) {
    seen = fs::exists(results) ? complete_lines(results) : 0;
    if (seen >= 4) break;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(exited) << "the sweep ended before it could be interrupted";
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::size_t at_kill = complete_lines(results);
  ASSERT_LT(at_kill, total) << "the sweep finished before the kill";
  // A write cut short leaves a torn last line; --resume drops it.
  {
    std::ofstream f(results, std::ios::app | std::ios::binary);
    f << R"({"format": "freeway/run@1", "id": "0123456789abcdef", "index": 3, "scen)";
  }
  const auto r = run_cli("sweep " + fixture("kill.json") + " --out " + dir + " --jobs 2 --resume");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("dropped a torn last line"));
  const auto lines = raw_lines(dir);
  std::map<std::string, int> count;
  for (const json& line : lines) {
    ASSERT_TRUE(line.is_object()) << "a line of results.jsonl does not parse";
    count[line["id"].get<std::string>()] += 1;
  }
  EXPECT_EQ(count.size(), total);
  for (const auto& [id, n] : count) EXPECT_EQ(n, 1) << id;
  EXPECT_EQ(by_id(dir), by_id(reference));
  EXPECT_GE(lines.size(), at_kill);
  EXPECT_THAT(r.out, HasSubstr("32 runs, " + std::to_string(total - at_kill) + " run now"));
}

TEST(SweepRun, AFolderWithResultsNeedsResume) {
  const std::string dir = fresh_dir("again");
  ASSERT_EQ(run_sweep(fixture("crash.json"), dir, 1), harness::exit_negative);
  std::string log;
  EXPECT_EQ(run_sweep(fixture("crash.json"), dir, 1, 1, 1, false, &log), harness::exit_bad_input);
  EXPECT_THAT(log, HasSubstr("already holds results; pass --resume"));
  // Resuming a finished sweep runs nothing and keeps every record once.
  EXPECT_EQ(run_sweep(fixture("crash.json"), dir, 1, 1, 1, true, &log), harness::exit_negative);
  EXPECT_THAT(log, HasSubstr("0 run now"));
  EXPECT_EQ(raw_lines(dir).size(), 2u);
}

TEST(SweepRun, RunsOverTheTimeoutAreStoppedAndRecorded) {
  const std::string dir = fresh_dir("timeout");
  write_file(dir + "/sweep.json",
             std::string(R"({"format": "freeway/sweep@1", "scenarios": [")") + scenario_file("triangle-field") +
                 R"("], "planners": [{"method": "cso", "margin": 0.05}], "seeds": [1, 2], "stills": "none"})");
  const auto r = run_cli("sweep " + dir + "/sweep.json --out " + dir + "/out --timeout 0.001 --jobs 2");
  EXPECT_EQ(r.code, 1) << r.out;
  const auto records = by_id(dir + "/out");
  ASSERT_EQ(records.size(), 2u);
  for (const auto& [id, rec] : records) {
    EXPECT_EQ(rec["status"], "timeout");
    EXPECT_EQ(rec["verdict"], "fail");
    EXPECT_THAT(rec["message"].get<std::string>(), HasSubstr("no result within 0.001 s"));
  }
}

TEST(SweepRun, CommandLineProblemsExitWith2) {
  EXPECT_EQ(run_cli("sweep " + fixture("small.json")).code, 2);  // --out missing
  EXPECT_EQ(run_cli("sweep " + fixture("small.json") + " --out /tmp/x --shard 4/3").code, 2);
  EXPECT_EQ(run_cli("sweep " + fixture("small.json") + " --out /tmp/x --shard a/b").code, 2);
  const auto r = run_cli("sweep /nonexistent/sweep.json --out /tmp/x");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("/nonexistent/sweep.json: cannot read file"));
  EXPECT_EQ(run_cli("report /nonexistent/folder").code, 2);
  EXPECT_EQ(harness::parse_shard("2/3"), std::make_pair(2, 3));
  EXPECT_FALSE(harness::parse_shard("0/3"));
  EXPECT_FALSE(harness::parse_shard("3"));
  EXPECT_FALSE(harness::parse_shard("1/2x"));
}
