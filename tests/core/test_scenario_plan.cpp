#include <gtest/gtest.h>

#include <cmath>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway {
namespace {

TEST(Params, TypedLookupWithFallback) {
  const ParamMap m{{"eps", 0.25}, {"name", std::string("astar")}, {"smooth", true}};
  EXPECT_EQ(param_number(m, "eps", 1.0), 0.25);
  EXPECT_EQ(param_number(m, "missing", 1.0), 1.0);
  EXPECT_EQ(param_number(m, "name", 3.0), 3.0);    // wrong type
  EXPECT_EQ(param_number(m, "smooth", 3.0), 3.0);  // a bool is not a number
  EXPECT_EQ(param_string(m, "name", "x"), "astar");
  EXPECT_EQ(param_string(m, "eps", "x"), "x");
  EXPECT_EQ(param_string(m, "missing", "dijkstra"), "dijkstra");
  EXPECT_TRUE(param_bool(m, "smooth", false));
  EXPECT_FALSE(param_bool(m, "eps", false));
  EXPECT_TRUE(param_bool(m, "missing", true));
}

TEST(Robot, RadiusIsFarthestVertex) {
  Robot r;
  EXPECT_TRUE(r.is_point());
  EXPECT_EQ(r.radius(), 0.0);
  r.polygon = rectangle(-1, -0.5, 4, 1);  // farthest corner (3, +-0.5)
  EXPECT_DOUBLE_EQ(r.radius(), std::hypot(3.0, 0.5));
  r.polygon = rectangle(2, 2, 1, 1);  // origin outside the robot
  EXPECT_DOUBLE_EQ(r.radius(), std::hypot(3.0, 3.0));
}

TEST(Expectation, ForMethodOverrides) {
  Expectation e;
  e.status = "found";
  e.length = 10.0;
  Expectation grid;
  grid.status = "found";
  grid.length = 12.5;
  e.methods["grid"] = grid;
  EXPECT_EQ(&e.for_method("visibility"), &e);
  EXPECT_EQ(e.for_method("grid").length, 12.5);
  EXPECT_EQ(e.for_method("").length, 10.0);
}

TEST(Scenario, FinalizeNormalisesAndDecomposes) {
  Scenario s;
  s.robot.polygon = Polygon{{{0, 0}, {0, 1}, {1, 1}, {1, 0}, {0.5, 0}}};  // clockwise, collinear
  Obstacle l{"L", Polygon{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}}}, {}};
  s.obstacles.push_back(l);
  s.obstacles.push_back(Obstacle{"box", rectangle(5, 5, 1, 1), {}});
  EXPECT_EQ(s.vertex_count(), 5u + 7u + 4u);
  finalize(s);
  EXPECT_EQ(s.robot.polygon.size(), 4u);
  EXPECT_GT(signed_area(s.robot.polygon), 0);
  ASSERT_EQ(s.robot.pieces.size(), 1u);
  EXPECT_EQ(s.obstacles[0].polygon.size(), 6u);
  EXPECT_EQ(s.obstacles[0].pieces.size(), 2u);
  double a = 0;
  for (const Polygon& p : s.obstacles[0].pieces) a += area(p);
  EXPECT_DOUBLE_EQ(a, 3.0);
  ASSERT_EQ(s.obstacles[1].pieces.size(), 1u);
  EXPECT_EQ(s.obstacles[1].pieces[0], rectangle(5, 5, 1, 1));
  EXPECT_EQ(s.vertex_count(), 4u + 6u + 4u);

  Scenario point;
  point.obstacles.push_back(Obstacle{"t", Polygon{{{0, 0}, {1, 0}, {0, 1}}}, {}});
  finalize(point);
  EXPECT_TRUE(point.robot.is_point());
  EXPECT_TRUE(point.robot.pieces.empty());
  EXPECT_EQ(point.vertex_count(), 3u);
}

TEST(Plan, StatusAndMotionNamesRoundTrip) {
  for (PlanStatus s : {PlanStatus::found, PlanStatus::no_path, PlanStatus::invalid_start, PlanStatus::invalid_goal,
                       PlanStatus::timeout}) {
    EXPECT_EQ(parse_plan_status(to_string(s)), s);
  }
  EXPECT_EQ(to_string(PlanStatus::no_path), "no_path");
  EXPECT_EQ(to_string(PlanStatus::invalid_goal), "invalid_goal");
  EXPECT_EQ(parse_plan_status("timeout"), PlanStatus::timeout);
  EXPECT_FALSE(parse_plan_status("Found"));
  EXPECT_FALSE(parse_plan_status(""));
  EXPECT_EQ(to_string(Motion::rotate), "rotate");
  EXPECT_EQ(parse_motion("translate"), Motion::translate);
  EXPECT_FALSE(parse_motion("slide"));
}

TEST(Plan, PathLengthSumsTranslations) {
  EXPECT_EQ(path_length({}), 0.0);
  EXPECT_EQ(path_length({Pose{1, 1, 0}}), 0.0);
  // A rotation in place adds nothing.
  EXPECT_DOUBLE_EQ(path_length({Pose{0, 0, 0}, Pose{3, 4, 0}, Pose{3, 4, 1.5}, Pose{3, 5, 1.5}}), 6.0);
  Plan p;
  EXPECT_FALSE(p.found());
  p.status = PlanStatus::found;
  EXPECT_TRUE(p.found());
}

}  // namespace
}  // namespace freeway
