// Reports of a sweep: CSV, aggregates, HTML, and OMPL benchmark logs read by OMPL's own
// ompl_benchmark_statistics.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

#include "freeway/harness/ompl_log.hpp"
#include "freeway/harness/report.hpp"
#include "freeway/harness/sweep.hpp"
#include "freeway/sim/execute.hpp"
#include "support_sweep.hpp"

namespace {

using namespace freeway;
using namespace sweep_test;
using ::testing::HasSubstr;
using ::testing::Not;

/// One small sweep shared by the tests of this file.
const std::string& sweep_dir() {
  static const std::string dir = [] {
    const std::string d = fresh_dir("reports");
    std::string log;
    EXPECT_EQ(run_sweep(fixture("small.json"), d, 2, 1, 1, false, &log), 0) << log;
    return d;
  }();
  return dir;
}

bool on_path(const std::string& tool) {
  return std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()) == 0;
}

}  // namespace

TEST(Reports, QuantilesInterpolateBetweenClosestRanks) {
  EXPECT_FALSE(harness::quantile({}, 0.5));
  EXPECT_EQ(*harness::quantile({3}, 0.95), 3);
  EXPECT_EQ(*harness::quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(*harness::quantile({1, 2, 3, 4, 5}, 0.95), 4.8);
  EXPECT_EQ(*harness::quantile({1, 2, 3, 4, 5}, 0), 1);
  EXPECT_EQ(*harness::quantile({1, 2, 3, 4, 5}, 1), 5);
}

TEST(Reports, SummaryCsvHasOneRowPerRunInRunOrder) {
  const std::string csv = read_file(sweep_dir() + "/summary.csv");
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_THAT(header, HasSubstr("index,id,scenario,family,planner,method,seed,repeat,status,plan_status,verdict"));
  EXPECT_THAT(header, HasSubstr("planned_clearance,sim_clearance,contacts"));
  EXPECT_THAT(header, HasSubstr("plan_ms,sim_ms"));
  EXPECT_THAT(header, HasSubstr("obstacle_vertices"));
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(line.rfind(std::to_string(rows) + ",", 0), 0u) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 20);
  EXPECT_THAT(
      csv, HasSubstr(",corridor-passage,bundled,cso(margin=0.05),cso,7,0,ok,found,pass,met,18.0,0.10000000000000009,"));
  EXPECT_THAT(csv, HasSubstr(",corridor,cso-dijkstra,cso,7,0,ok,no_path,fail,,"));
}

