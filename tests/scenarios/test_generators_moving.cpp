// The generators of moving worlds: traffic (blocks crossing at random speeds) and doors
// (a wall whose doors open and close).

#include <cmath>
#include <stdexcept>
#include <string>

#include "freeway/core/moving_check.hpp"
#include "freeway/scenarios/generators.hpp"
#include "support_files.hpp"

namespace freeway::scenarios {
namespace {

/// A robot waiting at `p` for `seconds` is never touched.
bool never_touched_at(const Scenario& s, const Pose& p, double seconds) {
  return check_timed_motion(s, {p, p}, {0, seconds}).collision_free;
}

TEST(MovingGenerators, TrafficIsSeededAndKeepsStartAndGoalClear) {
  const GeneratedScenario a = generate("traffic", {{"obstacles", 5.0}}, 7);
  const GeneratedScenario b = generate("traffic", {{"obstacles", 5.0}}, 7);
  EXPECT_EQ(a.document.dump(), b.document.dump());
  EXPECT_NE(a.document.dump(), generate("traffic", {{"obstacles", 5.0}}, 8).document.dump());
  const Scenario& s = a.scenario;
  ASSERT_EQ(s.obstacles.size(), 5u);
  for (const Obstacle& o : s.obstacles) {
    ASSERT_TRUE(o.moves()) << o.name;
    EXPECT_EQ(o.motion->repeat, Repeat::loop);
    // Speeds within the declared range (each leg at one speed).
    const double v = std::abs(o.motion->rate_at(0.0).dy);
    EXPECT_GE(v, 0.3 - 1e-3) << o.name;
    EXPECT_LE(v, 1.5 + 1e-3) << o.name;
  }
  // The file written reads back to the same motions.
  const Scenario again = parse_scenario(a.document.dump(), "traffic.json", "");
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    EXPECT_EQ(again.obstacles[i].motion->keyframes, s.obstacles[i].motion->keyframes);
  }
  EXPECT_TRUE(never_touched_at(s, s.start, 60));
  EXPECT_TRUE(never_touched_at(s, s.goal, 60));
  EXPECT_THROW(generate("traffic", {{"speed_min", 2.0}, {"speed_max", 1.0}}, 1), std::invalid_argument);
  EXPECT_THROW(generate("traffic", {{"obstacles", 40.0}}, 1), std::invalid_argument);
}

TEST(MovingGenerators, DoorsOpenAndCloseInAStaticWall) {
  const GeneratedScenario g = generate("doors", {{"doors", 2.0}}, 3);
  const Scenario& s = g.scenario;
  int doors = 0, walls = 0;
  for (const Obstacle& o : s.obstacles) {
    if (o.moves()) {
      ++doors;
      EXPECT_EQ(o.motion->repeat, Repeat::loop);
      EXPECT_GE(o.motion->period(), 4.0);
      EXPECT_LE(o.motion->period(), 10.0);
      // Fully open (slid up by the door's width, 1.2 m) for 40 % of the period.
      double open = 0;
      for (int k = 0; k < 1000; ++k) open += o.motion->at(o.motion->period() * (k + 0.5) / 1000).dy == 1.2;
      EXPECT_NEAR(open / 1000, 0.4, 2e-3) << o.name;
    } else {
      ++walls;
    }
  }
  EXPECT_EQ(doors, 2);
  EXPECT_EQ(walls, 3);
  EXPECT_TRUE(never_touched_at(s, s.start, 30));
  EXPECT_TRUE(never_touched_at(s, s.goal, 30));
  EXPECT_EQ(g.document.dump(), generate("doors", {{"doors", 2.0}}, 3).document.dump());
  EXPECT_THROW(generate("doors", {{"doors", 10.0}}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace freeway::scenarios
