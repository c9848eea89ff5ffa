// OMPL's RRT-Connect, RRT*, PRM* and BIT* on an SE(2) space whose validity checks are
// freeway's continuous swept-region tests (see ompl_planners.hpp for the contract).
#include "freeway/planner/ompl/ompl_planners.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/pieces.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// m: how far a rotation's bound may reach beyond the true swept region (check_motion's
/// default, so the final check judges the same regions).
constexpr double kArcTolerance = 1e-3;
/// m/rad: OMPL's rotation weight is at least this, so its distance stays a metric and its
/// goal test still sees the orientation when `rotation_weight` is 0.
constexpr double kMinOmplWeight = 1e-6;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Distance between the convex set hull(`s`) (1, 2 or >= 3 counter-clockwise points) and
/// the convex polygon `o`; 0 when they touch or overlap.
double set_distance(const std::vector<Vec2>& s, const Polygon& o) {
  if (s.size() >= 3) return convex_distance(Polygon{s}, o).distance;
  if (s.size() == 1) return point_polygon_distance(s[0], o).distance;
  if (contains(o, s[0])) return 0.0;
  double best = kInf;
  for (std::size_t i = 0; i < o.size(); ++i) {
    best = std::min(best, segment_segment_distance(s[0], s[1], o[i], o.at_cyclic(i + 1)).distance);
  }
  return best;
}

/// Continuous collision tests of the scenario's robot against its obstacle pieces and the
/// outside of its bounds, keeping a safety margin. Immutable after construction, so OMPL
/// may call it from several threads.
class SweptGeometry {
 public:
  SweptGeometry(const Scenario& s, double margin) : margin_(margin) {
    for (const Obstacle& o : s.obstacles) {
      for (const Polygon& p : o.pieces) targets_.push_back(boxed(p));
    }
    // The outside of the bounds as four slabs, thicker than anything the margin reaches.
    const Box& b = s.bounds;
    for (Polygon& w : world_walls(b, std::max(b.width(), b.height()) + 1.0 + margin)) {
      targets_.push_back(boxed(std::move(w)));
    }
    for (const Polygon& p : s.robot.pieces) pieces_.push_back(p.vertices);
    if (pieces_.empty()) pieces_.push_back({Vec2{0.0, 0.0}});  // a point robot
    double r_max = 0.0;
    for (const auto& p : pieces_) {
      for (const Vec2& v : p) r_max = std::max(r_max, norm(v));
    }
    // Sub-turns as check_motion splits them: the tangent apex of an arc of radius r over
    // an angle phi lies r (1 / cos(phi / 2) - 1) beyond the arc.
    max_sub_ = M_PI / 4.0;
    if (r_max > 0.0) max_sub_ = std::min(max_sub_, 2.0 * std::acos(1.0 / (1.0 + kArcTolerance / r_max)));
  }

  /// The robot at `pose` keeps the margin (and does not touch).
  bool pose_free(const Pose& pose) const {
    std::vector<Vec2> pts;
    for (const auto& piece : pieces_) {
      pts.clear();
      for (const Vec2& v : piece) pts.push_back(pose.apply(v));  // rotation keeps it convex, ccw
      if (!set_free(pts)) return false;
    }
    return true;
  }

  /// Translation from `a` to `b` at heading `theta`.
  bool translation_free(Vec2 a, Vec2 b, double theta) const {
    std::vector<Vec2> pts;
    for (const auto& piece : pieces_) {
      pts.clear();
      for (const Vec2& v : piece) {
        const Vec2 r = rotate(v, theta);
        pts.push_back(a + r);
        pts.push_back(b + r);
      }
      if (!set_free(convex_hull_points(pts))) return false;
    }
    return true;
  }

