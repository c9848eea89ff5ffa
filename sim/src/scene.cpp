#include "scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "freeway/core/pieces.hpp"

namespace freeway::sim::detail {

namespace {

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

Vec2 vertex_mean(const Polygon& p) {
  Vec2 c;
  for (const Vec2& v : p.vertices) c += v;
  return c / static_cast<double>(p.size());
}

/// The piece in body coordinates: relative to `origin`, so single-precision vertices
/// stay accurate far from the world origin.
std::vector<b2Vec2> local_vertices(const Polygon& piece, Vec2 origin) {
  std::vector<b2Vec2> out;
  out.reserve(piece.size());
  for (const Vec2& v : piece.vertices) out.push_back(to_b2(v - origin));
  return out;
}

}  // namespace

std::string box2d_problem(const std::vector<b2Vec2>& raw) {
  if (raw.size() < 3) return "fewer than 3 vertices";
  if (raw.size() > b2_maxPolygonVertices) {
    return std::to_string(raw.size()) + " vertices, more than Box2D's " + std::to_string(b2_maxPolygonVertices);
  }
  const float weld = 0.5f * b2_linearSlop;
  std::vector<b2Vec2> ps;
  for (const b2Vec2& v : raw) {
    bool unique =
        std::none_of(ps.begin(), ps.end(), [&](const b2Vec2& q) { return b2DistanceSquared(v, q) < weld * weld; });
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

double convex_width(const Polygon& p) {
  double w = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i];
    const Vec2 e = p.at_cyclic(i + 1) - a;
    const double len = norm(e);
    if (len == 0.0) continue;
    double far = 0.0;
    for (const Vec2& v : p.vertices) far = std::max(far, std::abs(cross(e, v - a)) / len);
    w = std::min(w, far);
  }
  return w;
}

Vec2 static_tile_origin(Vec2 p) {
  return {(std::floor(p.x / kStaticTile) + 0.5) * kStaticTile, (std::floor(p.y / kStaticTile) + 0.5) * kStaticTile};
}

std::string piece_problem_impl(const Polygon& piece) {
  if (piece.size() < 3) return "fewer than 3 vertices";
  return box2d_problem(local_vertices(piece, static_tile_origin(vertex_mean(piece))));
}

b2Body* Scene::static_body_at(Vec2 p, bool own) {
  b2BodyDef def;
  def.type = b2_staticBody;
  if (own) {
    def.position = to_b2(p);
    ++static_bodies;
    return world.CreateBody(&def);
  }
  auto [it, fresh] = static_tiles.try_emplace(std::make_pair(p.x, p.y), nullptr);
  if (fresh) {
    def.position = to_b2(p);
    it->second = world.CreateBody(&def);
    ++static_bodies;
  }
  return it->second;
}

void Scene::add_static(const std::vector<Polygon>& parts, const std::string& name, bool own_body) {
  names.push_back(name);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Polygon& piece = parts[k];
    if (piece.size() < 3) {
      throw std::invalid_argument("obstacle \"" + name + "\" piece " + std::to_string(k) +
                                  " cannot be simulated: fewer than 3 vertices");
    }
    const Vec2 mean = vertex_mean(piece);
    const Vec2 origin = own_body ? mean : static_tile_origin(mean);
    b2Body* body = static_body_at(origin, own_body);
    std::vector<b2Vec2> local = local_vertices(piece, origin);
    std::string problem = box2d_problem(local);
    if (!problem.empty()) {
      std::ostringstream msg;
      msg << "obstacle \"" << name << "\" piece " << k << " cannot be simulated: " << problem;
      throw std::invalid_argument(msg.str());
    }
    b2PolygonShape shape;
    shape.Set(local.data(), static_cast<int32>(local.size()));
    pieces.push_back({piece, bounding_box(piece), convex_width(piece), names.size() - 1});
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.userData.pointer = pieces.size();
    body->CreateFixture(&fd);
  }
}

