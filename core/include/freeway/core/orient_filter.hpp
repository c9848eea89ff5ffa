#pragma once
/// The orientation predicate's floating-point filter, inline for hot loops, and its exact
/// stages out of line. orient2d() (predicates.hpp) is this filter in front of the exact
/// expansions; orient2d_inline() adds an integer shortcut for grid coordinates; every other
/// filtered orientation test in the project uses the same bound from here.
///
/// The bound. With eps = 2^-53 (half an ulp of 1), the determinant
///   det = fl(fl(l) - fl(r)),  l = fl(a.x - c.x) * fl(b.y - c.y),  r = fl(a.y - c.y) * fl(b.x - c.x)
/// (four rounded differences, two rounded products, one rounded difference) is within
/// (3 eps + 16 eps^2) (|l| + |r|) of the exact determinant, the bound evaluated in floating
/// point included (Shewchuk, "Adaptive precision floating-point arithmetic and fast robust
/// geometric predicates", 1997: ccwerrboundA). The same holds for any expression of that
/// shape: differences taken from another of the three points, a sum l + r instead of the
/// difference (dot products), four points instead of three (cross of two directions).
/// The relative bound does not cover products that underflowed (each off by up to 2^-1075):
/// kOrientUnderflowGuard is added, so such tiny determinants simply take the exact stages.
/// A larger bound (2^-51 has been used) is also correct, only slower: the kernel uses the
/// smallest correct one, and the exact stages decide everything the filter leaves, so the
/// results do not depend on the bound.

#include <cmath>

#include "freeway/core/geometry.hpp"

namespace freeway {

/// Relative error bound of the filter: (3 + 16 eps) eps, eps = 2^-53.
inline constexpr double kOrientErrorBound = (3.0 + 16.0 * 0x1p-53) * 0x1p-53;
/// Absolute term added to the bound: covers underflowed products (see above).
inline constexpr double kOrientUnderflowGuard = 0x1p-1000;

/// The filter on det = l - r, where l and r are the rounded products of rounded coordinate
/// differences as above: +1 or -1 when that is certainly the sign of the exact determinant,
/// 0 when the filter cannot tell (the determinant may be 0 or of either sign).
/// Also false-safe for non-finite input (returns 0: NaN and infinite bounds compare false).
[[gnu::always_inline]] inline int orient_filter(double l, double r) {
  const double det = l - r;
  const double bound = kOrientErrorBound * (std::fabs(l) + std::fabs(r)) + kOrientUnderflowGuard;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return 0;
}

/// orient2d's stages after the filter, out of line (rarely reached off grid maps): the
/// exact sign of the orientation of (a, b, c). `det` is the filter's rounded determinant
/// (a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x): for integer coordinates of
/// magnitude at most 2^25 (grid worlds, MovingAI maps) it is exact and decides at once;
/// otherwise exact expansion arithmetic decides. 0 for non-finite input.
[[gnu::noinline]] int orient2d_exact(Vec2 a, Vec2 b, Vec2 c, double det);

/// orient2d(a, b, c), inline: the same exact sign (+1 counter-clockwise, -1 clockwise,
/// 0 collinear) with the filter and the axis-parallel collinear case (a zero factor in
/// both products: both are exactly 0) in line, the rest in orient2d_exact().
[[gnu::always_inline]] inline int orient2d_inline(Vec2 a, Vec2 b, Vec2 c) {
  const double ux = a.x - c.x, vy = b.y - c.y, uy = a.y - c.y, vx = b.x - c.x;
  const double l = ux * vy;
  const double r = uy * vx;
  if (const int s = orient_filter(l, r); s != 0) return s;
  if ((ux == 0 || vy == 0) && (uy == 0 || vx == 0)) return 0;
  return orient2d_exact(a, b, c, l - r);
}

}  // namespace freeway
