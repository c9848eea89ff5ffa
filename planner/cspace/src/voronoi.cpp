// The EP graph: the generalised Voronoi diagram of the free-space boundary, built with
// Boost.Polygon's exact Voronoi construction on integer segments, reduced to the parts
// in free space with clearance >= threshold and sampled with exact clearances. The sites
// (the free-space boundary as integer segments) are made in voronoi_sites.cpp.

#include "freeway/planner/cspace/voronoi.hpp"

#include <algorithm>
#include <array>
#include <boost/polygon/voronoi.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/predicates.hpp"
#include "freeway/planner/budget.hpp"

namespace freeway::planner {

std::string_view to_string(EpType t) {
  switch (t) {
    case EpType::edge_edge:
      return "edge-edge";
    case EpType::vertex_vertex:
      return "vertex-vertex";
    case EpType::vertex_edge:
      return "vertex-edge";
  }
  return "edge-edge";
}

/// Builds an EpGraph from the Voronoi diagram; all geometry in grid units until finish().
struct EpGraphBuilder {
  using VD = boost::polygon::voronoi_diagram<double>;
  using Cell = VD::cell_type;
  using VEdge = VD::edge_type;
  using Vertex = VD::vertex_type;
  static constexpr std::size_t none = std::numeric_limits<std::size_t>::max();

  EpGraphBuilder(EpGraph& graph, const detail::EpSites& s, const VD& diagram, double threshold, double tolerance)
      : g(graph), sites(s), vd(diagram), tau(threshold), tol(tolerance) {}

  EpGraph& g;
  const detail::EpSites& sites;
  const VD& vd;
  double tau;  ///< effective threshold, grid units
  double tol;  ///< arc tolerance, grid units
  std::vector<std::size_t> vertex_node;
  // Scratch buffers for one edge piece, reused.
  std::vector<Vec2> pts;
  std::vector<double> rs, pieces, lams, side_a, side_b;

  /// Segment endpoint incidences for the free-sector test at a vertex site.
  struct Incident {
    Vec2 at;
    Vec2 dir;
    bool outgoing;
  };
  std::vector<Incident> incidents;

  struct Site {
    bool is_point = false;
    Vec2 p;     ///< point site
    Vec2 a, b;  ///< segment site, free on the left of a -> b
  };

  Site site_of(const Cell& c) const {
    const auto& s = sites.segments[c.source_index()];
    Site r;
    if (c.contains_point()) {
      r.is_point = true;
      r.p = c.source_category() == boost::polygon::SOURCE_CATEGORY_SEGMENT_START_POINT
                ? Vec2{double(s[0]), double(s[1])}
                : Vec2{double(s[2]), double(s[3])};
    } else {
      r.a = {double(s[0]), double(s[1])};
      r.b = {double(s[2]), double(s[3])};
    }
    return r;
  }

  static int half_plane(Vec2 v) { return (v.y > 0 || (v.y == 0 && v.x > 0)) ? 0 : 1; }
  /// Counter-clockwise angle of a is smaller than that of b (exact), both in [0, 2π).
  static bool angle_less(Vec2 a, Vec2 b) {
    const int ha = half_plane(a), hb = half_plane(b);
    if (ha != hb) return ha < hb;
    return cross_sign({0, 0}, a, {0, 0}, b) > 0;
  }

  /// True when direction d from boundary vertex p points into free space: the
  /// incident segment direction just clockwise of d (or equal) is an outgoing one.
  bool free_sector(Vec2 p, Vec2 d) const {
    auto lo = std::lower_bound(incidents.begin(), incidents.end(), p,
                               [](const Incident& i, Vec2 q) { return i.at.x != q.x ? i.at.x < q.x : i.at.y < q.y; });
    const Incident* best = nullptr;
    const Incident* last = nullptr;
    for (auto it = lo; it != incidents.end() && it->at == p; ++it) {
      if (!last || angle_less(last->dir, it->dir)) last = &*it;
      if (!angle_less(d, it->dir) && (!best || angle_less(best->dir, it->dir))) best = &*it;
    }
    if (!best) best = last;
    return best && best->outgoing;
  }

