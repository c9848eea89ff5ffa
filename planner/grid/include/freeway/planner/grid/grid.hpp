#pragma once
/// The chain-code grid planner (`--method grid`): an occupancy grid over the scenario
/// bounds, conservatively rasterised from the convex C-obstacle pieces, searched as an
/// implicit 8-connected graph without corner cutting.
///
/// Coordinates. Cell (x, y) is the square
///   [origin.x + x·h, origin.x + (x+1)·h] × [origin.y + y·h, origin.y + (y+1)·h]
/// with h the cell size in metres; x is the column, y the row, node id = y·width + x.
/// For a MovingAI map, y is the row index as in the file (row 0 is the first row).
///
/// Freeman chain code. Each move between successive cells is one digit d = 0..7 for the
/// step (dx, dy) = (cos 45°·d, sin 45°·d) rounded, i.e. counter-clockwise in 45° steps
/// in the (x, y) cell plane with y pointing up:
///   0 = (+1, 0)   1 = (+1, +1)   2 = (0, +1)   3 = (-1, +1)
///   4 = (-1, 0)   5 = (-1, -1)   6 = (0, -1)   7 = (+1, -1)
/// Even digits are straight moves (length h), odd digits diagonal moves (length √2·h).
/// For a MovingAI map drawn as text (row 0 on top), y points down the page, so there
/// the digits turn clockwise on screen.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/plan.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/planner/search/search.hpp"

namespace freeway::planner {

/// A rectangular grid of square cells, each free or blocked.
class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// A grid of width × height free cells of size `cell` metres whose cell (0, 0) has its
  /// lower-left corner at `origin` (metres). Throws std::invalid_argument when a size is
  /// not positive or the cell size is not a positive finite number.
  OccupancyGrid(int width, int height, double cell, Vec2 origin = {});

  int width() const { return width_; }
  int height() const { return height_; }
  double cell() const { return cell_; }    ///< cell side, metres
  Vec2 origin() const { return origin_; }  ///< lower-left corner of cell (0, 0), metres
  std::size_t cell_count() const { return blocked_.size(); }

  bool in_bounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
  }
  std::pair<int, int> cell_of_index(std::size_t id) const {
    return {static_cast<int>(id % static_cast<std::size_t>(width_)),
            static_cast<int>(id / static_cast<std::size_t>(width_))};
  }
  /// Cells outside the grid read as blocked.
  bool blocked(int x, int y) const { return !in_bounds(x, y) || blocked_[index(x, y)] != 0; }
  void set_blocked(int x, int y, bool blocked = true) { blocked_[index(x, y)] = blocked ? 1 : 0; }
  std::size_t blocked_count() const;

  /// The x coordinate of the vertical grid line i (0..width), metres. Adjacent cells
  /// use the same value for their common side, so the cells tile without gaps.
  double line_x(int i) const { return origin_.x + i * cell_; }
  /// The y coordinate of the horizontal grid line j (0..height), metres.
  double line_y(int j) const { return origin_.y + j * cell_; }
  /// The closed square of cell (x, y), metres.
  Box cell_box(int x, int y) const { return {{line_x(x), line_y(y)}, {line_x(x + 1), line_y(y + 1)}}; }
  /// The centre of cell (x, y), metres.
  Vec2 cell_center(int x, int y) const { return {origin_.x + (x + 0.5) * cell_, origin_.y + (y + 0.5) * cell_}; }
  /// The cell containing point p (metres): the cell whose half-open square
  /// [x0, x1) × [y0, y1) holds p, except that points on the grid's far sides belong to
  /// the last column / row. nullopt outside the grid.
  std::optional<std::pair<int, int>> cell_of(Vec2 p) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_ = 1.0;
  Vec2 origin_;
  std::vector<std::uint8_t> blocked_;  // 1 = blocked, row-major
};

/// Blocks every cell whose open interior meets the closed convex polygon `convex`
/// (counter-clockwise, positive area; metres). Exact: decided by separating axes
/// (the two grid axes and the polygon's edge normals) with exact orientation tests, so
/// a cell the polygon only touches along its boundary stays free. Returns the number
/// of cells newly blocked.
std::size_t rasterize_convex(OccupancyGrid& grid, const Polygon& convex);

/// True when the closed convex counter-clockwise polygon meets the open interior of
/// the box (exact).
bool convex_overlaps_open_box(const Polygon& convex, const Box& box);

