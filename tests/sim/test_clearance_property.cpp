// Property: the clearance execute() reports at every step, and the witness of the run's
// smallest clearance, equal a brute-force minimum over every obstacle piece and wall, on
// random scenes of several rotated, non-convex obstacles close to the path and to each
// other (where the broadphase ranks several candidates and the separating-axis lower
// bound that orders them is not the exact distance). The clearance is the exact distance
// between the core shapes (Box2D's skin plays no part in it: execute.hpp), measured at the
// recorded pose itself, so the oracle recomputes it at the same double pose.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/sim/execute.hpp"
#include "freeway/sim/world.hpp"

using namespace freeway;
using namespace freeway::sim;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The sim and this oracle evaluate the same exact distance on the same double pose, by
// different formulas (vertex-edge scans or convex_distance, own rotations): coordinates
// are below 10 m, so they agree to a few 1e-15 m. 1e-9 m is far above that rounding and
// far below any real difference (a wrong piece or a missed vertex-edge pair is off by
// millimetres at least in these scenes).
constexpr double kTol = 1e-9;

/// A random star-shaped simple polygon around `c` (non-convex in general).
Polygon random_star(std::mt19937& rng, int n, Vec2 c, double rmin, double rmax) {
  std::uniform_real_distribution<double> ang(0.0, 2.0 * M_PI), rad(rmin, rmax);
  std::vector<double> a;
  for (;;) {
    a.clear();
    for (int i = 0; i < n; ++i) a.push_back(ang(rng));
    std::sort(a.begin(), a.end());
    double gap = a.front() + 2.0 * M_PI - a.back();
    double smallest = gap;
    for (int i = 1; i < n; ++i) {
      gap = std::max(gap, a[i] - a[i - 1]);
      smallest = std::min(smallest, a[i] - a[i - 1]);
    }
    if (gap < 0.8 * M_PI && smallest > 0.15) break;
  }
  Polygon p;
  for (double t : a) {
    const double r = rad(rng);
    p.vertices.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return p;
}

/// A rectangle w x h rotated by `theta` about its centre `c`.
Polygon rotated_rectangle(Vec2 c, double w, double h, double theta) {
  Polygon p;
  for (Vec2 v : {Vec2{-w / 2, -h / 2}, Vec2{w / 2, -h / 2}, Vec2{w / 2, h / 2}, Vec2{-w / 2, h / 2}}) {
    p.vertices.push_back(rotate(v, theta) + c);
  }
  return p;
}

/// One random obstacle near `c`: a non-convex star, a rotated slab or a triangle.
Polygon random_obstacle(std::mt19937& rng, Vec2 c) {
  std::uniform_int_distribution<int> kind(0, 2);
  std::uniform_real_distribution<double> angle(0.0, M_PI), u(0.0, 1.0);
  switch (kind(rng)) {
    case 0:
      return random_star(rng, 5 + static_cast<int>(u(rng) * 6.0), c, 0.12, 0.6);
    case 1:
      return rotated_rectangle(c, 0.15 + 0.9 * u(rng), 0.1 + 0.3 * u(rng), angle(rng));
    default:
      return random_star(rng, 3, c, 0.2, 0.5);
  }
}

bool simulable(const Scenario& s) {
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& p : o.pieces) {
      if (!piece_problem(p).empty()) return false;
    }
  }
  for (const Polygon& p : s.robot.pieces) {
    if (!piece_problem(p).empty()) return false;
  }
  return true;
}

struct Case {
  Scenario scenario;
  Plan plan;
  SimOptions options;
};

