// The space-time grid A*: states (cell, time step), waiting as an action, the moving
// obstacles rasterised per time step with the margin.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "freeway/core/clearance.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/grid/grid.hpp"
#include "freeway/planner/timing/sweep.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {
namespace {

/// Time steps a straight move (one cell side) and a diagonal move take; the step is a
/// half cell at full speed, so a diagonal move (sqrt 2 cells in 3 half cells) runs at
/// 0.94 of it.
constexpr int kStraightSteps = 2;
constexpr int kDiagonalSteps = 3;

/// Which cells the moving C-obstacles block in each time step, computed when first asked.
class MovingOccupancy {
 public:
  MovingOccupancy(const Scenario& s, const OccupancyGrid& grid, double dt, double horizon, double margin)
      : scratch_(grid.width(), grid.height(), grid.cell(), grid.origin()), dt_(dt), margin_(margin) {
    for (const Polygon& p : s.robot.pieces) robot_.push_back(rotate_all(p.vertices, s.start.theta));
    if (robot_.empty()) robot_.push_back({Vec2{0.0, 0.0}});
    for (const Obstacle& o : s.obstacles)
      for (detail::Sweep& sw : detail::obstacle_sweeps(o, horizon, 1e-3)) sweeps_.push_back(std::move(sw));
    words_ = (grid.cell_count() + 63) / 64;
  }

  /// Whether cell id is blocked at some time of step k ([k dt, (k + 1) dt]).
  bool blocked(std::size_t k, std::size_t id) {
    if (k >= steps_.size()) steps_.resize(k + 1);
    std::vector<std::uint64_t>& bits = steps_[k];
    if (bits.empty()) fill(k, bits);
    return (bits[id / 64] >> (id % 64)) & 1u;
  }

 private:
  static std::vector<Vec2> rotate_all(const std::vector<Vec2>& v, double theta) {
    std::vector<Vec2> out;
    for (const Vec2& p : v) out.push_back(rotate(p, theta));
    return out;
  }

  void fill(std::size_t k, std::vector<std::uint64_t>& bits) {
    check_budget();
    bits.assign(words_ + 1, 0);  // one word more than needed: never empty once filled
    const double ta = static_cast<double>(k) * dt_, tb = static_cast<double>(k + 1) * dt_;
    std::vector<Vec2> pts, diff;
    for (const detail::Sweep& sw : sweeps_) {
      if (!(sw.t0 < tb && sw.t1 > ta)) continue;
      pts.clear();
      for (const Vec2& v : sw.shape) {
        pts.push_back(v + sw.pos + sw.vel * (std::max(ta, sw.t0) - sw.t0));
        pts.push_back(v + sw.pos + sw.vel * (std::min(tb, sw.t1) - sw.t0));
      }
      for (const auto& r : robot_) {
        diff.clear();
        for (const Vec2& p : pts)
          for (const Vec2& q : r) diff.push_back(p - q);
        const auto planes = detail::grown_half_planes(convex_hull_points(diff), margin_);
        if (planes.empty()) continue;
        const Box b = bounding_box(diff);
        const double pad = margin_ * 2.0 + 1.0;
        std::vector<Vec2> poly{{b.min.x - pad, b.min.y - pad},
                               {b.max.x + pad, b.min.y - pad},
                               {b.max.x + pad, b.max.y + pad},
                               {b.min.x - pad, b.max.y + pad}};
        for (const auto& h : planes) poly = detail::clip(poly, h.n.x, h.n.y, h.c);
        if (poly.size() < 3 || !(detail::area(poly) > 0.0)) continue;
        const Polygon c{poly};
        rasterize_convex(scratch_, c);
        const Box cb = bounding_box(c);
        const int x0 =
            std::max(0, static_cast<int>(std::floor((cb.min.x - scratch_.origin().x) / scratch_.cell())) - 1);
        const int y0 =
            std::max(0, static_cast<int>(std::floor((cb.min.y - scratch_.origin().y) / scratch_.cell())) - 1);
        const int x1 = std::min(scratch_.width() - 1,
                                static_cast<int>(std::ceil((cb.max.x - scratch_.origin().x) / scratch_.cell())));
        const int y1 = std::min(scratch_.height() - 1,
                                static_cast<int>(std::ceil((cb.max.y - scratch_.origin().y) / scratch_.cell())));
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x)
            if (scratch_.blocked(x, y)) {
              const std::size_t id = scratch_.index(x, y);
              bits[id / 64] |= std::uint64_t{1} << (id % 64);
              scratch_.set_blocked(x, y, false);
            }
      }
    }
  }

