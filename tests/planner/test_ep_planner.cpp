// The EP planner: statuses, plan shape, objectives, modes, and that every plan keeps the
// clearance it reports (dense sampling with brute-force distances).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/cso/rotation_slices.hpp"
#include "freeway/planner/ep/ep.hpp"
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
    o.name = "o";
    o.name += std::to_string(i);
    o.polygon = std::move(obstacles[i]);
    s.obstacles.push_back(std::move(o));
  }
  finalize(s);
  return s;
}

ParamMap options(std::string objective = "shortest", std::string mode = "rotate-anywhere", double margin = 0) {
  ParamMap m;
  m["objective"] = objective;
  m["mode"] = mode;
  m["margin"] = margin;
  m["search"] = std::string("astar");
  m["clearance_weight"] = 1.0;
  m["arc_tolerance"] = 1e-3;
  m["geometry"] = false;
  return m;
}

/// Distance between the robot at a pose and the obstacles and walls, by brute force over
/// every pair of edges (0 when they overlap).
double brute_robot_clearance(const Scenario& s, const Pose& pose) {
  const Box& b = s.bounds;
  if (s.robot.is_point()) {
    const Vec2 p = pose.position();
    double best = std::min({p.x - b.min.x, b.max.x - p.x, p.y - b.min.y, b.max.y - p.y});
    for (const Obstacle& o : s.obstacles) {
      if (locate(o.polygon, p) == PointLocation::inside) return 0;
      best = std::min(best, point_boundary_distance(p, o.polygon).distance);
    }
    return std::max(0.0, best);
  }
  const Polygon r = transformed(s.robot.polygon, pose);
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& v : r.vertices) best = std::min({best, v.x - b.min.x, b.max.x - v.x, v.y - b.min.y, b.max.y - v.y});
  for (const Obstacle& o : s.obstacles) {
    const Polygon& q = o.polygon;
    for (const Vec2& v : r.vertices)
      if (locate(q, v) == PointLocation::inside) return 0;
    for (const Vec2& v : q.vertices)
      if (locate(r, v) == PointLocation::inside) return 0;
    for (std::size_t i = 0; i < r.size(); ++i)
      for (std::size_t j = 0; j < q.size(); ++j)
        best = std::min(best, segment_segment_distance(r[i], r.at_cyclic(i + 1), q[j], q.at_cyclic(j + 1)).distance);
  }
  return std::max(0.0, best);
}

/// Every sampled pose of the motion keeps at least the reported clearance.
void expect_keeps_reported_clearance(const Scenario& s, const Plan& p) {
  ASSERT_TRUE(p.min_clearance.has_value());
  const double reported = *p.min_clearance;
  double seen = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < p.waypoints.size(); ++i) {
    const Pose a = p.waypoints[i], b = p.waypoints[i + 1];
    if (p.motions[i] == Motion::translate) {
      const int n = 1 + static_cast<int>(distance(a.position(), b.position()) / 0.005);
      for (int k = 0; k <= n; ++k) {
        const double f = double(k) / n;
        const Pose q{a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f, a.theta};
        seen = std::min(seen, brute_robot_clearance(s, q));
      }
    } else {
      const double turn = std::remainder(b.theta - a.theta, 2 * M_PI);
      const int n = 1 + static_cast<int>(std::abs(turn) / 0.005);
      for (int k = 0; k <= n; ++k) seen = std::min(seen, brute_robot_clearance(s, {a.x, a.y, a.theta + turn * k / n}));
    }
  }
  EXPECT_GE(seen, reported - 1e-9) << s.name;
}

void expect_well_formed(const Scenario& s, const Plan& p) {
  ASSERT_TRUE(p.found()) << p.message;
  EXPECT_EQ(p.method, "ep");
  ASSERT_GE(p.waypoints.size(), 2u);
  EXPECT_EQ(p.waypoints.front(), s.start);
  EXPECT_EQ(p.waypoints.back().position(), s.goal.position());
  ASSERT_EQ(p.motions.size() + 1, p.waypoints.size());
  for (std::size_t i = 0; i < p.motions.size(); ++i) {
    if (p.motions[i] == Motion::translate) {
      EXPECT_EQ(p.waypoints[i].theta, s.start.theta);
      EXPECT_NE(p.waypoints[i].position(), p.waypoints[i + 1].position());
    } else {
      EXPECT_EQ(i + 1, p.motions.size());  // only a final turn at the goal
      EXPECT_EQ(p.waypoints[i].position(), p.waypoints[i + 1].position());
    }
  }
  // Translations plus the final turn at the scenario's rotation weight, by default the
  // robot's radius per radian.
  const double w = effective_rotation_weight(s, param_number(s.planner, "rotation_weight", -1.0));
  EXPECT_DOUBLE_EQ(p.length, motion_cost(p.waypoints, p.motions, w));
  ASSERT_EQ(p.clearance_profile.size(), p.waypoints.size());
  for (std::size_t i = 1; i < p.clearance_profile.size(); ++i) {
    EXPECT_NEAR(p.clearance_profile[i].first - p.clearance_profile[i - 1].first,
                distance(p.waypoints[i - 1].position(), p.waypoints[i].position()), 1e-9);
  }
  EXPECT_NEAR(p.clearance_profile.back().first, path_length(p.waypoints), 1e-9);
  EXPECT_GT(p.stats.nodes, 0u);
  EXPECT_GT(p.stats.edges, 0u);
  EXPECT_GT(p.stats.expanded, 0u);
}