TEST(Reports, SummaryJsonAggregatesPerPlannerAndFamily) {
  const json s = json::parse(read_file(sweep_dir() + "/summary.json"));
  EXPECT_EQ(s["format"], "freeway/sweep-summary@1");
  EXPECT_EQ(s["runs"], 20);
  EXPECT_EQ(s["overall"]["pass"], 16);
  EXPECT_DOUBLE_EQ(s["overall"]["pass_rate"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(s["overall"]["success_rate"].get<double>(), 0.8);
  EXPECT_EQ(s["overall"]["simulated"], 16);
  EXPECT_DOUBLE_EQ(s["overall"]["collision_free_rate"].get<double>(), 1.0);
  ASSERT_EQ(s["by_planner"].size(), 2u);
  EXPECT_EQ(s["by_planner"][0]["planner"], "cso(margin=0.05)");
  EXPECT_EQ(s["by_planner"][0]["runs"], 10);
  std::map<std::string, json> families;
  for (const json& f : s["by_family"]) families[f["family"].get<std::string>()] = f;
  ASSERT_EQ(families.size(), 3u);
  EXPECT_EQ(families["file"]["runs"], 4);
  EXPECT_EQ(families["bundled"]["runs"], 8);
  EXPECT_EQ(families["corridor"]["runs"], 8);
  EXPECT_DOUBLE_EQ(families["corridor"]["pass_rate"].get<double>(), 0.5);
  // corridor-passage keeps 0.1 m on each side, narrow-gap the 0.05 m margin: 4 runs
  // each, so the median interpolates halfway.
  const json& bundled = families["bundled"];
  EXPECT_EQ(bundled["length"]["n"], 8);
  EXPECT_NEAR(bundled["planned_clearance"]["median"].get<double>(), 0.075, 1e-9);
  EXPECT_NEAR(bundled["planned_clearance"]["min"].get<double>(), 0.05, 1e-9);
  for (const char* k : {"median", "p95", "min", "max"}) EXPECT_TRUE(bundled["plan_ms"][k].is_number()) << k;
  EXPECT_EQ(s["by_planner_family"].size(), 6u);
}

TEST(Reports, HtmlIsOneSelfContainedPageWithTablesAndCharts) {
  const std::string html = read_file(sweep_dir() + "/report.html");
  EXPECT_THAT(html, HasSubstr("<!DOCTYPE html>"));
  EXPECT_THAT(html, HasSubstr("By planner"));
  EXPECT_THAT(html, HasSubstr("By scenario family"));
  EXPECT_THAT(html, HasSubstr("Planning time per planner"));
  EXPECT_THAT(html, HasSubstr("Simulated minimum clearance per planner"));
  EXPECT_THAT(html, HasSubstr("Pass rate per family"));
  EXPECT_THAT(html, HasSubstr("Planning time against obstacle vertices"));
  EXPECT_GE(std::count(html.begin(), html.end(), '<'), 100);
  EXPECT_THAT(html, HasSubstr("Failing runs (4)"));
  EXPECT_THAT(html, HasSubstr("no plan: no_path"));
  EXPECT_THAT(html, Not(HasSubstr("http://")));  // no external resources
  EXPECT_THAT(html, Not(HasSubstr("<script")));
}

TEST(Reports, ReportRebuildsTheSameFiles) {
  const std::string dir = fresh_dir("rebuild");
  for (const char* f : {"results.jsonl", "manifest.json"}) fs::copy_file(sweep_dir() + "/" + f, dir + "/" + f);
  const auto r = run_cli("report " + dir);
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* f : {"summary.csv", "summary.json", "report.html"}) {
    EXPECT_EQ(read_file(dir + "/" + f), read_file(sweep_dir() + "/" + f)) << f;
  }
  for (const auto& e : fs::directory_iterator(sweep_dir() + "/ompl")) {
    EXPECT_EQ(read_file(dir + "/ompl/" + e.path().filename().string()), read_file(e.path().string()));
  }
}

TEST(Reports, OmplLogFollowsTheGrammar) {
  const std::string log = read_file(sweep_dir() + "/ompl/corridor-passage.log");
  std::istringstream in(log);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_GT(lines.size(), 30u);
  EXPECT_EQ(lines[0].rfind("freeway version ", 0), 0u);
  EXPECT_EQ(lines[1], "Experiment corridor-passage");
  EXPECT_EQ(lines[2], "3 experiment properties");
  EXPECT_EQ(lines[3], "obstacles INTEGER = 2");
  EXPECT_EQ(lines[4], "obstacle_vertices INTEGER = 8");
  EXPECT_EQ(lines[6].rfind("Running on ", 0), 0u);
  EXPECT_EQ(lines[7].rfind("Starting at ", 0), 0u);
  EXPECT_EQ(lines[8], "<<<|");
  EXPECT_THAT(log, HasSubstr("\n7 is the random seed\n"));
  EXPECT_THAT(log, HasSubstr("\n0 seconds per run\n0 MB per run\n2 runs per planner\n"));
  EXPECT_THAT(log, HasSubstr(" seconds spent to collect the data\n2 enum types\nstatus|Unknown status|"));
  EXPECT_THAT(log, HasSubstr("\n2 planners\ncso(margin=0.05)\n2 common properties\nmethod = cso\nmargin = 0.05\n16 "
                             "properties for each run\ntime REAL\nsolved BOOLEAN\n"));
  EXPECT_THAT(log, HasSubstr("\ncso-dijkstra\n3 common properties\nmethod = cso\nmargin = 0.05\nsearch = dijkstra\n"));
  // Every run line: 16 values, each followed by "; ".
  std::size_t run_lines = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] != "2 runs") continue;
    for (std::size_t k = 1; k <= 2; ++k) {
      const std::string& l = lines[i + k];
      ASSERT_GE(l.size(), 2u);
      EXPECT_EQ(l.substr(l.size() - 2), "; ") << l;
      std::size_t values = 0;
      for (std::size_t p = l.find("; "); p != std::string::npos; p = l.find("; ", p + 2)) ++values;
      EXPECT_EQ(values, harness::ompl_run_properties().size()) << l;
      ++run_lines;
    }
    EXPECT_EQ(lines[i + 3], ".");
  }
  EXPECT_EQ(run_lines, 4u);
}

