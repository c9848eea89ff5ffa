// Planning in time (planner/timing, the space-time grid): scenes with known arrival times
// (a sliding door, a door that never opens, a crossing that is waited out), a ping-pong
// pendulum's period, and a brute-force check of every timed plan on small random worlds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "freeway/core/distance.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

fw::ObstacleMotion motion(std::vector<fw::Keyframe> keys, fw::Repeat repeat = fw::Repeat::once, fw::Vec2 pivot = {}) {
  fw::ObstacleMotion m;
  m.keyframes = std::move(keys);
  m.repeat = repeat;
  m.pivot = pivot;
  return m;
}

/// A corridor [0, 10] x [0, 2] with the robot (a square of half side `half`, none: a
/// point) going from (1, 1) to (9, 1) at 1 m/s.
fw::Scenario corridor(double half, std::vector<fw::Obstacle> obstacles, double height = 2.0) {
  fw::Scenario s;
  s.name = "timing";
  s.bounds = {{0, 0}, {10, height}};
  if (half > 0) s.robot.polygon = fw::rectangle(-half, -half, 2 * half, 2 * half);
  s.obstacles = std::move(obstacles);
  s.start = {1, 1, 0};
  s.goal = {9, 1, 0};
  s.sim["max_speed"] = 1.0;
  s.sim["max_turn_rate"] = 1.0;
  fw::finalize(s);
  return s;
}

fw::Obstacle obstacle(std::string name, fw::Polygon p, std::optional<fw::ObstacleMotion> m) {
  fw::Obstacle o;
  o.name = std::move(name);
  o.polygon = std::move(p);
  o.motion = std::move(m);
  return o;
}

fw::Plan run(const std::string& method, const fw::Scenario& s, fw::ParamMap overrides = {}) {
  const fp::PlannerInfo* info = fp::find_planner(method);
  EXPECT_NE(info, nullptr);
  return fp::run_planner(*info, s, fp::resolve_options(*info, s.planner, overrides));
}

/// The pose of a timed plan at time t (the shared timed-plan semantics).
fw::Pose pose_at(const fw::Plan& p, double t) {
  if (t <= p.times.front()) return p.waypoints.front();
  for (std::size_t i = 0; i + 1 < p.times.size(); ++i) {
    if (t > p.times[i + 1]) continue;
    const double dt = p.times[i + 1] - p.times[i];
    if (!(dt > 0)) return p.waypoints[i + 1];
    const double f = (t - p.times[i]) / dt;
    const fw::Pose& a = p.waypoints[i];
    const fw::Pose& b = p.waypoints[i + 1];
    return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * fw::wrap_angle(b.theta - a.theta)};
  }
  return p.waypoints.back();
}

/// Samples the timed plan every `step` seconds (and at every waypoint time): the smallest
/// distance between the robot and a moving obstacle (exact convex distances), and checks
/// the schedule's form and limits.
double sampled_clearance(const fw::Scenario& s, const fw::Plan& p, double step = 2e-3) {
  EXPECT_EQ(p.times.size(), p.waypoints.size());
  EXPECT_EQ(p.motions.size() + 1, p.waypoints.size());
  EXPECT_EQ(p.times.front(), 0.0);
  const fw::MotionLimits lim = fw::motion_limits(s.sim, s.robot);
  for (std::size_t i = 0; i + 1 < p.times.size(); ++i) {
    const double dt = p.times[i + 1] - p.times[i];
    EXPECT_GE(dt, 0.0);
    const double d = fw::distance(p.waypoints[i].position(), p.waypoints[i + 1].position());
    const double turn = std::abs(fw::wrap_angle(p.waypoints[i + 1].theta - p.waypoints[i].theta));
    if (dt == 0.0) {
      EXPECT_EQ(d, 0.0);
      EXPECT_EQ(turn, 0.0);
    } else {
      EXPECT_LE(d / dt, lim.max_speed * (1 + 1e-9)) << "segment " << i;
      EXPECT_LE(turn / dt, lim.max_turn_rate * (1 + 1e-9)) << "segment " << i;
    }
  }
  std::vector<double> times;
  for (double t = 0; t < p.times.back(); t += step) times.push_back(t);
  times.insert(times.end(), p.times.begin(), p.times.end());
  double best = std::numeric_limits<double>::infinity();
  for (double t : times) {
    const fw::Pose pose = pose_at(p, t);
    std::vector<fw::Polygon> robot;
    for (const fw::Polygon& piece : s.robot.pieces) robot.push_back(fw::transformed(piece, pose));
    for (const fw::Obstacle& o : s.obstacles) {
      if (!o.moves()) continue;
      for (const fw::Polygon& piece : o.pieces_at(t)) {
        if (robot.empty()) best = std::min(best, fw::point_polygon_distance(pose.position(), piece).distance);
        for (const fw::Polygon& r : robot) best = std::min(best, fw::convex_distance(r, piece).distance);
      }
    }
  }
  return best;
}

