#include "freeway/planner/grid/grid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "freeway/core/clearance.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/space_cache.hpp"
#include "freeway/planner/timing/timing.hpp"

namespace freeway::planner {

// ---------------------------------------------------------------------------------------
// OccupancyGrid

OccupancyGrid::OccupancyGrid(int width, int height, double cell, Vec2 origin)
    : width_(width), height_(height), cell_(cell), origin_(origin) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("OccupancyGrid: width and height must be positive");
  if (!(cell > 0.0) || !std::isfinite(cell)) throw std::invalid_argument("OccupancyGrid: cell size must be positive");
  blocked_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
}

std::size_t OccupancyGrid::blocked_count() const {
  return static_cast<std::size_t>(std::count(blocked_.begin(), blocked_.end(), std::uint8_t{1}));
}

std::optional<std::pair<int, int>> OccupancyGrid::cell_of(Vec2 p) const {
  if (width_ == 0 || !(p.x >= line_x(0)) || !(p.x <= line_x(width_)) || !(p.y >= line_y(0)) ||
      !(p.y <= line_y(height_)))
    return std::nullopt;
  // Estimate, then correct against the exact grid lines so the answer agrees with
  // cell_box() even where the division rounds.
  auto locate = [&](double v, double lo, int n, auto line) {
    int i = static_cast<int>(std::floor((v - lo) / cell_));
    i = std::clamp(i, 0, n - 1);
    while (i > 0 && v < line(i)) --i;
    while (i < n - 1 && v >= line(i + 1)) ++i;
    return i;
  };
  const int x = locate(p.x, origin_.x, width_, [&](int i) { return line_x(i); });
  const int y = locate(p.y, origin_.y, height_, [&](int j) { return line_y(j); });
  return std::pair{x, y};
}

// ---------------------------------------------------------------------------------------
// Rasterisation

bool convex_overlaps_open_box(const Polygon& convex, const Box& box) {
  const std::size_t n = convex.size();
  if (n == 0) return false;
  // Grid axes: the open box's interval against the polygon's closed interval.
  double minx = convex[0].x, maxx = minx, miny = convex[0].y, maxy = miny;
  for (const Vec2& v : convex.vertices) {
    minx = std::min(minx, v.x);
    maxx = std::max(maxx, v.x);
    miny = std::min(miny, v.y);
    maxy = std::max(maxy, v.y);
  }
  if (!(minx < box.max.x && maxx > box.min.x && miny < box.max.y && maxy > box.min.y)) return false;
  if (n < 2) return true;  // a point strictly inside the box
  // Orientation of the polygon: the first non-zero turn (all turns agree when convex).
  int orientation = 0;
  for (std::size_t i = 0; i < n && orientation == 0 && n >= 3; ++i)
    orientation = orient2d(convex.at_cyclic(i), convex.at_cyclic(i + 1), convex.at_cyclic(i + 2));
  const Vec2 corners[4] = {box.min, {box.max.x, box.min.y}, box.max, {box.min.x, box.max.y}};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = convex[i], b = convex.at_cyclic(i + 1);
    if (a == b) continue;
    bool any_left = false, any_right = false;
    for (const Vec2& c : corners) {
      const int s = orient2d(a, b, c);
      any_left |= s > 0;
      any_right |= s < 0;
    }
    // The polygon lies on the closed inner side of each edge line; the box is separated
    // when no corner lies strictly on that side. A degenerate (collinear) polygon lies
    // on the line itself and is separated when the box does not straddle the line.
    if (orientation > 0 && !any_left) return false;
    if (orientation < 0 && !any_right) return false;
    if (orientation == 0 && !(any_left && any_right)) return false;
  }
  return true;
}