TEST(Reports, OmplLogsLoadWithOmplBenchmarkStatistics) {
  // scripts/deps installs it with the rest: missing, the set-up is incomplete.
  ASSERT_TRUE(on_path("ompl_benchmark_statistics"))
      << "ompl_benchmark_statistics not found on PATH: install the Debian package ompl-demos (scripts/deps)";
  const std::string dir = fresh_dir("ompl-db");
  const std::string db = dir + "/runs.db";
  const std::string cmd = "cd " + dir + " && ompl_benchmark_statistics " + sweep_dir() + "/ompl/*.log -d " + db +
                          " > " + dir + "/stats.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir + "/stats.log");
  // Count the runs per planner configuration with Python's sqlite3 module.
  const std::string query = dir + "/query.py";
  write_file(query,
             "import sqlite3, sys\n"
             "c = sqlite3.connect(sys.argv[1])\n"
             "for name, n in c.execute('SELECT p.name, COUNT(*) FROM runs r JOIN plannerConfigs p ON "
             "p.id = r.plannerid GROUP BY p.name ORDER BY p.name'):\n"
             "    print(f'{name}={n}')\n"
             "print('experiments=%d' % c.execute('SELECT COUNT(*) FROM experiments').fetchone()[0])\n"
             "print('solved=%d' % c.execute('SELECT SUM(solved) FROM runs').fetchone()[0])\n"
             "print('passes=%d' % c.execute(\"SELECT COUNT(*) FROM runs r JOIN enums e ON e.name = 'verdict' "
             "AND e.value = r.verdict WHERE e.description = 'pass'\").fetchone()[0])\n"
             "print('exact=%d' % c.execute(\"SELECT COUNT(*) FROM runs r JOIN enums e ON e.name = 'status' "
             "AND e.value = r.status WHERE e.description = 'Exact solution'\").fetchone()[0])\n"
             "print('lengths=%d' % c.execute('SELECT COUNT(solution_length) FROM runs').fetchone()[0])\n");
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const auto out = dir + "/query.out";
  ASSERT_EQ(std::system((python + " " + query + " " + db + " > " + out + " 2>&1").c_str()), 0) << read_file(out);
  EXPECT_EQ(read_file(out),
            "cso(margin=0.05)=10\ncso-dijkstra=10\nexperiments=5\nsolved=16\npasses=16\nexact=16\n"
            "lengths=16\n");
}

namespace {

/// A sweep's record in memory: a found plan executed, among `moving` moving obstacles.
harness::RunRecord made_record(std::size_t index, const std::string& family, const std::string& planner,
                               std::size_t moving, std::optional<double> time_to_goal, double waiting) {
  harness::RunRecord r;
  r.sweep = true;
  r.run.index = index;
  r.run.id = "000000000000000" + std::to_string(index);
  r.run.scenario = family + "-scenario";
  r.run.family = family;
  r.run.planner = planner;
  r.run.method = planner;
  r.world = {1, 4, 4, 0.3, moving};
  Plan plan;
  plan.status = PlanStatus::found;
  plan.length = 8.0;
  plan.waypoints = {{0, 0, 0}, {8, 0, 0}};
  plan.motions = {Motion::translate};
  r.plan = harness::PlanRecord::of(plan);
  sim::Execution e;
  e.verdict = "pass";
  e.reached_goal = true;
  if (moving > 0) {
    e.waiting_time = waiting;
    e.time_to_goal = time_to_goal;
    e.closest_approach = {{"door", 0.25, 4.0}};
  }
  r.sim = harness::SimRecord::of(e);
  r.verdict = "pass";
  return r;
}

}  // namespace

