// The CSO planner on hand-computed scenes: exact shortest lengths, statuses, pinches,
// margins, alternatives and the Plan fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

fw::Scenario scene(fw::Box bounds, fw::Polygon robot, std::vector<fw::Polygon> obstacles, fw::Pose start,
                   fw::Pose goal) {
  fw::Scenario s;
  s.name = "test";
  s.bounds = bounds;
  s.robot.polygon = std::move(robot);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    std::string name = "o";
    name += std::to_string(i);
    s.obstacles.push_back({name, obstacles[i], {}});
  }
  s.start = start;
  s.goal = goal;
  fw::finalize(s);
  return s;
}

fw::Plan run(const fw::Scenario& s, fw::ParamMap overrides = {}) {
  const fp::PlannerInfo* info = fp::find_planner("cso");
  EXPECT_NE(info, nullptr);
  return info->make()->plan(s, fp::resolve_options(*info, s.planner, overrides));
}

}  // namespace

TEST(CsoPlanner, PointRobotAroundOneSquare) {
  // Square [4,6]^2, start (2,5), goal (8,5): over (or under) the square,
  // (2,5) -> (4,6) -> (6,6) -> (8,5): 2*sqrt(2^2 + 1^2) + 2.
  const auto s = scene({{0, 0}, {10, 10}}, {}, {fw::rectangle(4, 4, 2, 2)}, {2, 5, 0}, {8, 5, 0});
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_NEAR(p.length, 2 * std::sqrt(5.0) + 2, 1e-9);
  EXPECT_EQ(p.method, "cso");
  EXPECT_EQ(p.search, "astar");
  ASSERT_EQ(p.waypoints.size(), 4u);
  EXPECT_EQ(p.waypoints.front(), (fw::Pose{2, 5, 0}));
  EXPECT_EQ(p.waypoints.back(), (fw::Pose{8, 5, 0}));
  EXPECT_EQ(p.motions.size(), 3u);
  for (auto m : p.motions) EXPECT_EQ(m, fw::Motion::translate);
  ASSERT_TRUE(p.min_clearance.has_value());
  EXPECT_EQ(*p.min_clearance, 0.0);  // the path touches the square's corners
  EXPECT_GT(p.stats.nodes, 0u);
  EXPECT_GT(p.stats.edges, 0u);
  EXPECT_FALSE(p.geometry.has_value());
  EXPECT_TRUE(p.message.empty());
}

TEST(CsoPlanner, PointRobotBetweenTwoSquares) {
  // Squares [4,6]x[1,4] and [4,6]x[5,8] leave a gap 4 < y < 5. From (1,2) to (9,7):
  // (1,2)->(6,5) would cut the lower square (y = 3.8 at x = 4), so the path bends at (4,4);
  // (4,4)->(9,7) would cut the upper one (y = 5 at x = 5.67), so it bends at (6,5):
  // sqrt(3^2+2^2) + sqrt(2^2+1^2) + sqrt(3^2+2^2) = 2*sqrt(13) + sqrt(5) = 9.4472...
  // (below the lower square costs sqrt(10) + 2 + sqrt(45) = 11.87).
  const auto s =
      scene({{0, 0}, {10, 9}}, {}, {fw::rectangle(4, 1, 2, 3), fw::rectangle(4, 5, 2, 3)}, {1, 2, 0}, {9, 7, 0});
  for (const char* search : {"astar", "dijkstra"}) {
    const fw::Plan p = run(s, {{"search", std::string(search)}});
    ASSERT_EQ(p.status, fw::PlanStatus::found) << search;
    EXPECT_NEAR(p.length, 2 * std::sqrt(13.0) + std::sqrt(5.0), 1e-9) << search;
    ASSERT_EQ(p.waypoints.size(), 4u);
    EXPECT_EQ(p.waypoints[1].position(), (fw::Vec2{4, 4}));
    EXPECT_EQ(p.waypoints[2].position(), (fw::Vec2{6, 5}));
  }
}

