// The run record: every field written and read back, bundled results lines and a
// `freeway run` record written again byte for byte, bad records named by file, line and
// JSON pointer, and a resume after a torn last line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "freeway/harness/run_record.hpp"
#include "freeway/harness/sweep.hpp"
#include "freeway/sim/execute.hpp"
#include "support_sweep.hpp"

namespace {

using namespace freeway;
using namespace sweep_test;
using harness::BadRecord;
using harness::RunRecord;
using ::testing::HasSubstr;

/// results.jsonl lines written by the sweeps (a pass; an execution error with a still; a
/// failure with still and video; no path; a timeout), as the format has them.
const char* const kResultsLines[] = {
    R"rec({"expect":{"checked":true,"failures":[],"met":true},"family":"file","format":"freeway/run@1","id":"02362cdf6e05419a","index":1,"method":"cso","options":{"margin":0.05},"origin":"scenarios/data/open-space.json","plan":{"alternatives":[],"format":"freeway/plan@1","length":9.449338601193208,"margin":0.05,"method":"cso","min_clearance":0.3999999999999986,"motions":["translate"],"scenario":"open-space","search":"astar","stats":{"edges":1995,"expanded":2,"nodes":11936,"preprocess_ms":67.78863499999999,"query_ms":109.02341500000001},"status":"found","waypoints":[[1.0,2.0,0.0],[7.0,9.3,0.0]]},"planner":"cso(margin=0.05)","reasons":[],"repeat":0,"scenario":"open-space","seed":0,"sim":{"allowed_tracking_error":0.024037008503093264,"contact_steps":0,"contacts":0,"contacts_by_obstacle":[],"continuity_bound":0.009999999776482582,"control":"velocity","disturbance":"none","dt":0.008333333333333333,"final_pose":[7.0,9.300000190734863,0.0],"first_contact":null,"goal_angle_error":0.0,"goal_position_error":1.9073486257070726e-07,"max_step_displacement":0.010016118057298032,"max_tracking_error":3.7285174417526176e-06,"min_clearance":0.399999809265136,"min_clearance_at":{"name":"wall-north","obstacle":[7.0,10.0],"robot":[7.0,9.600000190734864],"t":8.366666666666667},"reached_goal":true,"reference_duration":8.362324964420758,"required_clearance":0.02596299149690674,"rms_tracking_error":1.4723408599355277e-06,"sim_time":8.608333333333333,"skin":0.009999999776482582,"steps":1033,"substepped_steps":883,"time_limit":13.362324964420758},"status":"ok","timings":{"plan_ms":178.68348,"render_ms":0.002725,"sim_ms":18.31565,"total_ms":197.09398},"verdict":"pass","world":{"obstacle_vertices":0,"obstacles":0,"robot_radius":0.3605551275463989,"robot_vertices":3}})rec",
    R"rec({"expect":{"checked":false,"failures":[],"met":true},"family":"file","format":"freeway/run@1","id":"1ede768c5c60e032","index":0,"message":"cannot execute: obstacle \"thin-post\" piece 0 cannot be simulated: vertices closer than Box2D's weld distance (0.0025 m)","method":"cso","options":{"margin":0.05},"origin":"tests/fixtures/sweeps/thin-wall.scenario.json","plan":{"alternatives":[],"format":"freeway/plan@1","length":8.0,"margin":0.05,"method":"cso","min_clearance":0.40000000000000013,"motions":["translate"],"scenario":"thin-wall","search":"astar","stats":{"edges":1568,"expanded":2,"nodes":5381,"preprocess_ms":189.324608,"query_ms":193.792483},"status":"found","waypoints":[[1.0,2.0,0.0],[9.0,2.0,0.0]]},"planner":"cso(margin=0.05)","reasons":["error: cannot execute: obstacle \"thin-post\" piece 0 cannot be simulated: vertices closer than Box2D's weld distance (0.0025 m)"],"repeat":0,"scenario":"thin-wall","seed":0,"sim":null,"status":"error","still":"stills/1ede768c5c60e032.png","timings":{"plan_ms":384.161765,"render_ms":1948.591018,"sim_ms":1.449345,"total_ms":2334.289175},"verdict":"fail","world":{"obstacle_vertices":4,"obstacles":1,"robot_radius":0.282842712474619,"robot_vertices":4}})rec",
    R"rec({"expect":{"checked":true,"failures":[],"met":true},"family":"bundled","format":"freeway/run@1","id":"b43165f25b4cc398","index":21,"method":"cso","options":{"margin":0.0},"origin":"scenarios/data/figure1-triangle.json","plan":{"alternatives":[],"format":"freeway/plan@1","length":8.509314681077663,"margin":0.0,"method":"cso","min_clearance":0.0,"motions":["translate","translate","translate"],"scenario":"figure1-triangle","search":"astar","stats":{"edges":3120,"expanded":7,"nodes":16870,"preprocess_ms":71.93480100000002,"query_ms":43.14046899999998},"status":"found","waypoints":[[1.0,3.0,0.0],[3.7,4.2,0.0],[6.3,4.2,0.0],[9.0,3.0,0.0]]},"planner":"cso(margin=0)","reasons":["5 contacts with \"block\", first at t=2.825 s"],"repeat":0,"scenario":"figure1-triangle","seed":1,"sim":{"allowed_tracking_error":0.024037008503093264,"contact_steps":356,"contacts":5,"contacts_by_obstacle":[{"count":5,"first_t":2.825,"name":"block"}],"continuity_bound":0.009999999776482582,"control":"velocity","disturbance":"none","dt":0.008333333333333333,"final_pose":[9.000000953674316,3.0,-1.3759434011676982e-15],"first_contact":{"name":"block","point":[3.9902243614196777,3.9913103580474854],"t":2.825},"goal_angle_error":1.3759434011676982e-15,"goal_position_error":9.5367431640625e-07,"max_step_displacement":0.03731650380311077,"max_tracking_error":0.17903601498469296,"min_clearance":0.014390932027879,"min_clearance_at":{"name":"block","obstacle":[4.0,3.921007829225995],"robot":[3.985609067972121,3.921007829225995],"t":3.275},"reached_goal":true,"reference_duration":8.580177785004004,"required_clearance":0.0,"rms_tracking_error":0.04860792973123315,"sim_time":8.825,"skin":0.009999999776482582,"steps":1059,"substepped_steps":697,"time_limit":13.580177785004004},"status":"ok","still":"stills/b43165f25b4cc398.png","timings":{"plan_ms":117.459959,"render_ms":4545.784696,"sim_ms":14.949538,"total_ms":4678.375548},"verdict":"fail","video":"videos/b43165f25b4cc398.mp4","world":{"obstacle_vertices":4,"obstacles":1,"robot_radius":0.3605551275463989,"robot_vertices":3}})rec",
    R"rec({"expect":{"checked":true,"failures":[],"met":true},"family":"corridor","format":"freeway/run@1","id":"b9cdc956ae80e2b5","index":14,"method":"ep","options":{"objective":"max-clearance"},"origin":"scenarios/data/corridor-passage.json","plan":{"alternatives":[],"format":"freeway/plan@1","length":0.0,"margin":0.05,"message":"the equidistant-path graph does not connect start and goal","method":"ep","min_clearance":null,"motions":[],"scenario":"corridor-passage","search":"astar","stats":{"edges":16,"expanded":10,"nodes":18,"preprocess_ms":13.232692,"query_ms":0.050206},"status":"no_path","waypoints":[]},"planner":"ep(objective=max-clearance)","reasons":["no plan: no_path"],"repeat":0,"scenario":"corridor-passage","seed":1,"sim":null,"status":"ok","still":"stills/b9cdc956ae80e2b5.png","timings":{"plan_ms":14.110698,"render_ms":1851.658579,"sim_ms":null,"total_ms":1865.853337},"verdict":"fail","world":{"obstacle_vertices":8,"obstacles":2,"robot_radius":0.3535533905932738,"robot_vertices":4}})rec",
    R"rec({"expect":{"checked":false,"failures":[],"met":false},"family":"file","format":"freeway/run@1","id":"0b180ff271777aae","index":0,"message":"no result within 0.001 s; the run was stopped","method":"grid","options":{},"origin":"scenarios/data/triangle-field.json","plan":null,"planner":"grid","reasons":["timeout: no result within 0.001 s; the run was stopped"],"repeat":0,"scenario":"triangle-field","seed":0,"sim":null,"status":"timeout","timings":{"plan_ms":null,"render_ms":0.0,"sim_ms":null,"total_ms":88.58165},"verdict":"fail","world":{"obstacle_vertices":45,"obstacles":15,"robot_radius":0.3535533905932738,"robot_vertices":4}})rec",
};