fw::Scenario static_world_of(const fw::Scenario& s) {
  return fp::static_world(s);
}

bool waits(const fw::Plan& p) {
  for (std::size_t i = 0; i + 1 < p.waypoints.size(); ++i)
    if (p.waypoints[i] == p.waypoints[i + 1] && p.times[i + 1] > p.times[i]) return true;
  return false;
}

/// A door across the corridor at x in [5, 5.4] that slides up 3.5 m between t = 4 and 6.
fw::Obstacle sliding_door() {
  return obstacle("door", fw::rectangle(5, 0, 0.4, 2), motion({{0, 0, 0, 0}, {4, 0, 0, 0}, {6, 0, 3.5, 0}}));
}

}  // namespace

// The door's C-obstacle (the door grown by the robot's half side 0.1) leaves the line y = 1
// when its bottom -0.1 + 1.75 (t - 4) passes 1: t* = 4 + 1.1 / 1.75. The robot reaches the
// C-obstacle's side x = 4.9 at t = 3.9, waits there until t*, then drives the 4.1 m left.
TEST(Timing, SlidingDoorArrivesAtTheAnalyticTime) {
  const fw::Scenario s = corridor(0.1, {sliding_door()});
  const double expected = 4.0 + 1.1 / 1.75 + 4.1;
  for (const std::string method : {"cso", "ep", "grid"}) {
    const fw::Plan p = run(method, s);
    ASSERT_TRUE(p.found()) << method << ": " << p.message;
    ASSERT_TRUE(p.timed()) << method;
    if (method == "grid") {
      // Its path runs half a cell off the centre line, a little longer and later.
      EXPECT_GE(p.times.back(), expected - 0.05) << method;
      EXPECT_LE(p.times.back(), expected + 0.1) << method;
    } else {
      EXPECT_NEAR(p.times.back(), expected, 1e-6) << method;
    }
    EXPECT_TRUE(waits(p)) << method;
    EXPECT_GE(sampled_clearance(s, p), -1e-9) << method;
    EXPECT_EQ(p.waypoints.front(), s.start);
    EXPECT_EQ(p.waypoints.back().position(), s.goal.position());
  }
  // The wait is at x = 4.9 from t = 3.9 to t*.
  const fw::Plan p = run("cso", s);
  const auto w =
      std::find_if(p.waypoints.begin(), p.waypoints.end() - 1, [&](const fw::Pose& q) { return q == *(&q + 1); });
  ASSERT_NE(w, p.waypoints.end() - 1);
  const std::size_t i = static_cast<std::size_t>(w - p.waypoints.begin());
  EXPECT_NEAR(w->x, 4.9, 1e-12);
  EXPECT_NEAR(p.times[i], 3.9, 1e-9);
  EXPECT_NEAR(p.times[i + 1], 4.0 + 1.1 / 1.75, 1e-9);
}