std::size_t rasterize_convex(OccupancyGrid& grid, const Polygon& convex) {
  if (convex.size() == 0 || grid.cell_count() == 0) return 0;
  double minx = convex[0].x, maxx = minx, miny = convex[0].y, maxy = miny;
  for (const Vec2& v : convex.vertices) {
    minx = std::min(minx, v.x);
    maxx = std::max(maxx, v.x);
    miny = std::min(miny, v.y);
    maxy = std::max(maxy, v.y);
  }
  const double h = grid.cell();
  const Vec2 o = grid.origin();
  // Candidate range, one cell wider on each side than the rounded estimate; the exact
  // test decides. Clamped in double first so huge coordinates cannot overflow an int.
  auto index_range = [&](double lo, double hi, double origin, int n) {
    const double a = std::floor((lo - origin) / h) - 1.0, b = std::floor((hi - origin) / h) + 1.0;
    return std::pair{static_cast<int>(std::clamp(a, 0.0, double(n - 1))),
                     static_cast<int>(std::clamp(b, 0.0, double(n - 1)))};
  };
  if (!(maxx > o.x - h && minx < grid.line_x(grid.width()) + h && maxy > o.y - h &&
        miny < grid.line_y(grid.height()) + h))
    return 0;
  const auto [x0, x1] = index_range(minx, maxx, o.x, grid.width());
  const auto [y0, y1] = index_range(miny, maxy, o.y, grid.height());
  // In a row, the cells a convex polygon overlaps are contiguous (the polygon's part in
  // the row's open strip is convex, so its x-extent is an interval): the exact test finds
  // the first and the last, and the cells between them are blocked without one.
  std::size_t added = 0;
  for (int y = y0; y <= y1; ++y) {
    check_budget(static_cast<std::size_t>(x1 - x0 + 1));
    int first = x0;
    while (first <= x1 && !convex_overlaps_open_box(convex, grid.cell_box(first, y))) ++first;
    if (first > x1) continue;
    int last = x1;
    while (last > first && !convex_overlaps_open_box(convex, grid.cell_box(last, y))) --last;
    for (int x = first; x <= last; ++x) {
      if (grid.blocked(x, y)) continue;
      grid.set_blocked(x, y);
      ++added;
    }
  }
  return added;
}

// ---------------------------------------------------------------------------------------
// GridGraph

GridGraph::GridGraph(const OccupancyGrid& grid)
    : width_(grid.width()),
      height_(grid.height()),
      cell_(grid.cell()),
      inv_width_(grid.width() > 0 ? 1.0 / grid.width() : 1.0),
      moves_(grid.cell_count(), 0),
      free_(grid.cell_count(), 0) {
  for (int d = 0; d < 8; ++d) {
    const auto [dx, dy] = kSteps[d];
    offset_[d] = static_cast<std::ptrdiff_t>(dy) * width_ + dx;
    weight_[d] = (d % 2 == 0) ? cell_ : kSqrt2 * cell_;
  }
  std::size_t directed = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      if (grid.blocked(x, y)) continue;
      free_[grid.index(x, y)] = 1;
      std::uint8_t m = 0;
      for (int d = 0; d < 8; ++d) {
        const auto [dx, dy] = kSteps[d];
        if (grid.blocked(x + dx, y + dy)) continue;
        if (d % 2 == 1 && (grid.blocked(x + dx, y) || grid.blocked(x, y + dy))) continue;
        m = static_cast<std::uint8_t>(m | (1u << d));
        ++directed;
      }
      moves_[grid.index(x, y)] = m;
    }
  edge_count_ = directed / 2;
}

// ---------------------------------------------------------------------------------------
// Chain codes and grid paths

int chain_digit(int dx, int dy) {
  for (int d = 0; d < 8; ++d)
    if (GridGraph::kSteps[d].first == dx && GridGraph::kSteps[d].second == dy) return d;
  return -1;
}

double chain_length(const std::string& chain_code, double cell) {
  std::size_t even = 0, odd = 0;
  for (char c : chain_code) ((c - '0') % 2 == 0 ? even : odd) += 1;
  return cell * (static_cast<double>(even) + GridGraph::kSqrt2 * static_cast<double>(odd));
}

