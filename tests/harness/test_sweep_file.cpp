// Sweep files: strict reading with file, JSON pointer and reason; the run list.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "freeway/harness/sweep.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/sweep.hpp"
#include "support_sweep.hpp"

namespace {

using namespace freeway;
using namespace sweep_test;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::HasSubstr;

/// The issues of loading `text` (written beside the fixtures, so that relative scenario
/// paths resolve) as "pointer: message" lines.
std::vector<std::string> issues_of(const std::string& text) {
  const std::string dir = fresh_dir("file");
  const std::string path = dir + "/bad.json";
  // Paths in the texts are relative to the bundled scenarios' folder.
  std::string body = text;
  for (std::size_t p = body.find("@DATA@"); p != std::string::npos; p = body.find("@DATA@")) {
    body.replace(p, 6, FREEWAY_SCENARIO_DIR);
  }
  write_file(path, body);
  std::vector<std::string> out;
  try {
    harness::load_sweep(path);
  } catch (const scenarios::InputError& e) {
    for (const auto& issue : e.issues()) {
      EXPECT_TRUE(issue.file == path || issue.file.find(FREEWAY_SCENARIO_DIR) == 0) << issue.file;
      out.push_back(issue.pointer + ": " + issue.message);
    }
  }
  return out;
}

std::string sweep_with(const std::string& planners, const std::string& extra = "") {
  return R"({"format": "freeway/sweep@1", "scenarios": ["@DATA@/open-space.json"], "planners": )" + planners +
         (extra.empty() ? "" : ", " + extra) + "}";
}

}  // namespace

TEST(SweepFile, UnknownPlannerMethodSuggestsTheNearestRegisteredOne) {
  EXPECT_THAT(issues_of(sweep_with(R"([{"method": "cso", "margin": 0.05}, {"method": "csoo"}])")),
              Contains(AllOf(HasSubstr("/planners/1/method: unknown method \"csoo\"; did you mean \"cso\"?"),
                             HasSubstr("(registered: cso"))));
}

TEST(SweepFile, UnknownAndBadPlannerOptionsNameTheirPointer) {
  const auto issues =
      issues_of(sweep_with(R"([{"method": "cso", "margn": 0.05, "search": "astr"}, {"method": "cso", "margin": -1}])"));
  EXPECT_THAT(
      issues,
      Contains(HasSubstr("/planners/0/margn: unknown option \"margn\" for method \"cso\"; did you mean \"margin\"?")));
  EXPECT_THAT(issues, Contains(HasSubstr("/planners/0/search: ")));
  EXPECT_THAT(issues, Contains(AllOf(HasSubstr("/planners/0/search: "), HasSubstr("did you mean \"astar\"?"))));
  EXPECT_THAT(issues, Contains(HasSubstr("/planners/1/margin: ")));
}

TEST(SweepFile, PlannerEntriesNeedAMethodAndUniqueLabels) {
  auto issues = issues_of(sweep_with(R"([{"margin": 0.05}, {"method": "cso", "search": [1]}])"));
  EXPECT_THAT(issues, Contains("/planners/0: missing required key \"method\""));
  EXPECT_THAT(issues, Contains("/planners/1/search: expected a number, string or boolean, got an array of 1 element"));
  issues = issues_of(sweep_with(R"([{"method": "cso", "margin": 0.05}, {"method": "cso", "margin": 0.05}])"));
  EXPECT_THAT(
      issues,
      Contains(HasSubstr("/planners/1: planner label \"cso(margin=0.05)\" is used twice (first at /planners/0)")));
  EXPECT_THAT(issues_of(sweep_with("[]")), Contains("/planners: a sweep needs at least one planner"));
}

