// Property test of the CSO planner on 200 seeded random scenes against an independent
// brute force: every region vertex (split by free wedge at pinches) as a node, every
// pair tested naively against every region edge, Dijkstra.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <queue>
#include <random>

#include "freeway/core/predicates.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/cso/testing/baselines.hpp"
#include "freeway/planner/cspace/minkowski.hpp"

namespace fw = freeway;
namespace fp = freeway::planner;

namespace {

constexpr double kPi = std::numbers::pi;

fw::Polygon random_star(std::mt19937& rng, int n, double r, fw::Vec2 c) {
  std::uniform_real_distribution<double> jitter(0.1, 0.9), rad(0.45 * r, r);
  fw::Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + jitter(rng)) / n;
    const double q = rad(rng);
    p.vertices.push_back({c.x + q * std::cos(a), c.y + q * std::sin(a)});
  }
  return p;
}

fw::Polygon random_convex(std::mt19937& rng, int n, double r, fw::Vec2 c) {
  std::uniform_real_distribution<double> u(-r, r);
  std::vector<fw::Vec2> pts;
  for (int i = 0; i < n; ++i) pts.push_back({c.x + u(rng), c.y + u(rng)});
  return fp::convex_hull(pts);
}

struct Case {
  fw::Scenario s;
  double theta = 0, margin = 0;
};

Case random_case(std::mt19937& rng, int index) {
  Case c;
  fw::Scenario& s = c.s;
  s.name = "random-" + std::to_string(index);
  s.bounds = {{0, 0}, {10, 10}};
  std::uniform_real_distribution<double> unit(0, 1);
  if (index % 4 == 0) {
    // Unit grid cells with a point robot: shared edges, collinear corners and pinches.
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 8; ++y)
        if (unit(rng) < (index % 16 == 8 ? 0.5 : 0.35))
          s.obstacles.push_back({"cell", fw::rectangle(1 + x, 1 + y, 1, 1), {}});
    if (index % 8 == 4) s.robot.polygon = fw::rectangle(-0.2, -0.2, 0.4, 0.4);  // overlapping grown cells
  } else {
    std::uniform_real_distribution<double> pos(1.5, 8.5);
    const int n = 2 + static_cast<int>(unit(rng) * 4);
    for (int i = 0; i < n; ++i) {
      const fw::Vec2 ctr{pos(rng), pos(rng)};
      fw::Polygon p = unit(rng) < 0.5 ? random_convex(rng, 6, 0.6 + unit(rng), ctr)
                                      : random_star(rng, 7 + static_cast<int>(unit(rng) * 6), 0.8 + unit(rng), ctr);
      s.obstacles.push_back({"o", p, {}});
    }
    const double kind = unit(rng);
    if (kind < 0.25) {
      // point robot
    } else if (kind < 0.75) {
      s.robot.polygon = random_convex(rng, 5, 0.35, {0.05, -0.05});
    } else {
      s.robot.polygon = random_star(rng, 6, 0.4, {0, 0});
    }
    if (unit(rng) < 0.5) c.theta = (unit(rng) * 2 - 1) * kPi;
    if (index % 10 == 3) c.margin = 0.1;
  }
  std::uniform_real_distribution<double> q(0.2, 9.8);
  s.start = {q(rng), q(rng), c.theta};
  s.goal = {q(rng), q(rng), c.theta};
  if (index % 9 == 5) {
    // A closed frame of four bars around the goal (sometimes with a gap too narrow to pass).
    const fw::Vec2 g{3 + 4 * unit(rng), 3 + 4 * unit(rng)};
    const double r = 1.2, t = 0.2;
    s.obstacles.push_back({"bar", fw::rectangle(g.x - r, g.y - r, 2 * r, t), {}});
    s.obstacles.push_back({"bar", fw::rectangle(g.x - r, g.y + r - t, 2 * r, t), {}});
    s.obstacles.push_back({"bar", fw::rectangle(g.x - r, g.y - r, t, 2 * r), {}});
    s.obstacles.push_back({"bar", fw::rectangle(g.x + r - t, g.y - r, t, 0.9 * r + (index % 2) * 1.1 * r), {}});
    s.goal = {g.x, g.y, c.theta};
  }
  fw::finalize(s);
  return c;
}

// ---- independent brute force over the region rings ------------------------------------

struct Brute {
  const fp::CObstacleRegion& region;
  struct Occ {
    fw::Vec2 prev, next;
  };
  std::map<std::pair<double, double>, std::vector<Occ>> occ;  // vertex -> ring passes
  std::vector<std::pair<fw::Vec2, fw::Vec2>> edges;

