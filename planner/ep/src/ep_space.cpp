// EpSpace: the EP graph of a world with the indexes its queries need, and the queries:
// validity of start and goal, retraction onto the graph, and the three objectives.

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/distance.hpp"
#include "freeway/core/segment.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cspace/cspace.hpp"
#include "freeway/planner/ep/ep.hpp"

namespace freeway::planner {

std::string_view to_string(EpMode m) {
  return m == EpMode::fixed ? "fixed" : "rotate-anywhere";
}

std::string_view to_string(EpObjective o) {
  switch (o) {
    case EpObjective::shortest:
      return "shortest";
    case EpObjective::max_clearance:
      return "max-clearance";
    case EpObjective::weighted:
      return "weighted";
  }
  return "shortest";
}

namespace detail {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BBox = bg::model::box<BPoint>;
using BSeg = bg::model::segment<BPoint>;
using Item = std::pair<BBox, std::size_t>;
using Tree = bgi::rtree<Item, bgi::rstar<16>>;
using Clock = std::chrono::steady_clock;

constexpr double kInf = std::numeric_limits<double>::infinity();

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

BPoint bp(Vec2 p) {
  return BPoint(p.x, p.y);
}
BBox box_of(Vec2 a, Vec2 b, double grow = 0) {
  return BBox(BPoint(std::min(a.x, b.x) - grow, std::min(a.y, b.y) - grow),
              BPoint(std::max(a.x, b.x) + grow, std::max(a.y, b.y) + grow));
}
BBox box_of(const Box& b, double grow = 0) {
  return BBox(BPoint(b.min.x - grow, b.min.y - grow), BPoint(b.max.x + grow, b.max.y + grow));
}

std::vector<Segment> walls_of(const Box& b) {
  const Vec2 p0 = b.min, p1{b.max.x, b.min.y}, p2 = b.max, p3{b.min.x, b.max.y};
  return {{p0, p1}, {p1, p2}, {p2, p3}, {p3, p0}};
}

/// Convex hull (Andrew's monotone chain), counter-clockwise, no collinear vertices.
Polygon convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return Polygon{pts};
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return Polygon{h};
}

/// Distance between a convex shape given as a hull (a point, a segment or a convex
/// counter-clockwise polygon) and a convex counter-clockwise polygon.
double hull_distance(const Polygon& hull, const Polygon& q) {
  if (hull.size() >= 3) return convex_distance(hull, q).distance;
  if (hull.size() == 1) return point_polygon_distance(hull[0], q).distance;
  const Vec2 a = hull[0], b = hull[1];
  if (contains(q, a)) return 0.0;
  double best = kInf;
  for (std::size_t j = 0; j < q.size(); ++j)
    best = std::min(best, segment_segment_distance(a, b, q[j], q.at_cyclic(j + 1)).distance);
  return best;
}

/// Distance from a shape inside the box to the box's sides (0 when it reaches outside).
double wall_distance(const Polygon& hull, const Box& b) {
  double best = kInf;
  for (const Vec2& v : hull.vertices)
    best = std::min({best, v.x - b.min.x, b.max.x - v.x, v.y - b.min.y, b.max.y - v.y});
  return std::max(0.0, best);
}

}  // namespace
}  // namespace detail

using detail::BBox;
using detail::BPoint;
using detail::BSeg;
using detail::Item;
using detail::kInf;
using detail::Tree;

namespace detail {

struct EpSpaceData {
  EpGraph graph;
  double extent = 1;  ///< m, larger side of the region box
  double eps = 1e-9;  ///< m, slack on clearance comparisons

  // What clearances are measured against: obstacle (or C-obstacle) edges and the walls.
  Box box;
  std::vector<Segment> truth;
  Tree truth_tree;

  // Free-space test.
  std::vector<Obstacle> obstacles;  // rotate-anywhere (copies: the space outlives its scenario)
  Tree obstacle_tree;
  std::optional<CObstacleRegion> region;  // fixed
  bool fits = true;                       // the robot fits in the world (fixed mode)

  // Graph lookup.
  Tree edge_tree;                        // bounding box of every edge's polyline
  std::vector<std::size_t> sample_edge;  // edge of every sample

  // Robot clearance over translations (always the real world).
  Box bounds;
  std::vector<Polygon> pieces;
  Tree piece_tree;
  Robot robot;

