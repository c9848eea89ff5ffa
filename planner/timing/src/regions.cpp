// The forbidden regions that moving obstacles cast on the (progress, time) plane of a path.

#include <algorithm>
#include <cmath>
#include <limits>

#include "freeway/core/moving_check.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/timing/sweep.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {

// The core's space-time check owns these two worlds; the planners use the same ones.
Scenario world_at(const Scenario& scenario, double t) {
  return frozen_at(scenario, t);
}

Scenario static_world(const Scenario& scenario) {
  return without_moving_obstacles(scenario);
}

std::vector<double> path_progress(const std::vector<Pose>& waypoints, const std::vector<Motion>& motions,
                                  const MotionLimits& limits) {
  (void)motions;
  std::vector<double> tau(waypoints.size(), 0.0);
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Pose& a = waypoints[i];
    const Pose& b = waypoints[i + 1];
    const double move = distance(a.position(), b.position()) / limits.max_speed;
    const double turn = std::abs(wrap_angle(b.theta - a.theta)) / limits.max_turn_rate;
    tau[i + 1] = tau[i] + std::max(move, turn);
  }
  return tau;
}

Pose pose_at_progress(const std::vector<Pose>& waypoints, const std::vector<double>& progress, double tau) {
  if (waypoints.empty()) return {};
  if (!(tau > progress.front())) return waypoints.front();
  if (!(tau < progress.back())) return waypoints.back();
  const auto it = std::upper_bound(progress.begin(), progress.end(), tau);
  const std::size_t i = static_cast<std::size_t>(it - progress.begin()) - 1;
  if (tau == progress[i] || i + 1 >= waypoints.size()) return waypoints[i];
  const double d = progress[i + 1] - progress[i];
  const double f = d > 0 ? (tau - progress[i]) / d : 0.0;
  const Pose& a = waypoints[i];
  const Pose& b = waypoints[i + 1];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * wrap_angle(b.theta - a.theta)};
}

double default_horizon(const Scenario& scenario, double path_time) {
  double settle = 0.0, period = 0.0;
  for (const Obstacle& o : scenario.obstacles) {
    if (!o.moves()) continue;
    const double p = o.motion->period();
    if (std::isfinite(p))
      period = std::max(period, p);
    else
      settle = std::max(settle, o.motion->duration());
  }
  return settle + 2.0 * path_time + 4.0 * period + 10.0;
}

namespace detail {

double max_sub_turn(double radius, double arc_tolerance) {
  double max_sub = M_PI / 4.0;
  if (radius > 0.0) max_sub = std::min(max_sub, 2.0 * std::acos(1.0 / (1.0 + arc_tolerance / radius)));
  return max_sub;
}

void append_arc_bound(Vec2 va, Vec2 vb, double half, Vec2 apex, Vec2 pa, Vec2 pb, bool with_apex,
                      std::vector<Vec2>& out) {
  (void)half;
  for (const Vec2& p : {pa, pb}) {
    out.push_back(p + va);
    out.push_back(p + vb);
    if (with_apex) out.push_back(p + apex);
  }
}

std::vector<HalfPlane> grown_half_planes(const std::vector<Vec2>& hull, double margin) {
  std::vector<HalfPlane> out;
  const std::size_t n = hull.size();
  if (n < 3) return out;
  // Tangent directions at most `step` apart: the circumscribed polygon's corners then lie
  // margin * (1 / cos(step / 2) - 1) <= kMarginExcess * margin beyond the rounded set.
  const double step = 2.0 * std::acos(1.0 / (1.0 + kMarginExcess));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = hull[i], b = hull[(i + 1) % n];
    const Vec2 e = b - a;
    const double len = norm(e);
    if (!(len > 0.0)) continue;
    const Vec2 nrm{e.y / len, -e.x / len};  // outward for a counter-clockwise hull
    out.push_back({nrm, dot(nrm, a) + margin});
    if (margin > 0.0) {
      // The corner at b: normals from this edge's to the next edge's.
      Vec2 e2 = hull[(i + 2) % n] - b;
      const double len2 = norm(e2);
      if (!(len2 > 0.0)) continue;
      const Vec2 n2{e2.y / len2, -e2.x / len2};
      const double a1 = std::atan2(nrm.y, nrm.x);
      double sweep = std::atan2(n2.y, n2.x) - a1;
      while (sweep < 0) sweep += 2.0 * M_PI;
      while (sweep >= 2.0 * M_PI) sweep -= 2.0 * M_PI;
      const int k = static_cast<int>(std::ceil(sweep / step));
      for (int j = 1; j < k; ++j) {
        const double ang = a1 + sweep * j / k;
        const Vec2 u{std::cos(ang), std::sin(ang)};
        out.push_back({u, dot(u, b) + margin});
      }
    }
  }
  return out;
}

