#pragma once
// The rotation mode's process-wide cache: the slices, roadmaps, rotation points and
// lower bound of the last world.
// Private to cso/src/rotation_slices.cpp, the one file that includes it.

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

#include "freeway/core/decomposition.hpp"
#include "freeway/core/distance.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/roadmap.hpp"
#include "freeway/planner/cso/space.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/space_cache.hpp"
#include "freeway/planner/cspace/voronoi.hpp"
#include "rotation_sweep.hpp"

namespace freeway::planner {
namespace {

// ---------------------------------------------------------------------------------------
// Process-wide cache: the slices and rotation points of the last world.

struct WorldKey {
  Box bounds;
  Polygon robot;
  std::vector<Polygon> obstacles;
  double margin = 0;
  bool operator==(const WorldKey&) const = default;
};

/// One orientation's configuration space: the C-obstacle region (with the margin),
/// built when the slice is first asked for, and its visibility roadmap, indexed when a
/// search first reaches the slice, a node's edges swept when the search first expands
/// it (the same edges in the same order as the whole roadmap's graph).
struct SliceData {
  double theta = 0;
  CObstacleRegion region;
  SpaceCache<bool, const LazyVisibilityRoadmap> roadmap;  ///< one entry (key true) once built
};

/// How many slices and point lists a world keeps before it drops them all.
constexpr std::size_t kMaxCached = 4096;

struct World {
  SpaceCache<double, SliceData, kMaxCached> slices;
  /// Rotation points by source and parameters (see plan_se2).
  SpaceCache<std::string, const std::vector<Vec2>, kMaxCached> points;
  /// Roadmap of the orientation-free lower bound (lower_bound_roadmap), once built (key true).
  SpaceCache<bool, const VisibilityRoadmap> lower_bound;
};

/// The last world planned in (process-wide).
SpaceCache<WorldKey, World> world_cache;

WorldKey world_key(const Scenario& s, double margin) {
  WorldKey key{s.bounds, s.robot.polygon, {}, margin};
  for (const Obstacle& o : s.obstacles) key.obstacles.push_back(o.polygon);
  return key;
}

std::shared_ptr<World> world_for(const Scenario& s, double margin) {
  return world_cache.get(world_key(s, margin), [] { return std::make_shared<World>(); });
}

/// The slice at `theta`: cached, or its region built now (the time added to `built_ms`).
std::shared_ptr<SliceData> slice_at(World& w, const Scenario& s, double theta, double margin, double& built_ms) {
  return w.slices.get(theta, [&] {
    const auto t0 = Clock::now();
    auto slice = std::make_shared<SliceData>();
    slice->theta = theta;
    slice->region = c_obstacle_region(s, theta, margin);
    built_ms += ms_since(t0);
    return slice;
  });
}

/// The slice's roadmap, built now if it is not yet (the time added to `built_ms`).
std::shared_ptr<const LazyVisibilityRoadmap> roadmap_of(SliceData& slice, double& built_ms) {
  return slice.roadmap.get(true, [&] {
    const auto t0 = Clock::now();
    auto roadmap = std::make_shared<const LazyVisibilityRoadmap>(slice.region);
    built_ms += ms_since(t0);
    return roadmap;
  });
}

/// Rotation points of one slice: the Voronoi diagram of its free space (computed on the
/// C-obstacles without the margin, whose diagram is the same and has far fewer sites
/// than the margin's rounded corners give) and, optionally, its roadmap corners pushed
/// off the C-obstacle boundary along the outward bisector.
std::vector<Vec2> slice_points(const Scenario& s, const SliceData& slice, double margin, const Se2Options& o,
                               const Se2ExtraPoints& x, double r) {
  std::vector<Vec2> out;
  const CObstacleRegion& region = slice.region;
  for (const Polygon& ring : region.rings) {
    if (x.push_distances.empty()) break;
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = ring[(i + n - 1) % n], v = ring[i], b = ring[(i + 1) % n];
      if (orient2d(a, v, b) <= 0 || !region.free_box.contains(v)) continue;  // not a roadmap corner
      const Vec2 e1 = v - a, e2 = b - v;
      const Vec2 n1 = perp(e1) / norm(e1), n2 = perp(e2) / norm(e2);  // into the region
      Vec2 d = -(n1 + n2);
      const double len = norm(d);
      if (!(len > 0)) continue;
      d = d / len;
      for (double f : x.push_distances) {
        const Vec2 p = v + d * (f * r);
        if (region.free_box.contains(p)) out.push_back(p);
      }
    }
  }
  if (o.cspace_gvd) {
    const CObstacleRegion bare = margin > 0 ? c_obstacle_region(s, slice.theta, 0.0) : CObstacleRegion{};
    const CObstacleRegion& base = margin > 0 ? bare : region;
    const std::vector<Vec2> g = gvd_points({base.free_box, base.rings}, margin, o.sample_min * r, o.sample_max * r);
    out.insert(out.end(), g.begin(), g.end());
  }
  return out;
}

using PointsPtr = std::shared_ptr<const std::vector<Vec2>>;

/// A cached list of points, or `make()` now (its time added to `built_ms`).
template <class Make>
PointsPtr cached_points(World& w, const std::string& key, double& built_ms, Make make) {
  return w.points.get(key, [&] {
    const auto t0 = Clock::now();
    auto pts = std::make_shared<const std::vector<Vec2>>(make());
    built_ms += ms_since(t0);
    return pts;
  });
}

}  // namespace
}  // namespace freeway::planner