/// A long bottom passage x in [7, 13] at y in [0, 0.6] (clearance 0.3) or the top way
/// round (clearance 1.5).
Scenario two_ways(Polygon robot = {}) {
  return make_scenario({{0, 0}, {20, 10}}, {2, 1, 0}, {18, 1, 0}, {rectangle(7, 0.6, 6, 6.4)}, std::move(robot));
}

double bottleneck(const Plan& p) {
  double b = std::numeric_limits<double>::infinity();
  for (const auto& [s, r] : p.clearance_profile) b = std::min(b, r);
  return b;
}

}  // namespace

TEST(EpPlanner, StatusCases) {
  EpPlanner planner;
  // A room walled in by four overlapping bars, the goal inside.
  const std::vector<Polygon> room = {rectangle(5, 5, 4, 0.5), rectangle(5, 8.5, 4, 0.5), rectangle(5, 5, 0.5, 4),
                                     rectangle(8.5, 5, 0.5, 4)};
  {
    const Scenario s = make_scenario({{0, 0}, {10, 10}}, {1, 1, 0}, {7, 7, 0}, room);
    const Plan p = planner.plan(s, options());
    EXPECT_EQ(p.status, PlanStatus::no_path) << p.message;
    EXPECT_FALSE(p.message.empty());
  }
  {
    const Scenario s = make_scenario({{0, 0}, {10, 10}}, {5.2, 6, 0}, {1, 1, 0}, room);
    const Plan p = planner.plan(s, options());
    EXPECT_EQ(p.status, PlanStatus::invalid_start);
    EXPECT_NE(p.message.find("inside obstacle"), std::string::npos) << p.message;
  }
  {
    const Scenario s = make_scenario({{0, 0}, {10, 10}}, {1, 1, 0}, {5.2, 6, 0}, room);
    EXPECT_EQ(planner.plan(s, options()).status, PlanStatus::invalid_goal);
  }
  {
    const Scenario s = make_scenario({{0, 0}, {10, 10}}, {-1, 1, 0}, {2, 2, 0}, {});
    EXPECT_EQ(planner.plan(s, options()).status, PlanStatus::invalid_start);
  }
  {
    // Free for the reference point, but closer than the robot radius (0.5) to a wall.
    const Scenario s = make_scenario({{0, 0}, {10, 10}}, {0.3, 5, 0}, {5, 5, 0}, {}, rectangle(-0.1, -0.5, 0.2, 1));
    const Plan p = planner.plan(s, options());
    EXPECT_EQ(p.status, PlanStatus::invalid_start);
    EXPECT_NE(p.message.find("robot radius + margin"), std::string::npos) << p.message;
    // The margin counts too.
    const Scenario s2 = make_scenario({{0, 0}, {10, 10}}, {1, 5, 0}, {5, 5, 0}, {});
    EXPECT_EQ(planner.plan(s2, options("shortest", "rotate-anywhere", 0.5)).status, PlanStatus::found);
    EXPECT_EQ(planner.plan(s2, options("shortest", "rotate-anywhere", 1.5)).status, PlanStatus::invalid_start);
  }
}

TEST(EpPlanner, FoundPlanIsWellFormed) {
  EpPlanner planner;
  const Scenario s = two_ways();
  for (const char* objective : {"shortest", "max-clearance", "weighted"}) {
    const Plan p = planner.plan(s, options(objective));
    expect_well_formed(s, p);
    expect_keeps_reported_clearance(s, p);
    for (std::size_t i = 0; i < p.waypoints.size(); ++i) {
      // The profile is the reference point's clearance.
      const Vec2 q = p.waypoints[i].position();
      const double brute =
          std::min({q.x, 20 - q.x, q.y, 10 - q.y, point_boundary_distance(q, s.obstacles[0].polygon).distance});
      EXPECT_NEAR(p.clearance_profile[i].second, brute, 1e-9);
    }
  }
}

