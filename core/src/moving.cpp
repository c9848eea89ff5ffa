#include "freeway/core/moving.hpp"

#include <algorithm>
#include <cmath>

namespace freeway {

std::string_view to_string(Repeat r) {
  switch (r) {
    case Repeat::once:
      return "once";
    case Repeat::loop:
      return "loop";
    case Repeat::ping_pong:
      return "ping-pong";
  }
  return "once";
}

std::optional<Repeat> parse_repeat(std::string_view s) {
  if (s == "once") return Repeat::once;
  if (s == "loop") return Repeat::loop;
  if (s == "ping-pong") return Repeat::ping_pong;
  return std::nullopt;
}

double ObstacleMotion::period() const {
  const double d = duration();
  if (keyframes.size() < 2 || !(d > 0)) return std::numeric_limits<double>::infinity();
  switch (repeat) {
    case Repeat::once:
      return std::numeric_limits<double>::infinity();
    case Repeat::loop:
      return d;
    case Repeat::ping_pong:
      return 2.0 * d;
  }
  return std::numeric_limits<double>::infinity();
}

double ObstacleMotion::local_time(double t) const {
  if (!(t > 0)) return 0.0;
  const double d = duration();
  const double p = period();
  if (!std::isfinite(p)) return std::min(t, d);
  double u = std::fmod(t, p);
  if (repeat == Repeat::ping_pong && u > d) u = p - u;
  return u;
}

namespace {

// The index i of the interval [keyframes[i].t, keyframes[i+1].t] that local time u lies in
// (the last interval for u at the end), for at least two keyframes.
std::size_t interval_of(const std::vector<Keyframe>& k, double u) {
  const auto it = std::upper_bound(k.begin(), k.end(), u, [](double x, const Keyframe& f) { return x < f.t; });
  const std::size_t i = static_cast<std::size_t>(it - k.begin());
  return std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, k.size() - 2);
}

}  // namespace

Displacement ObstacleMotion::at(double t) const {
  if (keyframes.empty()) return {};
  if (keyframes.size() == 1) return {keyframes[0].dx, keyframes[0].dy, keyframes[0].dtheta};
  const double u = local_time(t);
  const std::size_t i = interval_of(keyframes, u);
  const Keyframe& a = keyframes[i];
  const Keyframe& b = keyframes[i + 1];
  if (u >= b.t) return {b.dx, b.dy, b.dtheta};
  const double f = (u - a.t) / (b.t - a.t);
  return {a.dx + f * (b.dx - a.dx), a.dy + f * (b.dy - a.dy), a.dtheta + f * (b.dtheta - a.dtheta)};
}

Displacement ObstacleMotion::rate_at(double t) const {
  if (keyframes.size() < 2) return {};
  const double d = duration();
  const double p = period();
  if (t < 0) t = 0;
  if (!std::isfinite(p) && t >= d) return {};
  double u = std::isfinite(p) ? std::fmod(t, p) : t;
  // A breakpoint k p + x may come back from fmod as x less a rounding error (or as p less
  // one for x = 0): snap it to the keyframe time, so that the rate is the next piece's.
  const double eps = 1e-12 * std::max(1.0, t);
  if (std::isfinite(p) && p - u <= eps) u = 0.0;
  if (std::abs(u - d) <= eps) u = d;
  double sign = 1.0;
  if (repeat == Repeat::ping_pong && u >= d) {
    // Playing backwards: local time p - u decreases; the piece to the right of t is the
    // keyframe interval to the left of p - u.
    u = p - u;
    sign = -1.0;
  }
  for (const Keyframe& k : keyframes)
    if (std::abs(u - k.t) <= eps) u = k.t;
  std::size_t i;
  if (sign > 0) {
    i = interval_of(keyframes, u);
  } else {
    const auto it =
        std::lower_bound(keyframes.begin(), keyframes.end(), u, [](const Keyframe& f, double x) { return f.t < x; });
    const std::size_t j = static_cast<std::size_t>(it - keyframes.begin());
    i = std::clamp<std::size_t>(j == 0 ? 0 : j - 1, 0, keyframes.size() - 2);
  }
  const Keyframe& a = keyframes[i];
  const Keyframe& b = keyframes[i + 1];
  const double dt = b.t - a.t;
  return {sign * (b.dx - a.dx) / dt, sign * (b.dy - a.dy) / dt, sign * (b.dtheta - a.dtheta) / dt};
}

std::vector<double> ObstacleMotion::breakpoints(double t0, double t1) const {
  std::vector<double> out;
  if (keyframes.size() < 2 || !(t1 > t0)) return out;
  const double p = period();
  // Local keyframe times within one period, in world time from the period's start.
  std::vector<double> local;
  for (const Keyframe& k : keyframes) local.push_back(k.t);
  if (repeat == Repeat::ping_pong && std::isfinite(p))
    for (std::size_t i = keyframes.size() - 1; i-- > 0;) local.push_back(p - keyframes[i].t);
  if (!std::isfinite(p)) {
    for (double x : local)
      if (x > t0 && x < t1) out.push_back(x);
    return out;
  }
  const double first = std::floor(std::max(t0, 0.0) / p);
  for (double k = first; k * p < t1; k += 1.0)
    for (double x : local) {
      const double w = k * p + x;
      // k p + p and (k + 1) p + 0 are one instant, whatever the rounding says.
      if (w > t0 && w < t1 && (out.empty() || w > out.back() + 1e-12 * std::max(1.0, w))) out.push_back(w);
    }
  return out;
}

bool ObstacleMotion::is_static() const {
  for (const Keyframe& k : keyframes)
    if (k.dx != keyframes[0].dx || k.dy != keyframes[0].dy || k.dtheta != keyframes[0].dtheta) return false;
  return true;
}

Polygon ObstacleMotion::polygon_at(const Polygon& file_polygon, double t) const {
  const Displacement d = at(t);
  Polygon out = file_polygon;
  if (d.dtheta == 0.0) {
    for (Vec2& v : out.vertices) v += Vec2{d.dx, d.dy};
  } else {
    for (Vec2& v : out.vertices) v = apply(d, v);
  }
  return out;
}

}  // namespace freeway
