#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/grid/grid.hpp"
#include "freeway/scenarios/load.hpp"

using namespace freeway;
using namespace freeway::planner;

namespace {

Scenario make_scenario(Box bounds, Pose start, Pose goal, std::vector<Polygon> obstacles, Polygon robot = {}) {
  Scenario s;
  s.name = "test";
  s.bounds = bounds;
  s.start = start;
  s.goal = goal;
  s.robot.polygon = std::move(robot);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    Obstacle o;
    o.name = std::to_string(i);
    o.name.insert(0, 1, 'o');
    o.polygon = std::move(obstacles[i]);
    s.obstacles.push_back(std::move(o));
  }
  finalize(s);
  return s;
}

/// Every sampled position along the plan is free for the robot (not strictly inside
/// the C-obstacle region; touching allowed).
void expect_collision_free(const Scenario& s, const Plan& p, double margin) {
  const CObstacleRegion region = c_obstacle_region(s, s.start.theta, margin);
  for (std::size_t i = 0; i + 1 < p.waypoints.size(); ++i) {
    const Vec2 a = p.waypoints[i].position(), b = p.waypoints[i + 1].position();
    const int n = 1 + static_cast<int>(distance(a, b) / 0.01);
    for (int k = 0; k <= n; ++k) {
      const Vec2 q = a + (b - a) * (double(k) / n);
      ASSERT_NE(region.locate(q), PointLocation::inside)
          << s.name << ": segment " << i << " at (" << q.x << ", " << q.y << ")";
    }
  }
}

void expect_well_formed(const Scenario& s, const GridPlanResult& r) {
  const Plan& p = r.plan;
  ASSERT_TRUE(p.found()) << p.message;
  ASSERT_GE(p.waypoints.size(), 2u);
  EXPECT_EQ(p.waypoints.front(), s.start);
  EXPECT_EQ(p.waypoints.back().position(), s.goal.position());
  for (const Pose& w : p.waypoints) EXPECT_EQ(w.theta, s.start.theta);
  ASSERT_EQ(p.motions.size(), p.waypoints.size() - 1);
  for (Motion m : p.motions) EXPECT_EQ(m, Motion::translate);
  EXPECT_DOUBLE_EQ(p.length, path_length(p.waypoints));
  EXPECT_GE(p.length, distance(s.start.position(), s.goal.position()) - 1e-12);
  EXPECT_EQ(p.method, "grid");
  // The cell path: ends at the start and goal cells, chain code consistent.
  ASSERT_FALSE(r.path.cells.empty());
  EXPECT_TRUE(r.grid.cell_box(r.path.cells.front().first, r.path.cells.front().second).contains(s.start.position()));
  EXPECT_TRUE(r.grid.cell_box(r.path.cells.back().first, r.path.cells.back().second).contains(s.goal.position()));
  EXPECT_EQ(r.path.chain_code.size() + 1, r.path.cells.size());
  EXPECT_DOUBLE_EQ(r.path.length, chain_length(r.path.chain_code, r.grid.cell()));
  // Waypoints between the ends are cell centres of the path where the direction turns.
  std::size_t turns = 0;
  for (std::size_t i = 1; i + 1 < r.path.cells.size(); ++i)
    if (r.path.chain_code[i - 1] != r.path.chain_code[i]) ++turns;
  EXPECT_LE(p.waypoints.size(), turns + 4);
}

}  // namespace

TEST(GridPlanner, OpenSpaceStraightLine) {
  Scenario s = make_scenario({{0, 0}, {10, 10}}, {1.05, 5.05, 0.3}, {8.95, 5.05, 0.0}, {});
  GridPlanOptions o;
  o.resolution = 0.1;
  GridPlanResult r = plan_grid(s, o);
  expect_well_formed(s, r);
  EXPECT_EQ(r.path.chain_code, std::string(79, '0'));
  EXPECT_NEAR(r.plan.length, 7.9, 1e-9);
  EXPECT_LE(r.plan.waypoints.size(), 4u);  // start, first centre, last centre, goal
  EXPECT_EQ(r.grid.width(), 100);
  EXPECT_EQ(r.grid.height(), 100);
  EXPECT_EQ(r.plan.search, "astar");
  EXPECT_GT(r.plan.stats.nodes, 0u);
  EXPECT_GT(r.plan.stats.edges, 0u);
  EXPECT_GT(r.plan.stats.expanded, 0u);
}