  /// Distance and nearest point on the truth geometry.
  std::pair<double, Vec2> nearest(Vec2 p) const {
    if (truth.empty()) return {kInf, p};
    std::size_t k = 8;
    std::vector<Item> res;
    for (;;) {
      res.clear();
      truth_tree.query(boost::geometry::index::nearest(bp(p), static_cast<unsigned>(k)), std::back_inserter(res));
      double best = kInf, far = 0;
      Vec2 q = p;
      for (const Item& it : res) {
        const Segment& s = truth[it.second];
        const DistanceResult r = point_segment_distance(p, s.a, s.b);
        if (r.distance < best) {
          best = r.distance;
          q = r.b;
        }
        far = std::max(far, boost::geometry::distance(detail::bp(p), it.first));
      }
      if (res.size() < k || far >= best) return {best, q};
      k *= 4;
    }
  }

  double clearance(Vec2 p) const { return nearest(p).first; }

  /// True when every point of [a, b] keeps distance >= tau from the truth geometry (and
  /// > 0), exactly.
  bool segment_keeps(Vec2 a, Vec2 b, double tau) const {
    const double need = std::max(tau - eps, 0.0);
    bool ok = true;
    truth_tree.query(boost::geometry::index::intersects(detail::box_of(a, b, need + eps)),
                     boost::make_function_output_iterator([&](const Item& it) {
                       if (!ok) return;
                       const Segment& s = truth[it.second];
                       const double d = segment_segment_distance(a, b, s.a, s.b).distance;
                       if (d < need || d <= 0) ok = false;
                     }));
    return ok;
  }

  /// Smallest distance from [a, b] to the truth geometry, exactly.
  double segment_clearance(Vec2 a, Vec2 b) const {
    const double bound = std::min(clearance(a), clearance(b));
    if (!std::isfinite(bound)) return bound;
    double best = bound;
    truth_tree.query(boost::geometry::index::intersects(detail::box_of(a, b, bound + eps)),
                     boost::make_function_output_iterator([&](const Item& it) {
                       const Segment& s = truth[it.second];
                       best = std::min(best, segment_segment_distance(a, b, s.a, s.b).distance);
                     }));
    return best;
  }

  /// ∫ ds / R along [a, b] (composite Simpson on the exact clearance, R floored).
  double segment_integral(Vec2 a, Vec2 b) const {
    const double len = distance(a, b);
    if (len == 0) return 0;
    const int n = 16;
    const double floor_r = std::max(1e-9 * extent, 1e-12);
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w / std::max(clearance(a + (b - a) * (double(i) / n)), floor_r);
    }
    return sum * len / (3.0 * n);
  }

  /// Empty when p is free; otherwise why not.
  std::string not_free(Vec2 p) const {
    if (region) {
      if (!fits) return "the robot does not fit in the world bounds";
      if (!region->is_free(p)) return "the robot overlaps an obstacle (inside a C-obstacle) or leaves the world bounds";
      return {};
    }
    if (!bounds.contains(p)) return "it lies outside the world bounds";
    std::string hit;
    obstacle_tree.query(boost::geometry::index::intersects(detail::bp(p)),
                        boost::make_function_output_iterator([&](const Item& it) {
                          if (!hit.empty()) return;
                          if (locate(obstacles[it.second].polygon, p) == PointLocation::inside)
                            hit = "it lies inside obstacle \"" + obstacles[it.second].name + "\"";
                        }));
    return hit;
  }

  double translation_clearance(const std::vector<Pose>& waypoints) const;
};

}  // namespace detail

using detail::EpSpaceData;

// ---------------------------------------------------------------------------------------
// Queries

namespace detail {
namespace {

/// Where a start or goal joins the graph: at a node, or inside edge `edge` on the chord
/// from sample k to k + 1 at fraction f in [0, 1).
struct Attach {
  bool at_node = false;
  std::size_t node = 0;
  std::size_t edge = 0, k = 0;
  double f = 0;
  Vec2 point;
};

struct Connection {
  bool ok = false;
  Attach at;
  double clearance = 0;  ///< m, of the connecting segment
  double integral = 0;
  bool retracted = false;  ///< straight away from the nearest obstacle (else nearest visible)
};

/// An edge added for one query.
struct Extra {
  std::size_t a = 0, b = 0;
  std::vector<Vec2> pts;  ///< a -> b
  double length = 0, integral = 0, clearance = 0;
};

struct Arc {
  std::size_t to;
  double length, integral, clearance;
  std::size_t id;  ///< edge id (base) or extra index
  bool base;
};

/// The base graph plus a few query nodes and edges.
struct Overlay {
  const EpGraph& g;
  std::vector<Vec2> extra_pos;  ///< nodes g.nodes().size() + i
  std::vector<Extra> extras;

