#pragma once
// The Box2D scene of a scenario, shared by World and execute(). Internal to sim/: the
// only header that names Box2D types.

#include <box2d/box2d.h>
// box2d.h does not include the distance/collision helpers.
#include <box2d/b2_collision.h>
#include <box2d/b2_distance.h>

#include <memory>
#include <string>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::sim::detail {

inline b2Vec2 to_b2(Vec2 v) {
  return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y));
}
inline Vec2 to_vec(b2Vec2 v) {
  return {static_cast<double>(v.x), static_cast<double>(v.y)};
}

/// One static convex piece as the validator sees it: world coordinates in double
/// precision, and the index of its obstacle's name.
struct StaticPiece {
  Polygon polygon;
  Box box;             // bounding box of `polygon`
  double width = 0.0;  // m, smallest extent over the piece's edge normals
  std::size_t name = 0;
};

/// The smallest width of a convex polygon: min over its edges of the farthest vertex
/// from the edge's line, m.
double convex_width(const Polygon& p);

struct SceneOptions {
  double density = 1.0;        // kg/m^2
  double friction = 0.3;       // Coulomb coefficient
  double point_radius = 1e-3;  // m, the disk that stands in for a point robot
};

/// A zero-gravity b2World: one static body per convex obstacle piece (positioned at the
/// piece's vertex mean, local vertices), four static walls outside the bounds and the
/// robot as a dynamic bullet body at the scenario's start pose.
///
/// User data: a static body's pointer is its name index + 1; a static fixture's pointer
/// is its piece index + 1; robot fixtures carry 0.
struct Scene {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* robot = nullptr;
  std::vector<std::string> names;
  std::vector<StaticPiece> pieces;
  std::size_t static_bodies = 0;
  std::size_t robot_fixtures = 0;
  bool point_robot = false;

  Scene(const Scenario& s, const SceneOptions& options);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// The static piece behind a fixture, or nullptr for a robot fixture.
  const StaticPiece* piece_of(const b2Fixture* f) const {
    // Box2D 2.4's user-data accessors are not const.
    const auto p = const_cast<b2Fixture*>(f)->GetUserData().pointer;
    return p == 0 ? nullptr : &pieces[p - 1];
  }
  const std::string& name_of(const b2Fixture* f) const { return name_of(f->GetBody()); }
  const std::string& name_of(const b2Body* b) const { return names[const_cast<b2Body*>(b)->GetUserData().pointer - 1]; }

 private:
  void add_static(const std::vector<Polygon>& parts, const std::string& name);
};

/// Box2D's rejection reason for a piece given in body coordinates, "" when accepted.
std::string box2d_problem(const std::vector<b2Vec2>& local);

}  // namespace freeway::sim::detail