namespace {

/// A* over jump points: jump point search (Harabor and Grastien) in its variant without
/// corner cutting, read off the graph's allowed-move masks. Straight jumps stop at the
/// goal and where a side cell is free beside the current cell but not beside the previous
/// one (a forced neighbour); diagonal jumps stop at the goal and where a straight jump
/// along either of their components stops; a diagonal move has no forced neighbours when
/// corners may not be cut. A jump point reached by a straight move keeps that direction
/// plus its forced sides and the diagonals towards them, one reached diagonally keeps the
/// diagonal and its two components, and the start keeps every allowed move. The search is
/// the A* core (astar_core.hpp) with this class as its policy.
class JumpPointSearch {
 public:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  JumpPointSearch(const GridGraph& graph, std::size_t goal) : graph_(graph), goal_(goal) {
    for (int d = 0; d < 8; ++d) {
      const auto [dx, dy] = GridGraph::kSteps[d];
      offset_[d] = static_cast<std::ptrdiff_t>(dy) * graph.width() + dx;
      weight_[d] = (d % 2 == 0) ? graph.cell() : GridGraph::kSqrt2 * graph.cell();
    }
  }

  /// The A* core's policy (astar_core.hpp): successors are the jump points.
  static constexpr bool kHeuristic = true;
  static constexpr bool kPruneUnreachable = false;
  static constexpr bool kSpecialEntries = false;
  double heuristic(std::size_t v) const { return graph_.heuristic(v, goal_); }
  bool is_goal(std::size_t u) const { return u == goal_; }
  template <class Relax>
  void expand(std::size_t u, double, Relax&& relax) const {
    const std::uint32_t parent = ws_->state(u).parent;
    unsigned successors = this->successors(u, parent == SearchWorkspace::none ? -1 : direction(parent, u));
    while (successors != 0) {
      const int d = __builtin_ctz(successors);
      successors &= successors - 1;
      std::size_t steps = 0;
      const std::size_t v = (d % 2 == 0) ? straight(u, d, steps) : diagonal(u, d, steps);
      if (v == kNone) continue;
      relax(v, static_cast<double>(steps) * weight_[d]);
    }
  }

  SearchResult run(std::size_t start, SearchWorkspace& ws) {
    SearchResult r;
    ws.begin(graph_.node_count());
    ws.touch(start).g = 0.0;
    const double h0 = graph_.heuristic(start, goal_);
    ws.push(h0, static_cast<float>(h0), start);
    ws_ = &ws;
    const AStarRun run = astar_core<JumpPointSearch&>(ws, *this);  // by reference: offsets, weights
    r.expanded = run.expanded;
    if (run.found) reconstruct(ws, start, r);
    return r;
  }

 private:
  static constexpr unsigned bit(int d) { return 1u << (d & 7); }

  /// The chain code of the straight or diagonal line from node a to node b.
  int direction(std::size_t a, std::size_t b) const {
    const auto w = static_cast<std::uint32_t>(graph_.width());
    const std::uint32_t ya = graph_.row_of(static_cast<std::uint32_t>(a));
    const std::uint32_t yb = graph_.row_of(static_cast<std::uint32_t>(b));
    const auto xa = static_cast<std::int64_t>(a - std::size_t{ya} * w);
    const auto xb = static_cast<std::int64_t>(b - std::size_t{yb} * w);
    const int dx = (xb > xa) - (xb < xa);
    const int dy = (yb > ya) - (yb < ya);
    return chain_digit(dx, dy);
  }

  /// Pruned successor directions of node u entered along direction d (-1: the start).
  unsigned successors(std::size_t u, int d) const {
    const unsigned m = graph_.moves(u);
    if (d < 0) return m;
    if (d % 2 == 1) return m & (bit(d) | bit(d + 7) | bit(d + 1));
    const unsigned forced = m & ~static_cast<unsigned>(graph_.moves(u - static_cast<std::size_t>(offset_[d])));
    unsigned s = bit(d);
    if (forced & bit(d + 2)) s |= bit(d + 2) | bit(d + 1);
    if (forced & bit(d + 6)) s |= bit(d + 6) | bit(d + 7);
    return m & s;
  }

  /// Jumps from u along the straight direction d; kNone when a blocked cell ends the run.
  std::size_t straight(std::size_t u, int d, std::size_t& steps) const {
    const unsigned sides = bit(d + 2) | bit(d + 6);
    const auto o = static_cast<std::size_t>(offset_[d]);
    unsigned mp = graph_.moves(u);
    for (;;) {
      if (!(mp & bit(d))) return kNone;
      u += o;
      ++steps;
      if (u == goal_) return u;
      const unsigned mn = graph_.moves(u);
      if (mn & ~mp & sides) return u;
      mp = mn;
    }
  }

