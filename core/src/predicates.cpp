#include "freeway/core/predicates.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace freeway {
namespace {

/// One term s * u * v of a sum of products.
struct Term {
  double u;
  double v;
  bool negative;
};

/// s + e == a + b exactly, with s = fl(a + b) (Knuth's branch-free two-sum).
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

/// p + e == a * b exactly, with p = fl(a * b), provided no overflow and the product
/// is far enough from the underflow range (callers check safe_factor() or scale).
inline void two_product(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

/// d + e == a - b exactly, with d = fl(a - b).
inline void two_diff(double a, double b, double& d, double& e) {
  d = a - b;
  const double bv = a - d;
  const double av = d + bv;
  e = (a - av) + (bv - b);
}

/// True when |x| is zero or within [2^-480, 2^480]: products of two such numbers, and
/// their rounding errors, are exactly representable (no overflow, no underflow).
inline bool safe_factor(double x) {
  const double m = std::fabs(x);
  return m == 0.0 || (m >= 0x1p-480 && m <= 0x1p+480);
}

/// Adds b to the expansion e[0..n) (non-overlapping components in increasing order of
/// magnitude) in place, dropping zero components; returns the new length.
/// Shewchuk's GROW-EXPANSION with zero elimination.
int grow_expansion(double* e, int n, double b) {
  double q = b;
  int h = 0;
  for (int i = 0; i < n; ++i) {
    double sum, err;
    two_sum(q, e[i], sum, err);
    q = sum;
    if (err != 0.0) e[h++] = err;
  }
  if (q != 0.0 || h == 0) e[h++] = q;
  return h;
}

inline int sign_of(double x) {
  return (x > 0.0) - (x < 0.0);
}

/// Exact sign of a sum of terms whose factors span a huge exponent range: every factor
/// is an integer times a power of two, so each product is a 106-bit integer times a
/// power of two; the positive and negative parts are summed as wide fixed-point
/// integers and compared.
int wide_sign(const Term* terms, int count) {
  // A factor is m * 2^e with a 53-bit integer m and e in [-1126, 971], so a product is a
  // 106-bit integer times 2^e with e in [-2252, 1942]: offsetting by 2252 makes every
  // product a non-negative integer below 2^4300.
  constexpr int kOffset = 2252;
  constexpr int kWords = 68;  // 4352 bits: room for the largest product plus carries
  using Wide = std::array<std::uint64_t, kWords>;
  Wide pos{}, neg{};
  auto add_shifted = [](Wide& acc, std::uint64_t lo, std::uint64_t hi, int shift) {
    const int word = shift / 64;
    const int bit = shift % 64;
    std::uint64_t parts[3];
    if (bit == 0) {
      parts[0] = lo;
      parts[1] = hi;
      parts[2] = 0;
    } else {
      parts[0] = lo << bit;
      parts[1] = (lo >> (64 - bit)) | (hi << bit);
      parts[2] = hi >> (64 - bit);
    }
    std::uint64_t carry = 0;
    for (int i = word; i < kWords; ++i) {
      const std::uint64_t add = (i - word < 3) ? parts[i - word] : 0;
      if (add == 0 && carry == 0 && i - word >= 3) break;
      const std::uint64_t s1 = acc[i] + add;
      const std::uint64_t c1 = s1 < add;
      const std::uint64_t s2 = s1 + carry;
      const std::uint64_t c2 = s2 < carry;
      acc[i] = s2;
      carry = c1 + c2;
    }
  };
  for (int k = 0; k < count; ++k) {
    const Term& t = terms[k];
    if (t.u == 0.0 || t.v == 0.0) continue;
    int eu, ev;
    const double fu = std::frexp(std::fabs(t.u), &eu);
    const double fv = std::frexp(std::fabs(t.v), &ev);
    const auto mu = static_cast<std::uint64_t>(std::ldexp(fu, 53));
    const auto mv = static_cast<std::uint64_t>(std::ldexp(fv, 53));
    __extension__ using U128 = unsigned __int128;
    const U128 m = static_cast<U128>(mu) * mv;
    const int shift = (eu - 53) + (ev - 53) + kOffset;
    const bool negative = t.negative != ((t.u < 0.0) != (t.v < 0.0));
    add_shifted(negative ? neg : pos, static_cast<std::uint64_t>(m), static_cast<std::uint64_t>(m >> 64), shift);
  }
  for (int i = kWords - 1; i >= 0; --i) {
    if (pos[i] != neg[i]) return pos[i] > neg[i] ? 1 : -1;
  }
  return 0;
}

/// Sums the exact products of terms[0..count), each factor scaled by 2^-scale_exp,
/// into the expansion h (at most 2 * count components); returns its length.
int expand_products(const Term* terms, int count, int scale_exp, double* h) {
  int n = 0;
  for (int k = 0; k < count; ++k) {
    double p, e;
    if (scale_exp == 0) {
      two_product(terms[k].u, terms[k].v, p, e);
    } else {
      two_product(std::ldexp(terms[k].u, -scale_exp), std::ldexp(terms[k].v, -scale_exp), p, e);
    }
    if (terms[k].negative) {
      p = -p;
      e = -e;
    }
    n = grow_expansion(h, n, e);
    n = grow_expansion(h, n, p);
  }
  return n;
}

/// Exact evaluation of sum_k (+-) u_k * v_k for finite factors (count <= 8).
/// Returns the sign; when `estimate` is non-null also stores the sum rounded to a
/// nearby double (relative error a few ulps), clamped so that its sign stays exact:
/// an underflowing non-zero result becomes the smallest subnormal of that sign, an
/// overflowing one becomes an infinity.
int exact_sum_of_products(const Term* terms, int count, double* estimate) {
  double h[16];
  // Common case: all factors in the safe range, the products are exact as they are.
  // The components of the expansion are non-overlapping and increasing in magnitude,
  // so the largest one carries the sign of the whole sum.
  bool safe = true;
  for (int k = 0; k < count && safe; ++k) safe = safe_factor(terms[k].u) && safe_factor(terms[k].v);
  if (safe && estimate == nullptr) return sign_of(h[expand_products(terms, count, 0, h) - 1]);

  // Otherwise scale all factors by a common power of two so that the largest is below
  // 1: the sign is unchanged (every product is scaled by the same positive factor) and
  // no product overflows. When the factors' exponents span at most 480 binades, no
  // product or product error term underflows either, so two-product stays exact.
  int max_exp = INT32_MIN, min_exp = INT32_MAX;
  for (int k = 0; k < count; ++k) {
    for (double f : {terms[k].u, terms[k].v}) {
      if (f == 0.0) continue;
      int e;
      std::frexp(f, &e);
      if (e > max_exp) max_exp = e;
      if (e < min_exp) min_exp = e;
    }
  }
  if (max_exp == INT32_MIN) {
    if (estimate) *estimate = 0.0;
    return 0;
  }
  if (max_exp - min_exp <= 480) {
    const int n = expand_products(terms, count, max_exp, h);
    const int s = sign_of(h[n - 1]);
    if (estimate) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += h[i];
      if (sign_of(sum) != s) sum = h[n - 1];
      double value = std::ldexp(sum, 2 * max_exp);
      if (value == 0.0 && s != 0) value = s * 0x1p-1074;
      *estimate = value;
    }
    return s;
  }
  const int s = wide_sign(terms, count);
  if (estimate) {
    // Only reached for wildly mixed magnitudes: a long-double sum is the estimate,
    // with the exact sign imposed.
    long double sum = 0.0L;
    for (int k = 0; k < count; ++k) {
      const long double t = static_cast<long double>(terms[k].u) * terms[k].v;
      sum += terms[k].negative ? -t : t;
    }
    double value = static_cast<double>(sum);
    if (sign_of(value) != s) value = s * 0x1p-1074;
    *estimate = value;
  }
  return s;
}

inline bool finite(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// An integer of magnitude at most 2^25: differences of two such numbers and products of
/// two differences are exact in double precision, and so is the difference of two such
/// products (below 2^53).
inline bool small_integer(double v) {
  // Adding and removing 1.5 * 2^52 rounds a number below 2^51 to an integer.
  return std::fabs(v) <= 0x1p25 && (v + 0x1.8p52) - 0x1.8p52 == v;
}
inline bool small_integer(Vec2 p) {
  return small_integer(p.x) && small_integer(p.y);
}

/// Exact cross(b - a, d - c) expanded into its eight coordinate products.
int exact_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double* estimate) {
  // (bx - ax)(dy - cy) - (by - ay)(dx - cx)
  const Term t[8] = {{b.x, d.y, false}, {b.x, c.y, true},  {a.x, d.y, true},  {a.x, c.y, false},
                     {b.y, d.x, true},  {b.y, c.x, false}, {a.y, d.x, false}, {a.y, c.x, true}};
  return exact_sum_of_products(t, 8, estimate);
}

/// Exact sign of u1 * v1 - u2 * v2 where every factor is the difference of two
/// coordinates, when those differences happen to be exact (common for collinear or
/// grid-aligned input): then two two-products decide. Returns 2 when not applicable.
int exact_difference_products(double u1a, double u1b, double v1a, double v1b, double u2a, double u2b, double v2a,
                              double v2b) {
  double u1, v1, u2, v2, t;
  two_diff(u1a, u1b, u1, t);
  if (t != 0.0) return 2;
  two_diff(v1a, v1b, v1, t);
  if (t != 0.0) return 2;
  two_diff(u2a, u2b, u2, t);
  if (t != 0.0) return 2;
  two_diff(v2a, v2b, v2, t);
  if (t != 0.0) return 2;
  if (!safe_factor(u1) || !safe_factor(v1) || !safe_factor(u2) || !safe_factor(v2)) return 2;
  double p1, e1, p2, e2;
  two_product(u1, v1, p1, e1);
  two_product(u2, v2, p2, e2);
  double h[4];
  int n = 0;
  n = grow_expansion(h, n, e1);
  n = grow_expansion(h, n, p1);
  n = grow_expansion(h, n, -e2);
  n = grow_expansion(h, n, -p2);
  return sign_of(h[n - 1]);
}

}  // namespace