TEST(CsoPlanner, TriangleRobotBesideRectangle) {
  // Robot (-0.3,-0.2), (0.3,-0.2), (0,0.3); reflected: (0.3,0.2), (-0.3,0.2), (0,-0.3).
  // Rectangle [4,6]x[2,4] grown by it (edge merge from the lowest vertices (4,2)+(0,-0.3)):
  //   (4,1.7) (6,1.7) (6.3,2.2) (6.3,4.2) (3.7,4.2) (3.7,2.2).
  // From (1,3) to (9,3): over the top, (1,3)->(3.7,4.2)->(6.3,4.2)->(9,3),
  //   2*sqrt(2.7^2 + 1.2^2) + 2.6 = 2*sqrt(8.73) + 2.6 = 8.5093...;
  // under it, (1,3)->(4,1.7)->(6,1.7)->(9,3), 2*sqrt(3^2 + 1.3^2) + 2 = 8.5392...
  const fw::Polygon tri{{{-0.3, -0.2}, {0.3, -0.2}, {0.0, 0.3}}};
  const auto s = scene({{0, 0}, {10, 6}}, tri, {fw::rectangle(4, 2, 2, 2)}, {1, 3, 0}, {9, 3, 0});
  const auto pieces = fp::c_obstacle_pieces(s, 0.0, 0.0);
  ASSERT_EQ(pieces.size(), 5u);  // the rectangle and four walls
  ASSERT_EQ(pieces[0].size(), 6u);
  EXPECT_NEAR(fw::area(pieces[0]), 2.6 * 2.5 - 2 * (0.5 * 0.3 * 0.5), 1e-12);
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_NEAR(p.length, 2 * std::sqrt(8.73) + 2.6, 1e-9);
  ASSERT_EQ(p.waypoints.size(), 4u);
  EXPECT_NEAR(p.waypoints[1].y, 4.2, 1e-12);
  // The robot touches the rectangle along the top edge.
  ASSERT_TRUE(p.min_clearance.has_value());
  EXPECT_NEAR(*p.min_clearance, 0.0, 1e-12);
}

TEST(CsoPlanner, FreeBoxFollowsTheRobotExtent) {
  const fw::Polygon tri{{{-0.3, -0.2}, {0.3, -0.2}, {0.0, 0.3}}};
  const auto s = scene({{0, 0}, {10, 6}}, tri, {}, {1, 3, 0}, {9, 3, 0});
  const fw::Box fb = fp::free_box(s, 0.0, 0.0);
  EXPECT_NEAR(fb.min.x, 0.3, 1e-15);
  EXPECT_NEAR(fb.min.y, 0.2, 1e-15);
  EXPECT_NEAR(fb.max.x, 9.7, 1e-15);
  EXPECT_NEAR(fb.max.y, 5.7, 1e-15);
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_NEAR(p.length, 8.0, 1e-12);
  // No obstacles: the walls are nearest, 0.7 m from the triangle's side corners at the
  // start (x = 1 - 0.3) and at the goal (x = 9 + 0.3).
  ASSERT_TRUE(p.min_clearance.has_value());
  EXPECT_NEAR(*p.min_clearance, 0.7, 1e-12);
}