  explicit Brute(const fp::CObstacleRegion& r) : region(r) {
    for (const auto& ring : r.rings) {
      const std::size_t n = ring.size();
      for (std::size_t i = 0; i < n; ++i) {
        occ[{ring[i].x, ring[i].y}].push_back({ring[(i + n - 1) % n], ring[(i + 1) % n]});
        edges.emplace_back(ring[i], ring[(i + 1) % n]);
      }
    }
  }

  /// Crossing-number point location; boundary counts as not inside.
  bool strictly_inside(fw::Vec2 p) const {
    bool in = false;
    for (const auto& [a, b] : edges) {
      if (fw::point_on_segment(p, a, b)) return false;
      if ((a.y > p.y) != (b.y > p.y)) {
        const int o = fw::orient2d(a, b, p);
        if (b.y > p.y ? o > 0 : o < 0) in = !in;
      }
    }
    return in;
  }
  bool point_free(fw::Vec2 p) const { return region.free_box.contains(p) && !strictly_inside(p); }

  /// The free wedges at vertex v as angle intervals between the region corners there;
  /// wedge_of gives the index of the wedge a direction leaves into, -1 when it points
  /// strictly into a corner.
  int wedge_of(fw::Vec2 v, fw::Vec2 towards) const {
    const auto it = occ.find({v.x, v.y});
    if (it == occ.end() || it->second.size() == 1) return 0;
    // Corners as [start, end) angle ranges CCW from next to prev; sort by start.
    std::vector<std::pair<double, double>> corners;
    for (const Occ& o : it->second) {
      double a0 = std::atan2(o.next.y - v.y, o.next.x - v.x), a1 = std::atan2(o.prev.y - v.y, o.prev.x - v.x);
      if (a1 < a0) a1 += 2 * kPi;
      corners.emplace_back(a0, a1);
    }
    std::sort(corners.begin(), corners.end());
    double d = std::atan2(towards.y - v.y, towards.x - v.x);
    if (d < corners[0].first - 1e-12) d += 2 * kPi;
    // Wedge k lies between corner k's end and corner k+1's start.
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const double end = corners[k].second;
      const double next = k + 1 < corners.size() ? corners[k + 1].first : corners[0].first + 2 * kPi;
      if (d >= end - 1e-12 && d <= next + 1e-12) return static_cast<int>(k);
      if (d > corners[k].first + 1e-12 && d < end - 1e-12) return -1;
    }
    return -1;
  }

  /// Naive exact-ish test: no proper crossing, sub-segments between boundary hits not
  /// strictly inside, no pass through a pinch.
  bool segment_free(fw::Vec2 p, fw::Vec2 q) const {
    if (p == q) return true;
    for (const auto& [a, b] : edges) {
      if (fw::segment_contact(p, q, a, b) == fw::SegmentContact::crossing) return false;
    }
    std::vector<std::pair<double, fw::Vec2>> hits{{0.0, p}, {1.0, q}};
    const fw::Vec2 d = q - p;
    for (const auto& [key, list] : occ) {
      const fw::Vec2 v{key.first, key.second};
      if (v == p || v == q || !fw::point_on_segment(v, p, q)) continue;
      hits.emplace_back(fw::dot(v - p, d) / fw::dot(d, d), v);
      if (list.size() > 1 && wedge_of(v, p) != wedge_of(v, q)) return false;  // pinch
      if (wedge_of(v, p) < 0 || wedge_of(v, q) < 0) return false;
    }
    std::sort(hits.begin(), hits.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i + 1 < hits.size(); ++i) {
      const fw::Vec2 a = hits[i].second, b = hits[i + 1].second;
      bool on_edge = false;
      for (const auto& [e0, e1] : edges) {
        if (fw::point_on_segment(a, e0, e1) && fw::point_on_segment(b, e0, e1)) {
          on_edge = true;
          break;
        }
      }
      if (!on_edge && strictly_inside((a + b) * 0.5)) return false;
    }
    return true;
  }

  /// Shortest start-goal length over (vertex, wedge) nodes; infinity when unreachable.
  double shortest(fw::Vec2 s, fw::Vec2 g) const {
    struct Node {
      fw::Vec2 p;
      int wedge;  // -2: start/goal (any direction)
    };
    std::vector<Node> nodes{{s, -2}, {g, -2}};
    for (const auto& [key, list] : occ) {
      const fw::Vec2 v{key.first, key.second};
      if (!region.free_box.contains(v)) continue;
      for (std::size_t w = 0; w < list.size(); ++w) nodes.push_back({v, static_cast<int>(w)});
    }
    const std::size_t n = nodes.size();
    std::vector<double> dist(n, INFINITY);
    std::vector<char> done(n, 0);
    dist[0] = 0;
    for (;;) {
      std::size_t u = n;
      for (std::size_t i = 0; i < n; ++i)
        if (!done[i] && dist[i] < INFINITY && (u == n || dist[i] < dist[u])) u = i;
      if (u == n) break;
      if (u == 1) return dist[1];
      done[u] = 1;
      for (std::size_t v = 0; v < n; ++v) {
        if (done[v]) continue;
        const fw::Vec2 a = nodes[u].p, b = nodes[v].p;
        if (a == b) {
          if (nodes[u].wedge == -2 || nodes[v].wedge == -2) dist[v] = std::min(dist[v], dist[u]);
          continue;
        }
        if (nodes[u].wedge >= 0 && wedge_of(a, b) != nodes[u].wedge) continue;
        if (nodes[v].wedge >= 0 && wedge_of(b, a) != nodes[v].wedge) continue;
        const double w = fw::distance(a, b);
        if (dist[u] + w >= dist[v]) continue;
        if (segment_free(a, b)) dist[v] = dist[u] + w;
      }
    }
    return INFINITY;
  }

  /// A returned path is free segment by segment and does not switch wedges at a pinch.
  bool path_free(const std::vector<fw::Vec2>& path) const {
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      if (!segment_free(path[i], path[i + 1])) return false;
      if (i > 0) {
        const int a = wedge_of(path[i], path[i - 1]), b = wedge_of(path[i], path[i + 1]);
        if (a < 0 || b < 0 || a != b) return false;
      }
    }
    return true;
  }
};

}  // namespace