namespace {

/// orient2d's exact stages without the integer shortcut: exact differences and
/// two-products when they apply, else the expansion.
int orient2d_expansions(Vec2 a, Vec2 b, Vec2 c) {
  if (!finite(a) || !finite(b) || !finite(c)) return 0;
  if (const int s = exact_difference_products(a.x, c.x, b.y, c.y, a.y, c.y, b.x, c.x); s != 2) return s;
  // (bx - ax)(cy - ay) - (by - ay)(cx - ax), expanded; the ax*ay terms cancel.
  const Term t[6] = {{b.x, c.y, false}, {b.x, a.y, true},  {a.x, c.y, true},
                     {b.y, c.x, true},  {b.y, a.x, false}, {a.y, c.x, false}};
  return exact_sum_of_products(t, 6, nullptr);
}

}  // namespace

int orient2d_exact(Vec2 a, Vec2 b, Vec2 c, double det) {
  // Grid coordinates, whose many collinear triples defeat the filter: det is exact.
  if (small_integer(a) && small_integer(b) && small_integer(c)) return sign_of(det);
  return orient2d_expansions(a, b, c);
}

int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  // The filter, then straight to the exact stages: the out-of-line callers (hulls,
  // decompositions, Minkowski sums) meet mostly non-integer collinear triples, for which
  // orient2d_inline's integer shortcut would only add work.
  const double l = (a.x - c.x) * (b.y - c.y);
  const double r = (a.y - c.y) * (b.x - c.x);
  if (const int s = orient_filter(l, r); s != 0) return s;
  return orient2d_expansions(a, b, c);
}