TEST(CsoPlanner, PinchBlocksTheDiagonal) {
  // Squares [2,4]^2 and [4,6]^2 touch at (4,4). From (2.5,5.5) to (5.5,2.5) the straight
  // line runs through the pinch; the path goes around either square:
  // (2.5,5.5)->(2,4)->(2,2)->(4,2)->(5.5,2.5): 2*sqrt(0.5^2 + 1.5^2) + 4.
  const auto s =
      scene({{0, 0}, {8, 8}}, {}, {fw::rectangle(2, 2, 2, 2), fw::rectangle(4, 4, 2, 2)}, {2.5, 5.5, 0}, {5.5, 2.5, 0});
  fp::CsoSpace space(s, 0.0, 0.0);
  EXPECT_FALSE(space.roadmap().segment_free({2.5, 5.5}, {5.5, 2.5}));
  EXPECT_TRUE(space.roadmap().segment_free({2.5, 5.5}, {4, 4}));  // ending at the pinch
  EXPECT_TRUE(space.roadmap().segment_free({4, 4}, {5.5, 2.5}));
  EXPECT_TRUE(space.roadmap().segment_free({3, 5}, {5, 7}));  // through it along the wedge
  EXPECT_FALSE(space.roadmap().segment_free({3.5, 4.5}, {4.5, 3.5}));
  const fw::Plan p = run(s, {{"search", std::string("dijkstra")}});
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_NEAR(p.length, 2 * std::sqrt(2.5) + 4, 1e-9);
  // The pinch point itself is a legal goal.
  const auto q = space.query({2.5, 5.5}, {4, 4}, fp::SearchAlgorithm::astar);
  ASSERT_EQ(q.status, fw::PlanStatus::found);
  EXPECT_NEAR(q.length, std::sqrt(4.5), 1e-12);
}

TEST(CsoPlanner, GridCellsTouchingDiagonally) {
  // A checkerboard of unit cells: the point robot cannot slip between diagonal cells.
  std::vector<fw::Polygon> cells;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y)
      if ((x + y) % 2 == 0) cells.push_back(fw::rectangle(2 + x, 2 + y, 1, 1));
  const auto s = scene({{0, 0}, {8, 8}}, {}, cells, {1, 1, 0}, {3.5, 4.5, 0});
  // (3.5,4.5) is the centre of a free cell whose four side neighbours are blocked; its
  // diagonal neighbours are free but reachable only through pinches: unreachable.
  EXPECT_EQ(run(s).status, fw::PlanStatus::no_path);
}

TEST(CsoPlanner, StatusesForStartAndGoal) {
  const std::vector<fw::Polygon> obs{fw::rectangle(4, 4, 2, 2)};
  EXPECT_EQ(run(scene({{0, 0}, {10, 10}}, {}, obs, {5, 5, 0}, {8, 8, 0})).status, fw::PlanStatus::invalid_start);
  EXPECT_EQ(run(scene({{0, 0}, {10, 10}}, {}, obs, {1, 1, 0}, {5, 4.5, 0})).status, fw::PlanStatus::invalid_goal);
  EXPECT_EQ(run(scene({{0, 0}, {10, 10}}, {}, obs, {11, 1, 0}, {1, 1, 0})).status, fw::PlanStatus::invalid_start);
  // On the boundary is allowed, also for the world bounds.
  const fw::Plan b = run(scene({{0, 0}, {10, 10}}, {}, obs, {4, 5, 0}, {10, 5, 0}));
  ASSERT_EQ(b.status, fw::PlanStatus::found);
  // (4,5) -> (4,6) along the edge -> (6,6) -> (10,5): 1 + 2 + sqrt(4^2 + 1^2).
  EXPECT_NEAR(b.length, 3 + std::sqrt(17.0), 1e-9);
}

TEST(CsoPlanner, WalledInGoalHasNoPath) {
  // Four overlapping bars close a frame around the goal.
  std::vector<fw::Polygon> walls{fw::rectangle(4, 4, 4, 0.5), fw::rectangle(4, 7.5, 4, 0.5),
                                 fw::rectangle(4, 4, 0.5, 4), fw::rectangle(7.5, 4, 0.5, 4)};
  const auto s = scene({{0, 0}, {10, 10}}, fw::rectangle(-0.1, -0.1, 0.2, 0.2), walls, {1, 1, 0}, {6, 6, 0});
  const fw::Plan p = run(s);
  EXPECT_EQ(p.status, fw::PlanStatus::no_path);
  EXPECT_FALSE(p.message.empty());
  EXPECT_TRUE(p.waypoints.empty());
}