void Scene::add_moving(const Obstacle& o) {
  names.push_back(o.name);
  const ObstacleMotion& motion = *o.motion;
  MovingBody m;
  m.motion = &motion;
  m.pieces = o.pieces;
  m.name = names.size() - 1;
  m.width = std::numeric_limits<double>::infinity();
  m.commanded = motion.at(0.0);
  b2BodyDef def;
  def.type = b2_kinematicBody;
  def.allowSleep = false;
  def.userData.pointer = names.size();
  def.position = to_b2(motion.pivot + Vec2{m.commanded.dx, m.commanded.dy});
  def.angle = static_cast<float>(m.commanded.dtheta);
  m.body = world.CreateBody(&def);
  for (std::size_t k = 0; k < o.pieces.size(); ++k) {
    const Polygon& piece = o.pieces[k];
    if (piece.size() < 3) {
      throw std::invalid_argument("obstacle \"" + o.name + "\" piece " + std::to_string(k) +
                                  " cannot be simulated: fewer than 3 vertices");
    }
    std::vector<b2Vec2> local = local_vertices(piece, motion.pivot);
    std::string problem = box2d_problem(local);
    if (!problem.empty()) {
      throw std::invalid_argument("obstacle \"" + o.name + "\" piece " + std::to_string(k) +
                                  " cannot be simulated: " + problem);
    }
    b2PolygonShape shape;
    shape.Set(local.data(), static_cast<int32>(local.size()));
    b2FixtureDef fd;
    fd.shape = &shape;
    m.body->CreateFixture(&fd);
    m.width = std::min(m.width, convex_width(piece));
    for (const Vec2& v : piece.vertices) m.reach = std::max(m.reach, distance(v, motion.pivot));
  }
  moving.push_back(std::move(m));
}

double Scene::drive_moving(double t0, double t1) {
  const double h = t1 - t0;
  double largest = 0.0;
  for (MovingBody& m : moving) {
    // The displacement over [t0, t1]: constant rates between breakpoints, each piece's
    // rate taken in its middle (a breakpoint's own time may round to the piece before).
    Displacement step;
    double a = t0;
    auto add = [&](double b) {
      if (!(b > a)) return;
      const Displacement r = m.motion->rate_at(0.5 * (a + b));
      step.dx += r.dx * (b - a);
      step.dy += r.dy * (b - a);
      step.dtheta += r.dtheta * (b - a);
      a = b;
    };
    for (double b : m.motion->breakpoints(t0, t1)) add(b);
    add(t1);
    // Box2D's pose now, and where the body must be at t1.
    const Displacement now = box2d_pose(m);
    m.commanded = {m.commanded.dx + step.dx, m.commanded.dy + step.dy, m.commanded.dtheta + step.dtheta};
    m.body->SetLinearVelocity(to_b2({(m.commanded.dx - now.dx) / h, (m.commanded.dy - now.dy) / h}));
    m.body->SetAngularVelocity(static_cast<float>((m.commanded.dtheta - now.dtheta) / h));
    largest = std::max(largest, std::hypot(step.dx, step.dy) + m.reach * std::abs(step.dtheta));
  }
  return largest;
}

Displacement Scene::box2d_pose(const MovingBody& m) const {
  const b2Vec2 p = m.body->GetPosition();
  return {static_cast<double>(p.x) - m.motion->pivot.x, static_cast<double>(p.y) - m.motion->pivot.y,
          static_cast<double>(m.body->GetAngle())};
}

Scene::Scene(const Scenario& s, const SceneOptions& options) {
  world.SetAllowSleeping(false);
  world.SetContinuousPhysics(true);
  for (const Obstacle& o : s.obstacles) {
    if (o.moves()) {
      add_moving(o);
    } else {
      add_static(o.motion ? o.pieces_at(0.0) : o.pieces, o.name, false);
    }
  }
  // Walls: four slabs outside the bounds, as thick as the world is wide or high.
  const Box& b = s.bounds;
  std::array<Polygon, 4> walls = world_walls(b, std::max(b.width(), b.height()));
  std::vector<Polygon> wall(1);
  for (std::size_t k = 0; k < walls.size(); ++k) {
    wall[0] = std::move(walls[k]);
    add_static(wall, std::string(kWallNames[k]), true);
  }

  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.bullet = true;
  def.allowSleep = false;
  def.position = to_b2(s.start.position());
  def.angle = static_cast<float>(s.start.theta);
  robot = world.CreateBody(&def);
  // A density of 0 would leave Box2D's default mass (1 kg) and no rotational inertia.
  const float density = static_cast<float>(std::max(options.density, 1e-6));
  const float friction = static_cast<float>(options.friction);
  point_robot = s.robot.pieces.empty();
  if (point_robot) {
    b2CircleShape disk;
    disk.m_radius = static_cast<float>(options.point_radius);
    b2FixtureDef fd;
    fd.shape = &disk;
    fd.density = density;
    fd.friction = friction;
    robot->CreateFixture(&fd);
    ++robot_fixtures;
    return;
  }
  for (std::size_t k = 0; k < s.robot.pieces.size(); ++k) {
    std::vector<b2Vec2> local = local_vertices(s.robot.pieces[k], Vec2{});
    std::string problem = box2d_problem(local);
    if (!problem.empty()) {
      throw std::invalid_argument("robot piece " + std::to_string(k) + " cannot be simulated: " + problem);
    }
    b2PolygonShape shape;
    shape.Set(local.data(), static_cast<int32>(local.size()));
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = density;
    fd.friction = friction;
    robot->CreateFixture(&fd);
    ++robot_fixtures;
  }
}

}  // namespace freeway::sim::detail
