#include "freeway/sim/execute.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "freeway/core/distance.hpp"
#include "freeway/core/options.hpp"
#include "scene.hpp"

namespace freeway::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string format_g(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
std::string seconds(double t) {
  return format_g(t, 6) + " s";
}
std::string metres(double d) {
  return format_g(d, 4) + " m";
}

ControlMode parse_control(const std::string& s) {
  if (s == "velocity") return ControlMode::velocity;
  if (s == "force") return ControlMode::force;
  throw std::invalid_argument("sim.control must be \"velocity\" or \"force\", not \"" + s + "\"");
}

DisturbanceKind parse_disturbance(const std::string& s) {
  if (s == "none") return DisturbanceKind::none;
  if (s == "constant") return DisturbanceKind::constant;
  if (s == "noise") return DisturbanceKind::noise;
  throw std::invalid_argument("sim.disturbance must be \"none\", \"constant\" or \"noise\", not \"" + s + "\"");
}

/// The nearest obstacle piece to the robot at one pose.
struct Nearest {
  double distance = kInf;
  Vec2 robot_point;
  Vec2 obstacle_point;
  std::size_t name = 0;
};

/// Outward unit edge normals of a counter-clockwise convex polygon, with the polygon's
/// support value along each (the largest projection of its vertices).
struct Axes {
  std::vector<Vec2> normal;
  std::vector<double> support;

  void assign(const Polygon& p) {
    normal.clear();
    support.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 e = p.at_cyclic(i + 1) - p[i];
      const double len = norm(e);
      if (!(len > 0.0)) continue;
      const Vec2 n{e.y / len, -e.x / len};
      normal.push_back(n);
      support.push_back(dot(n, p[i]));
    }
  }
};

double min_projection(const Polygon& p, Vec2 n) {
  double m = kInf;
  for (const Vec2& v : p.vertices) m = std::min(m, dot(n, v));
  return m;
}

/// A lower bound on the distance between two convex polygons: their separation along
/// every edge normal of either (|a - b| >= n.(a - b) for any unit n). Cheap next to the
/// exact distance, so it decides which pieces need one.
double separation_bound(const Polygon& a, const Axes& aa, const Polygon& b, const Axes& ba) {
  double lb = 0.0;
  for (std::size_t i = 0; i < ba.normal.size(); ++i) lb = std::max(lb, min_projection(a, ba.normal[i]) - ba.support[i]);
  for (std::size_t i = 0; i < aa.normal.size(); ++i) lb = std::max(lb, min_projection(b, aa.normal[i]) - aa.support[i]);
  return lb;
}

double point_separation_bound(Vec2 p, const Axes& ba) {
  double lb = 0.0;
  for (std::size_t i = 0; i < ba.normal.size(); ++i) lb = std::max(lb, dot(ba.normal[i], p) - ba.support[i]);
  return lb;
}

/// The distance between two convex polygons already known to be disjoint (a positive
/// separation bound): then it is the smallest vertex-to-edge distance, the same value
/// and witnesses convex_distance() reaches through its disjoint case, without its
/// exact intersection tests. Squared distances, one square root.
DistanceResult separated_distance(const Polygon& a, const Polygon& b) {
  double best = kInf;
  Vec2 wa, wb;
  auto scan = [&](const Polygon& from, const Polygon& to, bool swap) {
    for (std::size_t j = 0; j < to.size(); ++j) {
      const Vec2 s0 = to[j], e = to.at_cyclic(j + 1) - s0;
      const double len2 = norm2(e);
      for (const Vec2& p : from.vertices) {
        double t = len2 > 0.0 ? dot(p - s0, e) / len2 : 0.0;
        const Vec2 q = t <= 0.0 ? s0 : t >= 1.0 ? to.at_cyclic(j + 1) : s0 + e * t;
        const double d2 = norm2(p - q);
        if (d2 < best) {
          best = d2;
          wa = swap ? q : p;
          wb = swap ? p : q;
        }
      }
    }
  };
  scan(a, b, false);
  scan(b, a, true);
  return {distance(wa, wb), wa, wb};
}