TEST(EpPlanner, ObjectivesChooseTheirRoutes) {
  EpPlanner planner;
  const Scenario s = two_ways();
  const Plan shortest = planner.plan(s, options("shortest"));
  const Plan widest = planner.plan(s, options("max-clearance"));
  ASSERT_TRUE(shortest.found() && widest.found());
  // Input on the integer grid moves by < 1e-8 m here.
  EXPECT_NEAR(bottleneck(shortest), 0.3, 1e-8);  // through the bottom passage
  EXPECT_NEAR(bottleneck(widest), 1.0, 1e-8);    // start and goal are 1 m from the floor
  EXPECT_LT(shortest.length, widest.length);
  // max-clearance ties are broken by length: no detour beyond the top way.
  EXPECT_LT(widest.length, 2 * 16 + 2 * 8);

  ParamMap w = options("weighted");
  w["clearance_weight"] = 0.0;
  const Plan w0 = planner.plan(s, w);
  EXPECT_NEAR(w0.length, shortest.length, 1e-9);
  w["clearance_weight"] = 20.0;
  const Plan w20 = planner.plan(s, w);
  EXPECT_GT(bottleneck(w20), 0.9);
  EXPECT_GE(w20.length, shortest.length);

  // The search algorithms agree on the shortest route, or at least find a route.
  for (const char* alg : {"dijkstra", "bfs", "best-first"}) {
    ParamMap o = options("shortest");
    o["search"] = std::string(alg);
    const Plan p = planner.plan(s, o);
    expect_well_formed(s, p);
    EXPECT_EQ(p.search, alg);
    if (std::string(alg) == "dijkstra")
      EXPECT_NEAR(p.length, shortest.length, 1e-9);
    else
      EXPECT_GE(p.length, shortest.length - 1e-9);
  }
}

TEST(EpPlanner, RobotRadiusPrunesTheGraph) {
  EpPlanner planner;
  // A square robot of radius 0.42 does not fit the bottom passage (clearance 0.3).
  const Scenario s = two_ways(rectangle(-0.3, -0.3, 0.6, 0.6));
  const Plan p = planner.plan(s, options("shortest"));
  expect_well_formed(s, p);
  EXPECT_GT(bottleneck(p), s.robot.radius());
  EXPECT_GE(*p.min_clearance, -1e-12);
  expect_keeps_reported_clearance(s, p);
  for (const Pose& w : p.waypoints) EXPECT_GT(w.y, 0.9);  // never in the passage
}

TEST(EpPlanner, TurnsInPlaceAtTheGoal) {
  EpPlanner planner;
  Scenario s = two_ways(rectangle(-0.6, -0.1, 1.2, 0.2));
  s.goal.theta = 1.2;
  const Plan p = planner.plan(s, options("shortest"));
  expect_well_formed(s, p);
  EXPECT_EQ(p.motions.back(), Motion::rotate);
  EXPECT_EQ(p.waypoints.back(), s.goal);
  expect_keeps_reported_clearance(s, p);
  // The turn costs the robot's radius per radian, as in the cso planner, or the weight asked for.
  const double translation = path_length(p.waypoints);
  EXPECT_NEAR(p.length, translation + s.robot.radius() * 1.2, 1e-12);
  ParamMap o = options("shortest");
  o["rotation_weight"] = 0.25;
  const Plan q = planner.plan(s, o);
  ASSERT_TRUE(q.found());
  EXPECT_NEAR(q.length, translation + 0.25 * 1.2, 1e-12);
  o["rotation_weight"] = 0.0;
  EXPECT_NEAR(planner.plan(s, o).length, translation, 1e-12);
}

TEST(EpPlanner, FixedModeLetsALongRobotThrough) {
  EpPlanner planner;
  // A corridor of width 1 (y in [4.5, 5.5]) and a robot 3 m long, 0.4 m wide along x:
  // its radius (1.5) rules out rotate-anywhere, the C-space of its fixed heading does not.
  const Scenario s =
      make_scenario({{0, 0}, {20, 10}}, {2, 5, 0}, {18, 5, 0.5}, {rectangle(0, 0, 20, 4.5), rectangle(0, 5.5, 20, 4.5)},
                    rectangle(-1.5, -0.2, 3, 0.4));
  EXPECT_EQ(planner.plan(s, options("shortest", "rotate-anywhere")).status, PlanStatus::invalid_start);
  const Plan p = planner.plan(s, options("shortest", "fixed", 0.1));
  ASSERT_TRUE(p.found()) << p.message;
  EXPECT_NE(p.message.find("orientation"), std::string::npos);
  for (Motion m : p.motions) EXPECT_EQ(m, Motion::translate);
  for (const Pose& w : p.waypoints) EXPECT_EQ(w.theta, 0.0);
  EXPECT_EQ(p.waypoints.back().position(), s.goal.position());
  EXPECT_NEAR(*p.min_clearance, 0.3, 1e-9);  // centred in the corridor
  expect_keeps_reported_clearance(s, p);
  EXPECT_EQ(planner.plan(s, options("shortest", "fixed", 0.35)).status, PlanStatus::invalid_start);
}