  /// Jumps from u along the diagonal direction d.
  std::size_t diagonal(std::size_t u, int d, std::size_t& steps) const {
    const auto o = static_cast<std::size_t>(offset_[d]);
    for (;;) {
      if (!(graph_.moves(u) & bit(d))) return kNone;
      u += o;
      ++steps;
      if (u == goal_) return u;
      std::size_t ignored = 0;
      if (straight(u, (d + 7) & 7, ignored) != kNone || straight(u, (d + 1) & 7, ignored) != kNone) return u;
    }
  }

  /// The cell path: jump points from the parents, the cells between them filled in.
  void reconstruct(SearchWorkspace& ws, std::size_t start, SearchResult& r) const {
    r.found = true;
    r.cost = ws.state(goal_).g;
    std::vector<std::size_t> jumps;
    for (std::size_t u = goal_;; u = ws.state(u).parent) {
      jumps.push_back(u);
      if (u == start || ws.state(u).parent == SearchWorkspace::none) break;
    }
    std::reverse(jumps.begin(), jumps.end());
    r.path.clear();
    r.path.push_back(jumps.front());
    for (std::size_t i = 1; i < jumps.size(); ++i) {
      const auto o = static_cast<std::size_t>(offset_[direction(jumps[i - 1], jumps[i])]);
      for (std::size_t u = jumps[i - 1]; u != jumps[i];) {
        u += o;
        r.path.push_back(u);
      }
    }
  }

  const GridGraph& graph_;
  std::size_t goal_;
  const SearchWorkspace* ws_ = nullptr;  // the workspace of the search running
  std::array<std::ptrdiff_t, 8> offset_{};
  std::array<double, 8> weight_{};
};

}  // namespace

GridPath find_grid_path(const GridGraph& graph, std::pair<int, int> start, std::pair<int, int> goal,
                        SearchAlgorithm algorithm, SearchWorkspace& workspace) {
  GridPath out;
  auto inside = [&](std::pair<int, int> c) {
    return c.first >= 0 && c.second >= 0 && c.first < graph.width() && c.second < graph.height();
  };
  if (!inside(start) || !inside(goal)) return out;
  const auto w = static_cast<std::size_t>(graph.width());
  const std::size_t s = static_cast<std::size_t>(start.second) * w + static_cast<std::size_t>(start.first);
  const std::size_t g = static_cast<std::size_t>(goal.second) * w + static_cast<std::size_t>(goal.first);
  if (!graph.is_free(s) || !graph.is_free(g)) return out;
  if (graph.node_count() > SearchWorkspace::max_nodes) throw std::length_error("search: more than 2^32 - 2 nodes");
  const SearchResult r = algorithm == SearchAlgorithm::astar ? JumpPointSearch(graph, g).run(s, workspace)
                                                             : search(graph, s, g, algorithm, workspace);
  out.expanded = r.expanded;
  if (!r.found) return out;
  out.cells.reserve(r.path.size());
  out.chain_code.reserve(r.path.size());
  for (std::size_t id : r.path) {
    const std::pair<int, int> c{static_cast<int>(id % w), static_cast<int>(id / w)};
    if (!out.cells.empty()) {
      const int d = chain_digit(c.first - out.cells.back().first, c.second - out.cells.back().second);
      out.chain_code.push_back(static_cast<char>('0' + d));
    }
    out.cells.push_back(c);
  }
  out.length = chain_length(out.chain_code, graph.cell());
  return out;
}

GridPath find_grid_path(const GridGraph& graph, std::pair<int, int> start, std::pair<int, int> goal,
                        SearchAlgorithm algorithm) {
  // Kept by the thread: a map-sized grid's per-cell states (16 bytes a cell) cost more to
  // allocate and clear than a jump point search takes, and generation stamps make a used
  // workspace as good as a fresh one.
  thread_local SearchWorkspace workspace;
  return find_grid_path(graph, start, goal, algorithm, workspace);
}

