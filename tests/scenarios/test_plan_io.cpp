// Plan JSON: writing, reading back, and strict errors.

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "freeway/scenarios/plan_io.hpp"
#include "support_files.hpp"

namespace freeway::scenarios {
namespace {

using nlohmann::json;
using testing::expect_issue;
using testing::fixture;
using testing::issues_of;

Plan sample_plan() {
  Plan p;
  p.scenario = "narrow-gap";
  p.method = "visibility";
  p.search = "astar";
  p.status = PlanStatus::found;
  p.length = 21.123456789012345;
  p.waypoints = {{1, 1, 0}, {5.5, 4.6, 0}, {5.5, 4.6, 0.7853981633974483}, {19, 9, 1.5708}};
  p.motions = {Motion::translate, Motion::rotate, Motion::translate};
  p.margin = 0.05;
  p.min_clearance = 0.1 + 0.2;  // not exactly representable in decimal
  p.stats = {12.5, 0.75, 40, 210, 17};
  p.alternatives = {{{1, 1, 0}, {19, 9, 0}}, {{1, 1, 0}, {10, 1, 0}, {19, 9, 0}}};
  PlanGeometry g;
  g.cso = {Polygon{{{4.7, -0.3}, {6.3, -0.3}, {6.3, 4.7}, {4.7, 4.7}}}};
  g.roadmap = {{{1, 1}, {4.7, 4.7}}, {{4.7, 4.7}, {6.3, 4.7}}};
  g.ep_graph = {EpEdge{{{0, 5}, {2.5, 5.2}, {5, 5}}, "vertex-edge", 0.4}, EpEdge{{{5, 5}, {9, 5}}, "edge-edge", 0.5}};
  p.geometry = g;
  p.clearance_profile = {{0.0, 0.3}, {2.5, 0.45}, {21.123456789012345, 0.3}};
  return p;
}

Plan sample_grid_plan() {
  Plan p;
  p.scenario = "maze";
  p.method = "grid";
  p.search = "astar";
  p.status = PlanStatus::found;
  p.waypoints = {{0.5, 0.5, 0}, {2.5, 0.5, 0}, {3.5, 1.5, 0}};
  p.motions = {Motion::translate, Motion::translate};
  p.length = 2 + std::sqrt(2.0);
  p.chain_code = "001";
  p.cells = 4;
  return p;
}

void expect_same(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.search, b.search);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.motions, b.motions);
  EXPECT_EQ(a.margin, b.margin);
  EXPECT_EQ(a.min_clearance, b.min_clearance);
  EXPECT_EQ(a.stats.preprocess_ms, b.stats.preprocess_ms);
  EXPECT_EQ(a.stats.query_ms, b.stats.query_ms);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
  EXPECT_EQ(a.stats.edges, b.stats.edges);
  EXPECT_EQ(a.stats.expanded, b.stats.expanded);
  EXPECT_EQ(a.alternatives, b.alternatives);
  EXPECT_EQ(a.clearance_profile, b.clearance_profile);
  EXPECT_EQ(a.chain_code, b.chain_code);
  EXPECT_EQ(a.cells, b.cells);
  ASSERT_EQ(a.geometry.has_value(), b.geometry.has_value());
  if (a.geometry) {
    EXPECT_EQ(a.geometry->cso, b.geometry->cso);
    EXPECT_EQ(a.geometry->roadmap, b.geometry->roadmap);
    ASSERT_EQ(a.geometry->ep_graph.size(), b.geometry->ep_graph.size());
    for (std::size_t i = 0; i < a.geometry->ep_graph.size(); ++i) {
      EXPECT_EQ(a.geometry->ep_graph[i].points, b.geometry->ep_graph[i].points);
      EXPECT_EQ(a.geometry->ep_graph[i].type, b.geometry->ep_graph[i].type);
      EXPECT_EQ(a.geometry->ep_graph[i].min_clearance, b.geometry->ep_graph[i].min_clearance);
    }
  }
}