TEST(CsoProperty, RandomScenesAgreeWithBruteForce) {
  std::mt19937 rng(20240917);
  int found = 0, no_path = 0, invalid = 0;
  for (int i = 0; i < 200; ++i) {
    const Case c = random_case(rng, i);
    SCOPED_TRACE("scene " + std::to_string(i));
    const fp::CsoSpace space(c.s, c.theta, c.margin);
    const Brute brute(space.region());
    const fw::Vec2 s = c.s.start.position(), g = c.s.goal.position();
    const auto dij = space.query(s, g, fp::SearchAlgorithm::dijkstra);
    const auto ast = space.query(s, g, fp::SearchAlgorithm::astar);
    ASSERT_EQ(dij.status, ast.status);
    if (!brute.point_free(s)) {
      EXPECT_EQ(dij.status, fw::PlanStatus::invalid_start);
      ++invalid;
      continue;
    }
    if (!brute.point_free(g)) {
      EXPECT_EQ(dij.status, fw::PlanStatus::invalid_goal);
      ++invalid;
      continue;
    }
    const double best = brute.shortest(s, g);
    if (!std::isfinite(best)) {
      EXPECT_EQ(dij.status, fw::PlanStatus::no_path);
      ++no_path;
      continue;
    }
    ++found;
    ASSERT_EQ(dij.status, fw::PlanStatus::found);
    EXPECT_NEAR(dij.length, best, 1e-9 * std::max(1.0, best));
    EXPECT_NEAR(ast.length, dij.length, 1e-9 * std::max(1.0, best));
    EXPECT_TRUE(brute.path_free(dij.path));
    EXPECT_TRUE(brute.path_free(ast.path));
    EXPECT_EQ(dij.path.front(), s);
    EXPECT_EQ(dij.path.back(), g);
    for (auto alg : {fp::SearchAlgorithm::bfs, fp::SearchAlgorithm::best_first}) {
      const auto r = space.query(s, g, alg);
      ASSERT_EQ(r.status, fw::PlanStatus::found);
      EXPECT_TRUE(brute.path_free(r.path));
      EXPECT_GE(r.length, best * (1 - 1e-9));
    }
    if (i % 5 == 0) {
      // The indexed roadmap build finds exactly the naive build's edges.
      EXPECT_EQ(fp::naive_graph(space.roadmap()).edge_count(), space.roadmap().edge_count());
    }
  }
  // The scenes exercise every outcome.
  EXPECT_GT(found, 100);
  EXPECT_GT(no_path, 3);
  EXPECT_GT(invalid, 10);
  std::printf("found %d, no_path %d, invalid %d\n", found, no_path, invalid);
}