/// `freeway run scenarios/data/open-space.json` as it prints it.
const char* const kRunJson = R"rec({
  "format": "freeway/run@1",
  "plan": {
    "alternatives": [],
    "format": "freeway/plan@1",
    "length": 9.449338601193208,
    "margin": 0.0,
    "method": "cso",
    "min_clearance": 0.3999999999999986,
    "motions": [
      "translate"
    ],
    "scenario": "open-space",
    "search": "astar",
    "stats": {
      "edges": 1932,
      "expanded": 2,
      "nodes": 14144,
      "preprocess_ms": 47.25114200000002,
      "query_ms": 61.17923199999998
    },
    "status": "found",
    "waypoints": [
      [
        1.0,
        2.0,
        0.0
      ],
      [
        7.0,
        9.3,
        0.0
      ]
    ]
  },
  "reasons": [],
  "scenario": "open-space",
  "sim": {
    "allowed_tracking_error": 0.024037008503093264,
    "contact_steps": 0,
    "contacts": 0,
    "contacts_by_obstacle": [],
    "continuity_bound": 0.009999999776482582,
    "control": "velocity",
    "disturbance": "none",
    "dt": 0.008333333333333333,
    "final_pose": [
      7.0,
      9.300000190734863,
      0.0
    ],
    "first_contact": null,
    "goal_angle_error": 0.0,
    "goal_position_error": 1.9073486257070726e-07,
    "max_step_displacement": 0.010016118057298032,
    "max_tracking_error": 3.7285174417526176e-06,
    "min_clearance": 0.399999809265136,
    "min_clearance_at": {
      "name": "wall-north",
      "obstacle": [
        7.0,
        10.0
      ],
      "robot": [
        7.0,
        9.600000190734864
      ],
      "t": 8.366666666666667
    },
    "reached_goal": true,
    "reference_duration": 8.362324964420758,
    "required_clearance": 0.0,
    "rms_tracking_error": 1.4723408599355277e-06,
    "sim_time": 8.608333333333333,
    "skin": 0.009999999776482582,
    "steps": 1033,
    "substepped_steps": 883,
    "time_limit": 13.362324964420758
  },
  "verdict": "pass"
}
)rec";