std::vector<Vec2> clip(const std::vector<Vec2>& poly, double a, double b, double e) {
  std::vector<Vec2> out;
  const std::size_t n = poly.size();
  if (n == 0) return out;
  out.reserve(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % n];
    const double fp = a * p.x + b * p.y - e, fq = a * q.x + b * q.y - e;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
      const double s = fp / (fp - fq);
      out.push_back(p + (q - p) * s);
    }
  }
  return out;
}

double area(const std::vector<Vec2>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) a += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}

std::vector<Sweep> robot_sweeps(const Robot& robot, const std::vector<Pose>& waypoints,
                                const std::vector<double>& progress, double arc_tolerance) {
  std::vector<std::vector<Vec2>> pieces;
  for (const Polygon& p : robot.pieces) pieces.push_back(p.vertices);
  if (pieces.empty()) pieces.push_back({Vec2{0.0, 0.0}});
  double r_max = 0.0;
  for (const auto& p : pieces)
    for (const Vec2& v : p) r_max = std::max(r_max, norm(v));
  const double max_sub = max_sub_turn(r_max, arc_tolerance);
  std::vector<Sweep> out;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const double d = progress[i + 1] - progress[i];
    if (!(d > 0.0)) continue;
    const Pose& a = waypoints[i];
    const Pose& b = waypoints[i + 1];
    const double turn = wrap_angle(b.theta - a.theta);
    if (turn == 0.0) {
      for (const auto& piece : pieces) {
        Sweep s;
        s.t0 = progress[i];
        s.t1 = progress[i + 1];
        for (const Vec2& v : piece) s.shape.push_back(rotate(v, a.theta));
        s.pos = a.position();
        s.vel = (b.position() - a.position()) / d;
        s.box = bounding_box(s.shape);
        const Box end = s.box;
        s.box = {Vec2{std::min(end.min.x + a.x, end.min.x + b.x), std::min(end.min.y + a.y, end.min.y + b.y)},
                 Vec2{std::max(end.max.x + a.x, end.max.x + b.x), std::max(end.max.y + a.y, end.max.y + b.y)}};
        out.push_back(std::move(s));
      }
      continue;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / max_sub)));
    for (int j = 0; j < n; ++j) {
      const double u0 = static_cast<double>(j) / n, u1 = static_cast<double>(j + 1) / n;
      const Vec2 pa = a.position() + (b.position() - a.position()) * u0;
      const Vec2 pb = j + 1 == n ? b.position() : a.position() + (b.position() - a.position()) * u1;
      const double ta = a.theta + turn * u0, tb = a.theta + turn * u1;
      const double half = 0.5 * (tb - ta);
      for (const auto& piece : pieces) {
        std::vector<Vec2> pts;
        for (const Vec2& v : piece)
          append_arc_bound(rotate(v, ta), rotate(v, tb), half, rotate(v, ta + half) * (1.0 / std::cos(half)), pa, pb,
                           norm2(v) > 0.0, pts);
        Sweep s;
        s.t0 = progress[i] + d * u0;
        s.t1 = j + 1 == n ? progress[i + 1] : progress[i] + d * u1;
        s.shape = convex_hull_points(pts);
        s.box = bounding_box(s.shape);
        out.push_back(std::move(s));
      }
    }
  }
  return out;
}