/// Exact clearance queries against the scene's static pieces, restricted through
/// Box2D's broadphase to the pieces near the robot, and among those to the ones whose
/// separation bound does not already exceed the nearest exact distance.
class ClearanceProbe : public b2QueryCallback {
 public:
  ClearanceProbe(const detail::Scene& scene, const Robot& robot)
      : scene_(scene), local_(robot.pieces), world_(robot.pieces), world_axes_(robot.pieces.size()) {
    diagonal_ = 0.0;
    axes_.resize(scene.pieces.size());
    for (std::size_t i = 0; i < scene.pieces.size(); ++i) {
      const detail::StaticPiece& p = scene.pieces[i];
      axes_[i].assign(p.polygon);
      diagonal_ = std::max(
          {diagonal_, std::abs(p.box.min.x), std::abs(p.box.max.x), std::abs(p.box.min.y), std::abs(p.box.max.y)});
    }
    diagonal_ = 4.0 * diagonal_ + 1.0;
  }

  /// Clearance at `pose`; `hint` (m) is a distance within which something is likely.
  Nearest at(const Pose& pose, double hint) {
    // The robot's core shapes at the pose, in double precision.
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    Box rb{{kInf, kInf}, {-kInf, -kInf}};
    auto place = [&](Vec2 v) {
      Vec2 w{c * v.x - s * v.y + pose.x, s * v.x + c * v.y + pose.y};
      rb.min.x = std::min(rb.min.x, w.x);
      rb.min.y = std::min(rb.min.y, w.y);
      rb.max.x = std::max(rb.max.x, w.x);
      rb.max.y = std::max(rb.max.y, w.y);
      return w;
    };
    const Vec2 point = pose.position();
    if (local_.empty()) {
      place({0.0, 0.0});
    } else {
      for (std::size_t k = 0; k < local_.size(); ++k) {
        for (std::size_t i = 0; i < local_[k].size(); ++i) world_[k].vertices[i] = place(local_[k][i]);
        world_axes_[k].assign(world_[k]);
      }
    }
    auto bound = [&](std::size_t robot_piece, std::size_t idx) {
      if (local_.empty()) return point_separation_bound(point, axes_[idx]);
      return separation_bound(world_[robot_piece], world_axes_[robot_piece], scene_.pieces[idx].polygon, axes_[idx]);
    };
    const std::size_t robot_pieces = std::max<std::size_t>(local_.size(), 1);

    double radius = std::isfinite(hint) && hint > 0.0 ? hint : 0.05;
    for (;;) {
      // Every piece within `radius` of the robot has its box within `radius` of the
      // robot's box, so it is among the candidates of any earlier query whose box
      // covers the robot's box grown by `radius`; otherwise query again, with room to
      // move before the next query.
      if (!covers(rb, radius)) query(rb, 2.0 * radius + 0.1);
      // Nearest bound first; ties by index, so the order never depends on the tree.
      ranked_.clear();
      for (std::size_t idx : candidates_) {
        const double gap = box_gap(rb, scene_.pieces[idx].box);
        if (gap > radius) continue;
        double lb = kInf;
        for (std::size_t k = 0; k < robot_pieces; ++k) lb = std::min(lb, bound(k, idx));
        lb = std::max(lb, gap);
        if (lb <= radius) ranked_.push_back({lb, idx});
      }
      std::sort(ranked_.begin(), ranked_.end());
      Nearest best;
      for (const auto& [lb, idx] : ranked_) {
        if (lb > best.distance) break;
        const detail::StaticPiece& piece = scene_.pieces[idx];
        if (local_.empty()) {
          DistanceResult d = point_polygon_distance(point, piece.polygon);
          if (d.distance < best.distance) best = {d.distance, d.a, d.b, piece.name};
          continue;
        }
        for (std::size_t k = 0; k < local_.size(); ++k) {
          const double lb_k = local_.size() > 1 ? bound(k, idx) : lb;
          if (lb_k > best.distance) continue;
          // Separated by a positive gap along some axis: disjoint for sure. Otherwise
          // they may touch or overlap, which convex_distance decides exactly.
          DistanceResult d =
              lb_k > 0.0 ? separated_distance(world_[k], piece.polygon) : convex_distance(world_[k], piece.polygon);
          if (d.distance < best.distance) best = {d.distance, d.a, d.b, piece.name};
        }
      }
      // Every piece within `radius` of the robot was a candidate: exact when inside.
      if (best.distance <= radius) return best;
      if (radius >= diagonal_) return best;
      radius = std::isfinite(best.distance) ? best.distance : std::min(4.0 * radius, diagonal_);
    }
  }

