#include <box2d/box2d.h>
// box2d.h does not include the distance/collision helpers.
#include <box2d/b2_collision.h>
#include <box2d/b2_distance.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "freeway/sim/world.hpp"

namespace freeway::sim {

double polygon_skin() { return static_cast<double>(b2_polygonRadius); }
std::size_t max_polygon_vertices() { return b2_maxPolygonVertices; }

namespace {

b2Vec2 to_b2(Vec2 v) { return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y)); }

/// Gift-wrapping hull as b2PolygonShape::Set computes it (float arithmetic, collinear
/// points dropped); returns the hull's vertex count.
int box2d_hull_count(const std::vector<b2Vec2>& ps) {
  const int n = static_cast<int>(ps.size());
  int i0 = 0;
  float x0 = ps[0].x;
  for (int i = 1; i < n; ++i) {
    float x = ps[i].x;
    if (x > x0 || (x == x0 && ps[i].y < ps[i0].y)) {
      i0 = i;
      x0 = x;
    }
  }
  std::vector<int> hull;
  int ih = i0;
  for (int guard = 0; guard <= n; ++guard) {
    hull.push_back(ih);
    int ie = 0;
    for (int j = 1; j < n; ++j) {
      if (ie == ih) {
        ie = j;
        continue;
      }
      b2Vec2 r = ps[ie] - ps[hull.back()];
      b2Vec2 v = ps[j] - ps[hull.back()];
      float c = b2Cross(r, v);
      if (c < 0.0f) ie = j;
      if (c == 0.0f && v.LengthSquared() > r.LengthSquared()) ie = j;
    }
    ih = ie;
    if (ie == i0) break;
  }
  return static_cast<int>(hull.size());
}

/// The piece in body coordinates: relative to its own centroid, so single-precision
/// vertices stay accurate far from the origin.
std::vector<b2Vec2> local_vertices(const Polygon& piece, Vec2 origin) {
  std::vector<b2Vec2> out;
  for (const Vec2& v : piece.vertices) out.push_back(to_b2(v - origin));
  return out;
}

Vec2 vertex_mean(const Polygon& p) {
  Vec2 c;
  for (const Vec2& v : p.vertices) c += v;
  return c / static_cast<double>(p.size());
}

std::string problem_of(const std::vector<b2Vec2>& raw) {
  if (raw.size() < 3) return "fewer than 3 vertices";
  if (raw.size() > b2_maxPolygonVertices) {
    return std::to_string(raw.size()) + " vertices, more than Box2D's " +
           std::to_string(b2_maxPolygonVertices);
  }
  const float weld = 0.5f * b2_linearSlop;
  std::vector<b2Vec2> ps;
  for (const b2Vec2& v : raw) {
    bool unique = std::none_of(ps.begin(), ps.end(), [&](const b2Vec2& q) {
      return b2DistanceSquared(v, q) < weld * weld;
    });
    if (unique) ps.push_back(v);
  }
  if (ps.size() < 3) return "vertices closer than Box2D's weld distance (0.0025 m)";
  if (box2d_hull_count(ps) < 3) return "degenerate hull (collinear vertices)";
  double area2 = 0.0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const b2Vec2& a = raw[i];
    const b2Vec2& b = raw[(i + 1) % raw.size()];
    area2 += static_cast<double>(a.x) * b.y - static_cast<double>(a.y) * b.x;
  }
  if (0.5 * area2 <= static_cast<double>(b2_epsilon)) return "area below Box2D's epsilon";
  return "";
}

}  // namespace

std::string piece_problem(const Polygon& piece) {
  if (piece.size() < 3) return "fewer than 3 vertices";
  return problem_of(local_vertices(piece, vertex_mean(piece)));
}

struct World::Impl {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* robot = nullptr;
  std::vector<std::string> obstacle_names;  // index = user data of static bodies - 1
  std::size_t static_bodies = 0;
  std::size_t static_fixtures = 0;
  std::size_t robot_fixtures = 0;