  std::size_t node_count() const { return g.nodes().size() + extra_pos.size(); }
  Vec2 position(std::size_t u) const {
    const std::size_t n = g.nodes().size();
    return u < n ? g.nodes()[u].position : extra_pos[u - n];
  }
  std::size_t add_node(Vec2 p) {
    extra_pos.push_back(p);
    return g.nodes().size() + extra_pos.size() - 1;
  }
  template <class F>
  void for_each_arc(std::size_t u, F&& f) const {
    if (u < g.nodes().size()) {
      const auto [b, e] = g.incident(u);
      for (const std::size_t* it = b; it != e; ++it) {
        const EpGraph::Edge& ed = g.edges()[*it];
        f(Arc{ed.u == u ? ed.v : ed.u, ed.length, ed.integral, ed.min_clearance, *it, true});
      }
    }
    for (std::size_t i = 0; i < extras.size(); ++i) {
      const Extra& x = extras[i];
      if (x.a == u)
        f(Arc{x.b, x.length, x.integral, x.clearance, i, false});
      else if (x.b == u)
        f(Arc{x.a, x.length, x.integral, x.clearance, i, false});
    }
  }
};

/// The overlay as a search.hpp graph for one objective.
struct View {
  const Overlay& o;
  EpObjective objective;
  double lambda;
  double min_clearance;

  std::size_t node_count() const { return o.node_count(); }
  double weight(const Arc& a) const {
    return objective == EpObjective::weighted ? a.length + lambda * a.integral : a.length;
  }
  template <class F>
  void for_each_neighbor(std::size_t u, F&& f) const {
    o.for_each_arc(u, [&](const Arc& a) {
      if (a.clearance >= min_clearance) f(a.to, weight(a));
    });
  }
  double heuristic(std::size_t u, std::size_t goal) const { return distance(o.position(u), o.position(goal)); }
};

/// Largest bottleneck clearance of any start -> goal route (-infinity when none).
double widest(const Overlay& o, std::size_t s, std::size_t t, std::size_t& expanded) {
  std::vector<double> best(o.node_count(), -kInf);
  std::vector<char> done(o.node_count(), 0);
  std::priority_queue<std::pair<double, std::size_t>> heap;
  best[s] = kInf;
  heap.push({kInf, s});
  while (!heap.empty()) {
    // Plain variables, not a structured binding: the lambda below uses b, and clang
    // before 16 cannot capture structured bindings.
    const double b = heap.top().first;
    const std::size_t u = heap.top().second;
    heap.pop();
    if (done[u] || b != best[u]) continue;
    done[u] = 1;
    ++expanded;
    check_budget();
    if (u == t) break;
    o.for_each_arc(u, [&](const Arc& a) {
      const double nb = std::min(b, a.clearance);
      if (nb > best[a.to]) {
        best[a.to] = nb;
        heap.push({nb, a.to});
      }
    });
  }
  return best[t];
}

}  // namespace
}  // namespace detail