TEST(GridPlanner, WallWithGapPointRobot) {
  // A wall at x in [4, 5] with a gap y in [4.5, 5.5].
  Scenario s =
      make_scenario({{0, 0}, {10, 10}}, {1, 1, 0}, {9, 9, 0}, {rectangle(4, 0, 1, 4.5), rectangle(4, 5.5, 1, 4.5)});
  for (SearchAlgorithm a :
       {SearchAlgorithm::astar, SearchAlgorithm::dijkstra, SearchAlgorithm::bfs, SearchAlgorithm::best_first}) {
    GridPlanOptions o;
    o.resolution = 0.25;
    o.search = a;
    GridPlanResult r = plan_grid(s, o);
    expect_well_formed(s, r);
    expect_collision_free(s, r.plan, 0.0);
    if (a == SearchAlgorithm::astar || a == SearchAlgorithm::dijkstra) {
      EXPECT_LT(r.plan.length, 13.0);
    }
  }
  GridPlanOptions a, d;
  a.resolution = d.resolution = 0.25;
  d.search = SearchAlgorithm::dijkstra;
  EXPECT_NEAR(plan_grid(s, a).path.length, plan_grid(s, d).path.length, 1e-9);
}

TEST(GridPlanner, PolygonRobotWithMarginStaysClear) {
  const Polygon robot{{{-0.3, -0.2}, {0.3, -0.2}, {0.0, 0.3}}};
  Scenario s = make_scenario({{0, 0}, {20, 10}}, {1, 1, 0}, {19, 9, 0},
                             {rectangle(5, 0, 1, 4.4), rectangle(5, 5.6, 1, 4.4), rectangle(12, 3, 2, 2)}, robot);
  GridPlanOptions o;
  o.margin = 0.05;
  GridPlanResult r = plan_grid(s, o);
  expect_well_formed(s, r);
  expect_collision_free(s, r.plan, 0.05);
  EXPECT_DOUBLE_EQ(r.grid.cell(), default_resolution(s, c_obstacle_pieces(s, 0.0, 0.05)));
  EXPECT_DOUBLE_EQ(r.plan.margin, 0.05);
}

TEST(GridPlanner, InvalidStartAndGoal) {
  Scenario s = make_scenario({{0, 0}, {10, 10}}, {4.5, 5, 0}, {9, 9, 0}, {rectangle(4, 4, 2, 2)});
  GridPlanOptions o;
  o.resolution = 0.5;
  GridPlanResult r = plan_grid(s, o);
  EXPECT_EQ(r.plan.status, PlanStatus::invalid_start);
  EXPECT_NE(r.plan.message.find("start"), std::string::npos);
  std::swap(s.start, s.goal);
  r = plan_grid(s, o);
  EXPECT_EQ(r.plan.status, PlanStatus::invalid_goal);
  EXPECT_NE(r.plan.message.find("goal"), std::string::npos);
  // Outside the bounds.
  s.goal = {11, 5, 0};
  EXPECT_EQ(plan_grid(s, o).plan.status, PlanStatus::invalid_goal);
  s.goal = {1, 1, 0};
  s.start = {-1, 5, 0};
  EXPECT_EQ(plan_grid(s, o).plan.status, PlanStatus::invalid_start);
}

TEST(GridPlanner, TouchingAnObstacleIsAllowed) {
  // The start lies on the obstacle's side, which is also a grid line: the free cell on
  // the left is used.
  Scenario s = make_scenario({{0, 0}, {10, 10}}, {4, 5, 0}, {1, 1, 0}, {rectangle(4, 4, 2, 2)});
  GridPlanOptions o;
  o.resolution = 0.5;
  GridPlanResult r = plan_grid(s, o);
  expect_well_formed(s, r);
  EXPECT_EQ(r.path.cells.front(), (std::pair<int, int>{7, 10}));
}