  std::size_t node_for(const Vertex* v, Vec2 pos, double r) {
    const std::size_t idx = static_cast<std::size_t>(v - &vd.vertices().front());
    if (vertex_node[idx] == none) {
      vertex_node[idx] = g.nodes_.size();
      g.nodes_.push_back({pos, r});
    }
    return vertex_node[idx];
  }
  std::size_t leaf(Vec2 pos, double r) {
    g.nodes_.push_back({pos, r});
    return g.nodes_.size() - 1;
  }

  /// Appends an edge from pending samples (points, clearances, and the integral of
  /// 1/R between consecutive samples).
  void emit(EpType type, std::size_t u, std::size_t v) {
    if (u == v || pts.size() < 2) return;
    EpGraph::Edge e;
    e.u = u;
    e.v = v;
    e.type = type;
    e.first = g.samples_.size();
    e.count = pts.size();
    double s = 0, integral = 0, rmin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i > 0) {
        s += distance(pts[i - 1], pts[i]);
        integral += pieces[i - 1];
      }
      rmin = std::min(rmin, rs[i]);
      g.samples_.push_back({pts[i], rs[i], s, integral});
    }
    e.length = s;
    e.integral = integral;
    e.min_clearance = rmin;
    g.edges_.push_back(e);
  }

  /// ∫ dt / R for R linear from r0 to r1 over length len.
  static double linear_integral(double len, double r0, double r1) {
    if (std::abs(r1 - r0) <= 1e-9 * std::max(r0, r1)) return 2.0 * len / (r0 + r1);
    return len * (std::log(r1) - std::log(r0)) / (r1 - r0);
  }

  /// A straight Voronoi edge A -> B. Clearance: linear between ra and rb (edge–edge) or
  /// the distance to point site `focus` (vertex–vertex, and point–segment edges Boost
  /// reports as linear).
  void straight(EpType type, const VEdge& ve, Vec2 A, Vec2 B, bool point_site, Vec2 focus, double ra, double rb) {
    const Vec2 D = B - A;
    const double len = norm(D);
    if (!(len > 0)) return;
    std::vector<std::pair<double, double>> keep;
    double t_min = -1;
    auto r_at = [&](double t) {
      if (point_site) return distance(A + D * t, focus);
      return ra + t * (rb - ra);
    };
    if (point_site) {
      const double a2 = dot(D, D), b = dot(A - focus, D), c = dot(A - focus, A - focus);
      t_min = std::clamp(-b / a2, 0.0, 1.0);
      if (r_at(t_min) >= tau) {
        keep.push_back({0, 1});
      } else {
        const double disc = std::max(0.0, b * b - a2 * (c - tau * tau));
        const double t1 = (-b - std::sqrt(disc)) / a2, t2 = (-b + std::sqrt(disc)) / a2;
        if (t1 > 0) keep.push_back({0, std::min(1.0, t1)});
        if (t2 < 1) keep.push_back({std::max(0.0, t2), 1});
      }
    } else {
      if (ra >= tau && rb >= tau) {
        keep.push_back({0, 1});
      } else if (ra >= tau || rb >= tau) {
        const double t = (tau - ra) / (rb - ra);
        if (ra >= tau)
          keep.push_back({0, t});
        else
          keep.push_back({t, 1});
      }
    }
    const double min_len = 1e-6;  // grid units
    Vec2 foot_dir = D / len;
    for (auto [ta, tb] : keep) {
      if ((tb - ta) * len < min_len) continue;
      pts.clear();
      rs.clear();
      pieces.clear();
      auto add = [&](double t) {
        pts.push_back(t == 0 ? A : t == 1 ? B : A + D * t);
        rs.push_back(t == 0 && !point_site ? ra : t == 1 && !point_site ? rb : r_at(t));
      };
      add(ta);
      if (point_site && (t_min - ta) * len > min_len && (tb - t_min) * len > min_len) add(t_min);
      add(tb);
      for (std::size_t i = 1; i < pts.size(); ++i) {
        const double l = distance(pts[i - 1], pts[i]);
        if (!point_site) {
          pieces.push_back(linear_integral(l, rs[i - 1], rs[i]));
        } else {
          const double u0 = dot(pts[i - 1] - focus, foot_dir), u1 = dot(pts[i] - focus, foot_dir);
          const double h = std::abs(cross(foot_dir, pts[i - 1] - focus));
          if (h > 1e-12 * std::max(std::abs(u0), std::abs(u1))) {
            pieces.push_back(std::abs(std::asinh(u1 / h) - std::asinh(u0 / h)));
          } else {
            pieces.push_back(std::abs(std::log(std::abs(u1) / std::abs(u0))));
          }
        }
      }
      const std::size_t u = ta == 0 ? node_for(ve.vertex0(), A, rs.front()) : leaf(pts.front(), rs.front());
      const std::size_t v = tb == 1 ? node_for(ve.vertex1(), B, rs.back()) : leaf(pts.back(), rs.back());
      emit(type, u, v);
    }
  }

  /// A parabolic Voronoi edge A -> B between point site F and segment site (a, b).
  void parabolic(const VEdge& ve, Vec2 A, Vec2 B, Vec2 F, Vec2 a, Vec2 b) {
    const Vec2 e = (b - a) / norm(b - a);
    Vec2 n = perp(e);
    if (dot(F - a, n) < 0) n = -n;
    const double d = dot(F - a, n), l1 = dot(F - a, e);
    if (!(d > 1e-9)) return;
    auto R = [&](double lam) { return (d * d + (lam - l1) * (lam - l1)) / (2 * d); };
    auto P = [&](double lam) { return a + e * lam + n * R(lam); };
    const double la = dot(A - a, e), lb = dot(B - a, e);
    // Free side: a point of the arc strictly to the left of the segment site.
    if (orient2d(a, b, P(0.5 * (la + lb))) <= 0) return;
    const double tau_c = tau + tol;
    const double w2 = 2 * d * tau_c - d * d;
    const double w = w2 > 0 ? std::sqrt(w2) : 0;
    const double lo = std::min(la, lb), hi = std::max(la, lb);
    std::vector<std::pair<double, double>> keep;  // increasing λ
    if (w <= 0) {
      keep.push_back({lo, hi});
    } else {
      if (lo < l1 - w) keep.push_back({lo, std::min(hi, l1 - w)});
      if (hi > l1 + w) keep.push_back({std::max(lo, l1 + w), hi});
    }
    const bool forward = la <= lb;
    if (!forward) std::reverse(keep.begin(), keep.end());
    const double min_len = 1e-6;
    for (auto [p, q] : keep) {
      if (q - p < min_len) continue;
      // Sample [p, q] in increasing λ, each side of the apex from the apex outward: a chord
      // [x, x + h] moving away from the apex deviates from the arc by h² / (8d) / sqrt(1 + m²)
      // with m the slope at its midpoint, at least the slope at x.
      lams.clear();
      auto side = [&](double near, double far, std::vector<double>& outv) {
        outv.push_back(near);
        double x = near;
        const double dir = far > near ? 1.0 : -1.0;
        for (std::size_t guard = 0; guard < 1000000; ++guard) {
          const double m = std::abs(x - l1) / d;
          const double h = std::max(std::sqrt(8 * d * tol * std::sqrt(1 + m * m)), 1e-9 * std::abs(far - near));
          if (std::abs(far - x) <= h) break;
          x += dir * h;
          outv.push_back(x);
        }
        outv.push_back(far);
      };
      if (p < l1 && l1 < q) {
        side_a.clear();
        side_b.clear();
        side(l1, p, side_a);
        side(l1, q, side_b);
        lams.assign(side_a.rbegin(), side_a.rend());
        lams.insert(lams.end(), side_b.begin() + 1, side_b.end());
      } else if (q <= l1) {
        side_a.clear();
        side(q, p, side_a);
        lams.assign(side_a.rbegin(), side_a.rend());
      } else {
        side(p, q, lams);
      }
      if (!forward) std::reverse(lams.begin(), lams.end());
      const double start = forward ? p : q, end = forward ? q : p;
      const bool at_a = start == la, at_b = end == lb;
      pts.clear();
      rs.clear();
      pieces.clear();
      for (std::size_t i = 0; i < lams.size(); ++i) {
        const double lam = lams[i];
        const bool first = i == 0, last = i + 1 == lams.size();
        pts.push_back(first && at_a ? A : last && at_b ? B : P(lam));
        rs.push_back(R(lam));
      }
      for (std::size_t i = 1; i < lams.size(); ++i)
        pieces.push_back(2 * std::abs(std::asinh((lams[i] - l1) / d) - std::asinh((lams[i - 1] - l1) / d)));
      const std::size_t u = at_a ? node_for(ve.vertex0(), A, rs.front()) : leaf(pts.front(), rs.front());
      const std::size_t v = at_b ? node_for(ve.vertex1(), B, rs.back()) : leaf(pts.back(), rs.back());
      emit(EpType::vertex_edge, u, v);
    }
  }

  static double line_distance(Vec2 p, Vec2 a, Vec2 b) { return std::abs(cross(b - a, p - a)) / norm(b - a); }

  void run() {
    for (const auto& s : sites.segments) {
      const Vec2 a{double(s[0]), double(s[1])}, b{double(s[2]), double(s[3])};
      incidents.push_back({a, b - a, true});
      incidents.push_back({b, a - b, false});
    }
    std::sort(incidents.begin(), incidents.end(), [](const Incident& i, const Incident& j) {
      return i.at.x != j.at.x ? i.at.x < j.at.x : i.at.y < j.at.y;
    });
    vertex_node.assign(vd.num_vertices(), none);
    g.nodes_.reserve(vd.num_vertices());
    g.edges_.reserve(vd.num_edges() / 4);
    g.samples_.reserve(vd.num_edges() * 2);
    for (const VEdge& ve : vd.edges()) {
      if (&ve > ve.twin()) continue;  // each twin pair once
      check_budget();
      // Secondary edges join a segment to its own endpoint (clearance 0 there). Infinite
      // edges reach outside the walls, so they lie outside the (bounded) free space: a
      // Voronoi edge meets the boundary only at input vertices, so it lies in one face.
      if (!ve.is_primary() || !ve.is_finite()) continue;
      const Site s0 = site_of(*ve.cell()), s1 = site_of(*ve.twin()->cell());
      const Vec2 A{ve.vertex0()->x(), ve.vertex0()->y()}, B{ve.vertex1()->x(), ve.vertex1()->y()};
      if (A == B) continue;
      const Vec2 M = (A + B) * 0.5;
      if (!s0.is_point && !s1.is_point) {
        if (orient2d(s0.a, s0.b, M) <= 0 || orient2d(s1.a, s1.b, M) <= 0) continue;
        straight(EpType::edge_edge, ve, A, B, false, {}, line_distance(A, s0.a, s0.b), line_distance(B, s0.a, s0.b));
      } else if (s0.is_point && s1.is_point) {
        if (!free_sector(s0.p, M - s0.p) || !free_sector(s1.p, M - s1.p)) continue;
        straight(EpType::vertex_vertex, ve, A, B, true, s0.p, 0, 0);
      } else {
        const Site& pt = s0.is_point ? s0 : s1;
        const Site& sg = s0.is_point ? s1 : s0;
        if (ve.is_curved()) {
          parabolic(ve, A, B, pt.p, sg.a, sg.b);
        } else {
          if (orient2d(sg.a, sg.b, M) <= 0) continue;
          straight(EpType::vertex_edge, ve, A, B, true, pt.p, 0, 0);
        }
      }
    }
  }

  /// Grid units to metres; adjacency.
  void finish() {
    const double u = sites.unit;
    const Vec2 o = sites.origin;
    for (EpGraph::Node& n : g.nodes_) {
      n.position = o + n.position * u;
      n.clearance *= u;
    }
    for (EpGraph::Sample& s : g.samples_) {
      s.point = o + s.point * u;
      s.clearance *= u;
      s.s *= u;
    }
    for (EpGraph::Edge& e : g.edges_) {
      e.length *= u;
      e.min_clearance *= u;
      // The ends are the nodes, exactly.
      g.samples_[e.first].point = g.nodes_[e.u].position;
      g.samples_[e.first + e.count - 1].point = g.nodes_[e.v].position;
    }
    std::vector<std::size_t> deg(g.nodes_.size() + 1, 0);
    for (const EpGraph::Edge& e : g.edges_) {
      ++deg[e.u];
      ++deg[e.v];
    }
    g.offsets_.assign(g.nodes_.size() + 1, 0);
    for (std::size_t i = 0; i < g.nodes_.size(); ++i) g.offsets_[i + 1] = g.offsets_[i] + deg[i];
    g.adjacency_.assign(g.offsets_.back(), 0);
    std::vector<std::size_t> fill(g.offsets_.begin(), g.offsets_.end() - 1);
    for (std::size_t i = 0; i < g.edges_.size(); ++i) {
      g.adjacency_[fill[g.edges_[i].u]++] = i;
      g.adjacency_[fill[g.edges_[i].v]++] = i;
    }
    g.sites_.reserve(sites.segments.size());
    for (const auto& s : sites.segments) {
      g.sites_.push_back({o + Vec2{double(s[0]), double(s[1])} * u, o + Vec2{double(s[2]), double(s[3])} * u});
    }
  }
};

