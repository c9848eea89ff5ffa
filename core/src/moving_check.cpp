#include "freeway/core/moving_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "convex_sets.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/predicates.hpp"

namespace freeway {

namespace {

using detail::enters_interior;
using detail::overlap_depth;
using detail::set_distance;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A convex point set moving rigidly on one interval [a, b] at a constant velocity and turn
/// rate: at time s its points are rotate(v, theta0 + omega (s - a)) + origin0 + velocity (s - a)
/// for the offsets v.
struct RigidMotion {
  const std::vector<Vec2>* offsets;
  Vec2 origin0;
  Vec2 velocity;
  double theta0 = 0.0;
  double omega = 0.0;
  double radius = 0.0;  ///< largest |v|

  Vec2 origin(double ds) const { return origin0 + velocity * ds; }
  double theta(double ds) const { return theta0 + omega * ds; }
  std::vector<Vec2> at(double ds) const {
    std::vector<Vec2> out;
    out.reserve(offsets->size());
    const Vec2 o = origin(ds);
    const double th = theta(ds);
    for (const Vec2& v : *offsets) out.push_back(rotate(v, th) + o);
    return out;
  }
  /// m/s, an upper bound of the speed of any of its points.
  double speed_bound() const { return norm(velocity) + std::abs(omega) * radius; }
};

double max_radius(const std::vector<Vec2>& offsets) {
  double r = 0.0;
  for (const Vec2& v : offsets) r = std::max(r, norm(v));
  return r;
}

/// The largest sub-turn (rad) whose arcs' tangent apexes stay within `tol` of arcs of radius r.
double max_sub_turn(double r, double tol) {
  double m = M_PI / 4.0;
  if (r > 0.0) m = std::min(m, 2.0 * std::acos(1.0 / (1.0 + tol / r)));
  return m;
}

/// The number of sub-turns of at most `sub` rad for a turn of `turn` rad, at most 4096 (larger
/// turns per piece are bounded by the disk they turn in).
int sub_pieces(double turn, double sub) {
  const double n = std::ceil(std::abs(turn) / sub);
  return n > 1.0 ? static_cast<int>(std::min(n, 4096.0)) : 1;
}

/// Appends points whose hull contains the motion's points over [ds0, ds1] (a turn of at most
/// max_sub_turn()): both end poses and, when turning, the tangent apexes of the arcs, each at
/// both end positions.
void append_swept_points(const RigidMotion& m, double ds0, double ds1, std::vector<Vec2>& out) {
  const Vec2 pa = m.origin(ds0), pb = m.origin(ds1);
  const double ta = m.theta(ds0), tb = m.theta(ds1);
  if (ta == tb) {
    for (const Vec2& v : *m.offsets) {
      const Vec2 r = rotate(v, ta);
      out.push_back(pa + r);
      if (pb != pa) out.push_back(pb + r);
    }
    return;
  }
  if (!(std::abs(tb - ta) <= M_PI / 4)) {
    // A turn too large for tangent apexes: the disk the points turn in, as a circumscribed
    // octagon at both ends.
    const double r = m.radius / std::cos(M_PI / 8);
    for (int k = 0; k < 8; ++k) {
      const Vec2 v = rotate(Vec2{r, 0.0}, k * M_PI / 4);
      out.push_back(pa + v);
      out.push_back(pb + v);
    }
    return;
  }
  const double half = 0.5 * (tb - ta);
  const double apex_scale = 1.0 / std::cos(half);
  for (const Vec2& v : *m.offsets) {
    const Vec2 va = rotate(v, ta), vb = rotate(v, tb);
    for (const Vec2& p : {pa, pb}) {
      out.push_back(p + va);
      out.push_back(p + vb);
      if (norm2(v) > 0.0) out.push_back(p + rotate(v, ta + half) * apex_scale);
    }
  }
}

/// The motion's swept hull over [ds0, ds1].
std::vector<Vec2> swept_hull(const RigidMotion& m, double ds0, double ds1) {
  std::vector<Vec2> pts;
  append_swept_points(m, ds0, ds1, pts);
  return convex_hull_points(std::move(pts));
}

/// Distance between two convex point sets (1, 2 or >= 3 points each, counter-clockwise).
DistanceResult hull_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (b.size() >= 3) return set_distance(a, Polygon{b});
  if (a.size() >= 3) {
    DistanceResult d = set_distance(b, Polygon{a});
    std::swap(d.a, d.b);
    return d;
  }
  // Points and segments.
  const Vec2 a0 = a[0], a1 = a.size() > 1 ? a[1] : a[0];
  const Vec2 b0 = b[0], b1 = b.size() > 1 ? b[1] : b[0];
  return segment_segment_distance(a0, a1, b0, b1);
}

/// Whether two convex point sets overlap in their interiors (exact on the given points).
bool sets_overlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (b.size() >= 3) return enters_interior(a, b);
  if (a.size() >= 3) return enters_interior(b, a);
  return false;  // segments and points have no interior
}