int dot_sign(Vec2 a, Vec2 b, Vec2 c) {
  // dot(b - a, c - a) has the structure of orient2d's determinant with one sign
  // flipped, so the same filter bound holds.
  const double left = (b.x - a.x) * (c.x - a.x);
  const double right = (b.y - a.y) * (c.y - a.y);
  // left + right == left - (-right), bit for bit.
  if (const int s = orient_filter(left, -right); s != 0) return s;
  if (!finite(a) || !finite(b) || !finite(c)) return 0;
  // (bx - ax)(cx - ax) - (by - ay)(ay - cy)
  if (const int s = exact_difference_products(b.x, a.x, c.x, a.x, b.y, a.y, a.y, c.y); s != 2) return s;
  // bx cx - bx ax - ax cx + ax^2 + by cy - by ay - ay cy + ay^2
  const Term t[8] = {{b.x, c.x, false}, {b.x, a.x, true}, {a.x, c.x, true}, {a.x, a.x, false},
                     {b.y, c.y, false}, {b.y, a.y, true}, {a.y, c.y, true}, {a.y, a.y, false}};
  return exact_sum_of_products(t, 8, nullptr);
}

int cross_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  // Four rounded differences and two products: the same error analysis as orient2d.
  const double left = (b.x - a.x) * (d.y - c.y);
  const double right = (b.y - a.y) * (d.x - c.x);
  if (const int s = orient_filter(left, right); s != 0) return s;
  if (!finite(a) || !finite(b) || !finite(c) || !finite(d)) return 0;
  if (const int s = exact_difference_products(b.x, a.x, d.y, c.y, b.y, a.y, d.x, c.x); s != 2) return s;
  return exact_cross(a, b, c, d, nullptr);
}

double cross_exact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (!finite(a) || !finite(b) || !finite(c) || !finite(d)) return cross(b - a, d - c);
  double value = 0.0;
  exact_cross(a, b, c, d, &value);
  return value;
}

}  // namespace freeway
