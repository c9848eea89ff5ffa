#include "freeway/core/scenario.hpp"

#include <algorithm>

#include "freeway/core/decomposition.hpp"

namespace freeway {

double param_number(const ParamMap& m, const std::string& key, double fallback) {
  const auto it = m.find(key);
  if (it == m.end()) return fallback;
  if (const double* d = std::get_if<double>(&it->second)) return *d;
  return fallback;
}

std::string param_string(const ParamMap& m, const std::string& key, const std::string& fallback) {
  const auto it = m.find(key);
  if (it == m.end()) return fallback;
  if (const std::string* s = std::get_if<std::string>(&it->second)) return *s;
  return fallback;
}

bool param_bool(const ParamMap& m, const std::string& key, bool fallback) {
  const auto it = m.find(key);
  if (it == m.end()) return fallback;
  if (const bool* b = std::get_if<bool>(&it->second)) return *b;
  return fallback;
}

double Robot::radius() const {
  // The farthest point of a polygon from any fixed point is one of its vertices.
  double r = 0.0;
  for (const Vec2& v : polygon.vertices) r = std::max(r, norm(v));
  return r;
}

const Expectation& Expectation::for_method(const std::string& method) const {
  const auto it = methods.find(method);
  return it == methods.end() ? *this : it->second;
}

std::vector<Polygon> Obstacle::pieces_at(double t) const {
  if (!motion) return pieces;
  std::vector<Polygon> out;
  out.reserve(pieces.size());
  for (const Polygon& p : pieces) out.push_back(motion->polygon_at(p, t));
  return out;
}

bool Scenario::has_moving_obstacles() const {
  return std::any_of(obstacles.begin(), obstacles.end(), [](const Obstacle& o) { return o.moves(); });
}

double robot_scale(const Robot& robot) {
  const double r = std::max(robot.is_point() ? 0.0 : robot.radius(), 0.1);
  return std::min(r / 0.3, 3.0);
}

MotionLimits motion_limits(const ParamMap& sim, const Robot& robot) {
  const double r = std::max(robot.is_point() ? 0.0 : robot.radius(), 0.1);
  const double k = robot_scale(robot);
  MotionLimits l;
  l.max_speed = param_number(sim, "max_speed", 1.0 * k);
  l.max_accel = param_number(sim, "max_accel", 2.0 * k);
  l.max_turn_rate = param_number(sim, "max_turn_rate", 0.5 * l.max_speed / r);
  l.max_turn_accel = param_number(sim, "max_turn_accel", 2.0 * l.max_turn_rate);
  return l;
}

std::size_t Scenario::vertex_count() const {
  std::size_t n = robot.polygon.size();
  for (const Obstacle& o : obstacles) n += o.polygon.size();
  return n;
}

void finalize(Scenario& s) {
  if (s.robot.is_point()) {
    s.robot.pieces.clear();
  } else {
    s.robot.polygon = normalize(s.robot.polygon);
    s.robot.pieces = convex_decomposition(s.robot.polygon);
  }
  for (Obstacle& o : s.obstacles) {
    o.polygon = normalize(o.polygon);
    o.pieces = convex_decomposition(o.polygon);
  }
}

}  // namespace freeway