// With the motion ignored, the plan is the static one through the closed door, untimed.
TEST(Timing, IgnoringMotionPlansInTheWorldAtTimeZero) {
  const fw::Scenario s = corridor(0.1, {sliding_door()});
  const fw::Plan p = run("cso", s, {{"moving", std::string("ignore")}});
  EXPECT_EQ(p.status, fw::PlanStatus::no_path);  // the door closes the corridor at t = 0
  EXPECT_FALSE(p.timed());
  fw::Scenario later = corridor(
      0.1, {obstacle("door", fw::rectangle(5, -3.5, 0.4, 2), motion({{0, 0, 0, 0}, {4, 0, 0, 0}, {6, 0, 3.5, 0}}))});
  const fw::Plan q = run("cso", later, {{"moving", std::string("ignore")}});
  ASSERT_TRUE(q.found());
  EXPECT_FALSE(q.timed());
  EXPECT_EQ(q.waypoints.size(), 2u);  // straight through where the door will be
}

// A door that only rattles in its frame (ping-pong by 0.3 m) never opens the corridor.
TEST(Timing, DoorThatNeverOpensIsNoPathWithAReason) {
  const fw::Scenario s = corridor(0.1, {obstacle("door", fw::rectangle(5, 0, 0.4, 2),
                                                 motion({{0, 0, 0, 0}, {2, 0, 0.3, 0}}, fw::Repeat::ping_pong))});
  for (const auto& [method, overrides] : std::vector<std::pair<std::string, fw::ParamMap>>{
           {"cso", {}},
           {"ep", {}},
           {"grid", {}},
           {"grid", {{"timing", std::string("spacetime")}, {"resolution", 0.2}}}}) {
    const fw::Plan p = run(method, s, overrides);
    EXPECT_EQ(p.status, fw::PlanStatus::no_path) << method;
    EXPECT_FALSE(p.timed());
    EXPECT_TRUE(p.waypoints.empty());
    if (overrides.empty()) {
      EXPECT_NE(p.message.find("\"door\""), std::string::npos) << p.message;
      EXPECT_NE(p.message.find("blocks"), std::string::npos) << p.message;
    }
  }
}

// A door that stays shut once it has closed (at t = 1, before the robot gets there): the
// reason names it and says it blocks until the horizon.
TEST(Timing, DoorShutForGoodNamesTheObstacleAndTime) {
  const fw::Scenario s =
      corridor(0.1, {obstacle("gate", fw::rectangle(5, 2.5, 0.4, 2), motion({{0, 0, 0, 0}, {1, 0, -2.5, 0}}))});
  const fw::Plan p = run("cso", s);
  EXPECT_EQ(p.status, fw::PlanStatus::no_path);
  EXPECT_NE(p.message.find("\"gate\" blocks it at (4.9, 1)"), std::string::npos) << p.message;
  EXPECT_NE(p.message.find("the horizon"), std::string::npos) << p.message;
}

TEST(Timing, ObstacleOverTheStartAtTimeZeroIsInvalidStart) {
  const fw::Scenario s =
      corridor(0.1, {obstacle("bus", fw::rectangle(0.5, 0.5, 1, 1), motion({{0, 0, 0, 0}, {2, 5, 0, 0}}))});
  for (const std::string method : {"cso", "ep", "grid"}) {
    const fw::Plan p = run(method, s);
    EXPECT_EQ(p.status, fw::PlanStatus::invalid_start) << method;
    EXPECT_NE(p.message.find("\"bus\""), std::string::npos) << p.message;
  }
  const fw::Plan g = run("grid", s, {{"timing", std::string("spacetime")}});
  EXPECT_EQ(g.status, fw::PlanStatus::invalid_start);
}