namespace {

using detail::Arc;
using detail::Attach;
using detail::Connection;
using detail::Extra;
using detail::Overlay;
using detail::View;

/// The attachment normalised: at a sample when f is (almost) 0 or 1, at a node when that
/// sample is an end of the edge.
Attach normalised(const EpGraph& g, Attach a) {
  const EpGraph::Edge& e = g.edges()[a.edge];
  if (a.f >= 1 - 1e-12) {
    ++a.k;
    a.f = 0;
  } else if (a.f <= 1e-12) {
    a.f = 0;
  }
  if (a.f == 0 && (a.k == 0 || a.k + 1 >= e.count)) {
    a.at_node = true;
    a.node = a.k == 0 ? e.u : e.v;
    a.point = g.nodes()[a.node].position;
  } else if (a.f == 0) {
    a.point = g.samples()[e.first + a.k].point;
  }
  return a;
}

Connection connect(const EpSpaceData& m, Vec2 p, double tau) {
  Connection c;
  const EpGraph& g = m.graph;
  if (g.edges().empty()) return c;
  const std::pair<double, Vec2> nearest_point = m.nearest(p);  // not a structured binding: captured below
  const double rp = nearest_point.first;
  const Vec2 q = nearest_point.second;
  // The segment start keeps at least `need` > 0 when the point touches an obstacle.
  auto keeps = [&](Vec2 to) {
    Vec2 from = p;
    if (rp <= m.eps && to != p) from = p + (to - p) * std::min(0.5, 1e-9 * m.extent / distance(p, to));
    if (from == to) return true;
    return m.segment_keeps(from, to, tau);
  };
  auto finish = [&](Attach at, bool retracted) {
    c.ok = true;
    c.at = normalised(g, at);
    c.retracted = retracted;
    c.clearance = c.at.point == p ? rp : m.segment_clearance(p, c.at.point);
    c.integral = m.segment_integral(p, c.at.point);
    return c;
  };
  // 1. Retraction: straight away from the nearest obstacle point to the first EP crossing.
  if (rp > m.eps && std::isfinite(rp)) {
    const Vec2 dir = (p - q) / distance(p, q);
    const Vec2 far = p + dir * (4 * m.extent);
    double best_t = kInf;
    Attach best;
    m.edge_tree.query(boost::geometry::index::intersects(BSeg(detail::bp(p), detail::bp(far))),
                      boost::make_function_output_iterator([&](const Item& it) {
                        const auto [sb, se] = g.samples_of(it.second);
                        for (const EpGraph::Sample* s = sb; s + 1 != se; ++s) {
                          const Vec2 c0 = s->point, c1 = (s + 1)->point, w = c1 - c0;
                          const double den = cross(dir, w);
                          if (den == 0) continue;
                          const double t = cross(c0 - p, w) / den;
                          const double f = cross(c0 - p, dir) / den;
                          if (t < -1e-12 * m.extent || f < -1e-12 || f > 1 + 1e-12) continue;
                          if (t < best_t) {
                            best_t = t;
                            best.edge = it.second;
                            best.k = static_cast<std::size_t>(s - sb);
                            best.f = std::clamp(f, 0.0, 1.0);
                            best.point = c0 + w * best.f;
                          }
                        }
                      }));
    if (std::isfinite(best_t)) {
      const Attach at = normalised(g, best);
      if (keeps(at.point)) return finish(at, true);
    }
  }
  // 2. The nearest EP sample that can be reached in a straight line.
  const auto& samples = g.samples();
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) order.push_back({norm2(samples[i].point - p), i});
  std::sort(order.begin(), order.end());
  for (const auto& [d2, i] : order) {
    (void)d2;
    if (samples[i].clearance < tau - m.eps) continue;
    if (!keeps(samples[i].point)) continue;
    Attach at;
    at.edge = m.sample_edge[i];
    at.k = i - g.edges()[at.edge].first;
    at.f = 0;
    at.point = samples[i].point;
    return finish(at, false);
  }
  return c;
}

/// Position of an attachment along its edge, for ordering two attachments on one edge.
double along(const EpGraph& g, const Attach& a) {
  const EpGraph::Sample* s = g.samples().data() + g.edges()[a.edge].first;
  if (a.f == 0) return s[a.k].s;
  return s[a.k].s + a.f * (s[a.k + 1].s - s[a.k].s);
}
double integral_at(const EpGraph& g, const Attach& a) {
  const EpGraph::Sample* s = g.samples().data() + g.edges()[a.edge].first;
  if (a.f == 0) return s[a.k].integral;
  return s[a.k].integral + a.f * (s[a.k + 1].integral - s[a.k].integral);
}

/// The part of edge e between two attachments (x before y along the edge) as a polyline.
Extra sub_piece(const EpSpaceData& m, const Attach& x, const Attach& y, double rx, double ry) {
  const EpGraph& g = m.graph;
  const EpGraph::Edge& e = g.edges()[x.edge];
  const EpGraph::Sample* s = g.samples().data() + e.first;
  Extra out;
  out.pts.push_back(x.point);
  out.clearance = std::min(rx, ry);
  // samples strictly after x and strictly before y
  const std::size_t from = x.k + 1;
  const std::size_t to = y.f == 0 ? y.k : y.k + 1;  // exclusive
  for (std::size_t i = from; i < to; ++i) {
    out.pts.push_back(s[i].point);
    out.clearance = std::min(out.clearance, s[i].clearance);
  }
  out.pts.push_back(y.point);
  out.length = std::max(0.0, along(g, y) - along(g, x));
  out.integral = std::max(0.0, integral_at(g, y) - integral_at(g, x));
  return out;
}