/// The grid as an implicit 8-connected graph for search(): node = y·width + x.
/// A straight move costs h, a diagonal move √2·h (metres); a diagonal move needs both
/// side-adjacent cells free (no corner cutting). The heuristic is the octile distance,
/// exact on an empty grid. The allowed moves are precomputed per cell, so later changes
/// to the grid are not seen.
class GridGraph {
 public:
  explicit GridGraph(const OccupancyGrid& grid);

  std::size_t node_count() const { return moves_.size(); }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    unsigned m = moves_[u];
    while (m != 0) {
      const unsigned d = static_cast<unsigned>(__builtin_ctz(m));
      m &= m - 1;
      f(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(u) + offset_[d]), weight_[d]);
    }
  }
  /// Octile distance between the cells, metres.
  double heuristic(std::size_t u, std::size_t goal) const {
    const auto w = static_cast<std::uint32_t>(width_);
    const auto a = static_cast<std::uint32_t>(u), b = static_cast<std::uint32_t>(goal);
    const std::uint32_t ay = row_of(a), by = row_of(b);
    const std::uint32_t ax = a - ay * w, bx = b - by * w;
    const std::uint32_t dx = ax > bx ? ax - bx : bx - ax;
    const std::uint32_t dy = ay > by ? ay - by : by - ay;
    const std::uint32_t lo = dx < dy ? dx : dy, hi = dx < dy ? dy : dx;
    return cell_ * (static_cast<double>(hi - lo) + kSqrt2 * static_cast<double>(lo));
  }

  int width() const { return width_; }
  int height() const { return height_; }
  double cell() const { return cell_; }
  /// Bit d set when the move with chain code d is allowed from node u.
  std::uint8_t moves(std::size_t u) const { return moves_[u]; }
  /// True when cell u was free in the grid.
  bool is_free(std::size_t u) const { return free_[u] != 0; }
  /// Number of undirected edges (allowed moves counted once).
  std::size_t edge_count() const { return edge_count_; }

  static constexpr double kSqrt2 = 1.41421356237309504880;

  /// id / width without an integer division: (id + 0.5) / width lies at least
  /// 0.5 / width from an integer, far more than the rounding error of the product.
  std::uint32_t row_of(std::uint32_t id) const {
    return static_cast<std::uint32_t>((static_cast<double>(id) + 0.5) * inv_width_);
  }
  /// The step (dx, dy) of chain code d.
  static constexpr std::array<std::pair<int, int>, 8> kSteps = {
      {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}}};

 private:
  int width_ = 0;
  int height_ = 0;
  double cell_ = 1.0;
  double inv_width_ = 1.0;
  std::vector<std::uint8_t> moves_;
  std::vector<std::uint8_t> free_;
  std::array<std::ptrdiff_t, 8> offset_{};
  std::array<double, 8> weight_{};
  std::size_t edge_count_ = 0;
};

/// A path over grid cells.
struct GridPath {
  std::vector<std::pair<int, int>> cells;  ///< (x, y) from start to goal; empty when none
  std::string chain_code;                  ///< one Freeman digit '0'..'7' per move
  double length = 0.0;                     ///< h·(even digits + √2·odd digits), metres
  std::size_t expanded = 0;                ///< nodes expanded by the search
};

/// The chain code digit of the step (dx, dy) between 8-adjacent cells, or -1.
int chain_digit(int dx, int dy);
/// h·(number of even digits + √2·number of odd digits), metres.
double chain_length(const std::string& chain_code, double cell);

/// Searches the grid from cell `start` to cell `goal`. Returns cells empty when no path
/// exists or either cell is blocked or outside (expanded is still reported). Pass a
/// workspace to reuse buffers across queries.
///
/// A* runs over jump points (jump point search without corner cutting): the same moves,
/// costs, heuristic and open-list order as the search family's A* on the graph, with the
/// successors of a node pruned to the directions a shortest path can continue in and
/// every direction followed until the next cell where it may turn (a jump point). The
/// length is a shortest one, the same number as plain A* (two chain lengths
/// a + b·√2 agree only with the same counts a and b); among equally short paths it may
/// return another one, and `expanded` counts jump points. Plain A* over every cell is
/// search(graph, ...) of the search family. Dijkstra, BFS and best-first use the search
/// family directly.
GridPath find_grid_path(const GridGraph& graph, std::pair<int, int> start, std::pair<int, int> goal,
                        SearchAlgorithm algorithm, SearchWorkspace& workspace);