  bool ReportFixture(b2Fixture* f) override {
    if (const detail::StaticPiece* p = scene_.piece_of(f)) {
      candidates_.push_back(static_cast<std::size_t>(p - scene_.pieces.data()));
    }
    return true;
  }

 private:
  bool covers(const Box& rb, double radius) const {
    return queried_ && covered_.min.x <= rb.min.x - radius && covered_.min.y <= rb.min.y - radius &&
           covered_.max.x >= rb.max.x + radius && covered_.max.y >= rb.max.y + radius;
  }

  /// Candidates: every static piece whose broadphase box meets the robot's box grown
  /// by `radius`.
  void query(const Box& rb, double radius) {
    candidates_.clear();
    covered_ = {{rb.min.x - radius, rb.min.y - radius}, {rb.max.x + radius, rb.max.y + radius}};
    // Slack for the single-precision query box.
    const double extent = std::max(
        {std::abs(covered_.min.x), std::abs(covered_.min.y), std::abs(covered_.max.x), std::abs(covered_.max.y)});
    const double slack = 1e-3 + 1e-6 * extent;
    b2AABB q;
    q.lowerBound = detail::to_b2({covered_.min.x - slack, covered_.min.y - slack});
    q.upperBound = detail::to_b2({covered_.max.x + slack, covered_.max.y + slack});
    scene_.world.QueryAABB(this, q);
    queried_ = true;
  }

  const detail::Scene& scene_;
  Box covered_;
  bool queried_ = false;
  std::vector<Polygon> local_;
  std::vector<Polygon> world_;
  std::vector<Axes> world_axes_;
  std::vector<Axes> axes_;
  std::vector<std::size_t> candidates_;
  std::vector<std::pair<double, std::size_t>> ranked_;
  double diagonal_ = 0.0;
};

/// Exact clearance against the moving obstacles at their poses at one instant: every
/// piece placed as Obstacle::pieces_at(t) places it, pruned by the separation bound and
/// measured exactly (convex_distance). Keeps each obstacle's closest approach.
class MovingProbe {
 public:
  MovingProbe(const detail::Scene& scene, const Robot& robot)
      : scene_(scene), local_(robot.pieces), world_(robot.pieces), world_axes_(robot.pieces.size()) {
    for (const detail::MovingBody& m : scene.moving) {
      closest.push_back({scene.names[m.name], kInf, 0.0});
      for (const Polygon& p : m.pieces) placed_.push_back(p);
    }
    placed_axes_.resize(placed_.size());
  }

  std::vector<ClosestApproach> closest;

  bool empty() const { return scene_.moving.empty(); }

  /// Replaces `n` by the nearest moving obstacle to the robot at `pose` at time t when
  /// that is nearer. Out of line: the clearance step that calls it stays small enough to
  /// be inlined in the loop.
  [[gnu::noinline]] void closer(const Pose& pose, double t, Nearest& n) {
    const Nearest m = at(pose, t);
    if (m.distance < n.distance) n = m;
  }