/// A seeded scene: a robot (a non-convex star, or a point every fourth seed), a plan of
/// two translations joined by a rotation in place, and obstacles placed near the plan
/// until ten of them keep the motion at least `free` metres clear (exact check).
Case random_case(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  Scenario& s = c.scenario;
  s.name = "clearance-property-" + std::to_string(seed);
  s.bounds = {{0, 0}, {10, 6}};
  const bool point = seed % 4 == 3;
  if (!point) {
    do {
      s.robot.polygon = random_star(rng, 4 + static_cast<int>(u(rng) * 5.0), {0, 0}, 0.12, 0.3);
      s.robot.pieces.clear();
      finalize(s);
    } while (!simulable(s));
  }
  const double theta0 = (u(rng) - 0.5) * M_PI, theta1 = theta0 + (u(rng) - 0.5) * 2.0;
  const Pose a{1.0, 1.5 + 3.0 * u(rng), theta0};
  const Pose m0{5.0, 1.5 + 3.0 * u(rng), theta0};
  const Pose m1{m0.x, m0.y, theta1};
  const Pose b{9.0, 1.5 + 3.0 * u(rng), theta1};
  s.start = a;
  s.goal = b;
  c.plan.scenario = s.name;
  c.plan.method = "hand";
  c.plan.status = PlanStatus::found;
  c.plan.waypoints = {a, m0, m1, b};
  c.plan.motions = {Motion::translate, Motion::rotate, Motion::translate};
  c.plan.margin = 0.0;

  // Candidate centres near the plan's polyline: the robot passes close to several
  // obstacles at once, and obstacles end up close to each other.
  const double free = 0.04;
  for (int tries = 0; tries < 600 && s.obstacles.size() < 10; ++tries) {
    const bool first_leg = u(rng) < 0.5;
    const Pose& p = first_leg ? a : m1;
    const Pose& q = first_leg ? m0 : b;
    const double along = u(rng);
    const Vec2 on{p.x + (q.x - p.x) * along, p.y + (q.y - p.y) * along};
    const Vec2 centre = on + rotate({0.25 + 0.9 * u(rng), 0.0}, 2.0 * M_PI * u(rng));
    Scenario trial = s;
    trial.obstacles.push_back({"ob" + std::to_string(s.obstacles.size()), random_obstacle(rng, centre), {}});
    for (Obstacle& o : trial.obstacles) o.pieces.clear();
    finalize(trial);
    if (!is_simple(trial.obstacles.back().polygon) || !simulable(trial)) continue;
    if (!s.bounds.contains(bounding_box(trial.obstacles.back().polygon).min) ||
        !s.bounds.contains(bounding_box(trial.obstacles.back().polygon).max)) {
      continue;
    }
    const MotionCheck mc = check_motion(trial, c.plan.waypoints, c.plan.motions);
    if (!mc.collision_free || mc.min_clearance < free) continue;
    s = std::move(trial);
  }
  c.options = SimOptions::from_params({}, s);
  // Every other seed fast enough that steps are sub-sampled for clearance.
  c.options.limits = seed % 2 == 0 ? MotionLimits{1.0, 2.0, 1.5, 3.0} : MotionLimits{4.0, 16.0, 6.0, 24.0};
  return c;
}

/// A static piece as the oracle sees it: a convex polygon or the half-plane outside one
/// side of the bounds (the walls are slabs outside the bounds, much wider than the robot
/// can reach, so inside the bounds their distance is the distance to their face's line).
struct Piece {
  std::string name;
  Polygon polygon;  // empty for a wall
  int wall = -1;    // 0 south, 1 north, 2 west, 3 east
};

std::vector<Piece> all_pieces(const Scenario& s) {
  std::vector<Piece> out;
  for (const Obstacle& o : s.obstacles) {
    for (const Polygon& p : o.pieces) out.push_back({o.name, p, -1});
  }
  out.push_back({"wall-south", {}, 0});
  out.push_back({"wall-north", {}, 1});
  out.push_back({"wall-west", {}, 2});
  out.push_back({"wall-east", {}, 3});
  return out;
}

/// Distance from a point inside the bounds to a wall's half-plane, with its foot.
DistanceResult wall_distance(Vec2 p, const Box& b, int wall) {
  switch (wall) {
    case 0:
      return {std::max(0.0, p.y - b.min.y), p, {p.x, b.min.y}};
    case 1:
      return {std::max(0.0, b.max.y - p.y), p, {p.x, b.max.y}};
    case 2:
      return {std::max(0.0, p.x - b.min.x), p, {b.min.x, p.y}};
    default:
      return {std::max(0.0, b.max.x - p.x), p, {b.max.x, p.y}};
  }
}