std::vector<Sweep> obstacle_sweeps(const Obstacle& o, double horizon, double arc_tolerance) {
  std::vector<Sweep> out;
  if (!o.moves()) return out;
  const ObstacleMotion& m = *o.motion;
  double r_max = 0.0;
  for (const Polygon& p : o.pieces)
    for (const Vec2& v : p.vertices) r_max = std::max(r_max, distance(v, m.pivot));
  const double max_sub = max_sub_turn(r_max, arc_tolerance);
  std::vector<double> times{0.0};
  for (double b : m.breakpoints(0.0, horizon)) times.push_back(b);
  times.push_back(horizon);
  for (std::size_t k = 0; k + 1 < times.size(); ++k) {
    const double ta = times[k], tb = times[k + 1];
    if (!(tb > ta)) continue;
    // The displacement is linear on the interval, at the rate of its middle (not the
    // difference of the ends: at the end of a loop that turns by whole turns, at(tb) is the
    // first keyframe's pose, whose dtheta is a whole turn less).
    const Displacement da = m.at(ta);
    const Displacement rate = m.rate_at(0.5 * (ta + tb));
    if (rate.dtheta == 0.0) {
      for (const Polygon& piece : o.pieces) {
        Sweep s;
        s.t0 = ta;
        s.t1 = tb;
        s.shape = m.polygon_at(piece, ta).vertices;
        s.pos = {0.0, 0.0};
        s.vel = {rate.dx, rate.dy};
        const Box b0 = bounding_box(s.shape);
        const Vec2 dv = s.vel * (tb - ta);
        s.box = {Vec2{b0.min.x + std::min(0.0, dv.x), b0.min.y + std::min(0.0, dv.y)},
                 Vec2{b0.max.x + std::max(0.0, dv.x), b0.max.y + std::max(0.0, dv.y)}};
        out.push_back(std::move(s));
      }
      continue;
    }
    const double turn = rate.dtheta * (tb - ta);
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / max_sub)));
    for (int j = 0; j < n; ++j) {
      const double s0 = ta + (tb - ta) * j / n, s1 = j + 1 == n ? tb : ta + (tb - ta) * (j + 1) / n;
      // The displacement is linear on the interval: from da at ta with the interval's rate.
      const Displacement d0{da.dx + rate.dx * (s0 - ta), da.dy + rate.dy * (s0 - ta),
                            da.dtheta + rate.dtheta * (s0 - ta)};
      const Displacement d1{da.dx + rate.dx * (s1 - ta), da.dy + rate.dy * (s1 - ta),
                            da.dtheta + rate.dtheta * (s1 - ta)};
      const double half = 0.5 * (d1.dtheta - d0.dtheta);
      const Vec2 pa = m.pivot + Vec2{d0.dx, d0.dy}, pb = m.pivot + Vec2{d1.dx, d1.dy};
      for (const Polygon& piece : o.pieces) {
        std::vector<Vec2> pts;
        for (const Vec2& v : piece.vertices) {
          const Vec2 r = v - m.pivot;
          append_arc_bound(rotate(r, d0.dtheta), rotate(r, d1.dtheta), half,
                           rotate(r, d0.dtheta + half) * (1.0 / std::cos(half)), pa, pb, norm2(r) > 0.0, pts);
        }
        Sweep s;
        s.t0 = s0;
        s.t1 = s1;
        s.shape = convex_hull_points(pts);
        s.box = bounding_box(s.shape);
        out.push_back(std::move(s));
      }
    }
  }
  return out;
}