double set_depth(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return overlap_depth(a, b);
}

/// Records a candidate minimum into `out`.
void offer(IntervalCheck& out, double d, double time, bool exact, Vec2 rp, Vec2 op) {
  if (d < out.clearance) {
    out.clearance = d;
    out.time = time;
    out.exact = exact;
    out.robot_point = rp;
    out.obstacle_point = op;
  }
}

void offer_contact(IntervalCheck& out, double time, double depth) {
  if (!out.contact_time || time < *out.contact_time) out.contact_time = time;
  out.penetration = std::max(out.penetration, depth);
}

/// The exact case: both translate on [a, b]. The robot piece overlaps the obstacle piece at
/// a + u (b - a) exactly when u delta lies in C = Q(a) - P(a), delta the relative displacement.
void check_translations(const RigidMotion& r, const RigidMotion& o, double a, double b, IntervalCheck& out) {
  const std::vector<Vec2> p0 = r.at(0.0), q0 = o.at(0.0);
  std::vector<Vec2> diff;
  diff.reserve(p0.size() * q0.size());
  for (const Vec2& q : q0)
    for (const Vec2& p : p0) diff.push_back(q - p);
  const std::vector<Vec2> c = convex_hull_points(std::move(diff));
  const double dt = b - a;
  const Vec2 delta = (r.velocity - o.velocity) * dt;
  std::vector<Vec2> path{Vec2{0.0, 0.0}};
  if (delta != Vec2{0.0, 0.0}) path.push_back(delta);
  const DistanceResult d = hull_distance(path, c);
  const double len2 = norm2(delta);
  auto time_of = [&](Vec2 x) {
    const double u = len2 > 0.0 ? std::clamp(dot(x, delta) / len2, 0.0, 1.0) : 0.0;
    return a + u * dt;
  };
  double t_min = time_of(d.a);
  if (d.distance <= 0.0 && c.size() >= 3 && len2 > 0.0) {
    // Touching or overlapping: the first parameter at which the segment reaches C (clipped
    // against C's edge half-planes).
    double u_in = 0.0, u_out = 1.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Vec2 e0 = c[i], e1 = c[(i + 1) % c.size()];
      const Vec2 n = perp(e1 - e0);  // points inward for a counter-clockwise polygon
      const double f0 = dot(n, Vec2{0.0, 0.0} - e0), fd = dot(n, delta);
      if (fd == 0.0) continue;
      const double u = -f0 / fd;
      if (fd > 0.0) {
        u_in = std::max(u_in, u);
      } else {
        u_out = std::min(u_out, u);
      }
    }
    if (u_in <= u_out) t_min = a + std::clamp(u_in, 0.0, 1.0) * dt;
  }
  if (sets_overlap(path, c)) offer_contact(out, t_min, set_depth(path, c));
  if (d.distance < out.clearance) {
    // Witnesses on the pieces themselves at that time.
    const double ds = t_min - a;
    const DistanceResult w = hull_distance(r.at(ds), o.at(ds));
    offer(out, d.distance, t_min, true, w.a, w.b);
  }
}