// A corridor [0, 10] x [0, 3] with a pillar [4, 6] x [1, 2.5]: the short route runs under
// it at y = 0.9, the detour over it is 2 sqrt(9 + 1.6^2) + 2 = 8.8 m. A block rises into the
// lower channel at x in [4.5, 5.5] (up to y = 1.05) between t = 3 and 3.5 and drops out
// between t = 4 and 4.5: for the point robot at y = 0.9 it is there from 3 + 1.1 / 2.5 to
// 4 + 0.15 / 2.5. The robot drives to x = 4.5 (t = 3.5), waits until 4 + 0.15 / 2.5 and
// arrives 4.5 s later, before the 8.8 s the detour would take.
TEST(Timing, CrossingIsWaitedOutWhenThatIsFasterThanTheDetour) {
  fw::Scenario s =
      corridor(0.0,
               {obstacle("pillar", fw::rectangle(4, 1, 2, 1.5), std::nullopt),
                obstacle("block", fw::rectangle(4.5, -1.2, 1, 1),
                         motion({{0, 0, 0, 0}, {3, 0, 0, 0}, {3.5, 0, 1.25, 0}, {4, 0, 1.25, 0}, {4.5, 0, 0, 0}}))},
               3.0);
  s.start = {1, 0.9, 0};
  s.goal = {9, 0.9, 0};
  const double expected = 4.0 + 0.15 / 2.5 + 4.5;
  const fw::Plan p = run("cso", s, {{"alternatives", 6.0}, {"rotation", false}});
  ASSERT_TRUE(p.found()) << p.message;
  EXPECT_NEAR(p.times.back(), expected, 1e-6);
  EXPECT_TRUE(waits(p));
  double detour = std::numeric_limits<double>::infinity();
  for (const auto& route : p.alternatives)
    if (std::any_of(route.begin(), route.end(), [](const fw::Pose& q) { return q.y > 2.0; }))
      detour = std::min(detour, fw::path_length(route));
  EXPECT_NEAR(detour, 2 * std::sqrt(9 + 1.6 * 1.6) + 2, 1e-9);
  EXPECT_LT(p.times.back(), detour);
  EXPECT_GE(sampled_clearance(s, p), -1e-9);
  for (const fw::Pose& w : p.waypoints) EXPECT_EQ(w.y, 0.9);  // the short route, no detour
}

// When the best route cannot be timed, the next ones are: the block stays in the lower
// channel for good, every route under the pillar is blocked, and the plan takes the detour
// over it at full speed.
TEST(Timing, UntimeableRouteFallsBackToTheNextAlternative) {
  fw::Scenario s = corridor(
      0.0,
      {obstacle("pillar", fw::rectangle(4, 1, 2, 1.5), std::nullopt),
       obstacle("block", fw::rectangle(4.5, -1.2, 1, 1), motion({{0, 0, 0, 0}, {3, 0, 0, 0}, {3.5, 0, 1.25, 0}}))},
      3.0);
  s.start = {1, 0.9, 0};
  s.goal = {9, 0.9, 0};
  const fw::Plan p = run("cso", s, {{"alternatives", 6.0}, {"rotation", false}});
  ASSERT_TRUE(p.found()) << p.message;
  EXPECT_NEAR(p.times.back(), 2 * std::sqrt(9 + 1.6 * 1.6) + 2, 1e-9);
  EXPECT_NEAR(p.length, 2 * std::sqrt(9 + 1.6 * 1.6) + 2, 1e-9);
  EXPECT_FALSE(waits(p));
  const fw::Plan none = run("cso", s, {{"alternatives", 0.0}, {"rotation", false}});
  EXPECT_EQ(none.status, fw::PlanStatus::no_path);
  EXPECT_NE(none.message.find("\"block\""), std::string::npos) << none.message;
}

