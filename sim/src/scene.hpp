#pragma once
// The Box2D scene of a scenario, shared by World and execute(). Internal to sim/: the
// only header that names Box2D types.

#include <box2d/box2d.h>
// box2d.h does not include the distance/collision helpers.
#include <box2d/b2_collision.h>
#include <box2d/b2_distance.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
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

/// A moving obstacle as a kinematic body: its pieces in the file pose, the body's origin
/// at the motion's pivot (so that Box2D's rotation is about the pivot), and the pose that
/// the velocities commanded so far lead to, integrated in double precision.
struct MovingBody {
  b2Body* body = nullptr;
  const ObstacleMotion* motion = nullptr;
  std::vector<Polygon> pieces;  // file pose
  double reach = 0.0;           // m, largest distance of a vertex from the pivot
  double width = 0.0;           // m, smallest convex_width of its pieces
  std::size_t name = 0;
  Displacement commanded;  // where the commanded velocities put the body (heading unwrapped)
};

/// Side of the square tiles that group the static pieces into bodies, m.
inline constexpr double kStaticTile = 32.0;
/// The origin of the static body that holds a piece whose vertex mean is `p`: the centre
/// of p's tile (a multiple of kStaticTile / 2, exact in float). A piece's vertices stay
/// within a tile or so of it, so their float coordinates keep about 1e-5 m.
Vec2 static_tile_origin(Vec2 p);

/// A zero-gravity b2World: one static body per kStaticTile tile that holds the vertex
/// mean of a convex piece of an obstacle that does not move (positioned at the tile's
/// centre, local vertices: Box2D's steps visit every body, so a map's thousands of
/// pieces cost a few hundred bodies, not thousands), one kinematic body
/// per moving obstacle (`MovingBody`), four static walls outside the bounds and the robot
/// as a dynamic bullet body at the scenario's start pose.
///
/// User data: a kinematic body's pointer is its name index + 1 (static bodies carry 0:
/// a tile holds the pieces of many obstacles); a static fixture's pointer is its piece
/// index + 1; robot and kinematic fixtures carry 0.
struct Scene {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* robot = nullptr;
  std::vector<std::string> names;
  std::vector<StaticPiece> pieces;
  std::vector<MovingBody> moving;
  std::size_t static_bodies = 0;
  std::size_t robot_fixtures = 0;
  bool point_robot = false;

  Scene(const Scenario& s, const SceneOptions& options);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// Sets every kinematic body's velocities for the step from t0 to t1 so that its pose
  /// after the step is its keyframed pose at t1: the displacement over the step is the
  /// motion's rate integrated piece by piece between its breakpoints, and the gap
  /// between Box2D's single-precision pose and the commanded one is closed in the same
  /// step. Updates `commanded`; returns the largest displacement of a moving obstacle's
  /// point over the step, m (|translation| + reach |turn|).
  double drive_moving(double t0, double t1);
  /// A kinematic body's pose as Box2D holds it, as a displacement from the file pose.
  Displacement box2d_pose(const MovingBody& m) const;

  /// The static piece behind a fixture, or nullptr for a robot or kinematic fixture.
  const StaticPiece* piece_of(const b2Fixture* f) const {
    // Box2D 2.4's user-data accessors are not const.
    const auto p = const_cast<b2Fixture*>(f)->GetUserData().pointer;
    return p == 0 ? nullptr : &pieces[p - 1];
  }
  /// The name of the obstacle (or wall) a static or kinematic fixture belongs to.
  const std::string& name_of(const b2Fixture* f) const {
    if (const StaticPiece* p = piece_of(f)) return names[p->name];
    return names[const_cast<b2Fixture*>(f)->GetBody()->GetUserData().pointer - 1];
  }

 private:
  /// The static body whose origin is `origin`: a wall's own (`own`), else the tile's,
  /// made when first asked for.
  b2Body* static_body_at(Vec2 origin, bool own);
  /// An obstacle's convex pieces as fixtures of static bodies: of their tiles' bodies,
  /// or (`own_body`, the walls) each of a body of its own at its vertex mean.
  void add_static(const std::vector<Polygon>& parts, const std::string& name, bool own_body);
  std::map<std::pair<double, double>, b2Body*> static_tiles;
  void add_moving(const Obstacle& o);
};

/// Box2D's rejection reason for a piece given in body coordinates, "" when accepted.
std::string box2d_problem(const std::vector<b2Vec2>& local);

}  // namespace freeway::sim::detail