  /// Rotation in place at `p` from `theta` by `turn` radians.
  bool rotation_free(Vec2 p, double theta, double turn) const {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / max_sub_)));
    std::vector<Vec2> pts;
    for (int j = 0; j < n; ++j) {
      const double ta = theta + turn * (static_cast<double>(j) / n);
      const double tb = j + 1 == n ? theta + turn : theta + turn * (static_cast<double>(j + 1) / n);
      const double half = 0.5 * (tb - ta);
      const double apex_scale = 1.0 / std::cos(half);
      for (const auto& piece : pieces_) {
        pts.clear();
        for (const Vec2& v : piece) {
          pts.push_back(p + rotate(v, ta));
          pts.push_back(p + rotate(v, tb));
          if (norm2(v) > 0.0) pts.push_back(p + rotate(v, ta + half) * apex_scale);
        }
        if (!set_free(convex_hull_points(pts))) return false;
      }
    }
    return true;
  }

  /// The motion a plan carries for the edge a -> b: rotate in place at a by the shortest
  /// signed angle, then translate to b at b's heading.
  bool edge_free(const Pose& a, const Pose& b) const {
    const double turn = wrap_angle(b.theta - a.theta);
    if (a.position() != b.position() && !translation_free(a.position(), b.position(), b.theta)) return false;
    return turn == 0.0 || rotation_free(a.position(), a.theta, turn);
  }

  /// The edge is free in both directions (what OMPL's motion validator answers).
  bool motion_free(const Pose& a, const Pose& b) const {
    // Translations first: cheaper, and they reject most bad edges.
    if (a.position() != b.position()) {
      if (!translation_free(a.position(), b.position(), b.theta)) return false;
      if (!translation_free(a.position(), b.position(), a.theta)) return false;
    }
    const double ab = wrap_angle(b.theta - a.theta), ba = wrap_angle(a.theta - b.theta);
    if (ab != 0.0 && !rotation_free(a.position(), a.theta, ab)) return false;
    if (ba != 0.0 && !rotation_free(b.position(), b.theta, ba)) return false;
    return true;
  }

 private:
  /// hull(`s`) keeps at least the margin from every target, without touching.
  bool set_free(const std::vector<Vec2>& s) const {
    const Box hb = bounding_box(s);
    for (const BoxedPiece& t : targets_) {
      if (box_gap(hb, t.box) > margin_) continue;
      const double d = set_distance(s, t.polygon);
      if (!(d > 0.0 && d >= margin_)) return false;
    }
    return true;
  }

  double margin_;
  double max_sub_ = M_PI / 4.0;
  std::vector<BoxedPiece> targets_;
  std::vector<std::vector<Vec2>> pieces_;
};

Pose pose_of(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

/// SE(2) whose interpolation follows the motion a plan carries for an edge: the rotation
/// in place first, then the translation, each over its share of the edge's cost. A part
/// of an edge is then a part of its motion (a shortcut through a point on an edge
/// sweeps no new ground), and a steered state lies on the motion from its tree parent.
/// The interpolation is not symmetric but motion validity is (EdgeValidator checks both
/// directions), which is what RRT* relies on when it reuses a check for the reverse
/// edge of a space that reports symmetric interpolation, as SE(2) does.
class EdgeSE2Space : public ob::SE2StateSpace {
 public:
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    if (t <= 0.0) {
      copyState(state, from);
      return;
    }
    if (t >= 1.0) {
      copyState(state, to);
      return;
    }
    const auto* a = from->as<StateType>();
    const auto* b = to->as<StateType>();
    auto* s = state->as<StateType>();
    const double turn = wrap_angle(b->getYaw() - a->getYaw());
    const double dx = b->getX() - a->getX(), dy = b->getY() - a->getY();
    const double d = std::hypot(dx, dy);
    const double r = getSubspaceWeight(1) * std::abs(turn);
    const double at = t * (d + r);
    if (at < r) {
      s->setXY(a->getX(), a->getY());
      s->setYaw(a->getYaw() + turn * (at / r));
      as<ob::SO2StateSpace>(1)->enforceBounds(s->as<ob::SO2StateSpace::StateType>(1));
    } else {
      const double u = d > 0.0 ? (at - r) / d : 1.0;
      s->setXY(a->getX() + u * dx, a->getY() + u * dy);
      s->setYaw(b->getYaw());
    }
  }
};