std::optional<std::vector<Vec2>> region_of(const Sweep& r, const Sweep& o, double margin) {
  // M = o.shape ⊕ (-r.shape), grown: the offsets r.pos(tau) - o.pos(t) that bring the two
  // shapes within the margin.
  std::vector<Vec2> diff;
  diff.reserve(r.shape.size() * o.shape.size());
  for (const Vec2& p : o.shape)
    for (const Vec2& q : r.shape) diff.push_back(p - q);
  const std::vector<Vec2> hull = convex_hull_points(std::move(diff));
  const std::vector<HalfPlane> planes = grown_half_planes(hull, margin);
  if (planes.empty()) return std::nullopt;
  std::vector<Vec2> poly{{r.t0 - kRegionGrowth, o.t0 - kRegionGrowth},
                         {r.t1 + kRegionGrowth, o.t0 - kRegionGrowth},
                         {r.t1 + kRegionGrowth, o.t1 + kRegionGrowth},
                         {r.t0 - kRegionGrowth, o.t1 + kRegionGrowth}};
  // offset(tau, t) = r.pos + r.vel (tau - r.t0) - o.pos - o.vel (t - o.t0).
  const Vec2 base = r.pos - r.vel * r.t0 - o.pos + o.vel * o.t0;
  for (const HalfPlane& h : planes) {
    const double a = dot(h.n, r.vel), b = -dot(h.n, o.vel);
    const double e = h.c - dot(h.n, base);
    poly = clip(poly, a, b, e);
    if (poly.size() < 3) return std::nullopt;
  }
  if (!(area(poly) > 1e-18)) return std::nullopt;
  return poly;
}

}  // namespace detail

std::vector<ForbiddenRegion> forbidden_regions(const Scenario& scenario, const std::vector<Pose>& waypoints,
                                               const std::vector<Motion>& motions, const std::vector<double>& progress,
                                               const TimingOptions& options, double horizon) {
  (void)motions;
  std::vector<ForbiddenRegion> out;
  const std::vector<detail::Sweep> robot =
      detail::robot_sweeps(scenario.robot, waypoints, progress, options.arc_tolerance);
  for (std::size_t oi = 0; oi < scenario.obstacles.size(); ++oi) {
    const Obstacle& ob = scenario.obstacles[oi];
    if (!ob.moves()) continue;
    const std::vector<detail::Sweep> obstacle = detail::obstacle_sweeps(ob, horizon, options.arc_tolerance);
    for (const detail::Sweep& o : obstacle) {
      for (const detail::Sweep& r : robot) {
        if (o.t1 < r.t0) continue;  // the robot is at progress tau no earlier than t = tau
        if (box_gap(r.box, o.box) > options.margin * (1.0 + detail::kMarginExcess) + 1e-9) continue;
        check_budget();  // a fast repeating motion over a long horizon casts many regions
        if (auto poly = detail::region_of(r, o, options.margin)) {
          ForbiddenRegion reg;
          reg.box = bounding_box(*poly);
          reg.vertices = std::move(*poly);
          reg.obstacle = oi;
          out.push_back(std::move(reg));
        }
      }
    }
  }
  return out;
}

std::optional<std::string> moving_obstacle_at_start(const Scenario& scenario, const Pose& p, double margin) {
  std::vector<std::vector<Vec2>> robot;
  for (const Polygon& piece : scenario.robot.pieces) {
    std::vector<Vec2> placed;
    for (const Vec2& v : piece.vertices) placed.push_back(p.apply(v));
    robot.push_back(std::move(placed));
  }
  if (robot.empty()) robot.push_back({p.position()});
  for (const Obstacle& o : scenario.obstacles) {
    if (!o.moves()) continue;
    for (const Polygon& piece : o.pieces_at(0.0)) {
      for (const auto& r : robot) {
        std::vector<Vec2> diff;
        for (const Vec2& a : piece.vertices)
          for (const Vec2& b : r) diff.push_back(a - b);
        const auto planes = detail::grown_half_planes(convex_hull_points(std::move(diff)), margin);
        if (planes.empty()) continue;
        double depth = std::numeric_limits<double>::infinity();
        for (const auto& h : planes) depth = std::min(depth, h.c);  // offset 0: robot placed at p
        if (depth > 1e-9) return o.name;
      }
    }
  }
  return std::nullopt;
}

std::vector<Motion> motions_of_route(const std::vector<Pose>& route) {
  std::vector<Motion> out;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const bool same_place = route[i].x == route[i + 1].x && route[i].y == route[i + 1].y;
    out.push_back(same_place && wrap_angle(route[i + 1].theta - route[i].theta) != 0.0 ? Motion::rotate
                                                                                       : Motion::translate);
  }
  return out;
}

}  // namespace freeway::planner
