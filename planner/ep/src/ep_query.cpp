// EpSpace's queries: validity of start and goal, retraction onto the graph, and the three
// objectives.

#include "ep_space_data.hpp"

namespace freeway::planner {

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