TEST(PlanIo, WritesTheDocumentedKeys) {
  const json j = plan_to_json(sample_plan());
  EXPECT_EQ(j["format"], "freeway/plan@1");
  EXPECT_EQ(j["scenario"], "narrow-gap");
  EXPECT_EQ(j["method"], "visibility");
  EXPECT_EQ(j["search"], "astar");
  EXPECT_EQ(j["status"], "found");
  EXPECT_FALSE(j.contains("message"));  // only when non-empty
  EXPECT_EQ(j["waypoints"].size(), 4u);
  EXPECT_EQ(j["waypoints"][1], json::array({5.5, 4.6, 0.0}));
  EXPECT_EQ(j["motions"], json::array({"translate", "rotate", "translate"}));
  EXPECT_EQ(j["margin"], 0.05);
  EXPECT_EQ(j["stats"]["nodes"], 40);
  EXPECT_EQ(j["stats"]["query_ms"], 0.75);
  EXPECT_EQ(j["alternatives"].size(), 2u);
  EXPECT_EQ(j["geometry"]["cso"][0].size(), 4u);
  EXPECT_EQ(j["geometry"]["roadmap"][0], json::parse("[[1.0, 1.0], [4.7, 4.7]]"));
  EXPECT_EQ(j["geometry"]["ep_graph"][0]["type"], "vertex-edge");
  EXPECT_EQ(j["geometry"]["ep_graph"][1]["points"], json::parse("[[5.0, 5.0], [9.0, 5.0]]"));
  EXPECT_EQ(j["clearance_profile"][1], json::array({2.5, 0.45}));
  EXPECT_FALSE(j.contains("chain_code"));
  EXPECT_FALSE(j.contains("cells"));
}

TEST(PlanIo, GridPlanKeys) {
  const Plan p = sample_grid_plan();
  const json j = plan_to_json(p);
  EXPECT_EQ(j["chain_code"], "001");
  EXPECT_EQ(j["cells"], 4);
  EXPECT_FALSE(j.contains("clearance_profile"));
  EXPECT_FALSE(j.contains("geometry"));
  expect_same(plan_from_json(j, "plan.json"), p);
}

TEST(PlanIo, NotFoundPlan) {
  Plan p;
  p.scenario = "walled-in";
  p.method = "visibility";
  p.status = PlanStatus::no_path;
  p.message = "the goal is enclosed";
  const json j = plan_to_json(p);
  EXPECT_EQ(j["status"], "no_path");
  EXPECT_EQ(j["message"], "the goal is enclosed");
  EXPECT_TRUE(j["min_clearance"].is_null());
  EXPECT_FALSE(j.contains("geometry"));
  EXPECT_FALSE(j.contains("clearance_profile"));
  EXPECT_TRUE(j["waypoints"].is_array());
  expect_same(plan_from_json(j, "plan.json"), p);
}

TEST(PlanIo, RoundTripInMemory) {
  const Plan p = sample_plan();
  expect_same(plan_from_json(plan_to_json(p), "plan.json"), p);
}

TEST(PlanIo, RoundTripThroughText) {
  const Plan p = sample_plan();
  const std::string text = plan_to_json(p).dump(2);
  expect_same(plan_from_json(parse_json(text, "plan.json"), "plan.json"), p);
}

TEST(PlanIo, LoadPlanFileWithoutMotions) {
  const Plan p = load_plan(fixture("good/plan.json"));
  EXPECT_EQ(p.status, PlanStatus::found);
  EXPECT_EQ(p.scenario, "full-example");
  ASSERT_EQ(p.waypoints.size(), 4u);
  EXPECT_EQ(p.waypoints[3], (Pose{3, 1, 0}));  // [x, y] means theta = 0
  EXPECT_EQ(p.motions, std::vector<Motion>(3, Motion::translate));
  EXPECT_EQ(p.min_clearance, 0.25);
  EXPECT_EQ(p.stats.edges, 30u);
  ASSERT_EQ(p.alternatives.size(), 1u);
  EXPECT_EQ(p.alternatives[0].size(), 3u);
  EXPECT_FALSE(p.geometry.has_value());
}