  OccupancyGrid scratch_;
  double dt_, margin_;
  std::vector<std::vector<Vec2>> robot_;
  std::vector<detail::Sweep> sweeps_;
  std::size_t words_ = 0;
  std::vector<std::vector<std::uint64_t>> steps_;
};

}  // namespace

GridPlanResult plan_spacetime(const Scenario& scenario, const GridPlanOptions& options) {
  const Scenario still = static_world(scenario);
  GridPlanResult result = plan_grid(still, options);
  Plan& plan = result.plan;
  plan.scenario = scenario.name;
  if (plan.status == PlanStatus::invalid_start || plan.status == PlanStatus::timeout) return result;
  if (auto name = moving_obstacle_at_start(scenario, scenario.start, options.margin)) {
    Plan bad;
    bad.scenario = plan.scenario;
    bad.method = plan.method;
    bad.search = plan.search;
    bad.status = PlanStatus::invalid_start;
    bad.margin = options.margin;
    plan = std::move(bad);
    plan.message = "the robot at the start is within the margin of the moving obstacle \"" + *name + "\" at t = 0";
    result.path = {};
    return result;
  }
  if (!plan.found()) return result;

  const auto t0 = std::chrono::steady_clock::now();
  const OccupancyGrid& grid = result.grid;
  const GridGraph graph(grid);
  const MotionLimits limits = motion_limits(scenario.sim, scenario.robot);
  const double h = grid.cell();
  const double dt = h / (kStraightSteps * limits.max_speed);
  const std::pair<int, int> start_cell = result.path.cells.front(), goal_cell = result.path.cells.back();
  const Vec2 start_centre = grid.cell_center(start_cell.first, start_cell.second);
  const Vec2 goal_centre = grid.cell_center(goal_cell.first, goal_cell.second);
  auto legs = [&](double d) { return static_cast<std::size_t>(std::ceil(d / (limits.max_speed * dt) - 1e-9)); };
  const std::size_t entry = legs(distance(scenario.start.position(), start_centre));
  const std::size_t exit = legs(distance(goal_centre, scenario.goal.position()));
  const double horizon = default_horizon(scenario, result.path.length / limits.max_speed);
  const auto max_steps = static_cast<std::size_t>(std::ceil(horizon / dt));
  MovingOccupancy moving(scenario, grid, dt, horizon + dt * (kDiagonalSteps + 1), options.margin);

  const std::size_t n = grid.cell_count();
  const std::size_t start_id = grid.index(start_cell.first, start_cell.second);
  const std::size_t goal_id = grid.index(goal_cell.first, goal_cell.second);
  auto free_during = [&](std::size_t id, std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k)
      if (moving.blocked(k, id)) return false;
    return true;
  };
  auto heuristic = [&](std::size_t id) {
    const auto [x, y] = grid.cell_of_index(id);
    const std::size_t dx = static_cast<std::size_t>(std::abs(x - goal_cell.first));
    const std::size_t dy = static_cast<std::size_t>(std::abs(y - goal_cell.second));
    const std::size_t lo = std::min(dx, dy), hi = std::max(dx, dy);
    return kDiagonalSteps * lo + kStraightSteps * (hi - lo) + exit;
  };

  // A* over (cell, step) with g = the step itself, so a state is final when first reached
  // (its own loop rather than astar_core: the state space, cells times steps, is too large
  // for the dense search workspace, and no state is ever improved).
  struct Entry {
    std::size_t f, k, id;
    bool operator>(const Entry& o) const { return f != o.f ? f > o.f : k < o.k; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  std::unordered_map<std::uint64_t, std::uint64_t> parent;  // state -> previous state
  auto key = [&](std::size_t k, std::size_t id) { return static_cast<std::uint64_t>(k) * n + id; };
  std::size_t expanded = 0;
  std::optional<std::size_t> end_step;
  if (free_during(start_id, 0, entry)) {
    open.push({entry + heuristic(start_id), entry, start_id});
    parent.emplace(key(entry, start_id), key(entry, start_id));
  }
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    ++expanded;
    check_budget();
    if (e.id == goal_id && free_during(goal_id, e.k, e.k + exit)) {
      end_step = e.k;
      break;
    }
    auto push = [&](std::size_t k, std::size_t id) {
      if (k > max_steps) return;
      if (parent.emplace(key(k, id), key(e.k, e.id)).second) open.push({k + heuristic(id), k, id});
    };
    if (!moving.blocked(e.k, e.id)) push(e.k + 1, e.id);  // wait a step
    const std::uint8_t moves = graph.moves(e.id);
    for (unsigned d = 0; d < 8; ++d) {
      if (!((moves >> d) & 1u)) continue;
      const auto [sx, sy] = GridGraph::kSteps[d];
      const auto [x, y] = grid.cell_of_index(e.id);
      const std::size_t to = grid.index(x + sx, y + sy);
      const int m = d % 2 == 0 ? kStraightSteps : kDiagonalSteps;
      bool ok = true;
      for (int j = 0; j < m && ok; ++j) {
        // Sub-step j covers fractions [j / m, (j + 1) / m] of the move: in the first cell
        // before half way, in the second after it.
        const std::size_t k = e.k + static_cast<std::size_t>(j);
        if (2 * j < m && moving.blocked(k, e.id)) ok = false;
        if (2 * (j + 1) > m && moving.blocked(k, to)) ok = false;
      }
      if (ok) push(e.k + static_cast<std::size_t>(m), to);
    }
  }

  plan.stats.expanded += expanded;
  if (!end_step) {
    plan.status = PlanStatus::no_path;
    plan.message = "no space-time grid path past the moving obstacles within " + std::to_string(horizon) + " s";
    plan.waypoints.clear();
    plan.motions.clear();
    plan.length = 0.0;
    plan.min_clearance.reset();
    plan.chain_code.reset();
    plan.cells.reset();
    result.path = {};
    plan.stats.query_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }

  // The states from the start cell to the goal cell.
  std::vector<std::pair<std::size_t, std::size_t>> states;  // (step, cell)
  for (std::uint64_t s = key(*end_step, goal_id);;) {
    states.push_back({static_cast<std::size_t>(s / n), static_cast<std::size_t>(s % n)});
    const std::uint64_t p = parent.at(s);
    if (p == s) break;
    s = p;
  }
  std::reverse(states.begin(), states.end());
  const double theta = scenario.start.theta;
  std::vector<Pose> wp{scenario.start};
  std::vector<double> times{0.0};
  auto add = [&](Pose p, double t) {
    if (p == wp.back() && t == times.back()) return;
    // A wait that continues a wait is one wait.
    if (wp.size() >= 2 && p == wp.back() && wp[wp.size() - 2] == p) {
      times.back() = t;
      return;
    }
    wp.push_back(p);
    times.push_back(t);
  };
  GridPath path;
  for (const auto& [k, id] : states) {
    const auto [x, y] = grid.cell_of_index(id);
    if (!path.cells.empty() && path.cells.back() != std::pair<int, int>{x, y}) {
      const int dgt = chain_digit(x - path.cells.back().first, y - path.cells.back().second);
      path.chain_code.push_back(static_cast<char>('0' + dgt));
    }
    if (path.cells.empty() || path.cells.back() != std::pair<int, int>{x, y}) path.cells.push_back({x, y});
    const Vec2 c = grid.cell_center(x, y);
    add({c.x, c.y, theta}, static_cast<double>(k) * dt);
  }
  add({scenario.goal.x, scenario.goal.y, theta}, static_cast<double>(*end_step + exit) * dt);
  path.length = chain_length(path.chain_code, h);
  path.expanded = expanded;

  plan.waypoints = std::move(wp);
  plan.motions.assign(plan.waypoints.size() - 1, Motion::translate);
  plan.times = std::move(times);
  plan.length = path_length(plan.waypoints);
  plan.min_clearance = path_clearance(still, plan.waypoints);
  plan.chain_code = path.chain_code;
  plan.cells = path.cells.size();
  result.path = std::move(path);

  // The answer is checked against the exact model of the decomposition.
  TimingOptions o;
  o.margin = options.margin;
  o.limits = limits;
  const std::vector<double> progress = path_progress(plan.waypoints, plan.motions, limits);
  const auto regions = forbidden_regions(scenario, plan.waypoints, plan.motions, progress, o, plan.times.back() + 1.0);
  if (auto hit = schedule_collision(regions, schedule_of(progress, plan.times))) {
    plan.status = PlanStatus::no_path;
    plan.message = "the space-time grid path fails the exact check against \"" +
                   scenario.obstacles[regions[*hit].obstacle].name + "\"";
    plan.waypoints.clear();
    plan.motions.clear();
    plan.times.clear();
  }
  plan.stats.query_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace freeway::planner