// ---------------------------------------------------------------------------------------
// Options

std::vector<ParamSpec> grid_param_specs() {
  return declared_params("grid", {"resolution", "search", "margin", "geometry", "moving", "timing"});
}

PlannerInfo grid_planner_info() {
  PlannerInfo info;
  info.name = "grid";
  info.summary =
      "8-connected occupancy grid over conservatively rasterised C-obstacles (no corner "
      "cutting), searched cell to cell; reports the Freeman chain code; the robot translates "
      "at its start orientation";
  info.params = grid_param_specs();
  info.make = [] { return std::make_unique<GridPlanner>(); };
  return info;
}

GridPlanOptions grid_options(const ParamMap& options) {
  GridPlanOptions o;
  o.resolution = param_number(options, "resolution", o.resolution);
  o.margin = param_number(options, "margin", o.margin);
  const std::string name = param_string(options, "search", std::string(to_string(o.search)));
  const auto alg = parse_search(name);
  if (!alg) throw std::invalid_argument("search: unknown algorithm \"" + name + "\"");
  o.search = *alg;
  o.geometry = param_bool(options, "geometry", o.geometry);
  if (!(o.resolution >= 0.0) || !std::isfinite(o.resolution))
    throw std::invalid_argument("resolution: must be a finite number >= 0");
  if (!(o.margin >= 0.0) || !std::isfinite(o.margin))
    throw std::invalid_argument("margin: must be a finite number >= 0");
  return o;
}

double smallest_gap(const std::vector<Polygon>& pieces, double cap) {
  struct Item {
    Box box;
    std::size_t index;
  };
  std::vector<Item> items;
  items.reserve(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (pieces[i].size() >= 3) items.push_back({bounding_box(pieces[i]), i});
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.box.min.x != b.box.min.x ? a.box.min.x < b.box.min.x : a.index < b.index;
  });
  auto covered = [&](Vec2 p, std::size_t a, std::size_t b) {
    for (const Item& it : items)
      if (it.index != a && it.index != b && it.box.contains(p) && contains(pieces[it.index], p)) return true;
    return false;
  };
  double best = cap;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Box& bi = items[i].box;
    for (std::size_t j = i + 1; j < items.size() && items[j].box.min.x - bi.max.x < best; ++j) {
      const Box& bj = items[j].box;
      const double gy = std::max(bj.min.y - bi.max.y, bi.min.y - bj.max.y);
      if (gy >= best) continue;
      const DistanceResult d = convex_distance(pieces[items[i].index], pieces[items[j].index]);
      if (!(d.distance > 0.0) || !(d.distance < best)) continue;
      if (covered((d.a + d.b) * 0.5, items[i].index, items[j].index)) continue;
      best = d.distance;
    }
  }
  return best;
}

double default_resolution(const Scenario& scenario, const std::vector<Polygon>& pieces) {
  const double side = std::max(scenario.bounds.width(), scenario.bounds.height());
  double h = side / 200.0;
  if (!scenario.robot.is_point()) h = std::min(h, scenario.robot.radius() / 2.0);
  if (scenario.map && scenario.map->cell > 0.0) h = std::min(h, scenario.map->cell);
  if (!pieces.empty()) h = std::min(h, smallest_gap(pieces, 4.0 * h) / 4.0);
  return std::max(h, side / 2000.0);
}

// ---------------------------------------------------------------------------------------
// Planner