EpGraph::EpGraph(const EpRegion& region, const EpBuildOptions& options) {
  if (!(options.threshold >= 0) || !std::isfinite(options.threshold))
    throw std::invalid_argument("EP graph: threshold must be a finite number >= 0");
  if (!(options.arc_tolerance > 0) || !std::isfinite(options.arc_tolerance))
    throw std::invalid_argument("EP graph: arc_tolerance must be a finite number > 0");
  threshold_ = options.threshold;
  arc_tolerance_ = options.arc_tolerance;
  const detail::EpSites sites = detail::ep_sites(region);
  check_budget();
  unit_ = sites.unit;
  EpGraphBuilder::VD vd;
  if (!sites.segments.empty()) {
    boost::polygon::voronoi_builder<int> builder;
    for (const auto& s : sites.segments) builder.insert_segment(s[0], s[1], s[2], s[3]);
    builder.construct(&vd);
  }
  const double extent = std::max(region.box.width(), region.box.height());
  const double tau = std::max(threshold_, 1e-9 * extent);
  EpGraphBuilder b(*this, sites, vd, tau / sites.unit, arc_tolerance_ / sites.unit);
  b.run();
  b.finish();
}

std::vector<EpEdge> EpGraph::drawable() const {
  std::vector<EpEdge> out;
  out.reserve(edges_.size());
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    EpEdge d;
    const auto [b, e] = samples_of(i);
    for (const Sample* s = b; s != e; ++s) d.points.push_back(s->point);
    d.type = std::string(to_string(edges_[i].type));
    d.min_clearance = edges_[i].min_clearance;
    out.push_back(std::move(d));
  }
  return out;
}