TEST(EpPlanner, GeometryAndOptions) {
  EpPlanner planner;
  const Scenario s = two_ways();
  ParamMap o = options();
  o["geometry"] = true;
  const Plan p = planner.plan(s, o);
  ASSERT_TRUE(p.found());
  ASSERT_TRUE(p.geometry.has_value());
  EXPECT_EQ(p.geometry->ep_graph.size(), p.stats.edges);
  for (const EpEdge& e : p.geometry->ep_graph) {
    EXPECT_TRUE(e.type == "edge-edge" || e.type == "vertex-vertex" || e.type == "vertex-edge") << e.type;
    EXPECT_GE(e.points.size(), 2u);
    EXPECT_GT(e.min_clearance, 0);
  }
  EXPECT_EQ(p.geometry->roadmap.size(), 2u);
  EXPECT_FALSE(planner.plan(s, options()).geometry.has_value());

  const PlannerInfo info = ep_planner_info();
  EXPECT_EQ(info.name, "ep");
  std::vector<std::string> names;
  for (const ParamSpec& ps : info.params) names.push_back(ps.name);
  EXPECT_EQ(names, (std::vector<std::string>{"objective", "search", "margin", "clearance_weight", "arc_tolerance",
                                             "mode", "rotation_weight", "geometry", "moving"}));
  const ParamMap resolved = resolve_options(info, {}, {{"objective", std::string("max-clearance")}});
  EXPECT_EQ(param_string(resolved, "objective", ""), "max-clearance");
  EXPECT_EQ(param_string(resolved, "mode", ""), "rotate-anywhere");
  EXPECT_THROW(resolve_options(info, {}, {{"objective", std::string("fastest")}}), std::invalid_argument);
  EXPECT_THROW(resolve_options(info, {}, {{"arc_tolerance", 0.0}}), std::invalid_argument);
  const auto made = info.make();
  EXPECT_TRUE(made->plan(s, resolved).found());
}

TEST(EpPlanner, PreprocessingIsReusedAcrossQueries) {
  const Scenario s = two_ways();
  const EpSpace space(s, EpMode::rotate_anywhere, 0.0, 1e-3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0.5, 19.5), y(0.5, 9.5);
  int found = 0;
  for (int i = 0; i < 40; ++i) {
    const Vec2 a{x(rng), y(rng)}, b{x(rng), y(rng)};
    const EpQueryResult r = space.query(a, b, {});
    if (r.status != PlanStatus::found) continue;
    ++found;
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    ASSERT_EQ(r.clearance.size(), r.path.size());
  }
  EXPECT_GT(found, 15);
  // The planner keeps its last preprocessing.
  EpPlanner planner;
  const Plan p1 = planner.plan(s, options());
  Scenario moved = s;
  moved.start = {3, 2, 0};
  const Plan p2 = planner.plan(moved, options());
  EXPECT_EQ(p1.stats.preprocess_ms, p2.stats.preprocess_ms);
  EXPECT_NE(p1.waypoints.front(), p2.waypoints.front());
  // The kept preprocessing does not refer to the scenario it was built from.
  {
    const Scenario first = two_ways();
    EXPECT_TRUE(planner.plan(first, options("weighted")).found());
  }
  Scenario inside = two_ways();
  inside.start = {10, 3, 0};
  const Plan p3 = planner.plan(inside, options("weighted"));
  EXPECT_EQ(p3.status, PlanStatus::invalid_start);
  EXPECT_NE(p3.message.find("\"o0\""), std::string::npos) << p3.message;
}