// A pendulum swinging 0.8 rad and back (ping-pong) repeats exactly every 4 s.
TEST(Timing, PingPongPendulumPeriodIsExact) {
  const fw::ObstacleMotion m = motion({{0, 0, 0, 0}, {2, 0, 0, 0.8}}, fw::Repeat::ping_pong, {5, 2});
  EXPECT_EQ(m.period(), 4.0);
  for (double t : {0.0, 0.3, 1.0, 1.7, 2.0, 2.5, 3.9}) {
    for (int k = 1; k <= 3; ++k) EXPECT_NEAR(m.at(t + 4.0 * k).dtheta, m.at(t).dtheta, 1e-12) << t;
    EXPECT_NEAR(m.at(4.0 - t).dtheta, m.at(t).dtheta, 1e-12) << t;  // the swing back mirrors the swing out
  }
  EXPECT_EQ(m.at(2.0).dtheta, 0.8);
  EXPECT_EQ(m.at(4.0).dtheta, 0.0);
  EXPECT_EQ(m.at(8.0).dtheta, 0.0);
  // A gate hinged at (5, 0) across the corridor swings open (flat along the floor, 1.5 rad)
  // in the first second, stays open until t = 7, swings shut in the eighth second and
  // again (ping-pong, period 8): the robot drives through at full speed, arriving at 8 s.
  const fw::Obstacle gate =
      obstacle("gate", fw::rectangle(4.95, 0.0, 0.1, 2.0),
               motion({{0, 0, 0, 0}, {1, 0, 0, 1.5}, {4, 0, 0, 1.5}}, fw::Repeat::ping_pong, {5, 0}));
  EXPECT_EQ(gate.motion->period(), 8.0);
  EXPECT_EQ(gate.motion->at(7.0).dtheta, 1.5);
  EXPECT_EQ(gate.motion->at(16.0).dtheta, 0.0);
  EXPECT_NEAR(gate.motion->at(16.5).dtheta, 0.75, 1e-12);
  const fw::Scenario s = corridor(0.1, {gate});
  for (const std::string method : {"cso", "grid"}) {
    const fw::Plan p = run(method, s, {{"margin", 0.05}});
    ASSERT_TRUE(p.found()) << method << ": " << p.message;
    if (method == "cso") {
      EXPECT_NEAR(p.times.back(), 8.0, 1e-9);
    }
    EXPECT_GE(sampled_clearance(s, p), 0.05 - 1e-9) << method;
  }
  // Opening only at t = 5 to 6, the gate is waited for, out of its sweep.
  const fw::Scenario late = corridor(
      0.1,
      {obstacle("gate", fw::rectangle(4.95, 0.0, 0.1, 2.0),
                motion({{0, 0, 0, 0}, {5, 0, 0, 0}, {6, 0, 0, 1.5}, {9, 0, 0, 1.5}}, fw::Repeat::ping_pong, {5, 0}))});
  for (const std::string method : {"cso", "grid"}) {
    const fw::Plan p = run(method, late, {{"margin", 0.05}});
    ASSERT_TRUE(p.found()) << method << ": " << p.message;
    EXPECT_TRUE(waits(p)) << method;
    EXPECT_GT(p.times.back(), 8.0 + 1.16 / 1.5);
    EXPECT_GE(sampled_clearance(late, p), 0.05 - 1e-9) << method;
  }
}