RunRecord every_field() {
  RunRecord r;
  r.sweep = true;
  r.run.index = 42;
  r.run.id = "0123456789abcdef";
  r.run.scenario = "scenario";
  r.run.family = "family";
  r.run.origin = "generator corridor {} seed 3";
  r.run.planner = "label(x=1)";
  r.run.method = "cso";
  r.run.options = {{"margin", 0.05}, {"geometry", true}, {"search", std::string("dijkstra")}};
  r.run.seed = -3;
  r.run.repeat = 2;
  r.world = {3, 17, 4, 0.25};
  r.status = "error";
  r.message = "a message";
  Plan plan;
  plan.scenario = "scenario";
  plan.method = "cso";
  plan.status = PlanStatus::found;
  plan.length = 2.5;
  plan.waypoints = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}};
  plan.motions = {Motion::translate, Motion::translate};
  plan.min_clearance = 0.125;
  plan.stats.nodes = 7;
  plan.stats.edges = 9;
  r.plan = harness::PlanRecord::of(plan);
  sim::Execution e;
  e.min_clearance = 0.375;
  e.contacts = 2;
  e.reached_goal = true;
  e.max_tracking_error = 0.0625;
  e.verdict = "fail";
  r.sim = harness::SimRecord::of(e);
  r.verdict = "fail";
  r.reasons = {"first reason", "second reason"};
  r.expect = {true, false, {"status no_path, expected found"}};
  r.timings = {1.5, 2.25, 0.5, 4.75};
  r.pictures = {"stills/0123456789abcdef.png", "videos/0123456789abcdef.mp4", std::vector<std::string>{"a problem"}};
  return r;
}

}  // namespace