namespace {

constexpr std::size_t kMaxCells = 25'000'000;

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

std::string cell_text(std::pair<int, int> c) {
  std::string out = std::to_string(c.first);
  out.insert(0, 1, '(');
  out += ", ";
  out += std::to_string(c.second);
  out += ')';
  return out;
}

/// Waypoint positions: the cell centres where the direction changes (and the ends).
std::vector<Vec2> turn_points(const OccupancyGrid& grid, const GridPath& path) {
  std::vector<Vec2> out;
  const std::size_t n = path.cells.size();
  for (std::size_t i = 0; i < n; ++i) {
    const bool turn = i == 0 || i + 1 == n || path.chain_code[i - 1] != path.chain_code[i];
    if (turn) out.push_back(grid.cell_center(path.cells[i].first, path.cells[i].second));
  }
  return out;
}

/// The cell containing p; when p lies on a grid line, a free cell among those whose
/// closed squares contain it, if there is one (a pose on a C-obstacle's boundary
/// touches it, which is allowed).
std::optional<std::pair<int, int>> free_cell_at(const OccupancyGrid& grid, Vec2 p) {
  const auto c = grid.cell_of(p);
  if (!c || !grid.blocked(c->first, c->second)) return c;
  const int xs[2] = {c->first, p.x == grid.line_x(c->first) ? c->first - 1 : c->first};
  const int ys[2] = {c->second, p.y == grid.line_y(c->second) ? c->second - 1 : c->second};
  for (int y : ys)
    for (int x : xs)
      if (!grid.blocked(x, y)) return std::pair{x, y};
  return c;
}

PlanGeometry geometry_of(std::vector<Polygon> pieces) {
  PlanGeometry g;
  g.cso = std::move(pieces);
  return g;
}

/// Everything a prepared grid depends on, compared exactly.
struct GridKey {
  Box bounds;
  std::vector<Polygon> obstacles;
  Polygon robot;
  double theta = 0, margin = 0, resolution = 0, map_cell = 0;
  bool operator==(const GridKey&) const = default;
};

/// The C-obstacle pieces at the start heading, the grid rasterised from them and its
/// graph: all of a run before the search, the same for every query of a world.
struct PreparedGrid {
  std::vector<Polygon> pieces;
  double h = 0;
  OccupancyGrid grid;
  GridGraph graph;
};

/// The last grid prepared (process-wide): a sweep's runs on one world share it.
SpaceCache<GridKey, const PreparedGrid> grid_cache;

std::shared_ptr<const PreparedGrid> prepare_grid(const Scenario& scenario, const GridPlanOptions& options) {
  GridKey key{scenario.bounds,
              {},
              scenario.robot.polygon,
              scenario.start.theta,
              options.margin,
              options.resolution,
              scenario.map ? scenario.map->cell : 0.0};
  for (const Obstacle& o : scenario.obstacles) key.obstacles.push_back(o.polygon);
  return grid_cache.get(key, [&] {
    const Box& b = scenario.bounds;
    std::vector<Polygon> pieces = c_obstacle_pieces(scenario, scenario.start.theta, options.margin);
    const double h = options.resolution > 0.0 ? options.resolution : default_resolution(scenario, pieces);
    if (!(h > 0.0) || !std::isfinite(h) || !(b.width() > 0.0) || !(b.height() > 0.0))
      throw std::invalid_argument("resolution: cannot build a grid over these bounds");
    // A column whose square would end within a rounding error of the bound is not added.
    const double wx = std::ceil(b.width() / h - 1e-9), wy = std::ceil(b.height() / h - 1e-9);
    if (wx * wy > static_cast<double>(kMaxCells))
      throw std::invalid_argument("resolution: " + std::to_string(h) + " m gives " +
                                  std::to_string(static_cast<long long>(wx)) + " x " +
                                  std::to_string(static_cast<long long>(wy)) + " cells (limit " +
                                  std::to_string(kMaxCells) + "); use a larger cell size");
    OccupancyGrid grid(std::max(1, static_cast<int>(wx)), std::max(1, static_cast<int>(wy)), h, b.min);
    for (const Polygon& piece : pieces) rasterize_convex(grid, piece);
    // Cells reaching past the bounds are blocked whatever the walls look like.
    for (int y = 0; y < grid.height(); ++y)
      for (int x = 0; x < grid.width(); ++x)
        if (grid.line_x(x + 1) > b.max.x || grid.line_y(y + 1) > b.max.y) grid.set_blocked(x, y);
    GridGraph graph(grid);
    return std::make_shared<const PreparedGrid>(PreparedGrid{std::move(pieces), h, std::move(grid), std::move(graph)});
  });
}

}  // namespace

