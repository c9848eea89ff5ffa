// EpSpace: the EP graph of a world with the indexes its queries need (ep_space_data.hpp),
// and the clearance of a plan; the queries are in ep_query.cpp.

#include "ep_space_data.hpp"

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

}  // namespace freeway::planner