TEST(CsoPlanner, MarginKeepsClearance) {
  const fw::Polygon tri{{{-0.3, -0.2}, {0.3, -0.2}, {0.0, 0.3}}};
  auto s = scene({{0, 0}, {10, 6}}, tri, {fw::rectangle(4, 2, 2, 2)}, {1, 3, 0}, {9, 3, 0});
  s.planner["margin"] = 0.1;  // scenario default
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_EQ(p.margin, 0.1);
  ASSERT_TRUE(p.min_clearance.has_value());
  EXPECT_GE(*p.min_clearance, 0.1 - 1e-12);
  EXPECT_LE(*p.min_clearance, 0.1 * 1.001 + 1e-9);
  EXPECT_GT(p.length, 2 * std::sqrt(8.73) + 2.6);
  // An override wins over the scenario default.
  const fw::Plan q = run(s, {{"margin", 0.0}});
  EXPECT_EQ(q.margin, 0.0);
  EXPECT_NEAR(q.length, 2 * std::sqrt(8.73) + 2.6, 1e-9);
}

TEST(CsoPlanner, SearchAlgorithmsAgreeOrStayValid) {
  const auto s =
      scene({{0, 0}, {10, 9}}, {}, {fw::rectangle(4, 1, 2, 3), fw::rectangle(4, 5, 2, 3)}, {1, 2, 0}, {9, 7, 0});
  const double best = run(s, {{"search", std::string("dijkstra")}}).length;
  EXPECT_NEAR(run(s, {{"search", std::string("astar")}}).length, best, 1e-12);
  for (const char* alg : {"bfs", "best-first"}) {
    const fw::Plan p = run(s, {{"search", std::string(alg)}});
    ASSERT_EQ(p.status, fw::PlanStatus::found) << alg;
    EXPECT_EQ(p.search, alg);
    EXPECT_GE(p.length, best - 1e-12) << alg;
  }
}

TEST(CsoPlanner, GoalOrientationNeedsRotation) {
  const auto s = scene({{0, 0}, {10, 10}}, fw::rectangle(-0.2, -0.1, 0.4, 0.2), {fw::rectangle(4, 4, 2, 2)},
                       {2, 5, 0.5}, {8, 5, 1.0});
  // Translation alone cannot turn the robot to the goal's orientation.
  const fw::Plan off = run(s, {{"rotation", false}});
  EXPECT_EQ(off.status, fw::PlanStatus::no_path);
  EXPECT_NE(off.message.find("translation alone cannot turn"), std::string::npos) << off.message;
  // With rotation (the default) the plan ends at the goal pose, turning in place.
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_EQ(p.waypoints.front(), s.start);
  EXPECT_EQ(p.waypoints.back(), s.goal);
  EXPECT_NE(std::find(p.motions.begin(), p.motions.end(), fw::Motion::rotate), p.motions.end());
}

TEST(CsoPlanner, GeometryAndAlternatives) {
  const auto s = scene({{0, 0}, {10, 10}}, {}, {fw::rectangle(4, 4, 2, 2)}, {2, 5, 0}, {8, 5, 0});
  const fw::Plan p = run(s, {{"geometry", true}, {"alternatives", 2.0}});
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  ASSERT_TRUE(p.geometry.has_value());
  EXPECT_EQ(p.geometry->cso.size(), 3u);  // the square, the wall frame's outside and inside
  EXPECT_FALSE(p.geometry->roadmap.empty());
  // Above and below the square are the two distinct routes of equal length.
  ASSERT_GE(p.alternatives.size(), 1u);
  const auto& alt = p.alternatives[0];
  EXPECT_NEAR(fw::path_length(alt), p.length, 1e-9);
  EXPECT_NE(alt[1].y > 5, p.waypoints[1].y > 5);
  for (const auto& a : p.alternatives) {
    EXPECT_EQ(a.front(), p.waypoints.front());
    EXPECT_EQ(a.back(), p.waypoints.back());
    EXPECT_GE(fw::path_length(a), p.length - 1e-9);
  }
}