 private:
  /// The nearest moving obstacle to the robot at `pose` at time t.
  Nearest at(const Pose& pose, double t) {
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    const Vec2 point = pose.position();
    for (std::size_t k = 0; k < local_.size(); ++k) {
      for (std::size_t i = 0; i < local_[k].size(); ++i) {
        const Vec2 v = local_[k][i];
        world_[k].vertices[i] = {c * v.x - s * v.y + pose.x, s * v.x + c * v.y + pose.y};
      }
      world_axes_[k].assign(world_[k]);
    }
    Nearest best;
    std::size_t idx = 0;
    for (std::size_t o = 0; o < scene_.moving.size(); ++o) {
      const detail::MovingBody& m = scene_.moving[o];
      const Displacement d = m.motion->at(t);
      Nearest near;
      for (const Polygon& file : m.pieces) {
        Polygon& piece = placed_[idx];
        Axes& axes = placed_axes_[idx++];
        // As ObstacleMotion::polygon_at places the piece.
        for (std::size_t i = 0; i < file.size(); ++i) {
          piece.vertices[i] = d.dtheta == 0.0 ? file[i] + Vec2{d.dx, d.dy} : m.motion->apply(d, file[i]);
        }
        if (local_.empty()) {
          const DistanceResult r = point_polygon_distance(point, piece);
          if (r.distance < near.distance) near = {r.distance, r.a, r.b, m.name};
          continue;
        }
        axes.assign(piece);
        for (std::size_t k = 0; k < local_.size(); ++k) {
          const double lb = separation_bound(world_[k], world_axes_[k], piece, axes);
          if (lb > near.distance) continue;
          // convex_distance, not separated_distance: a second caller would keep the
          // compiler from inlining that into ClearanceProbe::at, the hot loop.
          const DistanceResult r = convex_distance(world_[k], piece);
          if (r.distance < near.distance) near = {r.distance, r.a, r.b, m.name};
        }
      }
      if (near.distance < closest[o].distance) closest[o] = {closest[o].obstacle, near.distance, t};
      if (near.distance < best.distance) best = near;
    }
    return best;
  }

  const detail::Scene& scene_;
  std::vector<Polygon> local_;
  std::vector<Polygon> world_;
  std::vector<Axes> world_axes_;
  std::vector<Polygon> placed_;
  std::vector<Axes> placed_axes_;
};

/// Records every touching contact of the robot.
class ContactLog : public b2ContactListener {
 public:
  explicit ContactLog(const detail::Scene& scene) : scene_(scene) {}

  // Set before each step: the time and centre of mass at its start, and the motion the
  // controller commanded, to place a contact found by Box2D's time of impact.
  double step_t0 = 0.0;
  double dt = 0.0;
  Vec2 c0;
  Vec2 dc;
  double a0 = 0.0;
  double da = 0.0;

  bool touched = false;  // any touching contact during the current step
  int begins = 0;
  std::vector<ObstacleContacts> by_obstacle;
  std::optional<ContactEvent> first;

  void BeginContact(b2Contact* contact) override {
    if (!contact->IsTouching()) return;
    const b2Fixture* other = other_fixture(contact);
    if (other == nullptr) return;
    touched = true;
    ++begins;
    const double t = contact_time();
    const std::string& name = scene_.name_of(other);
    auto it = std::find_if(by_obstacle.begin(), by_obstacle.end(),
                           [&](const ObstacleContacts& o) { return o.obstacle == name; });
    if (it == by_obstacle.end()) {
      by_obstacle.push_back({name, 1, t});
    } else {
      ++it->count;
    }
    if (!first) {
      b2WorldManifold wm;
      contact->GetWorldManifold(&wm);
      const int n = contact->GetManifold()->pointCount;
      Vec2 p;
      for (int i = 0; i < n; ++i) p += detail::to_vec(wm.points[i]);
      if (n > 0) p = p / static_cast<double>(n);
      first = ContactEvent{t, p, name};
    }
  }

  void PreSolve(b2Contact* contact, const b2Manifold*) override {
    if (contact->IsTouching() && other_fixture(contact) != nullptr) touched = true;
  }

 private:
  const b2Fixture* other_fixture(b2Contact* c) const {
    const b2Fixture* a = c->GetFixtureA();
    const b2Fixture* b = c->GetFixtureB();
    if (a->GetBody() == scene_.robot) return b;
    if (b->GetBody() == scene_.robot) return a;
    return nullptr;
  }