TEST(RunRecord, EveryFieldIsWrittenAndReadBack) {
  const RunRecord r = every_field();
  const nlohmann::json j = r;
  const RunRecord back = j.get<RunRecord>();
  EXPECT_TRUE(back.sweep);
  EXPECT_EQ(back.run.index, 42u);
  EXPECT_EQ(back.run.id, "0123456789abcdef");
  EXPECT_EQ(back.run.scenario, "scenario");
  EXPECT_EQ(back.run.family, "family");
  EXPECT_EQ(back.run.origin, "generator corridor {} seed 3");
  EXPECT_EQ(back.run.planner, "label(x=1)");
  EXPECT_EQ(back.run.method, "cso");
  EXPECT_EQ(back.run.options, r.run.options);
  EXPECT_EQ(back.run.seed, -3);
  EXPECT_EQ(back.run.repeat, 2);
  EXPECT_EQ(back.world.obstacles, 3u);
  EXPECT_EQ(back.world.obstacle_vertices, 17u);
  EXPECT_EQ(back.world.robot_vertices, 4u);
  EXPECT_EQ(back.world.robot_radius, 0.25);
  EXPECT_EQ(back.status, "error");
  EXPECT_EQ(back.message, "a message");
  ASSERT_TRUE(back.plan);
  EXPECT_EQ(back.plan->document, r.plan->document);
  EXPECT_EQ(back.plan->status, "found");
  EXPECT_TRUE(back.found());
  EXPECT_EQ(back.plan->length, 2.5);
  EXPECT_EQ(back.plan->min_clearance, 0.125);
  EXPECT_EQ(back.plan->waypoints, 3u);
  EXPECT_EQ(back.plan->nodes, 7u);
  EXPECT_EQ(back.plan->edges, 9u);
  ASSERT_TRUE(back.sim);
  EXPECT_EQ(back.sim->document, r.sim->document);
  EXPECT_EQ(back.sim->min_clearance, 0.375);
  EXPECT_EQ(back.sim->contacts, 2u);
  EXPECT_EQ(back.sim->reached_goal, true);
  EXPECT_EQ(back.sim->max_tracking_error, 0.0625);
  EXPECT_EQ(back.verdict, "fail");
  EXPECT_EQ(back.reasons, r.reasons);
  EXPECT_TRUE(back.expect.checked);
  EXPECT_FALSE(back.expect.met);
  EXPECT_EQ(back.expect.failures, r.expect.failures);
  EXPECT_EQ(back.timings.plan_ms, 1.5);
  EXPECT_EQ(back.timings.sim_ms, 2.25);
  EXPECT_EQ(back.timings.render_ms, 0.5);
  EXPECT_EQ(back.timings.total_ms, 4.75);
  EXPECT_EQ(back.pictures.still, "stills/0123456789abcdef.png");
  EXPECT_EQ(back.pictures.video, "videos/0123456789abcdef.mp4");
  EXPECT_EQ(back.pictures.picture_problems, std::vector<std::string>{"a problem"});
  EXPECT_EQ(nlohmann::json(back).dump(), j.dump());

  // Absent values stay absent: no message, pictures or plan; null timings.
  RunRecord bare = r;
  bare.message.reset();
  bare.plan.reset();
  bare.sim.reset();
  bare.timings.plan_ms.reset();
  bare.timings.sim_ms.reset();
  bare.pictures = {};
  const nlohmann::json jb = bare;
  for (const char* key : {"message", "still", "video", "picture_problems"}) EXPECT_FALSE(jb.contains(key)) << key;
  EXPECT_TRUE(jb["plan"].is_null());
  EXPECT_TRUE(jb["sim"].is_null());
  EXPECT_TRUE(jb["timings"]["plan_ms"].is_null());
  const RunRecord bare_back = jb.get<RunRecord>();
  EXPECT_FALSE(bare_back.message || bare_back.plan || bare_back.sim || bare_back.timings.plan_ms ||
               bare_back.timings.sim_ms || bare_back.pictures.still || bare_back.pictures.video ||
               bare_back.pictures.picture_problems);
  EXPECT_EQ(nlohmann::json(bare_back).dump(), jb.dump());

  // `freeway run`'s record has the run's keys only.
  RunRecord run_only = r;
  run_only.sweep = false;
  const nlohmann::json jr = run_only;
  std::set<std::string> keys;
  for (const auto& [k, v] : jr.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"format", "scenario", "plan", "sim", "verdict", "reasons"}));
  EXPECT_EQ(jr["format"], "freeway/run@1");
  EXPECT_FALSE(jr.get<RunRecord>().sweep);
}