class PoseChecker : public ob::StateValidityChecker {
 public:
  PoseChecker(const ob::SpaceInformationPtr& si, const SweptGeometry& g) : ob::StateValidityChecker(si), g_(g) {}
  bool isValid(const ob::State* s) const override {
    checked_.fetch_add(1, std::memory_order_relaxed);
    return g_.pose_free(pose_of(s));
  }
  /// States checked so far (the node budget counts them).
  std::uint64_t checked() const { return checked_.load(std::memory_order_relaxed); }

 private:
  const SweptGeometry& g_;
  mutable std::atomic<std::uint64_t> checked_{0};
};

class EdgeValidator : public ob::MotionValidator {
 public:
  EdgeValidator(const ob::SpaceInformationPtr& si, const SweptGeometry& g) : ob::MotionValidator(si), g_(g) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = g_.motion_free(pose_of(s1), pose_of(s2));
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  /// When the edge is not free: the last state of a free part of it from s1, searched at
  /// 1/32 steps of the edge (the planners wrapped here do not ask for it).
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    if (checkMotion(s1, s2)) return true;
    const Pose a = pose_of(s1);
    ob::State* tmp = si_->allocState();
    double best = 0.0;
    if (last.first) si_->copyState(last.first, s1);
    for (int k = 1; k < 32; ++k) {
      const double t = k / 32.0;
      si_->getStateSpace()->interpolate(s1, s2, t, tmp);
      if (!g_.motion_free(a, pose_of(tmp))) break;
      best = t;
      if (last.first) si_->copyState(last.first, tmp);
    }
    last.second = best;
    si_->freeState(tmp);
    return false;
  }

 private:
  const SweptGeometry& g_;
};

/// Path length (the SE(2) distance summed over edges) with an informed sampler that
/// judges samples by that same cost. OMPL's own (PathLengthDirectInfSampler) measures
/// only the translation part of SE(2) while BIT* hands it the full start-goal cost, rotation
/// included, as the lower bound of its first batch: it then rejects every sample whose
/// detour through the plane is shorter than that bound, which with a rotation weight of
/// the robot's radius empties most of the free space (BIT* never got round the corner
/// of piano-mover). Rejection sampling on the full cost heuristic has no such gap.
class EdgeLengthObjective : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(pdef, max_calls);
  }
};

/// OMPL's console output, captured for the length of one request (warnings and errors
/// only, so nothing reaches stdout), with the previous handler and level restored after.
class CapturedLog : public ompl::msg::OutputHandler {
 public:
  CapturedLog() : level_(ompl::msg::getLogLevel()) {
    ompl::msg::useOutputHandler(this);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  }
  ~CapturedLog() override {
    ompl::msg::restorePreviousOutputHandler();
    ompl::msg::setLogLevel(level_);
  }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!muted_ && level >= ompl::msg::LOG_WARN && lines_.size() < 4) lines_.push_back(text);
  }
  void mute(bool m) {
    std::lock_guard<std::mutex> lock(mutex_);
    muted_ = m;
  }
  std::string first() {
    std::lock_guard<std::mutex> lock(mutex_);
    return lines_.empty() ? std::string() : lines_.front();
  }

 private:
  ompl::msg::LogLevel level_;
  std::mutex mutex_;
  bool muted_ = false;
  std::vector<std::string> lines_;
};

/// OMPL's seed generator, log handler and log level are process-wide: one request at a
/// time.
std::mutex& ompl_mutex() {
  static std::mutex m;
  return m;
}