  // Contacts found when the step starts are at its start time; those found by the time
  // of impact, part-way, are placed by how far the body had come along its commanded
  // motion.
  double contact_time() const {
    const Vec2 c = detail::to_vec(scene_.robot->GetWorldCenter());
    double alpha = 0.0;
    if (norm2(dc) > 0.0) {
      alpha = dot(c - c0, dc) / norm2(dc);
    } else if (da != 0.0) {
      alpha = (static_cast<double>(scene_.robot->GetAngle()) - a0) / da;
    }
    return step_t0 + std::clamp(alpha, 0.0, 1.0) * dt;
  }

  const detail::Scene& scene_;
};

Vec2 centre_of(const Pose& p, Vec2 local_centre) {
  return p.apply(local_centre);
}

}  // namespace

std::string to_string(ControlMode m) {
  return m == ControlMode::velocity ? "velocity" : "force";
}

std::string to_string(DisturbanceKind d) {
  switch (d) {
    case DisturbanceKind::none:
      return "none";
    case DisturbanceKind::constant:
      return "constant";
    case DisturbanceKind::noise:
      return "noise";
  }
  return "none";
}

SimOptions SimOptions::from_params(const ParamMap& m, const Scenario& s) {
  SimOptions o;
  const double k = robot_scale(s.robot);
  using opts::Block;
  o.dt = param_number(m, "dt", opts::default_number(Block::sim, "dt"));
  o.control = parse_control(param_string(m, "control", opts::default_string(Block::sim, "control")));
  o.limits = motion_limits(m, s.robot);
  o.density = param_number(m, "density", opts::default_number(Block::sim, "density"));
  o.friction = param_number(m, "friction", opts::default_number(Block::sim, "friction"));
  if (m.count("time_limit")) o.time_limit = param_number(m, "time_limit", 0.0);
  o.position_tolerance = param_number(m, "position_tolerance", 0.02 * k);
  o.angle_tolerance = param_number(m, "angle_tolerance", opts::default_number(Block::sim, "angle_tolerance"));
  o.allowed_tracking_error = o.position_tolerance;
  if (m.count("required_clearance")) o.required_clearance = param_number(m, "required_clearance", 0.0);
  o.disturbance = parse_disturbance(param_string(m, "disturbance", opts::default_string(Block::sim, "disturbance")));
  o.disturbance_force = {
      param_number(m, "disturbance_force_x", opts::default_number(Block::sim, "disturbance_force_x")),
      param_number(m, "disturbance_force_y", opts::default_number(Block::sim, "disturbance_force_y"))};
  o.disturbance_noise = param_number(m, "disturbance_noise", opts::default_number(Block::sim, "disturbance_noise"));
  o.disturbance_seed = static_cast<std::uint32_t>(
      param_number(m, "disturbance_seed", opts::default_number(Block::sim, "disturbance_seed")));
  return o;
}