TEST(GridPlanner, WalledInGoalIsNoPath) {
  Scenario s = make_scenario(
      {{0, 0}, {10, 10}}, {1, 1, 0}, {7.5, 7.5, 0},
      {rectangle(6, 6, 3, 0.2), rectangle(6, 8.8, 3, 0.2), rectangle(6, 6, 0.2, 3), rectangle(8.8, 6, 0.2, 3)});
  GridPlanResult r = plan_grid(s, GridPlanOptions{});
  EXPECT_EQ(r.plan.status, PlanStatus::no_path);
  EXPECT_TRUE(r.path.cells.empty());
  EXPECT_TRUE(r.plan.waypoints.empty());
  EXPECT_GT(r.plan.stats.expanded, 0u);
}

TEST(GridPlanner, StartAndGoalInOneCell) {
  Scenario s = make_scenario({{0, 0}, {10, 10}}, {1.1, 1.1, 0}, {1.2, 1.3, 0}, {});
  GridPlanOptions o;
  o.resolution = 1.0;
  GridPlanResult r = plan_grid(s, o);
  expect_well_formed(s, r);
  EXPECT_EQ(r.path.cells.size(), 1u);
  EXPECT_EQ(r.path.chain_code, "");
  EXPECT_EQ(r.plan.waypoints.size(), 2u);  // straight from start to goal
  EXPECT_DOUBLE_EQ(r.plan.length, std::hypot(0.1, 0.2));
  // Start == goal: two equal waypoints, length 0.
  s.goal = s.start;
  r = plan_grid(s, o);
  ASSERT_TRUE(r.plan.found());
  EXPECT_EQ(r.plan.waypoints.size(), 2u);
  EXPECT_EQ(r.plan.length, 0.0);
}

TEST(GridPlanner, ReportsClearance) {
  Scenario s = make_scenario({{0, 0}, {10, 10}}, {1, 5, 0}, {9, 5, 0}, {rectangle(4, 5.5, 2, 2)});
  GridPlanOptions o;
  o.resolution = 0.5;
  GridPlanResult r = plan_grid(s, o);
  ASSERT_TRUE(r.plan.found());
  ASSERT_TRUE(r.plan.min_clearance.has_value());
  EXPECT_GE(*r.plan.min_clearance, 0.0);
  EXPECT_LE(*r.plan.min_clearance, 0.5 + 1e-12);  // the straight line passes 0.5 below it
}

TEST(GridPlanner, OptionsAndRegistryInterface) {
  ParamMap m{{"resolution", 0.2}, {"search", std::string("best-first")}, {"margin", 0.1}, {"geometry", true}};
  GridPlanOptions o = grid_options(m);
  EXPECT_DOUBLE_EQ(o.resolution, 0.2);
  EXPECT_EQ(o.search, SearchAlgorithm::best_first);
  EXPECT_DOUBLE_EQ(o.margin, 0.1);
  EXPECT_TRUE(o.geometry);
  EXPECT_THROW(grid_options({{"search", std::string("a*")}}), std::invalid_argument);
  EXPECT_THROW(grid_options({{"margin", -1.0}}), std::invalid_argument);
  const GridPlanOptions d = grid_options({});
  EXPECT_EQ(d.search, SearchAlgorithm::astar);
  EXPECT_EQ(d.resolution, 0.0);
  const auto specs = grid_param_specs();
  ASSERT_EQ(specs.size(), 6u);
  EXPECT_EQ(specs[0].name, "resolution");
  EXPECT_EQ(specs[1].name, "search");
  EXPECT_EQ(specs[2].name, "margin");
  EXPECT_EQ(specs[3].name, "geometry");
  EXPECT_EQ(specs[4].name, "moving");
  EXPECT_EQ(specs[5].name, "timing");

  const PlannerInfo info = grid_planner_info();
  EXPECT_EQ(info.name, "grid");
  EXPECT_EQ(info.params.size(), specs.size());
  ASSERT_TRUE(info.make);
  EXPECT_NE(dynamic_cast<GridPlanner*>(info.make().get()), nullptr);
  // The registry's option resolution accepts the declared names and values.
  const ParamMap resolved = resolve_options(info, {{"margin", 0.05}, {"alternatives", 2.0}},
                                            {{"search", std::string("dijkstra")}, {"resolution", 0.5}});
  EXPECT_EQ(std::get<std::string>(resolved.at("search")), "dijkstra");
  EXPECT_DOUBLE_EQ(std::get<double>(resolved.at("margin")), 0.05);
  EXPECT_DOUBLE_EQ(grid_options(resolved).resolution, 0.5);
  EXPECT_THROW(resolve_options(info, {}, {{"resolution", -1.0}}), std::invalid_argument);
  EXPECT_THROW(resolve_options(info, {}, {{"search", std::string("a-star")}}), std::invalid_argument);

  Scenario s = make_scenario({{0, 0}, {10, 10}}, {1, 1, 0}, {9, 9, 0}, {rectangle(4, 4, 2, 2)});
  GridPlanner planner;
  Plan p = planner.plan(s, m);
  ASSERT_TRUE(p.found());
  ASSERT_TRUE(p.geometry.has_value());
  EXPECT_FALSE(p.geometry->cso.empty());
  EXPECT_EQ(p.search, "best-first");
  EXPECT_FALSE(planner.last_path().chain_code.empty());
  EXPECT_DOUBLE_EQ(planner.last_grid().cell(), 0.2);
  EXPECT_THROW(planner.plan(s, {{"resolution", 1e-5}}), std::invalid_argument);  // too many cells
}

