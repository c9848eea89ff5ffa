#pragma once
// The rotation mode's window: the part of a large world that an SE(2) search needs, as a
// world of its own (see Se2Options::window).
// Private to cso/src/rotation_slices.cpp, the one file that includes it.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/core/segment.hpp"

namespace freeway::planner {
namespace {

/// Name of the walls a window puts over the tiles it leaves out.
constexpr const char* kWindowWall = "window";

/// A world cut down to the square tiles within `reach` of a guide polyline.
struct Window {
  /// Every tile of the world is in the window: plan in the world itself.
  bool covers = true;
  /// The tiles' bounding box as bounds; the obstacles near the tiles (whole, as given)
  /// and walls (rectangles named kWindowWall) over the other tiles in that box.
  Scenario world;
  std::size_t tiles = 0, tiles_in = 0;
};

/// Tiles of side about `tile` over s.bounds (at most 1024 per side); a tile is in the
/// window when its centre is within reach + half its diagonal of a guide segment (so
/// every point within `reach` of the guide is in a tile of the window). An obstacle is
/// kept when its bounding box comes within `near` of a tile of the window: a robot whose
/// reference point is in the window reaches no farther than that.
Window window_around(const Scenario& s, const std::vector<Vec2>& guide, double reach, double tile, double near) {
  Window w;
  const Box b = s.bounds;
  const double side = std::max({tile, b.width() / 1024.0, b.height() / 1024.0});
  const auto nx = static_cast<long>(std::max(1.0, std::ceil(b.width() / side)));
  const auto ny = static_cast<long>(std::max(1.0, std::ceil(b.height() / side)));
  const double tx = b.width() / static_cast<double>(nx), ty = b.height() / static_cast<double>(ny);
  auto tile_box = [&](long i, long j) {
    const Vec2 lo{b.min.x + tx * static_cast<double>(i), b.min.y + ty * static_cast<double>(j)};
    return Box{lo, {i + 1 == nx ? b.max.x : lo.x + tx, j + 1 == ny ? b.max.y : lo.y + ty}};
  };
  auto clamp_x = [&](double x) {
    return std::clamp<long>(static_cast<long>(std::floor((x - b.min.x) / tx)), 0, nx - 1);
  };
  auto clamp_y = [&](double y) {
    return std::clamp<long>(static_cast<long>(std::floor((y - b.min.y) / ty)), 0, ny - 1);
  };
  std::vector<char> in(static_cast<std::size_t>(nx * ny), 0);
  const double r = reach + 0.5 * std::hypot(tx, ty);
  for (std::size_t k = 0; k < guide.size(); ++k) {
    const Vec2 p = guide[k], q = k + 1 < guide.size() ? guide[k + 1] : guide[k];
    const long i0 = clamp_x(std::min(p.x, q.x) - r), i1 = clamp_x(std::max(p.x, q.x) + r);
    const long j0 = clamp_y(std::min(p.y, q.y) - r), j1 = clamp_y(std::max(p.y, q.y) + r);
    for (long j = j0; j <= j1; ++j) {
      for (long i = i0; i <= i1; ++i) {
        const Box t = tile_box(i, j);
        const Vec2 c{(t.min.x + t.max.x) / 2, (t.min.y + t.max.y) / 2};
        if (point_segment_distance(c, p, q).distance <= r) in[static_cast<std::size_t>(j * nx + i)] = 1;
      }
    }
  }
  w.tiles = in.size();
  w.tiles_in = static_cast<std::size_t>(std::count(in.begin(), in.end(), 1));
  if (w.tiles_in == w.tiles) return w;
  w.covers = false;

  long bi0 = nx, bi1 = -1, bj0 = ny, bj1 = -1;
  for (long j = 0; j < ny; ++j) {
    for (long i = 0; i < nx; ++i) {
      if (!in[static_cast<std::size_t>(j * nx + i)]) continue;
      bi0 = std::min(bi0, i), bi1 = std::max(bi1, i), bj0 = std::min(bj0, j), bj1 = std::max(bj1, j);
    }
  }
  w.world = s;
  w.world.obstacles.clear();
  const Box lo = tile_box(bi0, bj0), hi = tile_box(bi1, bj1);
  w.world.bounds = {lo.min, hi.max};

  // Obstacles near a tile of the window (prefix sums of the tiles in the window).
  std::vector<long> sum(static_cast<std::size_t>((nx + 1) * (ny + 1)), 0);
  auto at = [&](long i, long j) -> long& { return sum[static_cast<std::size_t>(j * (nx + 1) + i)]; };
  for (long j = 0; j < ny; ++j) {
    for (long i = 0; i < nx; ++i) at(i + 1, j + 1) = at(i, j + 1) + at(i + 1, j) - at(i, j) + in[j * nx + i];
  }
  for (const Obstacle& o : s.obstacles) {
    const Box ob = bounding_box(o.polygon);
    const long i0 = clamp_x(ob.min.x - near), i1 = clamp_x(ob.max.x + near);
    const long j0 = clamp_y(ob.min.y - near), j1 = clamp_y(ob.max.y + near);
    if (at(i1 + 1, j1 + 1) - at(i0, j1 + 1) - at(i1 + 1, j0) + at(i0, j0) > 0) w.world.obstacles.push_back(o);
  }

  // Walls over the tiles left out: runs along each row, stacked while the runs match.
  struct Run {
    long i0, i1, j0;
  };
  std::vector<Run> open;
  auto wall = [&](const Run& run, long j_end) {
    const Box a = tile_box(run.i0, run.j0), z = tile_box(run.i1, j_end);
    Obstacle o;
    o.name = kWindowWall;
    o.generated_name = true;
    o.polygon = rectangle(a.min.x, a.min.y, z.max.x - a.min.x, z.max.y - a.min.y);
    o.pieces = {o.polygon};
    w.world.obstacles.push_back(std::move(o));
  };
  for (long j = bj0; j <= bj1 + 1; ++j) {
    std::vector<Run> row;
    for (long i = bi0; j <= bj1 && i <= bi1;) {
      if (in[static_cast<std::size_t>(j * nx + i)]) {
        ++i;
        continue;
      }
      long e = i;
      while (e + 1 <= bi1 && !in[static_cast<std::size_t>(j * nx + e + 1)]) ++e;
      row.push_back({i, e, j});
      i = e + 1;
    }
    std::vector<Run> next;
    for (const Run& run : open) {
      const auto same =
          std::find_if(row.begin(), row.end(), [&](const Run& x) { return x.i0 == run.i0 && x.i1 == run.i1; });
      if (same != row.end()) {
        next.push_back(run);
        same->i0 = -1;  // taken
      } else {
        wall(run, j - 1);
      }
    }
    for (const Run& x : row) {
      if (x.i0 >= 0) next.push_back(x);
    }
    open = std::move(next);
  }
  return w;
}

}  // namespace
}  // namespace freeway::planner