Attach end_attach(const EpGraph& g, std::size_t e, bool last) {
  Attach a;
  a.edge = e;
  const EpGraph::Edge& ed = g.edges()[e];
  a.k = last ? ed.count - 1 : 0;
  a.f = 0;
  a.point = g.samples()[ed.first + a.k].point;
  return a;
}

/// Adds terminal node `t` at p and its connection to the overlay.
void attach(const EpSpaceData& m, Overlay& o, std::size_t t, Vec2 p, const Connection& c,
            std::optional<std::pair<Attach, std::size_t>>& split) {
  Extra conn;
  conn.a = t;
  conn.pts = {p, c.at.point};
  conn.length = distance(p, c.at.point);
  conn.integral = c.integral;
  conn.clearance = c.clearance;
  if (c.at.at_node) {
    conn.b = c.at.node;
    o.extras.push_back(std::move(conn));
    return;
  }
  const EpGraph& g = m.graph;
  const std::size_t h = o.add_node(c.at.point);
  conn.b = h;
  o.extras.push_back(std::move(conn));
  const double rh = m.clearance(c.at.point);
  const EpGraph::Edge& e = g.edges()[c.at.edge];
  const Attach first = end_attach(g, c.at.edge, false), last = end_attach(g, c.at.edge, true);
  Extra to_u = sub_piece(m, first, c.at, g.nodes()[e.u].clearance, rh);
  std::reverse(to_u.pts.begin(), to_u.pts.end());
  to_u.a = h;
  to_u.b = e.u;
  Extra to_v = sub_piece(m, c.at, last, rh, g.nodes()[e.v].clearance);
  to_v.a = h;
  to_v.b = e.v;
  o.extras.push_back(std::move(to_u));
  o.extras.push_back(std::move(to_v));
  split = std::make_pair(c.at, h);
}

}  // namespace

EpSpace::EpSpace(const Scenario& s, EpMode mode, double margin, double arc_tolerance, double theta)
    : impl_(std::make_unique<EpSpaceData>()), mode_(mode), margin_(margin), threshold_(0), theta_(theta) {
  if (!(margin >= 0) || !std::isfinite(margin)) throw std::invalid_argument("EP planner: margin must be >= 0");
  const auto t0 = detail::Clock::now();
  EpSpaceData& m = *impl_;
  m.robot = s.robot;
  m.bounds = s.bounds;
  threshold_ = mode == EpMode::rotate_anywhere ? s.robot.radius() + margin : margin;
  EpRegion region;
  if (mode == EpMode::rotate_anywhere) {
    region.box = s.bounds;
    for (const Obstacle& o : s.obstacles) region.obstacles.push_back(o.polygon);
  } else {
    m.region = c_obstacle_region(s, theta, 0.0);
    region.box = m.region->free_box;
    region.obstacles = m.region->rings;
    m.fits = region.box.min.x <= region.box.max.x && region.box.min.y <= region.box.max.y;
  }
  m.box = region.box;
  m.extent = std::max({region.box.width(), region.box.height(), 1e-300});
  m.eps = 1e-9 * std::max(1.0, m.extent);
  if (m.fits && region.box.width() > 0 && region.box.height() > 0) {
    m.graph = EpGraph(region, {threshold_, arc_tolerance});
  }
  // Truth geometry: every obstacle edge (overlaps and parts outside the box are harmless
  // for points in free space) and the walls.
  if (m.fits) {
    for (const Polygon& p : region.obstacles)
      for (std::size_t i = 0; i < p.size(); ++i) m.truth.push_back({p[i], p.at_cyclic(i + 1)});
    for (const Segment& w : detail::walls_of(region.box)) m.truth.push_back(w);
  }
  {
    std::vector<Item> items;
    items.reserve(m.truth.size());
    for (std::size_t i = 0; i < m.truth.size(); ++i) items.push_back({detail::box_of(m.truth[i].a, m.truth[i].b), i});
    m.truth_tree = Tree(items.begin(), items.end());
  }
  if (mode == EpMode::rotate_anywhere) {
    std::vector<Item> items;
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      m.obstacles.push_back({s.obstacles[i].name, s.obstacles[i].polygon, {}});
      items.push_back({detail::box_of(bounding_box(s.obstacles[i].polygon)), i});
    }
    m.obstacle_tree = Tree(items.begin(), items.end());
  }
  {
    const EpGraph& g = m.graph;
    std::vector<Item> items;
    items.reserve(g.edges().size());
    m.sample_edge.assign(g.samples().size(), 0);
    for (std::size_t e = 0; e < g.edges().size(); ++e) {
      const auto [b, en] = g.samples_of(e);
      Box bb{b->point, b->point};
      for (const EpGraph::Sample* x = b; x != en; ++x) {
        bb.min = {std::min(bb.min.x, x->point.x), std::min(bb.min.y, x->point.y)};
        bb.max = {std::max(bb.max.x, x->point.x), std::max(bb.max.y, x->point.y)};
        m.sample_edge[static_cast<std::size_t>(x - g.samples().data())] = e;
      }
      items.push_back({detail::box_of(bb), e});
    }
    m.edge_tree = Tree(items.begin(), items.end());
  }
  {
    std::vector<Item> items;
    for (const Obstacle& o : s.obstacles) {
      for (const Polygon& p : o.pieces) {
        items.push_back({detail::box_of(bounding_box(p)), m.pieces.size()});
        m.pieces.push_back(p);
      }
    }
    m.piece_tree = Tree(items.begin(), items.end());
  }
  preprocess_ms_ = detail::ms_since(t0);
}

