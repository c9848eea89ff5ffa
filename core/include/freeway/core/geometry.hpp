#pragma once
/// Basic 2D value types: points/vectors, poses and axis-aligned boxes.
/// Units are metres and radians throughout the project.

#include <algorithm>
#include <cmath>

namespace freeway {

/// A point or vector in the plane, metres.
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr bool operator==(const Vec2&) const = default;
};

constexpr Vec2 operator*(double s, Vec2 v) {
  return {s * v.x, s * v.y};
}
constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
/// z-component of the 3D cross product (a.x*b.y - a.y*b.x); not robust, see predicates.hpp.
constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}
constexpr double norm2(Vec2 a) {
  return a.x * a.x + a.y * a.y;
}
inline double distance(Vec2 a, Vec2 b) {
  return norm(a - b);
}
/// Counter-clockwise rotation by theta radians.
inline Vec2 rotate(Vec2 v, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
constexpr Vec2 perp(Vec2 v) {
  return {-v.y, v.x};
}

/// The turn `a` taken the shorter way round, in (-π, π] (a half turn counts
/// counter-clockwise): how rotations are planned, checked and executed.
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a == -M_PI ? M_PI : a;
}

/// Pose of a robot's reference point: position in metres, heading in radians.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  constexpr Vec2 position() const { return {x, y}; }
  /// Maps a point given in the robot frame to the world frame.
  Vec2 apply(Vec2 local) const { return rotate(local, theta) + position(); }
  constexpr bool operator==(const Pose&) const = default;
};

/// Axis-aligned box [min.x, max.x] x [min.y, max.y].
struct Box {
  Vec2 min;
  Vec2 max;

  constexpr double width() const { return max.x - min.x; }
  constexpr double height() const { return max.y - min.y; }
  /// Closed containment: points on the boundary are inside.
  constexpr bool contains(Vec2 p) const { return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y; }
  constexpr bool overlaps(const Box& o) const {
    return min.x <= o.max.x && o.min.x <= max.x && min.y <= o.max.y && o.min.y <= max.y;
  }
  constexpr bool operator==(const Box&) const = default;
};

/// Euclidean distance between two boxes; 0 when they touch or overlap.
inline double box_gap(const Box& a, const Box& b) {
  const double dx = std::max({0.0, a.min.x - b.max.x, b.min.x - a.max.x});
  const double dy = std::max({0.0, a.min.y - b.max.y, b.min.y - a.max.y});
  return std::hypot(dx, dy);
}

}  // namespace freeway