GridPlanResult plan_grid(const Scenario& scenario, const GridPlanOptions& options) {
  GridPlanResult result;
  Plan& plan = result.plan;
  plan.scenario = scenario.name;
  plan.method = "grid";
  plan.search = std::string(to_string(options.search));
  plan.margin = options.margin;

  const auto t0 = std::chrono::steady_clock::now();
  const std::shared_ptr<const PreparedGrid> prepared = prepare_grid(scenario, options);
  const OccupancyGrid& grid = prepared->grid;
  const GridGraph& graph = prepared->graph;
  const double h = prepared->h;
  plan.stats.preprocess_ms = elapsed_ms(t0);
  plan.stats.nodes = grid.cell_count() - grid.blocked_count();
  plan.stats.edges = graph.edge_count();

  const auto t1 = std::chrono::steady_clock::now();
  auto check_end = [&](const Pose& pose, const char* what, PlanStatus bad) -> std::optional<std::pair<int, int>> {
    const auto c = free_cell_at(grid, pose.position());
    std::string why;
    if (!c) {
      why = "outside the grid over the bounds";
    } else if (grid.blocked(c->first, c->second)) {
      why = "in blocked cell " + cell_text(*c) + " at resolution " + std::to_string(h) + " m";
    } else {
      return c;
    }
    if (plan.status != PlanStatus::invalid_start) {
      plan.status = bad;
      plan.message = std::string(what) + " position is " + why;
    }
    return std::nullopt;
  };
  const auto start_cell = check_end(scenario.start, "start", PlanStatus::invalid_start);
  const auto goal_cell = check_end(scenario.goal, "goal", PlanStatus::invalid_goal);
  if (!start_cell || !goal_cell) {
    plan.stats.query_ms = elapsed_ms(t1);
    if (options.geometry) plan.geometry = geometry_of(prepared->pieces);
    result.grid = grid;
    return result;
  }

  GridPath path = find_grid_path(graph, *start_cell, *goal_cell, options.search);
  plan.stats.expanded = path.expanded;
  if (path.cells.empty()) {
    plan.status = PlanStatus::no_path;
    plan.message = "no grid path from cell " + cell_text(*start_cell) + " to cell " + cell_text(*goal_cell) +
                   " at resolution " + std::to_string(h) + " m";
  } else {
    plan.status = PlanStatus::found;
    const double theta = scenario.start.theta;
    plan.waypoints.push_back(scenario.start);
    // Within one closed free cell any segment is free: no detour through the centre.
    if (path.cells.size() > 1)
      for (const Vec2& p : turn_points(grid, path)) plan.waypoints.push_back({p.x, p.y, theta});
    plan.waypoints.push_back({scenario.goal.x, scenario.goal.y, theta});
    // Drop repeats (a pose exactly at its cell centre), keeping at least two waypoints.
    plan.waypoints.erase(std::unique(plan.waypoints.begin() + 1, plan.waypoints.end()), plan.waypoints.end());
    if (plan.waypoints.size() >= 3 && plan.waypoints[0] == plan.waypoints[1])
      plan.waypoints.erase(plan.waypoints.begin() + 1);
    plan.motions.assign(plan.waypoints.size() - 1, Motion::translate);
    plan.length = path_length(plan.waypoints);
    plan.chain_code = path.chain_code;
    plan.cells = path.cells.size();
  }
  plan.stats.query_ms = elapsed_ms(t1);
  if (plan.found()) plan.min_clearance = path_clearance(scenario, plan.waypoints);
  if (options.geometry) plan.geometry = geometry_of(prepared->pieces);
  result.path = std::move(path);
  result.grid = grid;
  return result;
}

Plan GridPlanner::plan(const Scenario& scenario, const ParamMap& options) {
  if (scenario.has_moving_obstacles()) {
    if (param_string(options, "moving", "plan") == "plan" &&
        param_string(options, "timing", "decomposition") == "spacetime") {
      last_ = plan_spacetime(scenario, grid_options(options));
      return last_.plan;
    }
    return plan_in_time(scenario, options, [this](const Scenario& w, const ParamMap& o) { return plan(w, o); });
  }
  last_ = plan_grid(scenario, grid_options(options));
  return last_.plan;
}

}  // namespace freeway::planner