TEST(CsoPlanner, StartEqualsGoal) {
  const auto s = scene({{0, 0}, {10, 10}}, {}, {fw::rectangle(4, 4, 2, 2)}, {2, 5, 0}, {2, 5, 0});
  const fw::Plan p = run(s);
  ASSERT_EQ(p.status, fw::PlanStatus::found);
  EXPECT_EQ(p.length, 0.0);
  EXPECT_EQ(p.waypoints.size(), 2u);
}

TEST(CsoPlanner, RobotTooLargeForTheWorld) {
  const auto s = scene({{0, 0}, {1, 1}}, fw::rectangle(-1, -1, 2, 2), {}, {0.5, 0.5, 0}, {0.6, 0.5, 0});
  EXPECT_EQ(run(s).status, fw::PlanStatus::invalid_start);
}

TEST(CsoPlanner, SpaceIsReusedAcrossQueries) {
  const auto s = scene({{0, 0}, {10, 10}}, {}, {fw::rectangle(4, 4, 2, 2)}, {2, 5, 0}, {8, 5, 0});
  const fp::CsoSpace space(s, 0.0, 0.0);
  const auto a = space.query({2, 5}, {8, 5}, fp::SearchAlgorithm::astar);
  const auto b = space.query({5, 2}, {5, 8}, fp::SearchAlgorithm::dijkstra);
  ASSERT_EQ(a.status, fw::PlanStatus::found);
  ASSERT_EQ(b.status, fw::PlanStatus::found);
  EXPECT_NEAR(a.length, 2 * std::sqrt(5.0) + 2, 1e-12);
  EXPECT_NEAR(b.length, 2 * std::sqrt(5.0) + 2, 1e-12);
  EXPECT_GE(space.preprocess_ms(), 0.0);
}

TEST(CsoPlanner, BundledScenariosMeetTheirExpectations) {
  for (const char* name : {"figure1-triangle", "narrow-gap", "triangle-field", "bug-trap", "rooms-doors",
                           "corridor-passage", "maze", "unreachable", "open-space"}) {
    const fw::Scenario s = fw::scenarios::load_scenario(std::string(FREEWAY_SCENARIO_DIR) + "/" + name + ".json");
    const fw::Plan p = run(s);
    const fw::Expectation& e = s.expect.for_method("cso");
    if (e.status) {
      EXPECT_EQ(fw::to_string(p.status), *e.status) << name;
    }
    if (e.length) {
      EXPECT_NEAR(p.length, *e.length, e.tol) << name;
    }
    if (e.min_clearance && p.min_clearance) {
      EXPECT_GE(*p.min_clearance, *e.min_clearance - 1e-12) << name;
    }
    if (p.found() && p.min_clearance) {
      EXPECT_GE(*p.min_clearance, p.margin - 1e-9) << name;
    }
  }
}

TEST(CsoPlanner, ZeroWidthPassageIsClosed) {
  // A 0.6 m passage for a 0.5 m square robot. Without margin the C-space passage is
  // 2.95 < y < 3.05 and the straight path of 18 m is found. With a margin of 0.05 m the
  // grown jaws meet along y = 3 (they overlap slightly, as the margin polygon contains
  // the disk): like a pinch, a zero-width passage is closed.
  auto s = scene({{0, 0}, {20, 6}}, fw::rectangle(-0.25, -0.25, 0.5, 0.5),
                 {fw::rectangle(9, 0, 1, 2.7), fw::rectangle(9, 3.3, 1, 2.7)}, {1, 3, 0}, {19, 3, 0});
  s.planner["margin"] = 0.05;
  const fw::Plan p0 = run(s, {{"margin", 0.0}});
  ASSERT_EQ(p0.status, fw::PlanStatus::found);
  EXPECT_NEAR(p0.length, 18.0, 1e-9);
  ASSERT_TRUE(p0.min_clearance.has_value());
  EXPECT_NEAR(*p0.min_clearance, 0.05, 1e-12);
  EXPECT_EQ(run(s, {{"margin", 0.049}}).status, fw::PlanStatus::found);
  EXPECT_EQ(run(s).status, fw::PlanStatus::no_path);
}