TEST(PlanIo, StrictErrors) {
  const std::string path = fixture("bad/plan-bad.json");
  const auto issues = issues_of([&] { load_plan(path); });
  expect_issue(issues, "/status", "invalid value \"fund\"; expected one of \"found\"");
  expect_issue(issues, "/status", "did you mean \"found\"?");
  expect_issue(issues, "/length", "must be >= 0, got -3");
  expect_issue(issues, "/waypoints/1/1", "expected a number, got string");
  expect_issue(issues, "/motions/1",
               "invalid value \"slide\"; expected one of \"translate\", \"rotate\", \"translate-rotate\"");
  expect_issue(issues, "/stats/nodes", "expected a non-negative integer, got 3.5");
  expect_issue(issues, "/extra", "unknown key \"extra\"");
  EXPECT_EQ(issues.size(), 6u) << testing::dump(issues);
  for (const auto& i : issues) EXPECT_EQ(i.file, path);
}

TEST(PlanIo, MissingAndMismatched) {
  const auto issues = issues_of([] {
    plan_from_json(json::parse(R"({"waypoints": [[0, 0], [1, 1]], "motions": ["translate", "rotate"],
                                    "stats": {"node": 1}, "geometry": {"cso": [[[0, 0], [1]]]}})"),
                   "p.json");
  });
  expect_issue(issues, "", "missing required key \"format\"");
  expect_issue(issues, "", "missing required key \"status\"");
  expect_issue(issues, "/motions", "expected 1 motions (one per step between the 2 waypoints), got 2");
  expect_issue(issues, "/stats/node", "unknown key \"node\"; did you mean \"nodes\"?");
  expect_issue(issues, "/geometry/cso/0/1", "expected a point [x, y], got an array of 1 element");
  EXPECT_EQ(issues.size(), 5u) << testing::dump(issues);
}

TEST(PlanIo, PlannerSpecificKeysAreChecked) {
  const auto issues = issues_of([] {
    plan_from_json(json::parse(R"({"format": "freeway/plan@1", "status": "no_path", "chain_code": "0128",
                                    "cells": -1, "clearance_profile": [[0, 1], [-1, 2], [3]],
                                    "geometry": {"ep_graph": [{"points": [[0, 0]], "type": "arc", "clearance": 1},
                                                              {"type": "edge-edge"}]}})"),
                   "p.json");
  });
  expect_issue(issues, "/chain_code", "a chain code holds only the digits 0-7, got \"8\" at index 3");
  expect_issue(issues, "/cells", "must be >= 0, got -1");
  expect_issue(issues, "/clearance_profile/1/0", "must be >= 0, got -1");
  expect_issue(issues, "/clearance_profile/2", "expected a pair [s, clearance], got an array of 1 element");
  expect_issue(issues, "/geometry/ep_graph/0/type", "invalid value \"arc\"");
  expect_issue(issues, "/geometry/ep_graph/0/clearance",
               "unknown key \"clearance\"; known keys: \"points\", \"type\", \"min_clearance\"");
  expect_issue(issues, "/geometry/ep_graph/1", "missing required key \"points\"");
  EXPECT_EQ(issues.size(), 7u) << testing::dump(issues);
}

TEST(PlanIo, FoundPlanNeedsWaypoints) {
  const auto issues = issues_of([] {
    plan_from_json(json::parse(R"({"format": "freeway/plan@1", "status": "found", "waypoints": []})"), "p.json");
  });
  ASSERT_EQ(issues.size(), 1u) << testing::dump(issues);
  expect_issue(issues, "/waypoints", "a found plan needs at least one waypoint");
}

TEST(PlanIo, WrongFormatAndNonFinite) {
  const auto issues = issues_of([] {
    plan_from_json(parse_json(R"({"format": "freeway/scenario@1", "status": "no_path", "margin": 1e999})", "p.json"),
                   "p.json");
  });
  expect_issue(issues, "/format", "unsupported format \"freeway/scenario@1\"; expected \"freeway/plan@1\"");
  expect_issue(issues, "/margin", "number is not finite");
  EXPECT_EQ(issues.size(), 2u) << testing::dump(issues);
}

TEST(PlanIo, UnreadablePlanFile) {
  const auto issues = issues_of([] { load_plan(fixture("bad/no-such-plan.json")); });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].message, "cannot read file: No such file or directory");
}

}  // namespace
}  // namespace freeway::scenarios