TEST(RunRecord, BundledResultsLinesAreWrittenBackByteForByte) {
  std::size_t line_no = 0;
  for (const char* line : kResultsLines) {
    ++line_no;
    const std::optional<RunRecord> r = harness::record_from_line(line, "results.jsonl", line_no);
    ASSERT_TRUE(r) << line_no;
    EXPECT_TRUE(r->sweep);
    EXPECT_EQ(nlohmann::json(*r).dump(), line) << line_no;
  }
  // What the lines hold, read through the fields.
  const RunRecord pass = *harness::record_from_line(kResultsLines[0], "", 1);
  EXPECT_TRUE(pass.passed());
  EXPECT_TRUE(pass.sim && pass.sim->contacts == 0u);
  const RunRecord error = *harness::record_from_line(kResultsLines[1], "", 2);
  EXPECT_EQ(error.status, "error");
  EXPECT_THAT(error.message.value_or(""), HasSubstr("cannot execute"));
  EXPECT_TRUE(error.pictures.still);
  const RunRecord filmed = *harness::record_from_line(kResultsLines[2], "", 3);
  EXPECT_TRUE(filmed.pictures.still && filmed.pictures.video);
  const RunRecord no_path = *harness::record_from_line(kResultsLines[3], "", 4);
  EXPECT_EQ(no_path.plan->status, "no_path");
  EXPECT_FALSE(no_path.sim);
  const RunRecord timeout = *harness::record_from_line(kResultsLines[4], "", 5);
  EXPECT_EQ(timeout.status, "timeout");
  EXPECT_FALSE(timeout.plan || timeout.timings.plan_ms || timeout.timings.sim_ms);
}

TEST(RunRecord, RunCommandRecordIsWrittenBackByteForByte) {
  const RunRecord r = nlohmann::json::parse(kRunJson).get<RunRecord>();
  EXPECT_FALSE(r.sweep);
  EXPECT_EQ(r.run.scenario, "open-space");
  EXPECT_EQ(r.verdict, "pass");
  EXPECT_EQ(nlohmann::json(r).dump(2) + "\n", kRunJson);
}