/// The robot's convex pieces in world coordinates at a pose.
std::vector<Polygon> robot_at(const Scenario& s, const Pose& pose) {
  std::vector<Polygon> out;
  for (const Polygon& p : s.robot.pieces) out.push_back(transformed(p, pose));
  return out;
}

/// Exact distance from the robot at `pose` to one piece (brute force, no bounds).
DistanceResult piece_distance(const Scenario& s, const std::vector<Polygon>& robot, const Pose& pose,
                              const Piece& piece) {
  DistanceResult best{kInf, {}, {}};
  if (robot.empty()) {
    if (piece.wall >= 0) return wall_distance(pose.position(), s.bounds, piece.wall);
    return point_polygon_distance(pose.position(), piece.polygon);
  }
  for (const Polygon& r : robot) {
    if (piece.wall >= 0) {
      for (Vec2 v : r.vertices) {
        const DistanceResult d = wall_distance(v, s.bounds, piece.wall);
        if (d.distance < best.distance) best = d;
      }
    } else {
      const DistanceResult d = convex_distance(r, piece.polygon);
      if (d.distance < best.distance) best = d;
    }
  }
  return best;
}

/// Distance from a point to the robot at `pose` (0 on or inside it).
double distance_to_robot(const std::vector<Polygon>& robot, const Pose& pose, Vec2 q) {
  if (robot.empty()) return distance(q, pose.position());
  double d = kInf;
  for (const Polygon& r : robot) d = std::min(d, point_polygon_distance(q, r).distance);
  return d;
}

/// Distance from a point to a named obstacle (any of its pieces; a wall's face line).
double distance_to_obstacle(const Scenario& s, const std::vector<Piece>& pieces, const std::string& name, Vec2 q) {
  double d = kInf;
  for (const Piece& p : pieces) {
    if (p.name != name) continue;
    if (p.wall >= 0) {
      const DistanceResult w = wall_distance(q, s.bounds, p.wall);
      d = std::min(d, w.distance);
    } else {
      d = std::min(d, point_polygon_distance(q, p.polygon).distance);
    }
  }
  return d;
}

/// A pose the sim measured: a recorded sample, or one of the interpolated poses of a
/// sub-sampled step.
struct Probe {
  double t;
  Pose pose;
  bool recorded;
  std::size_t sample;
};

/// Every pose whose clearance execute() measured, in order: each recorded sample and,
/// for a step whose largest point displacement exceeds the continuity bound, the
/// ceil(displacement / bound) - 1 (at most 63) evenly interpolated poses before it, as
/// documented for Execution::continuity_bound.
std::vector<Probe> measured_poses(const Scenario& s, const Execution& ex) {
  const double radius = s.robot.is_point() ? *ex.point_robot_radius : s.robot.radius();
  std::vector<Probe> out;
  std::size_t substepped = 0;
  for (std::size_t i = 0; i < ex.trajectory.size(); ++i) {
    const TrajectorySample& cur = ex.trajectory[i];
    if (i > 0) {
      const Pose& p = ex.trajectory[i - 1].pose;
      const Pose& q = cur.pose;
      const double disp = distance(q.position(), p.position()) + radius * std::abs(q.theta - p.theta);
      if (disp > ex.continuity_bound) {
        ++substepped;
        const int n = static_cast<int>(std::min(64.0, std::ceil(disp / ex.continuity_bound)));
        for (int j = 1; j < n; ++j) {
          const double w = static_cast<double>(j) / n;
          out.push_back({ex.trajectory[i - 1].t + w * ex.dt,
                         {p.x + (q.x - p.x) * w, p.y + (q.y - p.y) * w, p.theta + (q.theta - p.theta) * w},
                         false,
                         i});
        }
      }
    }
    out.push_back({cur.t, cur.pose, true, i});
  }
  EXPECT_EQ(substepped, ex.substepped_steps) << s.name;
  return out;
}

}  // namespace

