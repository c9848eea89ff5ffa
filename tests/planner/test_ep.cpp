// The EP graph against the design's own equations: vertex–vertex perpendicular
// bisectors, vertex–edge parabolas and edge–edge angle bisectors, on analytic fixtures;
// and every sample's clearance against a brute-force distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/cspace/voronoi.hpp"
#include "freeway/planner/ep/ep.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"

using namespace freeway;
using namespace freeway::planner;

namespace {

/// Distance from p to the nearest obstacle edge or wall, by looking at every one.
double brute_clearance(const EpRegion& r, Vec2 p) {
  double best = std::min({p.x - r.box.min.x, r.box.max.x - p.x, p.y - r.box.min.y, r.box.max.y - p.y});
  for (const Polygon& poly : r.obstacles)
    for (std::size_t i = 0; i < poly.size(); ++i)
      best = std::min(best, point_segment_distance(p, poly[i], poly.at_cyclic(i + 1)).distance);
  return best;
}

bool brute_free(const EpRegion& r, Vec2 p) {
  if (!r.box.contains(p)) return false;
  for (const Polygon& poly : r.obstacles)
    if (locate(normalize(poly), p) == PointLocation::inside) return false;
  return true;
}

/// Every sample is free, carries its brute-force clearance, and is at least the threshold.
void expect_samples_exact(const EpRegion& r, const EpGraph& g, double tol = 1e-9) {
  ASSERT_FALSE(g.edges().empty());
  for (const EpGraph::Sample& s : g.samples()) {
    ASSERT_TRUE(brute_free(r, s.point)) << s.point.x << ", " << s.point.y;
    ASSERT_NEAR(s.clearance, brute_clearance(r, s.point), tol) << s.point.x << ", " << s.point.y;
    ASSERT_GE(s.clearance, g.threshold() - 1e-12);
  }
  for (const EpGraph::Node& n : g.nodes()) ASSERT_NEAR(n.clearance, brute_clearance(r, n.position), tol);
}

/// A point on edge e at fraction f of the chord from sample k to k + 1.
Vec2 on_chord(const EpGraph& g, std::size_t e, std::size_t k, double f) {
  const EpGraph::Sample* s = g.samples_of(e).first;
  return s[k].point + (s[k + 1].point - s[k].point) * f;
}

}  // namespace

TEST(EpGraph, VertexVertexIsThePerpendicularBisector) {
  // Two diamonds whose corners P1 = (4, 5) and P2 = (6, 5) face each other, d = 2.
  EpRegion r;
  r.box = {{0, 0}, {10, 10}};
  r.obstacles = {Polygon{{{2, 5}, {3, 4}, {4, 5}, {3, 6}}}, Polygon{{{6, 5}, {7, 4}, {8, 5}, {7, 6}}}};
  const EpGraph g(r, {});
  expect_samples_exact(r, g);
  const Vec2 p1{4, 5}, p2{6, 5};
  const double d = 2;
  std::size_t checked = 0;
  bool at_alpha0 = false;
  double y_lo = 10, y_hi = 0;
  for (std::size_t e = 0; e < g.edges().size(); ++e) {
    if (g.edges()[e].type != EpType::vertex_vertex) continue;
    const auto [b, en] = g.samples_of(e);
    if (std::abs(distance(b->point, p1) - b->clearance) > 1e-9) continue;  // another pair of corners
    for (const EpGraph::Sample* s = b; s != en; ++s) {
      const Vec2 o = s->point;
      EXPECT_NEAR(o.x, 5.0, 1e-9);  // on the perpendicular bisector of P1 P2
      const double cos_a = dot(o - p1, p2 - p1) / (distance(o, p1) * d);
      EXPECT_NEAR(s->clearance, d / (2 * cos_a), 1e-6);
      EXPECT_NEAR(distance(o, p2), s->clearance, 1e-9);
      if (std::abs(o.y - 5) < 1e-9) {
        at_alpha0 = true;
        EXPECT_NEAR(s->clearance, d / 2, 1e-9);
      }
      y_lo = std::min(y_lo, o.y);
      y_hi = std::max(y_hi, o.y);
      ++checked;
    }
    // Between samples the straight edge stays equidistant, with R = d / (2 cos α).
    for (std::size_t k = 0; k + 1 < g.edges()[e].count; ++k) {
      for (double f : {0.25, 0.5, 0.75}) {
        const Vec2 o = on_chord(g, e, k, f);
        const double cos_a = dot(o - p1, p2 - p1) / (distance(o, p1) * d);
        EXPECT_NEAR(brute_clearance(r, o), d / (2 * cos_a), 1e-6);
      }
    }
  }
  EXPECT_GE(checked, 3u);
  EXPECT_TRUE(at_alpha0);
  // The corners are nearest while α <= 45° (the diamonds' edge normals): y in [4, 6].
  EXPECT_NEAR(y_lo, 4.0, 1e-9);
  EXPECT_NEAR(y_hi, 6.0, 1e-9);
}