ob::PlannerPtr make_ompl_planner(const std::string& which, const ob::SpaceInformationPtr& si, double range) {
  if (which == "rrtconnect") {
    auto p = std::make_shared<og::RRTConnect>(si);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (which == "rrtstar") {
    auto p = std::make_shared<og::RRTstar>(si);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (which == "prmstar") return std::make_shared<og::PRMstar>(si);
  // OMPL names its default (k-nearest) BIT* "kBITstar" and warns about any other name.
  return std::make_shared<og::BITstar>(si, "kBITstar");
}

/// Poses of an OMPL path, start first.
std::vector<Pose> poses_of(const og::PathGeometric& path) {
  std::vector<Pose> out;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(pose_of(path.getState(i)));
  return out;
}

/// The plan's waypoints and motions for a path of poses: per edge a rotation in place
/// (when the heading changes), then a translation (when the position does). Headings
/// accumulate from the scenario's start heading; the last one is the goal heading.
struct Motions {
  std::vector<Pose> waypoints;
  std::vector<Motion> motions;
  double translation = 0.0;  ///< m
  double rotation = 0.0;     ///< rad
};

Motions motions_of(const std::vector<Pose>& path, const Scenario& s) {
  Motions m;
  m.waypoints.push_back(s.start);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1];
    const Pose& b = path[i];
    const double turn = wrap_angle(b.theta - a.theta);
    const Pose here = m.waypoints.back();
    if (turn != 0.0) {
      m.waypoints.push_back({here.x, here.y, here.theta + turn});
      m.motions.push_back(Motion::rotate);
      m.rotation += std::abs(turn);
    }
    if (a.position() != b.position()) {
      m.waypoints.push_back({b.x, b.y, m.waypoints.back().theta});
      m.motions.push_back(Motion::translate);
      m.translation += distance(a.position(), b.position());
    }
  }
  if (m.motions.empty()) {  // start == goal
    m.waypoints.push_back(s.goal);
    m.motions.push_back(Motion::translate);
  }
  // The goal exactly: its position, and its heading up to whole turns.
  Pose& last = m.waypoints.back();
  last.x = s.goal.x;
  last.y = s.goal.y;
  last.theta = s.goal.theta + 2.0 * M_PI * std::round((last.theta - s.goal.theta) / (2.0 * M_PI));
  return m;
}

/// The first motion of `m` that `g` does not find free, or nullopt.
std::optional<std::size_t> first_blocked(const Motions& m, const SweptGeometry& g) {
  for (std::size_t i = 0; i < m.motions.size(); ++i) {
    const Pose& a = m.waypoints[i];
    const Pose& b = m.waypoints[i + 1];
    const bool ok = m.motions[i] == Motion::rotate
                        ? g.rotation_free(a.position(), a.theta, wrap_angle(b.theta - a.theta))
                        : g.translation_free(a.position(), b.position(), a.theta);
    if (!ok) return i;
  }
  return std::nullopt;
}

/// OMPL's shortcutting without its B-spline smoothing (which would turn every edge into
/// many small rotations and translations): vertex reduction and shortcuts through
/// points on edges, each new edge checked by the motion validator.
void shorten(og::PathGeometric& path, const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef) {
  og::PathSimplifier simplifier(si, pdef->getGoal(), pdef->getOptimizationObjective());
  for (int round = 0; round < 5; ++round) {
    bool changed = simplifier.reduceVertices(path);
    changed = simplifier.shortcutPath(path) || changed;
    if (!changed) break;
  }
  simplifier.collapseCloseVertices(path);
}

/// The planner's tree or roadmap edges, projected to the plane.
PlanGeometry geometry_of(const ob::PlannerData& data) {
  PlanGeometry g;
  std::vector<unsigned int> out;
  for (unsigned int i = 0; i < data.numVertices(); ++i) {
    const Pose a = pose_of(data.getVertex(i).getState());
    data.getEdges(i, out);
    for (unsigned int j : out) g.roadmap.emplace_back(a.position(), pose_of(data.getVertex(j).getState()).position());
  }
  return g;
}

std::string seconds_text(double s) {
  std::ostringstream os;
  os << s << " s";
  return os.str();
}

class OmplPlanner : public Planner {
 public:
  explicit OmplPlanner(std::string which) : which_(std::move(which)) {}
  Plan plan(const Scenario& s, const ParamMap& options) override;

 private:
  std::string which_;
};