TEST(ClearanceProperty, EveryStepsClearanceAndTheWitnessAreTheBruteForceMinimum) {
  constexpr unsigned kSeeds = 16;
  std::size_t crowded_steps = 0, substepped_runs = 0, obstacles = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const Case c = random_case(seed);
    const Scenario& s = c.scenario;
    SCOPED_TRACE(s.name);
    ASSERT_GE(s.obstacles.size(), 6u);
    obstacles += s.obstacles.size();
    const std::vector<Piece> pieces = all_pieces(s);

    const Execution ex = execute(s, c.plan, c.options);
    ASSERT_EQ(ex.trajectory.size(), ex.steps + 1);
    if (ex.substepped_steps > 0) ++substepped_runs;

    double best = kInf;
    std::vector<Probe> probes = measured_poses(s, ex);
    std::vector<double> probe_min(probes.size());
    for (std::size_t i = 0; i < probes.size(); ++i) {
      const Probe& pr = probes[i];
      const std::vector<Polygon> robot = robot_at(s, pr.pose);
      double nearest = kInf, second = kInf;
      std::string nearest_name;
      for (const Piece& piece : pieces) {
        const double d = piece_distance(s, robot, pr.pose, piece).distance;
        if (d < nearest) {
          if (piece.name != nearest_name) second = nearest;
          nearest = d;
          nearest_name = piece.name;
        } else if (d < second && piece.name != nearest_name) {
          second = d;
        }
      }
      probe_min[i] = nearest;
      best = std::min(best, nearest);
      if (pr.recorded) {
        EXPECT_NEAR(ex.trajectory[pr.sample].clearance, nearest, kTol) << "sample " << pr.sample << " t=" << pr.t;
        // Another obstacle within 0.1 m of the nearest one: several candidates that the
        // separating-axis bound must rank correctly.
        if (second - nearest < 0.1) ++crowded_steps;
      }
    }

    // The run's minimum is the brute-force minimum over every measured pose.
    EXPECT_NEAR(ex.min_clearance, best, kTol);
    // Its witness: at a measured pose of least clearance (ties allowed), a point on the
    // robot there and a point on the named obstacle, as far apart as the clearance.
    bool time_matches = false;
    for (std::size_t i = 0; i < probes.size(); ++i) {
      if (std::abs(probes[i].t - ex.min_clearance_at.t) < 1e-12 && probe_min[i] <= best + kTol) {
        time_matches = true;
        const Pose& at = probes[i].pose;
        EXPECT_NEAR(distance_to_robot(robot_at(s, at), at, ex.min_clearance_at.robot_point), 0.0, kTol);
        // The named obstacle is an argmin at that pose.
        double named = kInf;
        for (const Piece& piece : pieces) {
          if (piece.name == ex.min_clearance_at.obstacle) {
            named = std::min(named, piece_distance(s, robot_at(s, at), at, piece).distance);
          }
        }
        EXPECT_NEAR(named, best, kTol) << ex.min_clearance_at.obstacle;
      }
    }
    EXPECT_TRUE(time_matches) << "witness t=" << ex.min_clearance_at.t << " is no pose of least clearance";
    EXPECT_NEAR(distance_to_obstacle(s, pieces, ex.min_clearance_at.obstacle, ex.min_clearance_at.obstacle_point), 0.0,
                kTol);
    EXPECT_NEAR(distance(ex.min_clearance_at.robot_point, ex.min_clearance_at.obstacle_point), ex.min_clearance, kTol);
  }
  // The scenes do what they are for: crowded steps, sub-sampled runs, many obstacles.
  EXPECT_GT(crowded_steps, 1000u);
  EXPECT_GT(substepped_runs, 0u);
  EXPECT_GE(obstacles, 6u * kSeeds);
}