TEST(SweepFile, BadGeneratorEntries) {
  const auto issues = issues_of(R"({"format": "freeway/sweep@1", "planners": [{"method": "cso"}], "generators": [
      {"generator": "feild"},
      {"generator": "field", "params": {"sizemax": 1, "obstacles": [5, -1, 2.5], "robot": "octogon"}},
      {"generator": "field", "params": {"size_min": [0.5, 2], "size_max": 1}},
      {"generator": "movingai", "count": 0},
      {"generator": "corridor", "params": {"width": []}, "seed": -2}
  ]})");
  EXPECT_THAT(issues, Contains("/generators/0/generator: unknown generator \"feild\"; did you mean \"field\"?"));
  EXPECT_THAT(issues,
              Contains("/generators/1/params/sizemax: unknown parameter \"sizemax\"; did you mean \"size_max\"?"));
  EXPECT_THAT(issues, Contains("/generators/1/params/obstacles/1: must be >= 0, got -1"));
  EXPECT_THAT(issues, Contains("/generators/1/params/obstacles/2: expected an integer, got 2.5"));
  EXPECT_THAT(issues, Contains(HasSubstr("/generators/1/params/robot: invalid value \"octogon\"; expected one of")));
  EXPECT_THAT(issues,
              Contains(HasSubstr("/generators/2/params/size_min: size_min 2 must be <= size_max 1 (combination")));
  EXPECT_THAT(issues, Contains("/generators/3/count: must be >= 1, got 0"));
  EXPECT_THAT(issues, Contains("/generators/3/params: missing required parameter \"map\" of generator \"movingai\""));
  EXPECT_THAT(issues, Contains(HasSubstr("/generators/4/params/width: an empty array gives no combination")));
  EXPECT_THAT(issues, Contains("/generators/4/seed: must be >= 0, got -2"));
}

TEST(SweepFile, TopLevelKeysTypesAndOptionBlocks) {
  const auto issues = issues_of(R"({"format": "freeway/sweep@2", "scenarios": ["@DATA@/open-space.json"],
      "planer": [], "planners": [{"method": "cso"}], "seeds": [1, 2, 1, -1], "repeats": 0,
      "sim": {"dt": 0, "max_sped": 1}, "video": "failure", "output": {"width": 8, "colour": true},
      "timeout": 0, "video_sample": 2})");
  EXPECT_THAT(issues, Contains("/format: unsupported format \"freeway/sweep@2\"; expected \"freeway/sweep@1\""));
  EXPECT_THAT(issues, Contains("/planer: unknown key \"planer\"; did you mean \"planners\"?"));
  EXPECT_THAT(issues, Contains("/seeds/2: seed 1 is listed twice (first at /seeds/0)"));
  EXPECT_THAT(issues, Contains("/seeds/3: must be >= 0, got -1"));
  EXPECT_THAT(issues, Contains("/repeats: must be >= 1, got 0"));
  EXPECT_THAT(issues, Contains("/sim/dt: must be > 0, got 0"));
  EXPECT_THAT(issues, Contains("/sim/max_sped: unknown key \"max_sped\"; did you mean \"max_speed\"?"));
  EXPECT_THAT(issues, Contains(HasSubstr("/video: invalid value \"failure\"; expected one of \"none\", \"failures\", "
                                         "\"all\"; did you mean \"failures\"?")));
  EXPECT_THAT(issues, Contains("/output/width: must be >= 16, got 8"));
  EXPECT_THAT(issues, Contains(HasSubstr("/output/colour: unknown key \"colour\"")));
  EXPECT_THAT(issues, Contains("/timeout: must be > 0, got 0"));
  EXPECT_THAT(issues, Contains("/video_sample: must be between 0 and 1, got 2"));
}

TEST(SweepFile, ImageSizesHaveAnUpperBound) {
  // Found by fuzz_sweep: a width beyond int was converted before it was checked.
  const auto issues = issues_of(R"({"format": "freeway/sweep@1", "scenarios": ["@DATA@/open-space.json"],
      "planners": [{"method": "cso"}], "output": {"width": 99999999999320, "height": 16385}})");
  EXPECT_THAT(issues, Contains(HasSubstr("/output/width: must be <= 16384, got ")));
  EXPECT_THAT(issues, Contains("/output/height: must be <= 16384, got 16385"));
}

TEST(SweepFile, ScenarioListProblems) {
  const auto issues = issues_of(R"({"format": "freeway/sweep@1", "planners": [{"method": "cso"}],
      "scenarios": ["@DATA@/no-such-*.json", "@DATA@/missing.json", {"file": "x"}, 3,
                    "@DATA@/open-space.json", "@DATA@/open-space.json"]})");
  EXPECT_THAT(issues, Contains(HasSubstr("/scenarios/0: pattern \"")));
  EXPECT_THAT(issues, Contains(HasSubstr("matches no file")));
  EXPECT_THAT(issues, Contains(HasSubstr("/scenarios/1: cannot read file: No such file or directory")));
  EXPECT_THAT(issues, Contains("/scenarios/2/file: unknown key \"file\"; did you mean \"files\"?"));
  EXPECT_THAT(issues, Contains("/scenarios/2: missing required key \"files\""));
  EXPECT_THAT(issues, Contains(HasSubstr("/scenarios/3: expected a file path or glob")));
  EXPECT_THAT(issues_of(R"({"format": "freeway/sweep@1", "planners": [{"method": "cso"}]})"),
              Contains(": a sweep needs \"scenarios\" or \"generators\" (or both)"));
}

