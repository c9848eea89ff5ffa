#pragma once
/// Reference implementations and random shape generators shared by the core tests.

#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "freeway/core/geometry.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/predicates.hpp"

namespace freeway::test {

using BigInt = boost::multiprecision::cpp_int;

/// x * 2^1126 as an exact integer: every finite double is an integer multiple of
/// 2^-1074, and its 53-bit mantissa representation has exponent >= -1126.
inline BigInt scaled(double x) {
  if (x == 0.0) return 0;
  int e;
  const double f = std::frexp(std::fabs(x), &e);
  const auto m = static_cast<std::uint64_t>(std::ldexp(f, 53));
  BigInt v = m;
  v <<= (e - 53 + 1126);
  return x < 0 ? BigInt(-v) : v;
}

inline int sign(const BigInt& v) {
  return v > 0 ? 1 : (v < 0 ? -1 : 0);
}

/// Exact orientation sign by big-integer arithmetic.
inline int ref_orient(Vec2 a, Vec2 b, Vec2 c) {
  const BigInt ax = scaled(a.x), ay = scaled(a.y), bx = scaled(b.x), by = scaled(b.y);
  const BigInt cx = scaled(c.x), cy = scaled(c.y);
  return sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
}

/// Exact sign of dot(b - a, c - a).
inline int ref_dot(Vec2 a, Vec2 b, Vec2 c) {
  const BigInt ax = scaled(a.x), ay = scaled(a.y), bx = scaled(b.x), by = scaled(b.y);
  const BigInt cx = scaled(c.x), cy = scaled(c.y);
  return sign((bx - ax) * (cx - ax) + (by - ay) * (cy - ay));
}

/// Exact cross(b - a, d - c), times 2^2252.
inline BigInt ref_cross_scaled(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return (scaled(b.x) - scaled(a.x)) * (scaled(d.y) - scaled(c.y)) -
         (scaled(b.y) - scaled(a.y)) * (scaled(d.x) - scaled(c.x));
}

/// A BigInt v * 2^-shift rounded (truncated to 64 significant bits, then to double).
inline double to_double(BigInt v, int shift) {
  if (v == 0) return 0.0;
  const bool neg = v < 0;
  if (neg) v = -v;
  const int bits = static_cast<int>(boost::multiprecision::msb(v)) + 1;
  int drop = std::max(0, bits - 64);
  v >>= drop;
  const double r = std::ldexp(static_cast<double>(static_cast<std::uint64_t>(v)), drop - shift);
  return neg ? -r : r;
}

/// p on closed segment [a, b], from orientation signs (independent of segment.cpp).
inline bool brute_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  return orient2d(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

/// Closed segments share a point (textbook orientation test).
inline bool brute_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d), o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return brute_on_segment(c, a, b) || brute_on_segment(d, a, b) || brute_on_segment(a, c, d) ||
         brute_on_segment(b, c, d);
}

/// Brute-force O(n^2) simplicity test: non-adjacent edges disjoint; adjacent edges
/// meet only at their shared vertex (the far endpoint of neither lies on the other).
inline bool brute_is_simple(const std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    if (a == b) return false;
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec2 c = v[j], d = v[(j + 1) % n];
      if (j == i + 1) {
        if (brute_on_segment(a, c, d) || brute_on_segment(d, a, b)) return false;
      } else if (i == 0 && j == n - 1) {
        if (brute_on_segment(b, c, d) || brute_on_segment(c, a, b)) return false;
      } else if (brute_intersect(a, b, c, d)) {
        return false;
      }
    }
  }
  return true;
}

/// Random star-shaped polygon around c: sorted angles with gaps below pi, radii in
/// [rmin, rmax]. Counter-clockwise.
inline Polygon random_star(std::mt19937& rng, std::size_t n, Vec2 c = {0, 0}, double rmin = 0.2, double rmax = 1.0) {
  std::uniform_real_distribution<double> ang(0.0, 2.0 * M_PI), rad(rmin, rmax);
  std::vector<double> a;
  for (;;) {
    a.clear();
    for (std::size_t i = 0; i < n; ++i) a.push_back(ang(rng));
    std::sort(a.begin(), a.end());
    double gap = a.front() + 2.0 * M_PI - a.back();
    for (std::size_t i = 1; i < n; ++i) gap = std::max(gap, a[i] - a[i - 1]);
    if (gap < 0.9 * M_PI) break;
  }
  Polygon p;
  for (double t : a) {
    const double r = rad(rng);
    p.vertices.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return p;
}

/// Random x-monotone rectilinear polygon on an integer grid: k columns, bottom and top
/// profiles drawn from few levels, so equal neighbouring levels leave collinear vertices.
inline Polygon random_rectilinear(std::mt19937& rng, std::size_t k, int levels = 4) {
  std::uniform_int_distribution<int> lv(1, levels);
  std::vector<int> bottom(k), top(k);
  for (std::size_t i = 0; i < k; ++i) {
    bottom[i] = -lv(rng);
    top[i] = lv(rng);
  }
  Polygon p;
  auto add = [&](double x, double y) {
    if (p.vertices.empty() || p.vertices.back() != Vec2{x, y}) p.vertices.push_back({x, y});
  };
  // Bottom profile, left to right.
  for (std::size_t i = 0; i < k; ++i) {
    add(double(i), double(bottom[i]));
    add(double(i + 1), double(bottom[i]));
  }
  // Top profile, right to left.
  for (std::size_t i = k; i-- > 0;) {
    add(double(i + 1), double(top[i]));
    add(double(i), double(top[i]));
  }
  return p;
}

/// A random star polygon with integer coordinates whose edges are subdivided at every
/// lattice point they pass through (exactly collinear vertices), up to `per_edge`.
inline Polygon random_collinear_heavy(std::mt19937& rng, std::size_t n, std::size_t per_edge) {
  for (;;) {
    Polygon s = random_star(rng, n, {0, 0}, 0.3, 1.0);
    std::vector<Vec2> v;
    for (Vec2 q : s.vertices) {
      const Vec2 r{std::round(q.x * 60.0) * 2.0, std::round(q.y * 60.0) * 2.0};
      if (v.empty() || v.back() != r) v.push_back(r);
    }
    if (v.size() >= 3 && v.front() == v.back()) v.pop_back();
    if (v.size() < 3 || !brute_is_simple(v) || std::fabs(signed_area(Polygon{v})) == 0.0) continue;
    Polygon p;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2 a = v[i], b = v[(i + 1) % v.size()];
      p.vertices.push_back(a);
      const long dx = long(b.x - a.x), dy = long(b.y - a.y);
      const long g = std::gcd(std::labs(dx), std::labs(dy));
      for (long k = 1; k < g && std::size_t(k) <= per_edge; ++k) {
        p.vertices.push_back({a.x + double(dx / g * k), a.y + double(dy / g * k)});
      }
    }
    return p;
  }
}

inline Polygon map_polygon(const Polygon& p, double scale, double theta, Vec2 offset) {
  Polygon q;
  for (Vec2 v : p.vertices) q.vertices.push_back(rotate(v * scale, theta) + offset);
  return q;
}

}  // namespace freeway::test