TEST(EpGraph, VertexEdgeIsAParabola) {
  // Corner P3 = (4, 3) of a triangle above the edge P1 P2 from (1, 1) to (9, 1) of a slab:
  // d = 2, the foot (4, 1) at l1 = 3 from P1.
  EpRegion r;
  r.box = {{0, 0}, {10, 10}};
  r.obstacles = {Polygon{{{3, 4}, {4, 3}, {5, 4}}}, rectangle(1, 0.5, 8, 0.5)};
  const Vec2 p1{1, 1}, p3{4, 3};
  const double d = 2, l1 = 3;
  for (double tol : {1e-3, 1e-2}) {
    const EpGraph g(r, {0.0, tol});
    expect_samples_exact(r, g);
    std::size_t checked = 0;
    bool apex = false;
    for (std::size_t e = 0; e < g.edges().size(); ++e) {
      if (g.edges()[e].type != EpType::vertex_edge) continue;
      const auto [b, en] = g.samples_of(e);
      const Vec2 mid = b[g.edges()[e].count / 2].point;
      if (std::abs(distance(mid, p3) - (mid.y - 1)) > 1e-9 || mid.x < 1 || mid.x > 9) continue;  // another pair
      for (const EpGraph::Sample* s = b; s != en; ++s) {
        const Vec2 o = s->point;
        const double lambda = o.x - p1.x;  // the edge point P under O
        EXPECT_NEAR(s->clearance, (d * d + (lambda - l1) * (lambda - l1)) / (2 * d), 1e-6);
        const double cos_a = dot(o - p3, Vec2{0, -1}) / distance(o, p3);
        EXPECT_NEAR(s->clearance, d / (1 + cos_a), 1e-6);
        EXPECT_NEAR(o.y - 1, s->clearance, 1e-9);          // equidistant from the edge ...
        EXPECT_NEAR(distance(o, p3), s->clearance, 1e-9);  // ... and the vertex
        if (std::abs(lambda - l1) < 1e-12) {
          apex = true;
          EXPECT_NEAR(s->clearance, d / 2, 1e-12);
        }
        ++checked;
      }
      // Every chord is within the tolerance of the true parabola y = 1 + R(λ).
      for (std::size_t k = 0; k + 1 < g.edges()[e].count; ++k) {
        const Vec2 a = b[k].point, c = b[k + 1].point;
        for (int i = 0; i <= 64; ++i) {
          const double x = a.x + (c.x - a.x) * i / 64.0, lambda = x - p1.x;
          const Vec2 on_curve{x, 1 + (d * d + (lambda - l1) * (lambda - l1)) / (2 * d)};
          EXPECT_LE(point_segment_distance(on_curve, a, c).distance, tol * (1 + 1e-9));
        }
      }
    }
    EXPECT_GE(checked, 3u);
    EXPECT_TRUE(apex);
  }
}

TEST(EpGraph, ArcSamplingIsAdaptive) {
  EpRegion r;
  r.box = {{0, 0}, {10, 10}};
  r.obstacles = {Polygon{{{3, 4}, {4, 3}, {5, 4}}}, rectangle(1, 0.5, 8, 0.5)};
  const EpGraph fine(r, {0.0, 1e-4}), coarse(r, {0.0, 1e-2});
  EXPECT_GT(fine.samples().size(), coarse.samples().size());
  // Halving the tolerance a hundredfold takes about ten times the arc samples (h ~ sqrt(tol)).
  std::size_t nf = 0, nc = 0;
  for (std::size_t e = 0; e < fine.edges().size(); ++e)
    if (fine.edges()[e].type == EpType::vertex_edge) nf += fine.edges()[e].count - 1;
  for (std::size_t e = 0; e < coarse.edges().size(); ++e)
    if (coarse.edges()[e].type == EpType::vertex_edge) nc += coarse.edges()[e].count - 1;
  EXPECT_GT(nf, 5 * nc);
}