TEST(EpPlanner, StartOnTheGraphAndStartEqualsGoal) {
  EpPlanner planner;
  Scenario s = make_scenario({{0, 0}, {10, 4}}, {3, 2, 0}, {7, 2, 0}, {});
  Plan p = planner.plan(s, options());
  expect_well_formed(s, p);
  EXPECT_NEAR(p.length, 4.0, 1e-12);  // along the centre line
  EXPECT_NEAR(*p.min_clearance, 2.0, 1e-12);
  s.goal = {3, 1, 0};
  s.start = {3, 1, 0};
  p = planner.plan(s, options());
  ASSERT_TRUE(p.found()) << p.message;
  EXPECT_EQ(p.waypoints.front().position(), p.waypoints.back().position());
}

TEST(EpPlanner, StartTouchingAnObstacleJoinsTheNearestVisibleSample) {
  // A point robot may touch: clearance 0 at the start, no direction to retract along.
  const Scenario s = make_scenario({{0, 0}, {20, 10}}, {7, 3, 0}, {18, 1, 0}, {rectangle(7, 0.6, 6, 6.4)});
  const EpSpace space(s, EpMode::rotate_anywhere, 0.0, 1e-3);
  const EpQueryResult r = space.query(s.start.position(), s.goal.position(), {});
  ASSERT_EQ(r.status, PlanStatus::found) << r.message;
  EXPECT_FALSE(r.start_retracted);
  EXPECT_TRUE(r.goal_retracted);
  EXPECT_NEAR(r.clearance.front(), 0.0, 1e-12);
  EXPECT_LT(r.path[1].x, 7.0);  // on the free side
  EpPlanner planner;
  const Plan p = planner.plan(s, options());
  expect_well_formed(s, p);
  expect_keeps_reported_clearance(s, p);
}

TEST(EpPlanner, RandomScenesKeepTheReportedClearance) {
  EpPlanner planner;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const std::vector<Polygon> robots = {Polygon{}, rectangle(-0.2, -0.1, 0.4, 0.2),
                                       Polygon{{{-0.3, -0.2}, {0.3, -0.2}, {0.0, 0.3}}},
                                       rectangle(-0.6, -0.1, 0.9, 0.2)};
  int found = 0;
  for (int scene = 0; scene < 40; ++scene) {
    std::vector<Polygon> obstacles;
    for (int i = 0; i < 3 + scene % 5; ++i) {
      const Vec2 c{1 + 8 * u(rng), 1 + 8 * u(rng)};
      Polygon p;
      const int k = 3 + static_cast<int>(u(rng) * 4);
      for (int j = 0; j < k; ++j) {
        const double a = 2 * M_PI * (j + 0.8 * u(rng)) / k, q = 0.3 + 1.0 * u(rng);
        p.vertices.push_back({c.x + q * std::cos(a), c.y + q * std::sin(a)});
      }
      obstacles.push_back(p);
    }
    const Pose start{0.5 + 9 * u(rng), 0.5 + 9 * u(rng), 2 * M_PI * u(rng)};
    const Pose goal{0.5 + 9 * u(rng), 0.5 + 9 * u(rng), 2 * M_PI * u(rng)};
    Scenario s = make_scenario({{0, 0}, {10, 10}}, start, goal, obstacles, robots[scene % robots.size()]);
    s.name = "random-";
    s.name += std::to_string(scene);
    const char* objective = scene % 3 == 0 ? "shortest" : scene % 3 == 1 ? "max-clearance" : "weighted";
    const char* mode = scene % 2 ? "fixed" : "rotate-anywhere";
    const double margin = 0.05 * (scene % 3);
    const Plan p = planner.plan(s, options(objective, mode, margin));
    if (!p.found()) continue;
    ++found;
    expect_well_formed(s, p);
    expect_keeps_reported_clearance(s, p);
    EXPECT_GE(*p.min_clearance, margin - 1e-9) << s.name;
  }
  EXPECT_GT(found, 10);
}

TEST(EpPlanner, BundledScenarios) {
  EpPlanner planner;
  int found = 0;
  for (const auto& entry : std::filesystem::directory_iterator(FREEWAY_SCENARIO_DIR)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "scenario.schema.json") continue;
    const Scenario s = scenarios::load_scenario(entry.path().string());
    // Planners read resolved options only: the scenario's rotation weight is passed as
    // resolve_options would.
    ParamMap o = options();
    if (auto it = s.planner.find("rotation_weight"); it != s.planner.end()) o[it->first] = it->second;
    const Plan p = planner.plan(s, o);
    if (s.expect.methods.count("ep") && s.expect.methods.at("ep").status) {
      EXPECT_EQ(std::string(to_string(p.status)), *s.expect.methods.at("ep").status) << s.name;
    }
    if (!p.found()) continue;
    ++found;
    expect_well_formed(s, p);
    expect_keeps_reported_clearance(s, p);
  }
  EXPECT_GT(found, 0);
}
