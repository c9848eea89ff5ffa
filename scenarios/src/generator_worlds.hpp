#pragma once
// What the seeded world generators (generator_worlds.cpp) share with generate()
// (generators.cpp): the random numbers, the scenario being built, the rounding of
// coordinates, and the generators themselves.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "freeway/scenarios/generators.hpp"

namespace freeway::scenarios::gen {

inline constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------
// Random numbers

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [0, n), n >= 1, without modulo bias.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
    const std::uint64_t limit = max - max % n;
    std::uint64_t x = engine_();
    while (x >= limit) x = engine_();
    return x % n;
  }
  /// Uniform integer in [lo, hi].
  int between(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo + 1))); }
  bool chance(double p) { return uniform() < p; }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------------
// The scenario being built and its coordinates

/// Rounds to a micrometre, so that files stay readable; the loader normalises after.
inline double tidy(double v) {
  return std::round(v * 1e6) / 1e6;
}

inline Polygon tidy(const Polygon& p) {
  Polygon out;
  for (const Vec2& v : p.vertices) out.vertices.push_back({tidy(v.x), tidy(v.y)});
  return out;
}

inline Pose tidy(const Pose& p) {
  return Pose{tidy(p.x), tidy(p.y), tidy(p.theta)};
}

/// A rectangle clipped to [0, W] x [0, H]; none when nothing is left.
inline std::optional<Polygon> clipped_rect(double x0, double y0, double x1, double y1, double W, double H) {
  x0 = std::max(x0, 0.0);
  y0 = std::max(y0, 0.0);
  x1 = std::min(x1, W);
  y1 = std::min(y1, H);
  if (!(x1 - x0 > 1e-6) || !(y1 - y0 > 1e-6)) return std::nullopt;
  return rectangle(x0, y0, x1 - x0, y1 - y0);
}

/// A keyframe with its numbers rounded like coordinates.
inline Keyframe tidy(const Keyframe& k) {
  return Keyframe{tidy(k.t), tidy(k.dx), tidy(k.dy), tidy(k.dtheta)};
}

struct Builder {
  Scenario s;
  void add(const std::string& prefix, const Polygon& p) {
    s.obstacles.push_back(Obstacle{prefix + "-" + std::to_string(s.obstacles.size()), tidy(p), {}});
  }
  /// A moving obstacle: keyframes (times at least 1 ms apart, so they stay increasing once
  /// rounded) and repeat; the pivot is the polygon's area centroid.
  void add_moving(const std::string& prefix, const Polygon& p, const std::vector<Keyframe>& keyframes, Repeat repeat) {
    add(prefix, p);
    ObstacleMotion m;
    for (const Keyframe& k : keyframes) m.keyframes.push_back(tidy(k));
    m.repeat = repeat;
    m.pivot = centroid(s.obstacles.back().polygon);
    s.obstacles.back().motion = std::move(m);
  }
};

/// A numeric or string parameter's value: the one given, else the declared default.
double num(const ParamMap& p, const GeneratorInfo& info, const std::string& name);
std::string str(const ParamMap& p, const GeneratorInfo& info, const std::string& name);

// ---------------------------------------------------------------------------------------
// The generators: each fills b.s (obstacles, bounds, start, goal) from its parameters.

void make_field(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng);
void make_rooms(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng);
void make_maze(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng);
void make_corridor(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng);
void make_bugtrap(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng);
void make_movingai(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng, const std::string& base_dir);
void make_traffic(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng);
void make_doors(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng);

}  // namespace freeway::scenarios::gen