Plan OmplPlanner::plan(const Scenario& s, const ParamMap& options) {
  // The sampling planners ignore motion: they plan in the world frozen at t = 0, untimed.
  if (s.has_moving_obstacles()) return plan(world_at(s, 0.0), options);
  const auto t0 = Clock::now();
  Plan plan;
  plan.scenario = s.name;
  plan.method = "ompl-" + which_;
  const double margin = std::max(0.0, param_number(options, "margin", 0.0));
  plan.margin = margin;
  const double time_limit = param_number(options, "time_limit", 1.0);
  // OMPL reserves seed 0: freeway's seed 0 (a sweep's first) is OMPL's 4294967295.
  const double seed_value = std::clamp(param_number(options, "seed", 1.0), 0.0, 4294967294.0);
  const auto seed = static_cast<std::uint_fast32_t>(seed_value == 0.0 ? 4294967295.0 : seed_value);
  double w = param_number(options, "rotation_weight", -1.0);
  if (w < 0.0) w = s.robot.radius();
  const double range = param_number(options, "range", 0.0);
  const bool simplify = param_bool(options, "simplify", true);
  const bool first_solution = param_bool(options, "first_solution", false);
  const auto iterations = static_cast<unsigned int>(std::clamp(param_number(options, "iterations", 0.0), 0.0, 4e9));
  const bool geometry = param_bool(options, "geometry", false);
  const auto node_budget = static_cast<std::uint64_t>(std::max(0.0, param_number(options, "node_budget", 0.0)));

  const SweptGeometry geom(s, margin);
  auto finish = [&](const Motions& m) {
    plan.status = PlanStatus::found;
    plan.waypoints = m.waypoints;
    plan.motions = m.motions;
    plan.length = m.translation + w * m.rotation;
    const MotionCheck check = check_motion(s, plan.waypoints, plan.motions, kArcTolerance);
    plan.min_clearance = check.min_clearance;
    if (!check.collision_free && check.penetration > 1e-9) {
      std::ostringstream os;
      os << "the OMPL path fails the exact motion check at motion " << check.collision_segment.value_or(0)
         << " (obstacle \"" << check.collision_obstacle << "\", penetration " << check.penetration << " m)";
      plan.status = PlanStatus::no_path;
      plan.message = os.str();
    }
  };
  if (!geom.pose_free(s.start)) {
    plan.status = PlanStatus::invalid_start;
    plan.message =
        "the robot at the start touches or overlaps an obstacle or the outside of the world bounds, "
        "or is closer to one than the margin";
    plan.stats.query_ms = ms_since(t0);
    return plan;
  }
  if (!geom.pose_free(s.goal)) {
    plan.status = PlanStatus::invalid_goal;
    plan.message =
        "the robot at the goal touches or overlaps an obstacle or the outside of the world bounds, "
        "or is closer to one than the margin";
    plan.stats.query_ms = ms_since(t0);
    return plan;
  }
  if (s.start == s.goal) {
    finish(motions_of({s.start}, s));
    plan.stats.query_ms = ms_since(t0);
    return plan;
  }

  std::lock_guard<std::mutex> lock(ompl_mutex());
  CapturedLog log;
  // Every generator made after this draws its seed from `seed` (OMPL reports an error
  // when generators existed before; the reseeding still takes effect).
  log.mute(true);
  ompl::RNG::setSeed(seed);
  log.mute(false);

  auto space = std::make_shared<EdgeSE2Space>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, s.bounds.min.x);
  bounds.setHigh(0, s.bounds.max.x);
  bounds.setLow(1, s.bounds.min.y);
  bounds.setHigh(1, s.bounds.max.y);
  space->setBounds(bounds);
  space->setSubspaceWeight(1, std::max(w, kMinOmplWeight));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const auto checker = std::make_shared<PoseChecker>(si, geom);
  si->setStateValidityChecker(checker);
  si->setMotionValidator(std::make_shared<EdgeValidator>(si, geom));
  si->setup();

  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(s.start.x, s.start.y);
  start->setYaw(s.start.theta);
  goal->setXY(s.goal.x, s.goal.y);
  goal->setYaw(s.goal.theta);
  start.enforceBounds();
  goal.enforceBounds();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  auto objective = std::make_shared<EdgeLengthObjective>(si);
  // A threshold every finite cost meets: the optimizing planners stop at their first
  // solution.
  if (first_solution) objective->setCostThreshold(objective->infiniteCost());
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner = make_ompl_planner(which_, si, range);
  planner->setProblemDefinition(pdef);
  planner->setup();
  plan.stats.preprocess_ms = ms_since(t0);

  const auto t1 = Clock::now();
  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(time_limit);
  std::optional<ob::IterationTerminationCondition> counted;
  if (iterations > 0) {
    counted.emplace(iterations);
    ptc = ob::plannerOrTerminationCondition(ptc, *counted);
  }
  if (node_budget > 0) {
    ptc = ob::plannerOrTerminationCondition(
        ptc, ob::PlannerTerminationCondition([&checker, node_budget] { return checker->checked() >= node_budget; }));
  }
  planner->solve(ptc);
  const double solve_s = std::chrono::duration<double>(Clock::now() - t1).count();

  if (pdef->hasExactSolution()) {
    const auto* found = pdef->getSolutionPath()->as<og::PathGeometric>();
    const std::vector<Pose> raw = poses_of(*found);
    Motions m = motions_of(raw, s);
    if (simplify) {
      og::PathGeometric shorter(*found);
      shorten(shorter, si, pdef);
      Motions ms = motions_of(poses_of(shorter), s);
      // Shortcuts through points on edges are parts of checked motions; confirm each
      // motion anyway and keep the planner's own path when one is not free.
      if (!first_blocked(ms, geom) && ms.translation + w * ms.rotation <= m.translation + w * m.rotation) {
        m = std::move(ms);
      }
    }
    if (const auto blocked = first_blocked(m, geom)) {
      plan.status = PlanStatus::no_path;
      plan.message = "the OMPL path's motion " + std::to_string(*blocked) + " is not free";
    } else {
      finish(m);
    }
  } else {
    plan.status = PlanStatus::timeout;
    std::string limit = seconds_text(time_limit);
    if (counted && counted->getTimesCalled() >= iterations) {
      limit = std::to_string(iterations) + " iterations";
    } else if (node_budget > 0 && checker->checked() >= node_budget) {
      limit = "a node budget of " + std::to_string(node_budget) + " states checked";
    }
    plan.message = "no solution within " + limit + " (" + planner->getName() + ", " + seconds_text(solve_s) + " and " +
                   std::to_string(checker->checked()) + " states checked)";
    if (pdef->hasApproximateSolution()) {
      std::ostringstream os;
      os << "; the closest state reached is " << pdef->getSolutionDifference() << " from the goal in SE(2) distance";
      plan.message += os.str();
    }
    const std::string note = log.first();
    if (!note.empty()) plan.message += "; OMPL: " + note;
  }
  plan.stats.query_ms = ms_since(t1);

  // PRM*'s roadmap is large (hundreds of thousands of edges after a second): its own
  // counters instead of a copy of the graph unless the edges are asked for.
  const auto* prm = dynamic_cast<const og::PRM*>(planner.get());
  if (prm && !geometry) {
    plan.stats.nodes = prm->milestoneCount();
    plan.stats.edges = prm->edgeCount();
  } else {
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    plan.stats.nodes = data.numVertices();
    plan.stats.edges = data.numEdges();
    if (geometry) plan.geometry = geometry_of(data);
  }
  return plan;
}