EpSpace::~EpSpace() = default;

const EpGraph& EpSpace::graph() const {
  return impl_->graph;
}
double EpSpace::clearance(Vec2 p) const {
  return impl_->clearance(p);
}
double EpSpace::translation_clearance(const std::vector<Pose>& waypoints) const {
  return impl_->translation_clearance(waypoints);
}

double EpSpaceData::translation_clearance(const std::vector<Pose>& waypoints) const {
  double best = kInf;
  auto measure = [&](const Polygon& hull, Vec2 ref) {
    best = std::min(best, detail::wall_distance(hull, bounds));
    if (pieces.empty() || best == 0) return;
    // An upper bound from the piece nearest to the reference point, then every piece
    // whose box is within that bound.
    double bound = kInf;
    piece_tree.query(boost::geometry::index::nearest(detail::bp(ref), 1u),
                     boost::make_function_output_iterator(
                         [&](const Item& it) { bound = detail::hull_distance(hull, pieces[it.second]); }));
    bound = std::min(bound, best);
    best = std::min(best, bound);
    const Box hb = bounding_box(hull);
    piece_tree.query(boost::geometry::index::intersects(detail::box_of(hb, bound)),
                     boost::make_function_output_iterator([&](const Item& it) {
                       if (best == 0) return;
                       best = std::min(best, detail::hull_distance(hull, pieces[it.second]));
                     }));
  };
  const std::size_t segments = waypoints.size() > 1 ? waypoints.size() - 1 : waypoints.size();
  for (std::size_t i = 0; i < segments; ++i) {
    const Pose a = waypoints[i];
    const Pose b = waypoints.size() > 1 ? Pose{waypoints[i + 1].x, waypoints[i + 1].y, a.theta} : a;
    if (robot.is_point()) {
      Polygon hull{{a.position()}};
      if (b.position() != a.position()) hull.vertices.push_back(b.position());
      measure(hull, a.position());
      continue;
    }
    for (const Polygon& piece : robot.pieces) {
      std::vector<Vec2> pts;
      for (const Vec2& v : piece.vertices) {
        pts.push_back(a.apply(v));
        pts.push_back(b.apply(v));
      }
      measure(detail::convex_hull(std::move(pts)), a.position());
    }
  }
  return best;
}