std::vector<Vec2> gvd_points(const EpRegion& region, double margin, double lo, double hi) {
  std::vector<Vec2> out;
  if (!(region.box.width() > 0) || !(region.box.height() > 0)) return out;
  EpGraph g;
  try {
    g = EpGraph(region, {0.0, 1e-3});
  } catch (const BudgetExceeded&) {
    throw;
  } catch (const std::exception&) {
    return out;  // no diagram: the other rotation points remain
  }
  // Chains of edges through nodes of degree 2 (where the nearest pair of boundary
  // features changes, at every vertex of a rounded corner, say) are sampled as one
  // polyline; the other nodes (junctions and ends) are points themselves.
  const std::size_t nodes = g.nodes().size();
  std::vector<std::size_t> degree(nodes, 0);
  for (const EpGraph::Edge& e : g.edges()) {
    ++degree[e.u];
    ++degree[e.v];
  }
  struct Mark {
    Vec2 point;
    double clearance, s;
  };
  std::vector<std::vector<Mark>> chains;
  std::vector<char> used(g.edges().size(), 0);
  auto walk = [&](std::size_t from, std::size_t e) {
    std::vector<Mark> chain;
    for (;;) {
      used[e] = 1;
      const EpGraph::Edge& edge = g.edges()[e];
      const auto [b, end] = g.samples_of(e);
      std::vector<const EpGraph::Sample*> seq;
      for (const EpGraph::Sample* it = b; it < end; ++it) seq.push_back(it);
      if (edge.u != from) std::reverse(seq.begin(), seq.end());
      for (const EpGraph::Sample* it : seq) {
        const double s0 = chain.empty() ? 0.0 : chain.back().s + distance(chain.back().point, it->point);
        chain.push_back({it->point, it->clearance - margin, s0});
      }
      const std::size_t next = edge.u == from ? edge.v : edge.u;
      if (degree[next] != 2) break;
      const auto [ib, ie] = g.incident(next);
      std::size_t follow = e;
      for (const std::size_t* it = ib; it < ie; ++it) {
        if (*it != e && !used[*it]) follow = *it;
      }
      if (follow == e) break;
      from = next;
      e = follow;
    }
    chains.push_back(std::move(chain));
  };
  for (std::size_t u = 0; u < nodes; ++u) {
    if (degree[u] == 2) continue;
    const auto [ib, ie] = g.incident(u);
    for (const std::size_t* it = ib; it < ie; ++it) {
      if (!used[*it]) walk(u, *it);
    }
  }
  for (std::size_t e = 0; e < g.edges().size(); ++e) {
    if (!used[e]) walk(g.edges()[e].u, e);  // a loop of degree-2 nodes
  }
  for (int round = 0; round < 64; ++round) {
    out.clear();
    for (std::size_t u = 0; u < nodes; ++u) {
      if (degree[u] != 2 && g.nodes()[u].clearance >= margin) out.push_back(g.nodes()[u].position);
    }
    auto spacing = [&](double c) { return std::max(lo, std::min(c, std::max(hi, 0.25 * c))); };
    for (const auto& chain : chains) {
      if (chain.size() < 2 || out.size() > kMaxDiagramPoints) continue;
      const double L = chain.back().s;
      double next = spacing(chain.front().clearance);
      for (std::size_t k = 0; k + 1 < chain.size() && out.size() <= kMaxDiagramPoints; ++k) {
        const Mark& p = chain[k];
        const Mark& q = chain[k + 1];
        while (next < q.s && next < L - 0.5 * lo && out.size() <= kMaxDiagramPoints) {
          const double u = q.s > p.s ? std::clamp((next - p.s) / (q.s - p.s), 0.0, 1.0) : 0.0;
          const double c = p.clearance + (q.clearance - p.clearance) * u;
          if (c >= 0) out.push_back(p.point + (q.point - p.point) * u);
          next += spacing(c);
        }
      }
    }
    if (out.size() <= kMaxDiagramPoints) break;
    lo *= 2;
    hi *= 2;
  }
  return out;
}

}  // namespace freeway::planner