PlannerInfo info_for(const std::string& which, const std::string& summary, bool optimizing) {
  PlannerInfo info;
  info.name = "ompl-" + which;
  info.summary = summary + "; ignores moving obstacles (plans in the world frozen at t = 0, untimed)";
  std::vector<std::string> names = {"time_limit", "seed",       "margin",      "rotation_weight",
                                    "simplify",   "iterations", "node_budget", "geometry"};
  if (which == "rrtconnect" || which == "rrtstar") names.push_back("range");
  if (optimizing) names.push_back("first_solution");
  info.params = declared_params(info.name, names);
  info.make = [which] { return std::make_unique<OmplPlanner>(which); };
  return info;
}

}  // namespace

std::vector<PlannerInfo> ompl_planner_infos() {
  return {
      info_for("rrtconnect", "OMPL RRT-Connect on SE(2): bidirectional trees, first solution (baseline)", false),
      info_for("rrtstar", "OMPL RRT* on SE(2): asymptotically optimal tree, refined until the time limit (baseline)",
               true),
      info_for("prmstar", "OMPL PRM* on SE(2): asymptotically optimal roadmap, refined until the time limit (baseline)",
               true),
      info_for("bitstar", "OMPL BIT* on SE(2): batch informed trees, refined until the time limit (baseline)", true),
  };
}

}  // namespace freeway::planner