GridPath find_grid_path(const GridGraph& graph, std::pair<int, int> start, std::pair<int, int> goal,
                        SearchAlgorithm algorithm = SearchAlgorithm::astar);

/// Options of the grid planner (see grid_param_specs()).
struct GridPlanOptions {
  double resolution = 0.0;  ///< cell size h, metres; 0 = automatic (default_resolution)
  SearchAlgorithm search = SearchAlgorithm::astar;
  double margin = 0.0;    ///< safety margin added around the C-obstacles, metres
  bool geometry = false;  ///< fill Plan::geometry with the C-obstacle pieces
};

/// Reads "resolution", "search", "margin" and "geometry" from resolved options; absent keys keep
/// their defaults. Throws std::invalid_argument on an unknown search name or a
/// negative resolution or margin.
GridPlanOptions grid_options(const ParamMap& options);

/// The declared parameters of the grid planner: resolution (metres, 0 = automatic),
/// search, margin (metres), geometry.
std::vector<ParamSpec> grid_param_specs();

/// The registry entry for "grid": name, summary, grid_param_specs() and a factory
/// making a GridPlanner.
PlannerInfo grid_planner_info();

/// The automatic cell size for a scenario, metres: L/200 with L the larger side of the
/// bounds, reduced to half the robot radius for a polygon robot, to the map cell when
/// the scenario has a MovingAI map, and to a quarter of smallest_gap(pieces) so the
/// narrowest free passage between the C-obstacle pieces is a few cells wide; never
/// below L/2000.
double default_resolution(const Scenario& scenario, const std::vector<Polygon>& pieces = {});

/// The smallest positive distance between two of the convex pieces (metres) whose
/// closest-point segment's midpoint is not covered by another piece (a real free
/// passage, not the width of a piece in between), or `cap` when none is below it.
double smallest_gap(const std::vector<Polygon>& pieces, double cap);

/// Everything one grid planning run produces.
struct GridPlanResult {
  Plan plan;
  GridPath path;       ///< the cell path (empty unless plan.found())
  OccupancyGrid grid;  ///< the rasterised grid the search ran on
};

/// Plans on the grid for the scenario's start heading (translations only).
///
/// The Plan: waypoints = start pose, the centres of the path cells where the chain code
/// changes direction (collinear runs merged; none when start and goal share a cell),
/// goal position; every waypoint carries the start heading and every motion is a
/// translation (a goal heading other than the start's is not turned to).
/// min_clearance is path_clearance() of the waypoints. `length` = path_length(waypoints),
/// the true polyline length including the start and goal offsets from their cell
/// centres; the chain-code length between cell centres is `path.length`. Status
/// invalid_start / invalid_goal when the pose lies outside the grid or in a blocked cell
/// (a pose on a grid line may use any free cell whose closed square holds it);
/// no_path when the cells are not connected. Every segment of the plan lies in the
/// closure of free cells and meets no piece's interior: a free cell's open square
/// misses every closed C-obstacle piece, straight moves cross the shared side of two
/// free cells and diagonal moves pass corners shared by four free cells.
GridPlanResult plan_grid(const Scenario& scenario, const GridPlanOptions& options);

/// The space-time grid A* (option `timing` spacetime, for a scenario with moving obstacles):
/// the grid of plan_grid() over the static obstacles, states (cell, time step) with a step
/// of half a cell at full speed (a straight move takes 2 steps, a diagonal one 3, a wait 1),
/// every moving obstacle's C-obstacle (its region swept over the step, grown by the margin)
/// rasterised per step, and A* on the arrival step. The plan is timed (waypoints at the cell
/// centres with their times, a wait a repeated pose) and checked against the exact model of
/// the path-velocity decomposition (forbidden_regions()); a plan that fails it, or none within
/// the horizon (default_horizon()), is no_path. An obstacle over the start at t = 0:
/// invalid_start.
GridPlanResult plan_spacetime(const Scenario& scenario, const GridPlanOptions& options);

/// The grid planner behind the registry's "grid" entry.
class GridPlanner : public Planner {
 public:
  Plan plan(const Scenario& scenario, const ParamMap& options) override;
  /// The cell path (cells, chain code, chain length) of the last plan() call.
  const GridPath& last_path() const { return last_.path; }
  /// The occupancy grid of the last plan() call.
  const OccupancyGrid& last_grid() const { return last_.grid; }

 private:
  GridPlanResult last_;
};

}  // namespace freeway::planner
