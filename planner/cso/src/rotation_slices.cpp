#include "freeway/planner/cso/rotation_slices.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "freeway/core/clearance.hpp"
#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/clearance.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/space_cache.hpp"
#include "freeway/planner/cspace/voronoi.hpp"
#include "rotation_graph.hpp"
#include "rotation_window.hpp"
#include "se2_shortcut.hpp"

namespace freeway::planner {
namespace {

// ---------------------------------------------------------------------------------------
// Plans.

const char* kInvalidStart = "the robot at the start overlaps an obstacle or leaves the world bounds";
const char* kInvalidGoal = "the robot at the goal overlaps an obstacle or leaves the world bounds";

/// Appends a waypoint, merging a translation collinear with the previous one.
void append(std::vector<Pose>& wps, std::vector<Motion>& motions, Pose next, Motion m) {
  const Pose& last = wps.back();
  if (m == Motion::translate && last.position() == next.position()) return;
  if (m == Motion::rotate && wrap_angle(next.theta - last.theta) == 0.0) return;
  if (m == Motion::translate && !motions.empty() && motions.back() == m) {
    const Pose& prev = wps[wps.size() - 2];
    if (orient2d(prev.position(), last.position(), next.position()) == 0 &&
        dot(last.position() - prev.position(), next.position() - last.position()) > 0) {
      wps.back() = next;
      return;
    }
  }
  wps.push_back(next);
  motions.push_back(m);
}

/// True when check_motion accepts the rotation from a to b with clearance >= margin.
bool rotation_accepted(const Scenario& s, const Pose& a, const Pose& b, double margin) {
  const MotionCheck mc = check_motion(s, {a, b}, {Motion::rotate});
  return mc.collision_free && mc.min_clearance >= margin;
}

/// Merges each run of rotations at one point into as few rotate motions as check_motion
/// accepts with clearance >= margin, each turning one way by less than half a turn. The
/// planner checks elementary turns with a finer bound than check_motion's sub-turns, so
/// a merge is only kept when check_motion agrees.
void merge_rotations(const Scenario& s, double margin, std::vector<Pose>& wps, std::vector<Motion>& motions) {
  std::vector<Pose> out{wps[0]};
  std::vector<Motion> om;
  std::size_t i = 0;
  while (i < motions.size()) {
    if (motions[i] != Motion::rotate) {
      out.push_back(wps[i + 1]);
      om.push_back(motions[i]);
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < motions.size() && motions[j] == Motion::rotate) ++j;
    for (std::size_t a = i; a < j;) {
      std::size_t best = a + 1;
      double turn = wrap_angle(wps[a + 1].theta - wps[a].theta);
      for (std::size_t b = a + 2; b <= j; ++b) {
        const double step = wrap_angle(wps[b].theta - wps[b - 1].theta);
        if ((step > 0) != (turn > 0) || std::abs(turn + step) >= M_PI - 1e-9) break;
        turn += step;
        if (!rotation_accepted(s, wps[a], wps[b], margin)) break;
        best = b;
      }
      out.push_back(wps[best]);
      om.push_back(Motion::rotate);
      a = best;
    }
    i = j;
  }
  wps = std::move(out);
  motions = std::move(om);
}

/// Clearance lower bound: exact on translations, check_motion's bound on rotations (and
/// check_motion's on the whole plan when it translates and rotates together somewhere, as
/// the shortcut pass measures it).
std::optional<double> motion_clearance(const Scenario& s, const std::vector<Pose>& wps,
                                       const std::vector<Motion>& motions) {
  if (std::find(motions.begin(), motions.end(), Motion::translate_rotate) != motions.end())
    return check_motion(s, wps, motions).min_clearance;
  std::optional<double> c = path_clearance(s, wps);
  if (std::find(motions.begin(), motions.end(), Motion::rotate) == motions.end()) return c;
  const MotionCheck mc = check_motion(s, wps, motions);
  for (std::size_t i = 0; i < motions.size(); ++i) {
    if (motions[i] == Motion::rotate) c = std::min(c.value_or(kInf), mc.segment_clearance[i]);
  }
  return c;
}

/// A translation query's alternative routes as poses at heading theta.
std::vector<std::vector<Pose>> alternatives_at(const CsoQueryResult& q, double theta) {
  std::vector<std::vector<Pose>> out;
  for (const auto& route : q.alternatives) {
    std::vector<Pose> poses;
    for (const Vec2& p : route) poses.push_back({p.x, p.y, theta});
    out.push_back(std::move(poses));
  }
  return out;
}

Plan point_robot_plan(const Scenario& s, const Se2Options& o, Plan plan, double w) {
  const auto t0 = Clock::now();
  const CsoSpace space(s, s.start.theta, o.margin);
  const CsoQueryResult q = space.query(s.start.position(), s.goal.position(), o.search, o.alternatives);
  plan.status = q.status;
  plan.stats.preprocess_ms = space.preprocess_ms();
  plan.stats.query_ms = q.query_ms;
  plan.stats.nodes = space.roadmap().node_count();
  plan.stats.edges = space.roadmap().edge_count();
  plan.stats.expanded = q.expanded;
  if (q.status == PlanStatus::invalid_start) plan.message = kInvalidStart;
  if (q.status == PlanStatus::invalid_goal) plan.message = kInvalidGoal;
  if (q.status == PlanStatus::no_path) plan.message = "the goal cannot be reached from the start";
  if (q.status == PlanStatus::found) {
    plan.waypoints.push_back(s.start);
    for (std::size_t i = 1; i < q.path.size(); ++i)
      append(plan.waypoints, plan.motions, {q.path[i].x, q.path[i].y, s.start.theta}, Motion::translate);
    if (plan.motions.empty()) {  // start and goal at one position
      plan.waypoints.push_back(plan.waypoints.back());
      plan.motions.push_back(Motion::translate);
    }
    // A point turns anywhere: at the goal, by the shortest angle.
    if (wrap_angle(s.goal.theta - s.start.theta) != 0.0) {
      plan.waypoints.push_back(s.goal);
      plan.motions.push_back(Motion::rotate);
    }
    plan.waypoints.back() = s.goal;
    plan.length = motion_cost(plan.waypoints, plan.motions, w);
    plan.min_clearance = path_clearance(s, plan.waypoints);
    if (plan.motions.back() == Motion::translate) {
      plan.alternatives = alternatives_at(q, s.start.theta);
    }
  }
  if (o.geometry) {
    PlanGeometry g;
    g.cso = space.region().rings;
    g.roadmap = space.roadmap().edge_segments();
    g.roadmap.insert(g.roadmap.end(), q.connections.begin(), q.connections.end());
    plan.geometry = std::move(g);
  }
  plan.stats.query_ms = ms_since(t0) - plan.stats.preprocess_ms;
  return plan;
}

}  // namespace

double rotation_clearance(const Scenario& s, Vec2 p, double theta0, double turn, double max_step) {
  if (!(std::abs(turn) < M_PI)) throw std::invalid_argument("rotation_clearance: |turn| must be below pi");
  if (!(max_step > 0)) throw std::invalid_argument("rotation_clearance: max_step must be > 0");
  const Sweeper sweeper(s);
  if (s.robot.is_point()) return sweeper.point_clearance(p);
  return sweeper.rotation(p, theta0, turn, max_step, nullptr, -kInf);
}

namespace {

/// The lower-bound roadmap of the last whole world a window was guided in (the world
/// cache holds the windows' worlds).
SpaceCache<WorldKey, const VisibilityRoadmap> guide_bounds;

/// The start orientation's roadmap of the last whole world a window was guided in, swept
/// on demand: a guide needs one shortest path, not every edge.
struct GuideKey {
  WorldKey world;
  double theta = 0;
  bool operator==(const GuideKey&) const = default;
};
SpaceCache<GuideKey, const LazyVisibilityRoadmap> guide_roadmaps;

}  // namespace

std::vector<double> rotation_bound_to_goal(const Scenario& s, double margin, Vec2 goal, const std::vector<Vec2>& points,
                                           bool every_connection, bool near_node) {
  const auto bound = lower_bound_roadmap(s, margin);
  if (!bound) return {};
  const GoalDistance to_go(bound, goal, s.robot.radius() + margin, every_connection);
  std::vector<double> out;
  out.reserve(points.size());
  for (const Vec2 p : points) out.push_back(near_node ? to_go.near_node(p) : to_go(p));
  return out;
}

namespace {

/// plan_se2(s, o), with Se2ExtraPoints::exact_node_bound as `own_node_bound`.
Plan plan_in_window(const Scenario& s, const Se2Options& o, bool own_node_bound) {
  Se2ExtraPoints whole_x;
  whole_x.exact_node_bound = own_node_bound;
  if (!o.window || s.robot.is_point() || o.theta_slices < 1) return plan_se2(s, o, whole_x);
  const auto t0 = Clock::now();
  double guide_ms = 0;
  auto timed = [&](auto make) {
    const auto tb = Clock::now();
    auto made = make();
    guide_ms += ms_since(tb);
    return made;
  };
  auto whole = [&] {
    Plan p = plan_se2(s, o, whole_x);
    p.stats.preprocess_ms += guide_ms;
    p.stats.query_ms = std::max(0.0, ms_since(t0) - p.stats.preprocess_ms);
    return p;
  };
  // The guide: the translation at the start orientation, else the way round the
  // obstacles grown by the disk inside the robot (the A* bound's roadmap). Shortest
  // translations (A*, Dijkstra) come from the roadmap swept on demand; the other
  // searches' paths from the whole roadmap, which is also built for alternatives and
  // geometry.
  const WorldKey key = world_key(s, o.margin);
  const Vec2 start = s.start.position(), goal = s.goal.position();
  std::shared_ptr<const CsoSpace> space;
  auto whole_space = [&] {
    if (!space) space = timed([&] { return shared_space(s, s.start.theta, o.margin); });
    return space;
  };
  std::vector<Vec2> guide;
  if (o.search == SearchAlgorithm::astar || o.search == SearchAlgorithm::dijkstra) {
    const auto lazy = timed([&] {
      return guide_roadmaps.get({key, s.start.theta}, [&] {
        return std::make_shared<const LazyVisibilityRoadmap>(c_obstacle_region(s, s.start.theta, o.margin));
      });
    });
    if (!lazy->is_free(start)) return whole();  // invalid_start, answered by the whole world's search
    if (start == goal) {
      guide = {start, goal};
    } else if (lazy->is_free(goal)) {
      RoadmapPath p = lazy->shortest_path(start, goal);
      if (p.found) guide = std::move(p.points);
    }
  } else {
    if (!whole_space()->region().is_free(start)) return whole();
    const CsoQueryResult q = space->query(start, goal, o.search, 0);
    if (q.status == PlanStatus::found) guide = q.path;
  }
  if (guide.empty() && inner_radius(s.robot) >= 0) {
    const auto bound = guide_bounds.get(key, [&] { return timed([&] { return lower_bound_roadmap(s, o.margin); }); });
    if (bound && bound->region().is_free(start) && bound->region().is_free(goal)) {
      const RoadmapPath p = bound->shortest_path(start, goal);
      if (p.found) guide = p.points;
    }
  }
  if (guide.empty()) return whole();

  const double r = s.robot.radius();
  double reach = o.window_reach * r + o.margin;
  for (int round = 0; round < 2; ++round, reach *= 4) {
    const Window win = window_around(s, guide, reach, reach, 2 * r + o.margin + kRotationSlack);
    if (win.covers) break;
    Se2Options wo = o;
    wo.alternatives = 0;
    wo.geometry = false;
    wo.cspace_gvd = false;
    Se2ExtraPoints wx;
    wx.workspace_gvd = true;
    wx.exact_node_bound = own_node_bound;
    Plan p = plan_se2(win.world, wo, wx);
    if (p.status != PlanStatus::found) continue;  // a wider window, then the whole world
    p.min_clearance = motion_clearance(s, p.waypoints, p.motions);
    const bool turns = std::find(p.motions.begin(), p.motions.end(), Motion::rotate) != p.motions.end();
    if (o.alternatives > 0 && !turns && wrap_angle(s.goal.theta - s.start.theta) == 0.0) {
      const CsoQueryResult qa = whole_space()->query(start, goal, o.search, o.alternatives);
      p.alternatives = alternatives_at(qa, s.start.theta);
    }
    if (o.geometry) {
      PlanGeometry g;
      g.cso = whole_space()->region().rings;
      g.roadmap = space->roadmap().edge_segments();
      p.geometry = std::move(g);
    }
    p.stats.preprocess_ms += guide_ms;
    p.stats.query_ms = std::max(0.0, ms_since(t0) - p.stats.preprocess_ms);
    return p;
  }
  return whole();
}

}  // namespace

Plan plan_se2(const Scenario& s, const Se2Options& o) {
  return plan_in_window(s, o, false);
}

Plan plan_se2_own_node_bounds(const Scenario& s, const Se2Options& o) {
  return plan_in_window(s, o, true);
}

Plan plan_se2(const Scenario& s, const Se2Options& o, const Se2ExtraPoints& x) {
  const auto t0 = Clock::now();
  Plan plan;
  plan.scenario = s.name;
  plan.method = "cso";
  plan.search = std::string(to_string(o.search));
  plan.margin = o.margin;
  if (o.theta_slices < 1) throw std::invalid_argument("cso: theta_slices must be >= 1");
  const double w = effective_rotation_weight(s, o.rotation_weight);
  if (s.robot.is_point()) return point_robot_plan(s, o, std::move(plan), w);

  // Slices (their C-obstacle regions; roadmaps come when the search reaches them).
  const Circle circle = make_circle(s.start.theta, s.goal.theta, o.theta_slices);
  const std::shared_ptr<World> world = world_for(s, o.margin);
  double built_ms = 0;
  // The start's and the goal's slices first: a pose overlapping at its own orientation
  // needs no others.
  std::vector<std::shared_ptr<SliceData>> slices(circle.slices());
  for (std::size_t k : {std::size_t{0}, circle.goal_slice}) {
    if (!slices[k]) slices[k] = slice_at(*world, s, circle.theta[circle.slice[k]], o.margin, built_ms);
  }
  const CObstacleRegion& first = slices[0]->region;
  const CObstacleRegion& last = slices[circle.goal_slice]->region;
  double roadmap_ms = 0;
  auto finish = [&](Plan p) {
    if (o.geometry) {
      PlanGeometry g;
      g.cso = first.rings;
      g.roadmap = roadmap_of(*slices[0], roadmap_ms)->edge_segments();
      p.geometry = std::move(g);
    }
    p.stats.preprocess_ms = built_ms + roadmap_ms;
    p.stats.query_ms = std::max(0.0, ms_since(t0) - p.stats.preprocess_ms);
    return p;
  };
  if (!first.is_free(s.start.position())) {
    plan.status = PlanStatus::invalid_start;
    plan.message = kInvalidStart;
    return finish(std::move(plan));
  }
  if (!last.is_free(s.goal.position())) {
    plan.status = PlanStatus::invalid_goal;
    plan.message = kInvalidGoal;
    return finish(std::move(plan));
  }
  if (s.start.position() == s.goal.position() && circle.goal_slice == 0) {
    plan.status = PlanStatus::found;
    plan.waypoints = {s.start, s.goal};
    plan.motions = {Motion::translate};
    plan.min_clearance = path_clearance(s, plan.waypoints);
    return finish(std::move(plan));
  }

  // The regions of the other slices, now when the rotation points come from them, else
  // when the search reaches them.
  const bool regions_first = o.cspace_gvd || !x.push_distances.empty();
  for (std::size_t k = 0; regions_first && k < circle.slices(); ++k) {
    check_budget();
    if (!slices[k]) slices[k] = slice_at(*world, s, circle.theta[circle.slice[k]], o.margin, built_ms);
  }

  // Rotation points: start, goal, then per slice and for the workspace (see the header),
  // rounded to a lattice so that nearly equal points are one: a fine lattice where the
  // robot cannot turn freely, coarser ones (never coarser than the room to spare) where
  // it can.
  const double r = s.robot.radius();
  const Sweeper sweeper(s);
  const double need = o.margin + kRotationSlack;
  auto snapped = [&](std::vector<Vec2> pts) {
    if (!(o.snap > 0)) return pts;
    const double fine = o.snap * r, coarse = std::max(fine, o.snap_max * r);
    for (Vec2& p : pts) {
      const double spare = sweeper.point_clearance(p) - (sweeper.r_max() + need);
      double h = fine;
      while (2 * h <= spare && 2 * h <= coarse) h *= 2;
      p = {std::round(p.x / h) * h, std::round(p.y / h) * h};
    }
    return pts;
  };
  std::vector<Vec2> extra;
  auto params = [&] {
    std::string k;
    for (double f : x.push_distances) k += std::to_string(f) + ",";
    return k + "|" + std::to_string(o.sample_min) + "," + std::to_string(o.sample_max) + "," +
           std::to_string(o.cspace_gvd) + "|" + std::to_string(o.snap) + "," + std::to_string(o.snap_max);
  }();
  for (std::size_t k = 0; regions_first && k < slices.size(); ++k) {
    char key[64];
    std::snprintf(key, sizeof key, "slice %a ", slices[k]->theta);
    const auto pts = cached_points(*world, key + params, built_ms,
                                   [&] { return snapped(slice_points(s, *slices[k], o.margin, o, x, r)); });
    extra.insert(extra.end(), pts->begin(), pts->end());
  }
  if (x.workspace_gvd) {
    const auto pts = cached_points(*world, "workspace " + params, built_ms, [&] {
      EpRegion region{s.bounds, {}};
      for (const Obstacle& ob : s.obstacles) region.obstacles.push_back(ob.polygon);
      return snapped(gvd_points(region, o.margin, o.sample_min * r, o.sample_max * r));
    });
    extra.insert(extra.end(), pts->begin(), pts->end());
  }
  std::sort(extra.begin(), extra.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
  std::vector<Vec2> points{s.start.position()};
  std::size_t goal_point = 0;
  if (!(s.goal.position() == s.start.position())) {
    goal_point = 1;
    points.push_back(s.goal.position());
  }
  for (const Vec2& p : extra) {
    if (!(p == s.start.position()) && !(p == s.goal.position())) points.push_back(p);
  }

  std::shared_ptr<const VisibilityRoadmap> bound;
  if (inner_radius(s.robot) >= 0) {
    bound = world->lower_bound.get(true, [&] {
      const auto tb = Clock::now();
      auto made = lower_bound_roadmap(s, o.margin);
      built_ms += ms_since(tb);
      return made;
    });
  }
  const GoalDistance to_go(bound, s.goal.position(), s.robot.radius() + o.margin, false, !x.exact_node_bound);
  const Se2Graph graph(sweeper, circle, slices, points, goal_point, need, w, o.neighbours, o.node_neighbours, to_go,
                       !x.eager_graph, [&](std::size_t k) {
                         check_budget();
                         return slice_at(*world, s, circle.theta[circle.slice[k]], o.margin, built_ms);
                       });
  const std::size_t start_node = graph.node(0, 0), goal_node = graph.node(goal_point, circle.goal_slice);
  // Separated from the goal whatever the orientation: no search needed.
  const SearchResult res =
      graph.to_go(start_node) < kInf ? search(graph, start_node, goal_node, o.search) : SearchResult{};
  roadmap_ms += graph.roadmap_ms();
  plan.stats.nodes = graph.nodes_built();
  plan.stats.edges = graph.edges_built();
  plan.stats.expanded = res.expanded;
  if (!res.found) {
    plan.status = PlanStatus::no_path;
    plan.message = "no sequence of translations and in-place rotations over " + std::to_string(o.theta_slices) +
                   " orientations joins the start to the goal";
    return finish(std::move(plan));
  }

  // The node path as waypoints: translations within a slice, rotations between slices
  // through every elementary turn (merged afterwards).
  std::vector<Pose> wps{s.start};
  std::vector<Motion> motions;
  const std::size_t S = circle.slices();
  for (std::size_t k = 1; k < res.path.size(); ++k) {
    const std::size_t a = res.path[k - 1], b = res.path[k];
    const std::size_t sa = graph.slice_of(a), sb = graph.slice_of(b);
    const Vec2 pb = graph.position(b);
    if (sa == sb) {
      append(wps, motions, {pb.x, pb.y, graph.theta_of(b)}, Motion::translate);
      continue;
    }
    // A rotation at a point: forward over gap sa or backward over gap sb (the cheaper
    // free one when both lead there, as with two slices).
    const std::size_t i = graph.point_of(a);
    const bool fwd_ok = (sa + 1) % S == sb && graph.gap_free(i, sa);
    const bool back_ok = (sb + 1) % S == sa && graph.gap_free(i, sb);
    const bool forward = fwd_ok && (!back_ok || circle.gap_turn[sa] <= circle.gap_turn[sb]);
    std::vector<std::size_t> bp = circle.gap_points(forward ? sa : sb);
    if (!forward) std::reverse(bp.begin(), bp.end());
    for (std::size_t m = 1; m < bp.size(); ++m) append(wps, motions, {pb.x, pb.y, circle.theta[bp[m]]}, Motion::rotate);
  }
  merge_rotations(s, o.margin, wps, motions);
  if (motions.empty()) {
    wps.push_back(wps.back());
    motions.push_back(Motion::translate);
  }
  wps.back().theta = s.goal.theta;  // the same heading as the goal slice's, exactly the goal's value

  plan.status = PlanStatus::found;
  plan.waypoints = std::move(wps);
  plan.motions = std::move(motions);
  plan.length = motion_cost(plan.waypoints, plan.motions, w);
  plan.min_clearance = motion_clearance(s, plan.waypoints, plan.motions);
  const bool single_slice = std::find(plan.motions.begin(), plan.motions.end(), Motion::rotate) == plan.motions.end();
  if (o.alternatives > 0 && single_slice && circle.goal_slice == 0) {
    const CsoSpace space(s, s.start.theta, o.margin);
    const CsoQueryResult q = space.query(s.start.position(), s.goal.position(), o.search, o.alternatives);
    plan.alternatives = alternatives_at(q, s.start.theta);
  }
  if (o.shortcut && shortcut_se2(s, o.margin + kRotationSlack, w, plan.waypoints, plan.motions)) {
    plan.length = motion_cost(plan.waypoints, plan.motions, w);
    plan.min_clearance = check_motion(s, plan.waypoints, plan.motions).min_clearance;
  }
  return finish(std::move(plan));
}

}  // namespace freeway::planner