TEST(GridPlanner, DefaultResolution) {
  Scenario s = make_scenario({{0, 0}, {20, 10}}, {1, 1, 0}, {2, 2, 0}, {});
  EXPECT_DOUBLE_EQ(default_resolution(s), 0.1);  // point robot: 20 / 200
  s.robot.polygon = rectangle(-0.05, -0.05, 0.1, 0.1);
  finalize(s);
  EXPECT_NEAR(default_resolution(s), std::hypot(0.05, 0.05) / 2, 1e-12);
  s.robot.polygon = rectangle(-1e-4, -1e-4, 2e-4, 2e-4);
  finalize(s);
  EXPECT_DOUBLE_EQ(default_resolution(s), 0.01);  // clipped at 20 / 2000
}

TEST(GridPlanner, SmallestGap) {
  // Two squares 0.1 apart, a third far away.
  std::vector<Polygon> p{rectangle(0, 0, 1, 1), rectangle(1.1, 0, 1, 1), rectangle(5, 5, 1, 1)};
  EXPECT_NEAR(smallest_gap(p, 10.0), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(smallest_gap(p, 0.05), 0.05);  // nothing below the cap
  // A piece filling the gap: overlapping pieces and a covered gap do not count; the
  // next smallest is from the second square to the far one.
  p.push_back(rectangle(0.9, -0.5, 0.3, 2));
  EXPECT_NEAR(smallest_gap(p, 10.0), std::hypot(2.9, 4.0), 1e-12);
  EXPECT_DOUBLE_EQ(smallest_gap({}, 3.0), 3.0);
}

TEST(GridPlanner, AutomaticResolutionResolvesANarrowPassage) {
  // A point robot and a 0.1 m slot in a wall across a 20 m world: L/200 = 0.1 would
  // leave no free cell in the slot.
  Scenario s =
      make_scenario({{0, 0}, {20, 6}}, {1, 3, 0}, {19, 3, 0}, {rectangle(9, 0, 1, 2.95), rectangle(9, 3.05, 1, 2.95)});
  const auto pieces = c_obstacle_pieces(s, 0.0, 0.0);
  EXPECT_NEAR(default_resolution(s, pieces), 0.1 / 4, 1e-9);
  GridPlanResult r = plan_grid(s, GridPlanOptions{});
  expect_well_formed(s, r);
  expect_collision_free(s, r.plan, 0.0);
  GridPlanOptions coarse;
  coarse.resolution = 0.1;
  EXPECT_EQ(plan_grid(s, coarse).plan.status, PlanStatus::no_path);
}

TEST(GridPlanner, BundledScenarios) {
  const std::filesystem::path dir(FREEWAY_SCENARIO_DIR);
  int run = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "scenario.schema.json") continue;
    const Scenario s = scenarios::load_scenario(entry.path().string());
    GridPlanner planner;
    ParamMap options;
    if (auto it = s.planner.find("margin"); it != s.planner.end()) options["margin"] = it->second;
    if (auto it = s.planner.find("resolution"); it != s.planner.end()) options["resolution"] = it->second;
    const Plan p = planner.plan(s, options);
    const Expectation& e = s.expect.for_method("grid");
    if (e.status) {
      EXPECT_EQ(std::string(to_string(p.status)), *e.status) << s.name << ": " << p.message;
    }
    if (p.found()) {
      expect_collision_free(s, p, grid_options(options).margin);
      if (e.length && &e != &s.expect) {
        EXPECT_NEAR(p.length, *e.length, e.tol) << s.name;
      }
    }
    ++run;
  }
  EXPECT_GE(run, 5);
}