/// The bounded case: either turns on [a, b]. Branch and bound over sub-intervals: a
/// sub-interval's hull distance bounds the clearance on it from below; it is refined while it
/// could improve the minimum and either set moves more than `tol` on it.
void check_rotations(const RigidMotion& r, const RigidMotion& o, double a, double b, double tol, IntervalCheck& out) {
  const double spread_rate = r.speed_bound() + o.speed_bound();
  const double sub = std::min(max_sub_turn(r.radius, tol), max_sub_turn(o.radius, tol));
  const double turn_rate = std::max(std::abs(r.omega), std::abs(o.omega));
  const double dt = b - a;
  const int n = sub_pieces(turn_rate * dt, sub);
  constexpr int kMaxDepth = 40;
  // Pieces examined at most; past it every piece counts as fine (its bound stands as it is,
  // an overlap of its hulls as a contact): the answer stays conservative.
  std::size_t budget = 1u << 18;
  // Depth-first in time order, so the first contact found is the earliest.
  struct Piece {
    double s0, s1;
    int depth;
  };
  std::vector<Piece> stack;
  for (int j = n; j-- > 0;) {
    const double s0 = dt * j / n, s1 = j + 1 == n ? dt : dt * (j + 1) / n;
    stack.push_back({s0, s1, 0});
  }
  // An upper bound of the minimum from instants (the true distance there), to prune pieces
  // whose bound cannot go below it. Not when an instant overlaps: the first contact is then
  // searched piece by piece.
  double upper = kInf;
  DistanceResult upper_at{kInf, {}, {}};
  double upper_time = a;
  constexpr int kSamples = 8;
  for (int j = 0; j <= n * kSamples; ++j) {
    const double s = dt * j / (n * kSamples);
    const std::vector<Vec2> ps = r.at(s), qs = o.at(s);
    if (sets_overlap(ps, qs)) {
      upper = kInf;
      upper_at.distance = kInf;
      break;
    }
    const DistanceResult d = hull_distance(ps, qs);
    if (d.distance < upper) {
      upper = d.distance;
      upper_at = d;
      upper_time = a + s;
    }
  }
  bool touched = false;
  while (!stack.empty()) {
    const Piece pc = stack.back();
    stack.pop_back();
    if (budget > 0) --budget;
    const std::vector<Vec2> hr = swept_hull(r, pc.s0, pc.s1), ho = swept_hull(o, pc.s0, pc.s1);
    const DistanceResult d = hull_distance(hr, ho);
    const bool fine = spread_rate * (pc.s1 - pc.s0) <= tol || pc.depth >= kMaxDepth || budget == 0;
    const double mid = 0.5 * (pc.s0 + pc.s1);
    if (d.distance > 0.0 || !sets_overlap(hr, ho)) {
      // Pieces whose bound is at least the true distance at an instant cannot hold the
      // minimum; a bound within tol of the best so far is kept as it is (refining could
      // lower the minimum by less than tol).
      if (d.distance >= out.clearance || d.distance >= upper) continue;
      if (fine || d.distance >= std::min(out.clearance, upper) - tol) {
        offer(out, d.distance, a + mid, false, d.a, d.b);
      } else {
        stack.push_back({mid, pc.s1, pc.depth + 1});
        stack.push_back({pc.s0, mid, pc.depth + 1});
      }
      continue;
    }
    // The hulls overlap: look for a real overlap at an instant of the piece.
    if (touched) continue;  // the first contact is known; the clearance is 0
    // An overlap at the piece's start is the first contact; one later in the piece is
    // refined towards its start until the piece is fine.
    bool found = false;
    for (const double s : {pc.s0, mid, pc.s1}) {
      const std::vector<Vec2> ps = r.at(s), qs = o.at(s);
      if (sets_overlap(ps, qs) && (s == pc.s0 || fine)) {
        offer_contact(out, a + (fine ? pc.s0 : s), set_depth(ps, qs));
        found = true;
        break;
      }
    }
    if (!found && !fine) {
      stack.push_back({mid, pc.s1, pc.depth + 1});
      stack.push_back({pc.s0, mid, pc.depth + 1});
      continue;
    }
    if (!found) offer_contact(out, a + pc.s0, set_depth(hr, ho));  // conservative: within tol
    touched = true;
    offer(out, 0.0, *out.contact_time, false, d.a, d.b);
  }
  // Every pruned piece is at least `upper` away: the instant's distance stands when it is the
  // smallest (every other piece's bound is above it).
  if (upper < out.clearance) offer(out, upper, upper_time, false, upper_at.a, upper_at.b);
}

/// Offsets of an obstacle piece from its motion's pivot.
std::vector<Vec2> offsets_from(const Polygon& piece, Vec2 pivot) {
  std::vector<Vec2> out;
  out.reserve(piece.size());
  for (const Vec2& v : piece.vertices) out.push_back(v - pivot);
  return out;
}

/// The constant-velocity sub-intervals of [t0, t1] for a motion (the whole interval without).
/// Throws std::invalid_argument when the interval holds more than 1e6 of them (or lies beyond
/// 1e12 periods).
std::vector<double> cuts(const Obstacle& o, double t0, double t1) {
  std::vector<double> out{t0};
  if (o.motion && t1 > t0) {
    const double p = o.motion->period();
    if (std::isfinite(p) && ((t1 - t0) / p * static_cast<double>(o.motion->keyframes.size()) > 1e6 || t1 / p > 1e12)) {
      throw std::invalid_argument("obstacle \"" + o.name + "\" repeats its motion more than 1e6 times between " +
                                  std::to_string(t0) + " s and " + std::to_string(t1) + " s");
    }
    for (double t : o.motion->breakpoints(t0, t1)) out.push_back(t);
  }
  out.push_back(t1);
  return out;
}