TEST(SweepFile, ProblemsInsideAScenarioFileNameThatFile) {
  const std::string dir = fresh_dir("inner");
  write_file(dir + "/broken.json", R"({"format": "freeway/scenario@1", "name": "b", "bounds": [0, 0, 1, 1],
      "start": [0, 0], "goal": [2, 2]})");
  write_file(dir + "/sweep.json",
             R"({"format": "freeway/sweep@1", "scenarios": ["broken.json"], "planners": [{"method": "cso"}]})");
  try {
    harness::load_sweep(dir + "/sweep.json");
    FAIL() << "no error";
  } catch (const scenarios::InputError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].file, dir + "/broken.json");
    EXPECT_EQ(e.issues()[0].pointer, "/goal");
    EXPECT_THAT(e.issues()[0].message, HasSubstr("outside the bounds"));
  }
}

TEST(SweepFile, DuplicateScenarioNamesAreRejected) {
  const std::string dir = fresh_dir("dupe");
  const std::string open = read_file(scenario_file("open-space"));
  write_file(dir + "/a.json", open);
  write_file(dir + "/b.json", open);
  write_file(dir + "/sweep.json",
             R"({"format": "freeway/sweep@1", "scenarios": ["*.json"], "planners": [{"method": "cso"}]})");
  // sweep.json matches its own glob and is no scenario: the loader says so, and the two
  // copies of open-space clash by name.
  try {
    harness::load_sweep(dir + "/sweep.json");
    FAIL() << "no error";
  } catch (const scenarios::InputError& e) {
    std::vector<std::string> messages;
    for (const auto& i : e.issues()) messages.push_back(i.message);
    EXPECT_THAT(messages, Contains(HasSubstr("scenario name \"open-space\" is used twice")));
  }
}

TEST(SweepFile, RunListOrderIdsAndLabels) {
  const harness::Sweep sw = harness::load_sweep(fixture("small.json"));
  ASSERT_EQ(sw.spec.scenarios.size(), 5u);
  EXPECT_EQ(sw.spec.scenarios[0].scenario.name, "open-space");
  EXPECT_EQ(sw.spec.scenarios[0].family, "file");
  EXPECT_EQ(sw.spec.scenarios[1].family, "bundled");
  EXPECT_EQ(sw.spec.scenarios[3].scenario.name, "corridor-height4-length8-width0.6-s1");
  EXPECT_EQ(sw.spec.scenarios[3].family, "corridor");
  ASSERT_EQ(sw.spec.planners.size(), 2u);
  EXPECT_EQ(sw.spec.planners[0].label, "cso(margin=0.05)");
  EXPECT_EQ(sw.spec.planners[1].label, "cso-dijkstra");
  EXPECT_EQ(sw.spec.seeds, (std::vector<std::int64_t>{7, 8}));
  ASSERT_EQ(sw.runs.size(), 5u * 2u * 2u);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < sw.runs.size(); ++i) {
    EXPECT_EQ(sw.runs[i].index, i);
    EXPECT_EQ(sw.runs[i].id.size(), 16u);
    ids.insert(sw.runs[i].id);
  }
  EXPECT_EQ(ids.size(), sw.runs.size());
  // scenario-major, then planner, then seed
  EXPECT_EQ(sw.runs[1].seed, 8);
  EXPECT_EQ(sw.runs[2].planner, 1u);
  EXPECT_EQ(sw.runs[4].scenario, 1u);
  // Ids depend on content, not on the reading.
  const harness::Sweep again = harness::load_sweep(fixture("small.json"));
  for (std::size_t i = 0; i < sw.runs.size(); ++i) EXPECT_EQ(again.runs[i].id, sw.runs[i].id);
}

TEST(SweepFile, GridParametersExpandAsACartesianProduct) {
  const auto combos =
      scenarios::expand_grid(nlohmann::json::parse(R"({"a": [1, 2], "b": "x", "c": [true, false, true]})"));
  ASSERT_EQ(combos.size(), 6u);
  EXPECT_EQ(std::get<double>(combos[0].at("a")), 1.0);
  EXPECT_EQ(std::get<bool>(combos[1].at("c")), false);
  EXPECT_EQ(std::get<double>(combos[3].at("a")), 2.0);
  EXPECT_EQ(std::get<std::string>(combos[5].at("b")), "x");
}