namespace {

/// The grids' sizes, resolution and blocked cells are equal.
bool same_grid(const OccupancyGrid& a, const OccupancyGrid& b) {
  if (a.width() != b.width() || a.height() != b.height() || a.cell() != b.cell()) return false;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.blocked(x, y) != b.blocked(x, y)) return false;
  return true;
}

}  // namespace

TEST(GridPlanner, PreparedGridIsKeptOnlyForTheSameWorld) {
  // The pieces, grid and graph of a world are kept for the next run on it (a sweep's
  // queries of one map). A run on a world that differs in anything the grid depends on
  // (an obstacle, the robot, the start heading, the margin, the resolution) gets its own:
  // the same grid and plan as when another world came before it.
  const Polygon robot = rectangle(-0.3, -0.2, 0.6, 0.4);
  const Scenario base = make_scenario({{0, 0}, {10, 10}}, {1, 1, 0}, {9, 9, 0},
                                      {rectangle(4, 0, 1, 4.5), rectangle(4, 5.5, 1, 4.5)}, robot);
  const Scenario other = make_scenario({{0, 0}, {20, 5}}, {1, 1, 0}, {19, 4, 0}, {rectangle(9, 0, 1, 3)}, robot);
  GridPlanOptions o;
  o.margin = 0.05;
  struct Variant {
    const char* what;
    Scenario s;
    GridPlanOptions o;
  };
  std::vector<Variant> variants;
  variants.push_back({"the same world", base, o});
  {
    Scenario s = base;
    s.obstacles[1].polygon = rectangle(4, 6.0, 1, 4.0);
    finalize(s);
    variants.push_back({"an obstacle moved", s, o});
  }
  {
    Scenario s = base;
    s.robot.polygon = rectangle(-0.4, -0.2, 0.8, 0.4);
    finalize(s);
    variants.push_back({"another robot", s, o});
  }
  {
    Scenario s = base;
    s.start.theta = M_PI / 2;
    variants.push_back({"another start heading", s, o});
  }
  GridPlanOptions wider = o;
  wider.margin = 0.2;
  variants.push_back({"another margin", base, wider});
  GridPlanOptions finer = o;
  finer.resolution = 0.04;  // the default here is 10 m / 200
  variants.push_back({"another resolution", base, finer});

  const GridPlanResult first = plan_grid(base, o);
  ASSERT_TRUE(first.plan.found()) << first.plan.message;
  for (const Variant& v : variants) {
    (void)plan_grid(base, o);
    const GridPlanResult after_base = plan_grid(v.s, v.o);
    (void)plan_grid(other, o);
    const GridPlanResult after_other = plan_grid(v.s, v.o);
    EXPECT_TRUE(same_grid(after_base.grid, after_other.grid)) << v.what;
    EXPECT_EQ(after_base.plan.status, after_other.plan.status) << v.what;
    EXPECT_EQ(after_base.plan.waypoints, after_other.plan.waypoints) << v.what;
    EXPECT_EQ(after_base.path.chain_code, after_other.path.chain_code) << v.what;
    // Each variant but the first changes the grid: the test would see a stale one.
    EXPECT_EQ(same_grid(after_base.grid, first.grid), std::string(v.what) == "the same world") << v.what;
  }
}