  void add_static(const std::vector<Polygon>& pieces, const std::string& name) {
    obstacle_names.push_back(name);
    b2BodyDef def;
    def.type = b2_staticBody;
    def.userData.pointer = obstacle_names.size();
    b2Body* body = nullptr;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const Polygon& piece = pieces[k];
      Vec2 origin = vertex_mean(piece);
      std::vector<b2Vec2> local = local_vertices(piece, origin);
      std::string problem = problem_of(local);
      if (!problem.empty()) {
        std::ostringstream msg;
        msg << "obstacle \"" << name << "\" piece " << k << " cannot be simulated: " << problem;
        throw std::invalid_argument(msg.str());
      }
      // One body per piece keeps the shape local to its own centroid (float accuracy);
      // all of an obstacle's bodies carry the obstacle's name.
      def.position = to_b2(origin);
      body = world.CreateBody(&def);
      ++static_bodies;
      b2PolygonShape shape;
      shape.Set(local.data(), static_cast<int32>(local.size()));
      b2FixtureDef fd;
      fd.shape = &shape;
      body->CreateFixture(&fd);
      ++static_fixtures;
    }
  }
};

World::World(const Scenario& s) : impl_(std::make_unique<Impl>()) {
  for (const Obstacle& o : s.obstacles) impl_->add_static(o.pieces, o.name);
  // Walls: four slabs outside the bounds, as thick as the world is wide or high.
  const Box& b = s.bounds;
  const double t = std::max(b.width(), b.height());
  impl_->add_static({rectangle(b.min.x - t, b.min.y - t, b.width() + 2 * t, t)}, "wall-south");
  impl_->add_static({rectangle(b.min.x - t, b.max.y, b.width() + 2 * t, t)}, "wall-north");
  impl_->add_static({rectangle(b.min.x - t, b.min.y, t, b.height())}, "wall-west");
  impl_->add_static({rectangle(b.max.x, b.min.y, t, b.height())}, "wall-east");

  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.bullet = true;
  def.position = to_b2(s.start.position());
  def.angle = static_cast<float>(s.start.theta);
  impl_->robot = impl_->world.CreateBody(&def);
  for (std::size_t k = 0; k < s.robot.pieces.size(); ++k) {
    std::vector<b2Vec2> local = local_vertices(s.robot.pieces[k], Vec2{});
    std::string problem = problem_of(local);
    if (!problem.empty()) {
      throw std::invalid_argument("robot piece " + std::to_string(k) +
                                  " cannot be simulated: " + problem);
    }
    b2PolygonShape shape;
    shape.Set(local.data(), static_cast<int32>(local.size()));
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = static_cast<float>(param_number(s.sim, "density", 1.0));
    fd.friction = static_cast<float>(param_number(s.sim, "friction", 0.3));
    impl_->robot->CreateFixture(&fd);
    ++impl_->robot_fixtures;
  }
}

World::~World() = default;

std::size_t World::static_body_count() const { return impl_->static_bodies; }
std::size_t World::static_fixture_count() const { return impl_->static_fixtures; }
std::size_t World::robot_fixture_count() const { return impl_->robot_fixtures; }

std::vector<std::string> World::overlapping_obstacles(const Pose& pose) const {
  std::vector<std::string> names;
  b2Transform xf(to_b2(pose.position()), b2Rot(static_cast<float>(pose.theta)));
  for (b2Body* body = impl_->world.GetBodyList(); body; body = body->GetNext()) {
    if (body == impl_->robot) continue;
    const std::string& name = impl_->obstacle_names[body->GetUserData().pointer - 1];
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    bool hit = false;
    for (b2Fixture* rf = impl_->robot->GetFixtureList(); rf && !hit; rf = rf->GetNext()) {
      for (b2Fixture* of = body->GetFixtureList(); of && !hit; of = of->GetNext()) {
        hit = b2TestOverlap(rf->GetShape(), 0, of->GetShape(), 0, xf, body->GetTransform());
      }
    }
    if (hit) names.push_back(name);
  }
  return names;
}

}  // namespace freeway::sim
