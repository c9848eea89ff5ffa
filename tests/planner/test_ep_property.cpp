// Property of the max-clearance objective on seeded random scenes: the bottleneck of the
// EP route equals the largest margin δ for which start and goal are still connected when
// the free space is eroded by δ, found independently by a binary search on the CSO
// planner's margin (point robot).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/ep/ep.hpp"

using namespace freeway;
using namespace freeway::planner;

namespace {

Scenario random_scene(std::mt19937& rng, int index) {
  std::uniform_real_distribution<double> u(0, 1);
  Scenario s;
  s.name = "random-";
  s.name += std::to_string(index);
  s.bounds = {{0, 0}, {10, 10}};
  const int n = 3 + index % 6;
  for (int i = 0; i < n; ++i) {
    const Vec2 c{1.5 + 7 * u(rng), 1.5 + 7 * u(rng)};
    Polygon p;
    const int k = 3 + static_cast<int>(u(rng) * 5);
    for (int j = 0; j < k; ++j) {
      const double a = 2 * M_PI * (j + 0.8 * u(rng)) / k, q = 0.4 + 1.1 * u(rng);
      p.vertices.push_back({c.x + q * std::cos(a), c.y + q * std::sin(a)});
    }
    Obstacle o;
    o.name = "o";
    o.name += std::to_string(i);
    o.polygon = p;
    s.obstacles.push_back(o);
  }
  finalize(s);
  return s;
}

}  // namespace

TEST(EpProperty, MaxClearanceBottleneckIsTheLargestConnectingErosion) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (int index = 0; checked < 50 && index < 400; ++index) {
    Scenario s = random_scene(rng, index);
    const EpSpace ep(s, EpMode::rotate_anywhere, 0.0, 1e-3);
    // Start and goal in free space, 0.05 m or more from everything.
    auto pick = [&]() {
      for (int tries = 0; tries < 1000; ++tries) {
        const Vec2 p{0.2 + 9.6 * u(rng), 0.2 + 9.6 * u(rng)};
        bool inside = false;
        for (const Obstacle& o : s.obstacles) inside = inside || locate(o.polygon, p) != PointLocation::outside;
        if (!inside && ep.clearance(p) >= 0.05) return p;
      }
      return Vec2{-1, -1};
    };
    const Vec2 a = pick(), b = pick();
    if (a.x < 0 || b.x < 0) continue;
    s.start = {a.x, a.y, 0};
    s.goal = {b.x, b.y, 0};
    EpQueryOptions q;
    q.objective = EpObjective::max_clearance;
    const EpQueryResult r = ep.query(a, b, q);
    auto connected = [&](double delta) {
      return CsoSpace(s, 0.0, delta).query(a, b, SearchAlgorithm::dijkstra).status == PlanStatus::found;
    };
    if (r.status != PlanStatus::found) {
      EXPECT_FALSE(connected(0.0)) << s.name << ": " << r.message;
      continue;
    }
    const double bottleneck = r.bottleneck;
    // The profile is measured on the input; the graph on its rounding to the integer grid.
    EXPECT_NEAR(bottleneck, *std::min_element(r.clearance.begin(), r.clearance.end()), 1e-8) << s.name;
    // Binary search on the CSO margin. The CSO grows obstacles by a polygon circumscribing
    // the disk (at most 1e-3 relative larger), so its answer lies in [b / (1 + 1e-3), b].
    double lo = 0, hi = bottleneck + 0.05;
    ASSERT_TRUE(connected(lo)) << s.name;
    ASSERT_FALSE(connected(hi)) << s.name;
    while (hi - lo > 1e-4) {
      const double mid = 0.5 * (lo + hi);
      (connected(mid) ? lo : hi) = mid;
    }
    EXPECT_NEAR(0.5 * (lo + hi), bottleneck, 1e-3 * std::max(1.0, bottleneck) + 1e-4) << s.name;
    ++checked;
  }
  EXPECT_EQ(checked, 50);
}