/// The obstacle piece's rigid motion on [a, b] (a constant-velocity piece of its motion),
/// read at the middle of the piece, so that a breakpoint rounded to either side of a keyframe
/// time cannot pick the neighbouring piece's velocity.
RigidMotion obstacle_motion(const Obstacle& o, const std::vector<Vec2>& offsets, double a, double b) {
  RigidMotion m{&offsets, {}, {}, 0.0, 0.0, max_radius(offsets)};
  if (!o.motion) return m;
  const double mid = b > a ? 0.5 * (a + b) : a;
  const Displacement d = o.motion->at(mid), v = o.motion->rate_at(mid);
  const double back = mid - a;
  m.origin0 = o.motion->pivot + Vec2{d.dx - v.dx * back, d.dy - v.dy * back};
  m.velocity = {v.dx, v.dy};
  m.theta0 = d.dtheta - v.dtheta * back;
  m.omega = v.dtheta;
  return m;
}

}  // namespace

Pose TimedSegment::at(double t) const {
  if (!(t1 > t0) || t <= t0) return from;
  if (t >= t1) return to;
  const double f = (t - t0) / (t1 - t0);
  return {from.x + f * (to.x - from.x), from.y + f * (to.y - from.y), from.theta + f * (to.theta - from.theta)};
}

std::vector<TimedSegment> timed_segments(const std::vector<Pose>& waypoints, const std::vector<double>& times) {
  if (waypoints.empty()) throw std::invalid_argument("timed_segments: no waypoints");
  if (times.size() != waypoints.size()) {
    throw std::invalid_argument("timed_segments: " + std::to_string(waypoints.size()) + " waypoints need as many " +
                                "times, got " + std::to_string(times.size()));
  }
  std::vector<TimedSegment> out;
  if (waypoints.size() == 1) {
    out.push_back({waypoints[0], waypoints[0], times[0], times[0]});
    return out;
  }
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Pose& a = waypoints[i];
    const Pose& b = waypoints[i + 1];
    out.push_back({a, Pose{b.x, b.y, a.theta + wrap_angle(b.theta - a.theta)}, times[i], times[i + 1]});
  }
  return out;
}

std::vector<Polygon> swept_region(const Obstacle& obstacle, double t0, double t1, double arc_tolerance) {
  if (!(arc_tolerance > 0.0)) throw std::invalid_argument("swept_region: arc_tolerance must be > 0");
  if (!obstacle.moves() || !(t1 > t0)) return obstacle.pieces_at(t0);
  std::vector<Polygon> out;
  const std::vector<double> c = cuts(obstacle, t0, t1);
  for (const Polygon& piece : obstacle.pieces) {
    const std::vector<Vec2> offsets = offsets_from(piece, obstacle.motion->pivot);
    for (std::size_t k = 0; k + 1 < c.size(); ++k) {
      const RigidMotion m = obstacle_motion(obstacle, offsets, c[k], c[k + 1]);
      const double dt = c[k + 1] - c[k];
      const double sub = max_sub_turn(m.radius, arc_tolerance);
      const int n = sub_pieces(m.omega * dt, sub);
      for (int j = 0; j < n; ++j) {
        const double s0 = dt * j / n, s1 = j + 1 == n ? dt : dt * (j + 1) / n;
        out.push_back(Polygon{swept_hull(m, s0, s1)});
      }
    }
  }
  return out;
}

