#pragma once
/// MovingAI grid benchmarks (N. Sturtevant, "Benchmarks for Grid-Based Pathfinding",
/// 2012): `.map` grids and `.scen` query lists.
///
/// Cell (x, y) is column x of row y, rows numbered as in the file (row 0 first). As
/// polygons, cell (x, y) is the square [x, x+1]·cell × [y, y+1]·cell, metres.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::scenarios {

/// A MovingAI map: width × height cells, passable or blocked.
struct GridMap {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> passable;  ///< 1 = passable, row-major: index y·width + x

  /// Out-of-range cells read as blocked.
  bool is_passable(int x, int y) const {
    return x >= 0 && y >= 0 && x < width && y < height &&
           passable[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] != 0;
  }
  std::size_t blocked_count() const;
};

/// One line of a `.scen` file.
struct MovingAIQuery {
  int bucket = 0;
  std::string map;            ///< the map path as written in the file
  int map_width = 0;          ///< cells
  int map_height = 0;         ///< cells
  int sx = 0, sy = 0;         ///< start cell
  int gx = 0, gy = 0;         ///< goal cell
  double optimal_length = 0;  ///< 8-connected optimum without corner cutting, cells
  /// Half a unit of the last printed digit of optimal_length (0.5 for "12",
  /// 0.000005 for "3.41421"), cells: the precision the file states.
  double optimal_tolerance = 0.5;
  int line = 0;  ///< 1-based line in the file
};

/// Reads a `.map` file: the header lines `type octile`, `height H`, `width W` (height and
/// width in either order), `map`, then H rows of W characters; `.`, `G` and `S` are
/// passable, every other character blocked. Throws InputError (file, line, column,
/// reason) for every malformed line, or when the file cannot be read.
GridMap read_movingai_map(const std::string& path);
/// Parses `.map` text; `file` names the source in messages.
GridMap parse_movingai_map(std::string_view text, const std::string& file);

/// Reads a `.scen` file: `version 1` or `version 1.0`, then lines
/// `bucket map width height sx sy gx gy optimal_length` (whitespace separated). Blank
/// lines are skipped. Throws InputError listing every malformed line.
std::vector<MovingAIQuery> read_movingai_scen(const std::string& path);
/// Parses `.scen` text; `file` names the source in messages.
std::vector<MovingAIQuery> parse_movingai_scen(std::string_view text, const std::string& file);

/// Half a unit of the last printed digit of a decimal number token ("446.00" ->
/// 0.005, "6" -> 0.5, "1.5e2" -> 5); 0.5 when the token has no digits.
double printed_precision(std::string_view token);

/// The blocked cells as a few axis-aligned rectangles (counter-clockwise, metres):
/// maximal horizontal runs of blocked cells in each row, then runs with the same x
/// extent in consecutive rows merged into taller rectangles. The rectangles cover
/// exactly the blocked cells and have disjoint interiors. Order: by bottom row, then by
/// left column.
std::vector<Polygon> blocked_cells_as_polygons(const GridMap& map, double cell);

/// The map as the any-angle planners see it (`freeway movingai --method cso`): a point
/// robot, the blocked cells of unit size as those rectangles (obstacles "cells-0", ...),
/// world bounds = the map; finalised.
Scenario movingai_scenario(const GridMap& map, const std::string& name);

}  // namespace freeway::scenarios