TEST(Reports, TimeToGoalAndWaitingAppearOnlyWithMovingObstacleRuns) {
  const std::vector<harness::RunRecord> still = {made_record(0, "static", "cso", 0, std::nullopt, 0),
                                                 made_record(1, "static", "grid", 0, std::nullopt, 0)};
  std::vector<harness::RunRecord> mixed = still;
  mixed.push_back(made_record(2, "doors", "cso", 1, 11.025, 1.5));
  mixed.push_back(made_record(3, "doors", "grid", 1, 12.5, 0.0));
  mixed.push_back(made_record(4, "doors", "grid", 1, std::nullopt, 2.0));  // did not arrive

  // Without moving runs: none of the columns, keys or charts.
  const std::string csv_still = harness::summary_csv(still);
  EXPECT_THAT(csv_still, Not(HasSubstr("time_to_goal")));
  EXPECT_THAT(csv_still, HasSubstr("reached_goal,max_tracking_error,plan_ms,sim_ms"));
  const json sum_still = harness::summary_json(still, json::object());
  EXPECT_FALSE(sum_still["overall"].contains("time_to_goal"));
  EXPECT_FALSE(sum_still["overall"].contains("waiting_time"));
  const std::string html_still = harness::report_html(still, sum_still, json::object());
  EXPECT_THAT(html_still, Not(HasSubstr("Time to goal")));
  EXPECT_THAT(html_still, Not(HasSubstr("time to goal")));
  EXPECT_THAT(html_still, Not(HasSubstr("waiting")));

  // With them: the columns after max_tracking_error, empty where a run has no value.
  const std::string csv = harness::summary_csv(mixed);
  std::istringstream in(csv);
  std::string header, row;
  std::getline(in, header);
  EXPECT_THAT(header, HasSubstr("reached_goal,max_tracking_error,time_to_goal,waiting_time,plan_ms,sim_ms"));
  std::vector<std::string> rows;
  while (std::getline(in, row)) rows.push_back(row);
  ASSERT_EQ(rows.size(), 5u);
  // reached_goal, max_tracking_error, time_to_goal, waiting_time, plan_ms, sim_ms
  EXPECT_THAT(rows[0], HasSubstr(",true,0.0,,,,,"));  // a static run: both empty
  EXPECT_THAT(rows[2], HasSubstr(",true,0.0,11.025,1.5,,,"));
  EXPECT_THAT(rows[4], HasSubstr(",true,0.0,,2.0,,,"));
  const json sum = harness::summary_json(mixed, json::object());
  EXPECT_EQ(sum["overall"]["time_to_goal"]["n"], 2);
  EXPECT_DOUBLE_EQ(sum["overall"]["time_to_goal"]["min"].get<double>(), 11.025);
  EXPECT_DOUBLE_EQ(sum["overall"]["time_to_goal"]["max"].get<double>(), 12.5);
  EXPECT_EQ(sum["overall"]["waiting_time"]["n"], 3);
  EXPECT_DOUBLE_EQ(sum["by_planner"][0]["time_to_goal"]["median"].get<double>(), 11.025);
  const std::string html = harness::report_html(mixed, sum, json::object());
  EXPECT_THAT(html, HasSubstr("<th>time to goal median, s</th><th>waiting median, s</th>"));
  EXPECT_THAT(html, HasSubstr("<th>time to goal, s</th><th>waiting, s</th>"));
  // A chart per planner, over the families with moving runs.
  EXPECT_THAT(html, HasSubstr(">Time to goal: cso</text>"));
  EXPECT_THAT(html, HasSubstr(">Time to goal: grid</text>"));
  const std::string charts = html.substr(html.find(">Time to goal: cso</text>"));
  EXPECT_THAT(charts, HasSubstr(">doors</tspan>"));
  EXPECT_THAT(charts.substr(0, charts.find("</figure>")), Not(HasSubstr(">static</tspan>")));
}