// Brute force on small random worlds (seeded): every found timed plan, sampled every 2 ms,
// keeps the margin from every moving obstacle (exact distances), and on the space-time grid
// plan's own path the decomposition's arrival is no later than the grid's.
TEST(Timing, RandomWorldsKeepTheMarginAndTheExactScheduleIsNoSlower) {
  std::mt19937 rng(20261221);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const double margin = 0.05;
  int found = 0, compared = 0;
  for (int world = 0; world < 12; ++world) {
    fw::Scenario s;
    s.name = "random-" + std::to_string(world);
    s.bounds = {{0, 0}, {8, 5}};
    s.robot.polygon =
        world % 2 ? fw::rectangle(-0.15, -0.15, 0.3, 0.3) : fw::Polygon{{{-0.2, -0.15}, {0.2, 0}, {-0.2, 0.15}}};
    s.start = {0.5, 2.5, 0};
    s.goal = {7.5, 2.5, 0};
    s.sim["max_speed"] = 1.0;
    s.sim["max_turn_rate"] = 1.0;
    s.obstacles.push_back(obstacle("rock", fw::rectangle(uni(2.5, 5), uni(0.2, 1.2), 0.6, 0.6), std::nullopt));
    for (int k = 0; k < 3; ++k) {
      const double w = uni(0.3, 0.9), h = uni(0.3, 0.9);
      const fw::Polygon p = fw::rectangle(uni(2, 6), uni(0.3, 4.7) - h / 2, w, h);
      std::vector<fw::Keyframe> keys{{0, 0, 0, 0}};
      double t = 0;
      const int n = 1 + static_cast<int>(rng() % 3);
      for (int j = 0; j < n; ++j) {
        t += uni(0.8, 3.0);
        keys.push_back({t, uni(-2.5, 2.5), uni(-2.5, 2.5), k == 2 ? uni(-1.5, 1.5) : 0.0});
      }
      const fw::Repeat r = static_cast<fw::Repeat>(rng() % 3);
      if (r == fw::Repeat::loop) keys.push_back({t + uni(0.8, 2.0), 0, 0, 0});
      s.obstacles.push_back(obstacle("mover-" + std::to_string(k), p, motion(keys, r, fw::centroid(p))));
    }
    fw::finalize(s);
    for (const auto& [method, overrides] : std::vector<std::pair<std::string, fw::ParamMap>>{
             {"cso", {{"rotation", false}, {"alternatives", 2.0}}},
             {"grid", {{"resolution", 0.1}}},
             {"grid", {{"resolution", 0.1}, {"timing", std::string("spacetime")}}}}) {
      fw::ParamMap o = overrides;
      o["margin"] = margin;
      const fw::Plan p = run(method, s, o);
      if (!p.found()) continue;
      ++found;
      ASSERT_TRUE(p.timed()) << s.name << " " << method;
      EXPECT_GE(sampled_clearance(s, p), margin - 1e-9) << s.name << " " << method;
      if (o.count("timing")) {
        // The grid plan's path without its waits, timed exactly.
        std::vector<fw::Pose> path{p.waypoints.front()};
        for (const fw::Pose& w : p.waypoints)
          if (!(w == path.back())) path.push_back(w);
        std::vector<fw::Motion> motions(path.size() - 1, fw::Motion::translate);
        fp::TimingOptions t;
        t.margin = margin;
        t.limits = fw::motion_limits(s.sim, s.robot);
        const fp::TimingResult exact = fp::time_path(s, path, motions, t);
        ASSERT_EQ(exact.status, fw::PlanStatus::found) << s.name << ": " << exact.message;
        EXPECT_LE(exact.arrival, p.times.back() + 1e-9) << s.name;
        ++compared;
      }
    }
  }
  EXPECT_GE(found, 12);
  EXPECT_GE(compared, 4);
}

// The space-time grid finds the sliding door's wait too, no earlier than the exact arrival
// and within its discretisation (cells of 0.1 m, steps of 0.05 s) of it.
TEST(Timing, SpaceTimeGridWaitsForTheSlidingDoor) {
  const fw::Scenario s = corridor(0.1, {sliding_door()});
  const fw::Plan p = run("grid", s, {{"timing", std::string("spacetime")}, {"resolution", 0.1}});
  ASSERT_TRUE(p.found()) << p.message;
  const double exact = 4.0 + 1.1 / 1.75 + 4.1;
  EXPECT_GE(p.times.back(), exact - 1e-9);
  EXPECT_LE(p.times.back(), exact + 0.5);
  EXPECT_GE(sampled_clearance(s, p), -1e-9);
}

// The forbidden region of a translating robot against a translating obstacle is the affine
// preimage of the C-obstacle: here a rectangle in (progress, time) known in closed form.
TEST(Timing, RegionOfTheSlidingDoorIsItsAffinePreimage) {
  const fw::Scenario s = corridor(0.1, {sliding_door()});
  const std::vector<fw::Pose> path{s.start, s.goal};
  const std::vector<fw::Motion> motions{fw::Motion::translate};
  fp::TimingOptions o;
  o.limits = fw::motion_limits(s.sim, s.robot);
  const std::vector<double> progress = fp::path_progress(path, motions, o.limits);
  ASSERT_EQ(progress.back(), 8.0);
  const auto regions = fp::forbidden_regions(s, path, motions, progress, o, 20.0);
  // Rising interval [4, 6]: tau in [3.9, 4.5], t up to t*.
  bool rising = false;
  for (const fp::ForbiddenRegion& r : regions) {
    if (!(r.box.min.y > 3.0 && r.box.min.y < 4.0)) continue;
    rising = true;
    EXPECT_NEAR(r.box.min.x, 3.9, 2e-9);
    EXPECT_NEAR(r.box.max.x, 4.5, 2e-9);
    EXPECT_NEAR(r.box.max.y, 4.0 + 1.1 / 1.75, 1e-12);
  }
  EXPECT_TRUE(rising);
}