TEST(RunRecord, BadValueIsNamedByFileLineAndPointer) {
  auto message = [](const std::string& line) -> std::string {
    try {
      harness::record_from_line(line, "dir/results.jsonl", 7);
    } catch (const BadRecord& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(message(R"({"id": "ab", "index": 1, "timings": {"plan_ms": "fast"}})"),
            "dir/results.jsonl:7: /timings/plan_ms: expected number, got string");
  EXPECT_EQ(message(R"({"id": "ab", "index": 1, "reasons": ["x", 2]})"),
            "dir/results.jsonl:7: /reasons/1: expected string, got number");
  EXPECT_EQ(message(R"({"id": "ab", "index": 1, "options": {"a/b": [1]}})"),
            "dir/results.jsonl:7: /options/a~1b: expected boolean, number or string, got array");
  EXPECT_EQ(message(R"({"id": "ab", "index": 1, "plan": 3})"),
            "dir/results.jsonl:7: /plan: expected object or null, got number");
  try {
    harness::record_from_line(R"({"id": "ab", "index": 1, "world": {"obstacles": -1}})", "f", 2);
    ADD_FAILURE() << "no error";
  } catch (const BadRecord& e) {
    EXPECT_EQ(e.pointer(), "/world/obstacles");
  }
  // Not a run record at all: no error, no record.
  EXPECT_FALSE(harness::record_from_line("[1, 2]", "f", 1));
  EXPECT_FALSE(harness::record_from_line(R"({"index": 1})", "f", 1));
  EXPECT_FALSE(harness::record_from_line(R"({"id": "ab", "index": -1})", "f", 1));
  EXPECT_FALSE(harness::record_from_line("{not json", "f", 1));

  // The results reader reports each bad line with its file and line and keeps the rest.
  const std::string dir = fresh_dir("bad-record");
  write_file(dir + "/results.jsonl", std::string(kResultsLines[0]) + "\n" +
                                         R"({"id": "ab", "index": 1, "verdict": 5})" + "\n" + "not json\n" +
                                         kResultsLines[3] + "\n" + R"({"id": "torn)");
  std::ostringstream err;
  const std::vector<RunRecord> records = harness::read_results(dir, err);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(nlohmann::json(records[0]).dump(), kResultsLines[0]);  // index 1
  EXPECT_EQ(nlohmann::json(records[1]).dump(), kResultsLines[3]);  // index 14
  const std::string results = dir + "/results.jsonl";
  EXPECT_THAT(err.str(), HasSubstr(results + ":2: /verdict: expected string, got number; skipped\n"));
  EXPECT_THAT(err.str(), HasSubstr(results + ":3: not a run record; skipped\n"));
  EXPECT_THAT(err.str(), HasSubstr(results + ":5: torn last line (no newline) ignored\n"));
}

TEST(RunRecord, ResumeAfterATornLastLineRunsThatRunAgainAndLosesNone) {
  const std::string reference = fresh_dir("torn-reference");
  ASSERT_EQ(run_sweep(fixture("small.json"), reference, 2), 0);
  const std::string text = read_file(reference + "/results.jsonl");
  ASSERT_EQ(text.back(), '\n');
  const std::size_t last_start = text.rfind('\n', text.size() - 2) + 1;
  const std::string last_line = text.substr(last_start, text.size() - 1 - last_start);
  const std::string torn_id = nlohmann::json::parse(last_line)["id"].get<std::string>();

  // The last line cut in the middle, as a write interrupted by a crash leaves it.
  const std::string dir = fresh_dir("torn-resume");
  write_file(dir + "/results.jsonl", text.substr(0, last_start + last_line.size() / 2));
  fs::copy_file(reference + "/manifest.json", dir + "/manifest.json");
  std::string log;
  ASSERT_EQ(run_sweep(fixture("small.json"), dir, 2, 1, 1, true, &log), 0) << log;
  EXPECT_THAT(log, HasSubstr("dropped a torn last line (" + std::to_string(last_line.size() / 2) + " bytes)"));
  EXPECT_THAT(log, HasSubstr(", 1 run now in "));

  // Every earlier line kept as it was, the torn run appended once more, nothing lost.
  const std::string after = read_file(dir + "/results.jsonl");
  EXPECT_EQ(after.substr(0, last_start), text.substr(0, last_start));
  const std::vector<json> lines = raw_lines(dir);
  ASSERT_EQ(lines.size(), 20u);
  std::map<std::string, int> count;
  for (const json& line : lines) {
    ASSERT_TRUE(line.is_object());
    count[line["id"].get<std::string>()] += 1;
  }
  EXPECT_EQ(count.size(), 20u);
  for (const auto& [id, n] : count) EXPECT_EQ(n, 1) << id;
  EXPECT_EQ(lines.back()["id"], torn_id);
  EXPECT_EQ(by_id(dir), by_id(reference));
}

TEST(RunRecord, MovingObstacleRunsCarryTimeToGoalWaitingAndClosestApproach) {
  RunRecord r = every_field();
  r.world.moving_obstacles = 2;
  sim::Execution e;
  e.verdict = "pass";
  e.waiting_time = 1.5;
  e.time_to_goal = 11.025;
  e.closest_approach = {{"door", 0.3, 4.625}, {"bar", 1.25, 0.5}};
  r.sim = harness::SimRecord::of(e);
  const nlohmann::json j = r;
  EXPECT_EQ(j["world"]["moving_obstacles"], 2);
  EXPECT_EQ(j["sim"]["time_to_goal"], 11.025);
  EXPECT_EQ(j["sim"]["waiting_time"], 1.5);
  EXPECT_EQ(j["sim"]["closest_approach"].dump(),
            R"([{"distance":0.3,"name":"door","t":4.625},{"distance":1.25,"name":"bar","t":0.5}])");
  const RunRecord back = j.get<RunRecord>();
  EXPECT_EQ(back.world.moving_obstacles, 2u);
  ASSERT_TRUE(back.sim);
  EXPECT_EQ(back.sim->time_to_goal, 11.025);
  EXPECT_EQ(back.sim->waiting_time, 1.5);
  EXPECT_EQ(back.sim->closest_approach,
            (std::vector<harness::ApproachRecord>{{"door", 0.3, 4.625}, {"bar", 1.25, 0.5}}));
  EXPECT_EQ(nlohmann::json(back).dump(), j.dump());

  // A run that did not get there: time_to_goal is null, the rest stays.
  e.time_to_goal.reset();
  const nlohmann::json late = harness::SimRecord::of(e).document;
  EXPECT_TRUE(late.contains("time_to_goal") && late["time_to_goal"].is_null());
  EXPECT_FALSE(harness::SimRecord{}.time_to_goal);
  // A run in a static world of an untimed plan has none of the keys, nor the world's count.
  const nlohmann::json plain = every_field();
  for (const char* key : {"time_to_goal", "waiting_time", "closest_approach"}) {
    EXPECT_FALSE(plain["sim"].contains(key)) << key;
  }
  EXPECT_FALSE(plain["world"].contains("moving_obstacles"));
}