TEST(EpGraph, EdgeEdgeIsTheAngleBisector) {
  // A notch with apex A = (2, 5) whose sides have slopes ±1/2: φ = 2 atan(1/2), so at
  // distance s from the apex along the bisector y = 5, R = s sin(φ/2) = s / sqrt(5).
  // Second fixture: a funnel of two separate triangles on the same two lines, whose apex
  // is not an obstacle point.
  const double sin_half = 1 / std::sqrt(5.0);
  EpRegion notch;
  notch.box = {{0, 0}, {12, 10}};
  notch.obstacles = {Polygon{{{1, 1}, {6, 1}, {6, 3}, {2, 5}, {6, 7}, {6, 9}, {1, 9}}}};
  EpRegion funnel;
  funnel.box = {{0, 0}, {12, 10}};
  funnel.obstacles = {Polygon{{{4, 6}, {8, 8}, {4, 8}}}, Polygon{{{4, 4}, {4, 2}, {8, 2}}}};
  for (const EpRegion* r : {&notch, &funnel}) {
    const EpGraph g(*r, {});
    expect_samples_exact(*r, g);
    double x_lo = 12, x_hi = 0;
    for (std::size_t e = 0; e < g.edges().size(); ++e) {
      if (g.edges()[e].type != EpType::edge_edge) continue;
      const auto [b, en] = g.samples_of(e);
      if (std::abs(b->point.y - 5) > 1e-9 || std::abs((en - 1)->point.y - 5) > 1e-9) continue;
      for (const EpGraph::Sample* s = b; s != en; ++s) {
        const double along = s->point.x - 2;
        EXPECT_NEAR(s->clearance, along * sin_half, 1e-6);
        x_lo = std::min(x_lo, s->point.x);
        x_hi = std::max(x_hi, s->point.x);
      }
      // R grows linearly between the samples.
      for (double f : {0.1, 0.5, 0.9}) {
        const Vec2 o = on_chord(g, e, 0, f);
        EXPECT_NEAR(brute_clearance(*r, o), (o.x - 2) * sin_half, 1e-6);
      }
    }
    if (r == &notch) {
      EXPECT_LT(x_lo, 2 + 1e-6);  // reaches (just short of) the apex
      EXPECT_GT(x_hi, 5.0);
    } else {
      // Both lines' edges are nearest from x = 4.5 on.
      EXPECT_NEAR(x_lo, 4.5, 1e-9);
      EXPECT_GT(x_hi, 7.0);
    }
  }
}

TEST(EpGraph, EmptyRoomIsItsMedialAxis) {
  EpRegion r;
  r.box = {{0, 0}, {10, 4}};
  const EpGraph g(r, {});
  expect_samples_exact(r, g);
  // The centre line y = 2 from x = 2 to 8 and four corner bisectors.
  double best = 0;
  for (const EpGraph::Sample& s : g.samples()) best = std::max(best, s.clearance);
  EXPECT_NEAR(best, 2.0, 1e-12);
  std::size_t centre = 0;
  for (const EpGraph::Edge& e : g.edges()) {
    if (e.type == EpType::edge_edge && std::abs(e.min_clearance - 2.0) < 1e-9) {
      ++centre;
      EXPECT_NEAR(e.length, 6.0, 1e-12);
    }
  }
  EXPECT_EQ(centre, 1u);
  EXPECT_EQ(g.edges().size(), 5u);
}

TEST(EpGraph, PruningKeepsTheThreshold) {
  // Gap of width 1 between two boxes: clearance 0.5 in the gap.
  EpRegion r;
  r.box = {{0, 0}, {10, 10}};
  r.obstacles = {rectangle(0, 4, 4.5, 2), rectangle(5.5, 4, 4.5, 2)};
  for (double tau : {0.0, 0.4, 0.49, 0.6, 1.5}) {
    const EpGraph g(r, {tau, 1e-3});
    expect_samples_exact(r, g);
    bool through_gap = false;
    for (const EpGraph::Sample& s : g.samples()) EXPECT_GE(s.clearance, tau - 1e-12);
    for (std::size_t e = 0; e < g.edges().size(); ++e) {
      const auto [b, en] = g.samples_of(e);
      for (const EpGraph::Sample* s = b; s + 1 != en; ++s) {
        const Vec2 p = s->point, q = (s + 1)->point;
        if (std::abs(p.x - 5) < 1e-9 && std::abs(q.x - 5) < 1e-9 && std::min(p.y, q.y) < 5 && std::max(p.y, q.y) > 5)
          through_gap = true;
      }
    }
    EXPECT_EQ(through_gap, tau < 0.5) << tau;
  }
}

TEST(EpGraph, OverlappingTouchingAndOutsideObstaclesAreUnioned) {
  EpRegion r;
  r.box = {{0, 0}, {10, 10}};
  r.obstacles = {
      rectangle(2, 2, 3, 3),      rectangle(4, 4, 3, 3),      // overlapping
      rectangle(7, 1, 1, 1),      rectangle(8, 1, 1, 1),      // sharing an edge
      rectangle(1, 7, 1, 1),      rectangle(2, 8, 1, 1),      // touching at a corner
      rectangle(5, 8, 1, 1),      rectangle(5.5, 9, 1, 0.5),  // a corner on an edge
      rectangle(-2, 4, 3, 1),                                 // through the wall
      rectangle(9.5, -5, 20, 20),                             // mostly outside the world
  };
  const EpGraph g(r, {});
  expect_samples_exact(r, g);
  // Clockwise input is accepted too.
  EpRegion cw = r;
  for (Polygon& p : cw.obstacles) std::reverse(p.vertices.begin(), p.vertices.end());
  const EpGraph g2(cw, {});
  EXPECT_EQ(g2.samples().size(), g.samples().size());
}