IntervalCheck check_interval(const Robot& robot, const TimedSegment& seg, const Obstacle& obstacle,
                             double arc_tolerance) {
  if (!(arc_tolerance > 0.0)) throw std::invalid_argument("check_interval: arc_tolerance must be > 0");
  IntervalCheck out;
  out.clearance = kInf;
  out.time = seg.t0;
  static const std::vector<std::vector<Vec2>> point_robot{{Vec2{0.0, 0.0}}};
  std::vector<std::vector<Vec2>> robot_pieces;
  for (const Polygon& p : robot.pieces) robot_pieces.push_back(p.vertices);
  const auto& rp = robot_pieces.empty() ? point_robot : robot_pieces;
  const double dt = seg.t1 - seg.t0;
  const Vec2 rv = dt > 0.0 ? (seg.to.position() - seg.from.position()) / dt : Vec2{0.0, 0.0};
  const double rw = dt > 0.0 ? (seg.to.theta - seg.from.theta) / dt : 0.0;
  const std::vector<double> c = cuts(obstacle, seg.t0, seg.t1);
  const Vec2 pivot = obstacle.motion ? obstacle.motion->pivot : Vec2{0.0, 0.0};
  for (const Polygon& piece : obstacle.pieces) {
    const std::vector<Vec2> offsets = offsets_from(piece, pivot);
    for (std::size_t k = 0; k + 1 < c.size(); ++k) {
      const double a = c[k], b = c[k + 1];
      const RigidMotion om = obstacle_motion(obstacle, offsets, a, b);
      const Pose ra = seg.at(a);
      for (const auto& rpiece : rp) {
        const RigidMotion rm{&rpiece, ra.position(), rv, ra.theta, rw, max_radius(rpiece)};
        if (!(b > a)) {
          // An instant.
          const std::vector<Vec2> ps = rm.at(0.0), qs = om.at(0.0);
          const DistanceResult d = hull_distance(ps, qs);
          if (sets_overlap(ps, qs)) offer_contact(out, a, set_depth(ps, qs));
          offer(out, d.distance, a, true, d.a, d.b);
        } else if (rm.omega == 0.0 && om.omega == 0.0) {
          check_translations(rm, om, a, b, out);
        } else {
          check_rotations(rm, om, a, b, arc_tolerance, out);
        }
      }
    }
  }
  if (out.contact_time) out.clearance = 0.0;
  return out;
}

TimedMotionCheck check_timed_motion(const Scenario& scenario, const std::vector<Pose>& waypoints,
                                    const std::vector<double>& times, double arc_tolerance) {
  const std::vector<TimedSegment> segments = timed_segments(waypoints, times);
  TimedMotionCheck out;
  for (const Obstacle& o : scenario.obstacles) {
    if (!o.moves()) continue;
    ClosestApproach best{o.name, kInf, 0.0, true, waypoints.front(), 0, {}, {}};
    std::optional<Contact> first;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const IntervalCheck c = check_interval(scenario.robot, segments[i], o, arc_tolerance);
      if (c.clearance < best.distance) {
        best.distance = c.clearance;
        best.time = c.time;
        best.exact = c.exact;
        best.robot = segments[i].at(c.time);
        best.segment = i;
        best.robot_point = c.robot_point;
        best.obstacle_point = c.obstacle_point;
      }
      if (c.contact_time) {
        if (!first) first = Contact{o.name, *c.contact_time, segments[i].at(*c.contact_time), i, 0.0};
        first->penetration = std::max(first->penetration, c.penetration);
      }
    }
    out.closest.push_back(std::move(best));
    if (first) {
      out.collision_free = false;
      out.penetration = std::max(out.penetration, first->penetration);
      out.contacts.push_back(std::move(*first));
    }
  }
  std::stable_sort(out.contacts.begin(), out.contacts.end(),
                   [](const Contact& x, const Contact& y) { return x.time < y.time; });
  if (!out.contacts.empty()) out.first_contact = out.contacts.front();
  return out;
}

Scenario without_moving_obstacles(const Scenario& scenario) {
  Scenario s = scenario;
  std::erase_if(s.obstacles, [](const Obstacle& o) { return o.moves(); });
  return s;
}

Scenario frozen_at(const Scenario& scenario, double t) {
  Scenario s = scenario;
  for (Obstacle& o : s.obstacles) {
    if (!o.motion) continue;
    o.pieces = o.pieces_at(t);
    o.polygon = o.polygon_at(t);
    o.motion.reset();
  }
  return s;
}

ScheduleCheck check_schedule(const std::vector<Pose>& waypoints, const std::vector<double>& times,
                             const MotionLimits& limits) {
  const std::vector<TimedSegment> segments = timed_segments(waypoints, times);
  ScheduleCheck out;
  constexpr double kSlack = 1e-9;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const TimedSegment& s = segments[i];
    const double dt = s.t1 - s.t0;
    const double len = distance(s.from.position(), s.to.position());
    const double turn = std::abs(s.to.theta - s.from.theta);
    double speed = 0.0, rate = 0.0;
    if (dt > 0.0) {
      speed = len / dt;
      rate = turn / dt;
    } else if (len > 0.0 || turn > 0.0) {
      speed = len > 0.0 ? kInf : 0.0;
      rate = turn > 0.0 ? kInf : 0.0;
    }
    out.max_speed = std::max(out.max_speed, speed);
    out.max_turn_rate = std::max(out.max_turn_rate, rate);
    const bool ok = speed <= limits.max_speed * (1.0 + kSlack) && rate <= limits.max_turn_rate * (1.0 + kSlack);
    if (!ok && !out.first_violation) {
      out.within_limits = false;
      out.first_violation = i;
    }
  }
  return out;
}

}  // namespace freeway
