#pragma once
/// Robust geometric predicates: exact signs for double-precision input.

#include "freeway/core/geometry.hpp"
#include "freeway/core/orient_filter.hpp"

namespace freeway {

/// Sign of the orientation of the triangle (a, b, c), exact for any finite double input:
/// +1 when c lies to the left of the directed line a->b (counter-clockwise turn),
/// -1 when to the right, 0 when the three points are exactly collinear.
/// A fast floating-point filter answers most calls; the rest fall back to exact
/// expansion arithmetic (Shewchuk's two-sum / two-product), never to an epsilon.
/// The filter and the exact stages are orient_filter.hpp's (orient2d_inline() for hot loops).
int orient2d(Vec2 a, Vec2 b, Vec2 c);

/// Approximate value of the doubled signed area of (a, b, c); its sign may be wrong
/// for nearly collinear points: use orient2d() for decisions.
inline double orient2d_value(Vec2 a, Vec2 b, Vec2 c) {
  return cross(b - a, c - a);
}

/// Exact sign of the determinant | a.x-c.x  a.y-c.y ; b.x-c.x b.y-c.y | style dot test:
/// sign of dot(b - a, c - a), exact for any finite double input.
int dot_sign(Vec2 a, Vec2 b, Vec2 c);

/// Exact sign of cross(b - a, d - c) for any finite double input: +1 when direction
/// d - c points to the left of direction b - a, 0 when they are exactly parallel.
/// orient2d(a, b, c) == cross_sign(a, b, a, c).
int cross_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// cross(b - a, d - c) evaluated exactly and then rounded to a nearby double (within a
/// few ulps unless the coordinates' magnitudes span more than ~2^480): its sign always
/// equals cross_sign(a, b, c, d); a non-zero result too small for a double comes back
/// as the smallest subnormal of that sign, one too large as an infinity.
double cross_exact(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

}  // namespace freeway