TEST(SweepFile, BundledSweepsLoad) {
  const fs::path dir = fs::path(FREEWAY_SCENARIO_DIR).parent_path() / "sweeps";
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "sweep.schema.json") continue;
    SCOPED_TRACE(entry.path().string());
    try {
      const harness::Sweep sw = harness::load_sweep(entry.path().string());
      EXPECT_FALSE(sw.runs.empty());
      ++loaded;
    } catch (const scenarios::InputError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GE(loaded, 1);
}

TEST(SweepFile, TheMapSweepIsTenQueriesOfEachMapByThreePlanners) {
  const fs::path maps = fs::path(FREEWAY_SCENARIO_DIR).parent_path() / "sweeps" / "maps.json";
  ASSERT_TRUE(fs::exists(fs::path(FREEWAY_SCENARIO_DIR) / "../../../shared/data/movingai/AR0011SR.map"))
      << "maps.json reads the MovingAI maps from ../shared/data/movingai beside the checkout";
  const harness::Sweep sw = harness::load_sweep(maps.string());
  EXPECT_EQ(sw.runs.size(), 90u);
  std::map<std::string, int> per_family;
  for (const auto& s : sw.spec.scenarios) ++per_family[s.family];
  EXPECT_EQ(per_family, (std::map<std::string, int>{{"16room_000", 10}, {"AR0011SR", 10}, {"arena", 10}}));
  std::set<std::string> methods;
  for (const auto& p : sw.spec.planners) methods.insert(p.method);
  EXPECT_EQ(methods, (std::set<std::string>{"cso", "ep", "grid"}));
}

TEST(SweepFile, DemoSweepCoversSixFamiliesAndThreePlanners) {
  const harness::Sweep sw =
      harness::load_sweep((fs::path(FREEWAY_SCENARIO_DIR).parent_path() / "sweeps" / "demo.json").string());
  std::set<std::string> families, methods;
  for (const auto& s : sw.spec.scenarios) families.insert(s.family);
  for (const auto& p : sw.spec.planners) methods.insert(p.method);
  EXPECT_GE(families.size(), 6u);
  EXPECT_TRUE(methods.count("cso") && methods.count("ep") && methods.count("grid"));
}

TEST(SweepFile, SchemaKnowsEveryTopLevelKey) {
  const fs::path schema = fs::path(FREEWAY_SCENARIO_DIR).parent_path() / "sweeps" / "sweep.schema.json";
  const auto j = nlohmann::json::parse(read_file(schema.string()));
  std::set<std::string> keys;
  for (const auto& [k, v] : j.at("properties").items()) keys.insert(k);
  EXPECT_EQ(keys,
            (std::set<std::string>{"format", "name", "description", "scenarios", "generators", "planners", "seeds",
                                   "repeats", "sim", "video", "video_sample", "stills", "output", "timeout"}));
  EXPECT_EQ(j.value("additionalProperties", true), false);
}

TEST(SweepFile, SchemaDeclaresEveryGeneratorParameter) {
  const fs::path schema = fs::path(FREEWAY_SCENARIO_DIR).parent_path() / "sweeps" / "sweep.schema.json";
  const auto j = nlohmann::json::parse(read_file(schema.string()));
  for (const auto& g : scenarios::generators()) {
    SCOPED_TRACE(g.name);
    const auto& def = j.at("$defs").at("params_" + g.name);
    std::set<std::string> in_schema, declared;
    for (const auto& [k, v] : def.at("properties").items()) in_schema.insert(k);
    for (const auto& p : g.params) declared.insert(p.name);
    EXPECT_EQ(in_schema, declared);
    for (const auto& p : g.params) {
      const auto& one = def["properties"][p.name]["anyOf"][0];
      if (p.kind == scenarios::GeneratorParam::Kind::number || p.kind == scenarios::GeneratorParam::Kind::integer) {
        EXPECT_EQ(one.at("minimum").get<double>(), p.min) << p.name;
        EXPECT_EQ(one.at("maximum").get<double>(), p.max) << p.name;
        EXPECT_EQ(one.at("default").get<double>(), std::get<double>(p.default_value)) << p.name;
      }
    }
  }
}