Execution execute(const Scenario& s, const Plan& plan, const SimOptions& opt) {
  if (!(opt.dt > 0.0) || !std::isfinite(opt.dt)) throw std::invalid_argument("sim.dt must be positive");
  if (opt.velocity_iterations < 1 || opt.position_iterations < 0) {
    throw std::invalid_argument("Box2D iteration counts must be positive");
  }
  const Reference ref(plan.waypoints, plan.motions, plan.times, opt.limits, s.start.theta);
  detail::Scene scene(s, {opt.density, opt.friction, opt.point_robot_radius});
  // Runs among moving obstacles and timed plans report their timing.
  const bool timing = !scene.moving.empty() || plan.timed();
  b2Body* body = scene.robot;
  const bool point = scene.point_robot;

  Execution ex;
  ex.control = to_string(opt.control);
  ex.disturbance = to_string(opt.disturbance);
  ex.dt = opt.dt;
  ex.reference_duration = ref.duration();
  ex.time_limit = opt.time_limit.value_or(ref.duration() + 5.0);
  ex.skin = static_cast<double>(b2_polygonRadius);
  ex.allowed_tracking_error = opt.allowed_tracking_error;
  ex.required_clearance = opt.required_clearance.value_or(std::max(0.0, plan.margin - opt.allowed_tracking_error));
  if (point) {
    ex.point_robot_radius = opt.point_robot_radius;
    ex.notes.push_back("point robot simulated as a disk of radius " + metres(opt.point_robot_radius) +
                       "; clearance measured from its reference point");
  }
  if (opt.density <= 0.0) {
    ex.notes.push_back("density 0 simulated as 1e-06 kg/m^2 so the body keeps a finite mass");
  }

  // Largest distance of a robot point from the reference point, and the continuity
  // bound: min(skin, half the narrowest piece).
  const double radius = point ? opt.point_robot_radius : s.robot.radius();
  double narrowest = kInf;
  for (const detail::StaticPiece& p : scene.pieces) narrowest = std::min(narrowest, p.width);
  for (const detail::MovingBody& m : scene.moving) narrowest = std::min(narrowest, m.width);
  for (const Polygon& p : s.robot.pieces) narrowest = std::min(narrowest, detail::convex_width(p));
  ex.continuity_bound = std::min(ex.skin, 0.5 * narrowest);

  ContactLog log(scene);
  log.dt = opt.dt;
  if (opt.validate) scene.world.SetContactListener(&log);
  ClearanceProbe probe(scene, s.robot);
  MovingProbe moving(scene, s.robot);

  const Vec2 local_centre = detail::to_vec(body->GetLocalCenter());
  const double mass = static_cast<double>(body->GetMass());
  const double inertia_c =
      std::max(0.0, static_cast<double>(body->GetInertia()) - mass * norm2(local_centre));  // about the centre
  const double wn = opt.force_bandwidth;
  const double kp_f = wn * wn, kd_f = 2.0 * wn;

  std::mt19937 rng(opt.disturbance_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);

  auto body_pose = [&] {
    const b2Vec2 p = body->GetPosition();
    return Pose{static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(body->GetAngle())};
  };
  auto ref_centre = [&](double t) { return centre_of(ref.pose_at(t), local_centre); };

  Pose pose = body_pose();
  double clearance_hint = 0.05;
  // Inlined as before moving obstacles were measured: the added branch is what kept it out.
  auto note_clearance = [&](const Pose& p, double t, double hint) __attribute__((always_inline)) {
    Nearest n = probe.at(p, hint);
    if (!moving.empty()) moving.closer(p, t, n);
    if (n.distance < ex.min_clearance) {
      ex.min_clearance = n.distance;
      ex.min_clearance_at = {t, n.robot_point, n.obstacle_point, scene.names[n.name]};
    }
    return n.distance;
  };
  ex.min_clearance = kInf;
  double tracking_sq = 0.0;
  if (opt.validate) {
    const double c0 = note_clearance(pose, 0.0, clearance_hint);
    clearance_hint = c0;
    if (opt.record_trajectory) {
      const double expected = ex.time_limit / opt.dt + 2.0;
      ex.trajectory.reserve(static_cast<std::size_t>(std::min(expected, 1e7)));
      ex.trajectory.push_back({0.0, pose, c0, 0});
    }
  }

  const auto max_steps = static_cast<std::size_t>(std::ceil(ex.time_limit / opt.dt - 1e-9));
  double settled_for = 0.0;
  const bool check_angle = !point;
  auto goal_errors = [&](const Pose& p) {
    return std::pair{distance(p.position(), s.goal.position()),
                     check_angle ? std::abs(wrap_angle(p.theta - s.goal.theta)) : 0.0};
  };

  // Start of the stretch within the goal tolerances that lasts to the end (< 0: outside).
  double at_goal_since = -1.0;
  auto note_goal = [&](const Pose& p, double t) {
    const auto [pe, ae] = goal_errors(p);
    if (pe > opt.position_tolerance || ae > opt.angle_tolerance) {
      at_goal_since = -1.0;
    } else if (at_goal_since < 0.0) {
      at_goal_since = t;
    }
  };
  if (timing) note_goal(pose, 0.0);

  std::size_t k = 0;
  while (k < max_steps) {
    const double t = static_cast<double>(k) * opt.dt;
    const double t1 = static_cast<double>(k + 1) * opt.dt;
    const Pose r0 = ref.pose_at(t), r1 = ref.pose_at(t1);
    const Vec2 c = detail::to_vec(body->GetWorldCenter());
    const Vec2 cr0 = centre_of(r0, local_centre), cr1 = centre_of(r1, local_centre);
    const Vec2 v_next = (cr1 - cr0) / opt.dt;  // reference velocity over the step
    const double w_next = (r1.theta - r0.theta) / opt.dt;
    Vec2 v_cmd;
    double w_cmd = 0.0;
    if (opt.control == ControlMode::velocity) {
      v_cmd = v_next + opt.position_gain * (cr0 - c);
      w_cmd = w_next + opt.angle_gain * (r0.theta - pose.theta);
      body->SetLinearVelocity(detail::to_b2(v_cmd));
      body->SetAngularVelocity(static_cast<float>(w_cmd));
    } else {
      // PD on the centre of mass, with the reference's acceleration over the step as
      // feed-forward (exact tracking in discrete time when there is no error).
      const Pose rm = ref.pose_at(t - opt.dt);
      const Vec2 v_prev = (cr0 - ref_centre(t - opt.dt)) / opt.dt;
      const double w_prev = (r0.theta - rm.theta) / opt.dt;
      const Vec2 v = detail::to_vec(body->GetLinearVelocity());
      const double w = static_cast<double>(body->GetAngularVelocity());
      const Vec2 accel = (v_next - v_prev) / opt.dt + kp_f * (cr0 - c) + kd_f * (v_prev - v);
      const double alpha = (w_next - w_prev) / opt.dt + kp_f * (r0.theta - pose.theta) + kd_f * (w_prev - w);
      body->ApplyForceToCenter(detail::to_b2(mass * accel), true);
      body->ApplyTorque(static_cast<float>(inertia_c * alpha), true);
      v_cmd = v + opt.dt * accel;
      w_cmd = w + opt.dt * alpha;
    }
    switch (opt.disturbance) {
      case DisturbanceKind::none:
        break;
      case DisturbanceKind::constant:
        body->ApplyForceToCenter(detail::to_b2(opt.disturbance_force), true);
        break;
      case DisturbanceKind::noise: {
        const double fx = opt.disturbance_noise * gauss(rng);
        const double fy = opt.disturbance_noise * gauss(rng);
        body->ApplyForceToCenter(detail::to_b2({fx, fy}), true);
        break;
      }
    }
    log.step_t0 = t;
    log.c0 = c;
    log.dc = v_cmd * opt.dt;
    log.a0 = pose.theta;
    log.da = w_cmd * opt.dt;
    log.touched = false;
    // Largest displacement of a moving obstacle's point over the step.
    const double moving_disp = scene.moving.empty() ? 0.0 : scene.drive_moving(t, t1);

    scene.world.Step(static_cast<float>(opt.dt), opt.velocity_iterations, opt.position_iterations);
    ++k;

    const Pose prev = pose;
    pose = body_pose();
    if (timing) note_goal(pose, t1);
    if (opt.record_obstacle_poses) {
      for (const detail::MovingBody& m : scene.moving) {
        ex.obstacle_poses.push_back({t1, scene.names[m.name], m.commanded, scene.box2d_pose(m)});
      }
    }

    if (opt.validate) {
      // Continuity: the largest displacement of any robot point over the step.
      const double disp = distance(pose.position(), prev.position()) + radius * std::abs(pose.theta - prev.theta);
      ex.max_step_displacement = std::max(ex.max_step_displacement, disp);
      // Clearance at the new pose; sub-sampled at interpolated poses (and the moving
      // obstacles at the times between) when the step, the robot's and a moving
      // obstacle's together, is long enough to pass through something between samples.
      const double rel = disp + moving_disp;
      if (rel > ex.continuity_bound) {
        ++ex.substepped_steps;
        const int n = static_cast<int>(std::min(64.0, std::ceil(rel / ex.continuity_bound)));
        double h = clearance_hint;
        for (int j = 1; j < n; ++j) {
          const double u = static_cast<double>(j) / n;
          const Pose q{prev.x + (pose.x - prev.x) * u, prev.y + (pose.y - prev.y) * u,
                       prev.theta + (pose.theta - prev.theta) * u};
          h = note_clearance(q, t + u * opt.dt, h + rel / n);
        }
        clearance_hint = h;
      }
      const double clearance = note_clearance(pose, t1, clearance_hint + rel);
      clearance_hint = clearance;
      if (log.touched) ++ex.contact_steps;
      // Tracking.
      const double err = distance(pose.position(), ref.pose_at(t1).position());
      ex.max_tracking_error = std::max(ex.max_tracking_error, err);
      tracking_sq += err * err;
      if (opt.record_trajectory) {
        int touching = 0;
        for (b2ContactEdge* ce = body->GetContactList(); ce; ce = ce->next) {
          if (ce->contact->IsTouching()) ++touching;
        }
        ex.trajectory.push_back({t1, pose, clearance, touching});
      }
    }

    // Settling at the goal once the reference has ended.
    if (t1 >= ref.duration()) {
      const auto [pe, ae] = goal_errors(pose);
      if (pe <= opt.position_tolerance && ae <= opt.angle_tolerance) {
        settled_for += opt.dt;
        if (settled_for >= opt.settle_time - 1e-9) break;
      } else {
        settled_for = 0.0;
      }
    }
  }

  ex.steps = k;
  ex.sim_time = static_cast<double>(k) * opt.dt;
  ex.final_pose = pose;
  std::tie(ex.goal_position_error, ex.goal_angle_error) = goal_errors(pose);
  ex.reached_goal = ex.goal_position_error <= opt.position_tolerance && ex.goal_angle_error <= opt.angle_tolerance;

  if (!opt.validate) {
    ex.min_clearance = 0.0;
    ex.verdict = "fail";
    ex.reasons.push_back("validation was disabled");
    return ex;
  }
  ex.rms_tracking_error = k > 0 ? std::sqrt(tracking_sq / static_cast<double>(k)) : 0.0;
  if (timing) {
    ex.waiting_time = ref.waiting_time();
    if (ex.reached_goal && at_goal_since >= 0.0) ex.time_to_goal = at_goal_since;
    ex.closest_approach = moving.closest;
  }
  ex.contacts = log.begins;
  ex.contacts_by_obstacle = log.by_obstacle;
  ex.first_contact = log.first;

  for (const ObstacleContacts& o : ex.contacts_by_obstacle) {
    ex.reasons.push_back(std::to_string(o.count) + (o.count == 1 ? " contact" : " contacts") + " with \"" + o.obstacle +
                         "\", first at t=" + seconds(o.first_t));
  }
  if (ex.min_clearance < ex.required_clearance) {
    ex.reasons.push_back("min clearance " + metres(ex.min_clearance) + " (at t=" + seconds(ex.min_clearance_at.t) +
                         ", \"" + ex.min_clearance_at.obstacle + "\") is below the required " +
                         metres(ex.required_clearance));
  }
  if (!ex.reached_goal) {
    std::string r = "did not reach the goal within " + seconds(ex.time_limit) + ":";
    if (ex.goal_position_error > opt.position_tolerance) {
      r += " ended " + metres(ex.goal_position_error) + " from it (tolerance " + metres(opt.position_tolerance) + ")";
    }
    if (ex.goal_angle_error > opt.angle_tolerance) {
      if (ex.goal_position_error > opt.position_tolerance) r += " and";
      r += " " + format_g(ex.goal_angle_error, 4) + " rad off its heading (tolerance " +
           format_g(opt.angle_tolerance, 4) + " rad)";
    }
    ex.reasons.push_back(r);
  }
  ex.pass = ex.reasons.empty();
  ex.verdict = ex.pass ? "pass" : "fail";
  return ex;
}

}  // namespace freeway::sim
