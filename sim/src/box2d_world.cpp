#include <algorithm>

#include "freeway/core/options.hpp"
#include "freeway/sim/world.hpp"
#include "scene.hpp"

namespace freeway::sim {

namespace detail {
std::string piece_problem_impl(const Polygon& piece);
}

double polygon_skin() {
  return static_cast<double>(b2_polygonRadius);
}
std::size_t max_polygon_vertices() {
  return b2_maxPolygonVertices;
}

std::string piece_problem(const Polygon& piece) {
  return detail::piece_problem_impl(piece);
}

struct World::Impl {
  explicit Impl(const Scenario& s)
      : scene(s, {param_number(s.sim, "density", opts::default_number(opts::Block::sim, "density")),
                  param_number(s.sim, "friction", opts::default_number(opts::Block::sim, "friction")), 1e-3}) {}
  detail::Scene scene;
};

World::World(const Scenario& s) : impl_(std::make_unique<Impl>(s)) {}

World::~World() = default;

std::size_t World::static_body_count() const {
  return impl_->scene.static_bodies;
}
std::size_t World::static_fixture_count() const {
  return impl_->scene.pieces.size();
}
std::size_t World::robot_fixture_count() const {
  return impl_->scene.robot_fixtures;
}

std::vector<std::string> World::overlapping_obstacles(const Pose& pose) const {
  std::vector<std::string> names;
  const detail::Scene& sc = impl_->scene;
  if (sc.point_robot) return names;
  b2Transform xf(detail::to_b2(pose.position()), b2Rot(static_cast<float>(pose.theta)));
  for (const b2Body* body = sc.world.GetBodyList(); body; body = body->GetNext()) {
    if (body == sc.robot) continue;
    for (const b2Fixture* of = body->GetFixtureList(); of; of = of->GetNext()) {
      const std::string& name = sc.name_of(of);
      if (std::find(names.begin(), names.end(), name) != names.end()) continue;
      bool hit = false;
      for (const b2Fixture* rf = sc.robot->GetFixtureList(); rf && !hit; rf = rf->GetNext()) {
        hit = b2TestOverlap(rf->GetShape(), 0, of->GetShape(), 0, xf, body->GetTransform());
      }
      if (hit) names.push_back(name);
    }
  }
  return names;
}

}  // namespace freeway::sim