TEST(EpGraph, RandomScenesHaveExactClearances) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int scene = 0; scene < 30; ++scene) {
    EpRegion r;
    r.box = {{0, 0}, {10, 10}};
    const int n = 2 + scene % 7;
    for (int i = 0; i < n; ++i) {
      const Vec2 c{1 + 8 * u(rng), 1 + 8 * u(rng)};
      Polygon p;
      const int k = 3 + static_cast<int>(u(rng) * 4);
      for (int j = 0; j < k; ++j) {
        const double a = 2 * M_PI * (j + 0.8 * u(rng)) / k, q = 0.3 + 1.2 * u(rng);
        p.vertices.push_back({c.x + q * std::cos(a), c.y + q * std::sin(a)});
      }
      r.obstacles.push_back(p);
    }
    const EpGraph g(r, {0.05 * (scene % 3), 1e-3});
    if (g.edges().empty()) continue;
    // Rounding to the integer grid moves the input by < 1e-8 m here.
    expect_samples_exact(r, g, 1e-7);
  }
}

TEST(EpGraph, RejectsBadInput) {
  EpRegion r;
  r.box = {{0, 0}, {0, 10}};
  EXPECT_THROW(EpGraph(r, {}), std::invalid_argument);
  r.box = {{0, 0}, {10, 10}};
  EXPECT_THROW(EpGraph(r, {-1.0, 1e-3}), std::invalid_argument);
  EXPECT_THROW(EpGraph(r, {0.0, 0.0}), std::invalid_argument);
  // Everything blocked: an empty graph.
  r.obstacles = {rectangle(-1, -1, 12, 12)};
  EXPECT_TRUE(EpGraph(r, {}).edges().empty());
}

TEST(EpSites, RingsOrderedAsClippersPolyTreeGiveTheSameSites) {
  // The Voronoi input from Clipper's plain result with the rings put in its PolyTree's
  // order against the PolyTree itself: the same segments in the same order, so the same
  // graph, for the obstacles themselves and the start heading's C-obstacles of every
  // bundled scenario, generated worlds and the three MovingAI maps as loaded.
  std::vector<Scenario> worlds;
  for (const char* dir : {"", "/moving"}) {
    for (const auto& e : std::filesystem::directory_iterator(std::string(FREEWAY_SCENARIO_DIR) + dir)) {
      if (e.path().extension() != ".json" || e.path().filename().string().find("schema") != std::string::npos) continue;
      worlds.push_back(scenarios::load_scenario(e.path().string()));
    }
  }
  for (const char* g : {"field", "rooms", "maze", "corridor", "bugtrap"}) {
    for (std::uint64_t seed : {1, 2}) worlds.push_back(scenarios::generate(g, {}, seed).scenario);
  }
  std::filesystem::path dir = FREEWAY_MOVINGAI_DIR;
  if (const char* env = std::getenv("FREEWAY_MOVINGAI_DIR"); env != nullptr && *env != '\0') dir = env;
  for (const char* map : {"arena", "AR0011SR", "16room_000"}) {
    const std::filesystem::path path = dir / (std::string(map) + ".map");
    ASSERT_TRUE(std::filesystem::exists(path))
        << "MovingAI data not found in " << dir << " (set FREEWAY_MOVINGAI_DIR to ../shared/data/movingai)";
    const ParamMap params{{"map", path.string()},
                          {"cell", 1.0},
                          {"robot", std::string("triangle")},
                          {"robot_size", 0.36},
                          {"query", 1.0}};
    worlds.push_back(scenarios::generate("movingai", params, 1).scenario);
  }
  std::size_t compared = 0, segments = 0;
  for (const Scenario& s : worlds) {
    EpRegion own{s.bounds, {}};
    for (const Obstacle& o : s.obstacles) own.obstacles.push_back(o.polygon);
    const CObstacleRegion c = c_obstacle_region(s, s.start.theta, 0.05);
    for (const EpRegion& r : {own, EpRegion{c.free_box, c.rings}}) {
      if (!(r.box.width() > 0) || !(r.box.height() > 0)) continue;
      const detail::EpSites now = detail::ep_sites(r), tree = detail::ep_sites(r, true);
      EXPECT_EQ(now.unit, tree.unit) << s.name;
      EXPECT_EQ(now.origin, tree.origin) << s.name;
      EXPECT_EQ(now.segments, tree.segments) << s.name;
      segments += now.segments.size();
      ++compared;
    }
  }
  EXPECT_GT(compared, 40u);
  EXPECT_GT(segments, 20000u);
}