EpQueryResult EpSpace::query(Vec2 start, Vec2 goal, const EpQueryOptions& options) const {
  const auto t0 = detail::Clock::now();
  const EpSpaceData& m = *impl_;
  const EpGraph& g = m.graph;
  EpQueryResult r;
  auto done = [&](PlanStatus st, std::string msg) {
    r.status = st;
    r.message = std::move(msg);
    r.query_ms = detail::ms_since(t0);
    return r;
  };
  const double tau = threshold_;
  auto check = [&](Vec2 p, const char* what, PlanStatus bad) -> std::optional<EpQueryResult> {
    const std::string why = m.not_free(p);
    if (!why.empty()) return done(bad, std::string("the ") + what + " is not free: " + why);
    const double rp = m.clearance(p);
    if (rp < tau - m.eps) {
      std::ostringstream os;
      os << "the " << what << " is " << rp << " m from the nearest obstacle, closer than the required clearance " << tau
         << " m (" << (mode_ == EpMode::rotate_anywhere ? "robot radius + margin" : "margin") << ")";
      return done(bad, os.str());
    }
    return std::nullopt;
  };
  if (auto bad = check(start, "start", PlanStatus::invalid_start)) return *bad;
  if (auto bad = check(goal, "goal", PlanStatus::invalid_goal)) return *bad;

  const Connection cs = connect(m, start, tau);
  if (!cs.ok) return done(PlanStatus::no_path, "the start cannot be connected to the equidistant-path graph");
  const Connection cg = connect(m, goal, tau);
  if (!cg.ok) return done(PlanStatus::no_path, "the goal cannot be connected to the equidistant-path graph");
  r.connections = {{start, cs.at.point}, {goal, cg.at.point}};
  r.start_retracted = cs.retracted;
  r.goal_retracted = cg.retracted;

  Overlay o{g, {}, {}};
  const std::size_t S = o.add_node(start), G = o.add_node(goal);
  std::optional<std::pair<Attach, std::size_t>> split_s, split_g;
  attach(m, o, S, start, cs, split_s);
  attach(m, o, G, goal, cg, split_g);
  if (split_s && split_g && split_s->first.edge == split_g->first.edge) {
    const bool s_first = along(g, split_s->first) <= along(g, split_g->first);
    const auto& x = s_first ? *split_s : *split_g;
    const auto& y = s_first ? *split_g : *split_s;
    Extra piece = sub_piece(m, x.first, y.first, m.clearance(x.first.point), m.clearance(y.first.point));
    piece.a = x.second;
    piece.b = y.second;
    o.extras.push_back(std::move(piece));
  }

  double floor_clearance = -kInf;
  if (options.objective == EpObjective::max_clearance) {
    floor_clearance = detail::widest(o, S, G, r.expanded);
    if (!(floor_clearance > -kInf))
      return done(PlanStatus::no_path, "the equidistant-path graph does not connect start and goal");
  }
  const View view{o, options.objective, std::max(0.0, options.clearance_weight), floor_clearance};
  const SearchResult sr = search(view, S, G, options.search);
  r.expanded += sr.expanded;
  if (!sr.found) return done(PlanStatus::no_path, "the equidistant-path graph does not connect start and goal");

  // The polyline of the route.
  r.bottleneck = kInf;
  r.cost = 0;
  r.path.push_back(start);
  for (std::size_t i = 0; i + 1 < sr.path.size(); ++i) {
    const std::size_t u = sr.path[i], v = sr.path[i + 1];
    std::optional<Arc> best;
    view.o.for_each_arc(u, [&](const Arc& a) {
      if (a.to != v || a.clearance < floor_clearance) return;
      if (!best || view.weight(a) < view.weight(*best)) best = a;
    });
    if (!best) throw std::logic_error("EP planner: route edge not found");
    r.bottleneck = std::min(r.bottleneck, best->clearance);
    r.cost += view.weight(*best);
    std::vector<Vec2> pts;
    if (best->base) {
      const auto [b, e] = g.samples_of(best->id);
      for (const EpGraph::Sample* s = b; s != e; ++s) pts.push_back(s->point);
      if (g.edges()[best->id].u != u) std::reverse(pts.begin(), pts.end());
    } else {
      const Extra& x = o.extras[best->id];
      pts = x.pts;
      if (x.a != u) std::reverse(pts.begin(), pts.end());
    }
    for (std::size_t k = 1; k < pts.size(); ++k)
      if (pts[k] != r.path.back()) r.path.push_back(pts[k]);
  }
  if (r.path.back() != goal) r.path.push_back(goal);
  for (const Vec2& p : r.path) r.clearance.push_back(m.clearance(p));
  return done(PlanStatus::found, "");
}

}  // namespace freeway::planner
