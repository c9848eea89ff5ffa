#pragma once
// Scenes built in code for the render tests (no scenario loader, no core algorithms).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <string>

#include "freeway/core/scenario.hpp"
#include "freeway/render/image.hpp"
#include "freeway/render/palette.hpp"

namespace freeway::render::scenes {

inline Polygon poly(std::initializer_list<Vec2> pts) {
  return Polygon{std::vector<Vec2>(pts)};
}
inline Polygon rect(double x0, double y0, double x1, double y1) {
  return poly({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

/// A U opening upwards: outer [x0, x0+6] x [y0, y0+6], notch [x0+2, x0+4] x [y0+2, y0+6].
inline Polygon u_shape(double x0, double y0) {
  return poly({{x0, y0},
               {x0 + 6, y0},
               {x0 + 6, y0 + 6},
               {x0 + 4, y0 + 6},
               {x0 + 4, y0 + 2},
               {x0 + 2, y0 + 2},
               {x0 + 2, y0 + 6},
               {x0, y0 + 6}});
}
inline std::vector<Polygon> u_pieces(double x0, double y0) {
  return {rect(x0, y0, x0 + 2, y0 + 6), rect(x0 + 2, y0, x0 + 4, y0 + 2), rect(x0 + 4, y0, x0 + 6, y0 + 6)};
}

/// World [0,20] x [0,10]: a box [1,3]^2, a U at x 6..12 with its convex pieces, the same
/// U at x 13..19 without pieces (filled from the outline), a 1 x 0.5 robot.
inline Scenario test_scenario() {
  Scenario s;
  s.name = "render-test";
  s.bounds = {{0, 0}, {20, 10}};
  s.obstacles.push_back({"box", rect(1, 1, 3, 3), {rect(1, 1, 3, 3)}});
  s.obstacles.push_back({"u", u_shape(6, 1), u_pieces(6, 1)});
  s.obstacles.push_back({"u-outline", u_shape(13, 1), {}});
  s.robot.polygon = rect(-0.5, -0.25, 0.5, 0.25);
  s.robot.pieces = {s.robot.polygon};
  s.start = {1, 9, 0};
  s.goal = {19, 9, 0};
  return s;
}

/// Largest per-channel difference.
inline int diff(Rgb a, Rgb b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}
inline Rgb rgb(Rgba c) {
  return {c.r, c.g, c.b};
}
/// `top` blended over opaque `bottom` with top's alpha.
inline Rgb over(Rgba top, Rgb bottom) {
  auto mix = [&](int t, int b) { return static_cast<std::uint8_t>(std::lround(b + (t - b) * (top.a / 255.0))); };
  return {mix(top.r, bottom.r), mix(top.g, bottom.g), mix(top.b, bottom.b)};
}

}  // namespace freeway::render::scenes

namespace freeway::render {
inline std::ostream& operator<<(std::ostream& os, Rgb c) {
  return os << "rgb(" << int(c.r) << ", " << int(c.g) << ", " << int(c.b) << ")";
}
}  // namespace freeway::render