// Timing honours the resource limits: a node budget that the static plan fits in but the
// regions, the schedule or the space-time search do not ends in status timeout.
TEST(Timing, NodeBudgetEndsInTimeout) {
  const fw::Scenario s = corridor(0.1, {obstacle("door", fw::rectangle(5, 0, 0.4, 2),
                                                 motion({{0, 0, 0, 0}, {0.5, 0, 0.3, 0}}, fw::Repeat::ping_pong))});
  for (const std::string method : {"cso", "grid"}) {
    for (const std::string timing : {"decomposition", "spacetime"}) {
      if (method == "cso" && timing == "spacetime") continue;
      fw::ParamMap o{{"resolution", 0.1}, {"timing", timing}};
      if (method == "cso") o = {};
      // The smallest budget the static plan fits in (bisection), and a little more.
      double lo = 0.0, hi = 1e6;
      while (hi - lo > 1.0) {
        const double mid = std::floor(0.5 * (lo + hi));
        o["node_budget"] = mid;
        (run(method, static_world_of(s), o).found() ? hi : lo) = mid;
      }
      o["node_budget"] = hi + 5.0;
      ASSERT_TRUE(run(method, static_world_of(s), o).found());
      const fw::Plan p = run(method, s, o);
      EXPECT_EQ(p.status, fw::PlanStatus::timeout) << method << " " << timing << ": " << p.message;
    }
  }
}

// A translate_rotate path is timed as it is executed: its motions keep their type, and
// between timed waypoints neither the speed nor the turn rate exceeds its limit.
TEST(Timing, TranslateRotateKeepsBothRateLimits) {
  const fw::Scenario s = corridor(0.1, {sliding_door()});
  const fw::Pose mid{0.5 * (s.start.x + s.goal.x), 0.5 * (s.start.y + s.goal.y), s.start.theta + 0.3};
  const std::vector<fw::Pose> path{s.start, mid, s.goal};
  const std::vector<fw::Motion> motions{fw::Motion::translate_rotate, fw::Motion::translate_rotate};
  fp::TimingOptions o;
  o.limits = fw::motion_limits(s.sim, s.robot);
  const fp::TimingResult r = fp::time_path(s, path, motions, o);
  ASSERT_EQ(r.status, fw::PlanStatus::found) << r.message;
  const fp::TimedPath& t = r.path;
  ASSERT_EQ(t.times.size(), t.waypoints.size());
  ASSERT_EQ(t.motions.size() + 1, t.waypoints.size());
  bool combined = false;
  for (std::size_t i = 0; i + 1 < t.waypoints.size(); ++i) {
    combined = combined || t.motions[i] == fw::Motion::translate_rotate;
    const double dt = t.times[i + 1] - t.times[i];
    const fw::Pose& a = t.waypoints[i];
    const fw::Pose& b = t.waypoints[i + 1];
    if (dt <= 0.0) {
      EXPECT_EQ(a, b) << i;
      continue;
    }
    EXPECT_LE(fw::distance(a.position(), b.position()) / dt, o.limits.max_speed * (1 + 1e-9)) << i;
    EXPECT_LE(std::abs(fw::wrap_angle(b.theta - a.theta)) / dt, o.limits.max_turn_rate * (1 + 1e-9)) << i;
  }
  EXPECT_TRUE(combined);
}
