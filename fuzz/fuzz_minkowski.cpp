// Convex decomposition and Minkowski sums on arbitrary vertex lists. Any list may go
// through the validation (polygon_problem, normalize); the simple ones are decomposed
// (pieces convex, areas summing up), and pairs of them summed: the sum must hold every
// vertex sum a + b, satisfy Brunn-Minkowski, lie within the sum of the convex hulls, and
// cover the same area as Clipper's Minkowski sum.

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "freeway/core/decomposition.hpp"
#include "freeway/core/polygon.hpp"
#include "freeway/core/predicates.hpp"
#include "freeway/planner/cspace/minkowski.hpp"
#include "freeway/planner/cspace/testing/baselines.hpp"
#include "fuzz_checks.hpp"
#include "fuzz_support.hpp"

namespace {

using namespace freeway;

/// How the coordinates are drawn: small integers (exact sums, many coincidences), the
/// same scaled by 1e-6 or 1e3, small offsets near 1e6, or any double within ±1e6.
struct Scale {
  int mode = 0;
  double unit = 1.0;
  double offset = 0.0;
};

Scale pick_scale(FuzzedDataProvider& in) {
  Scale s;
  s.mode = in.ConsumeIntegralInRange(0, 4);
  if (s.mode == 1) s.unit = 1e-6;
  if (s.mode == 2) s.unit = 1e3;
  if (s.mode == 3) {
    s.unit = 1.0 / 64;
    s.offset = 999000.0;
  }
  return s;
}

double coordinate(FuzzedDataProvider& in, const Scale& s) {
  if (s.mode == 4) return in.ConsumeFloatingPointInRange(-1e6, 1e6);
  return s.offset + s.unit * in.ConsumeIntegralInRange(-12, 12);
}

Polygon vertex_list(FuzzedDataProvider& in, const Scale& s, std::size_t max_vertices) {
  Polygon p;
  const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(1, max_vertices);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = coordinate(in, s);
    const double y = coordinate(in, s);
    p.vertices.push_back({x, y});
  }
  return p;
}

double total_area(const std::vector<Polygon>& rings) {
  double a = 0;
  for (const Polygon& r : rings) a += signed_area(r);
  return a;
}

double extent(const Polygon& p) {
  double r = 0;
  for (const Vec2& v : p.vertices) r = std::max({r, std::abs(v.x), std::abs(v.y)});
  return r;
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double l2 = norm2(d);
  double t = l2 > 0 ? dot(p - a, d) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + d * t);
}

/// Winding number of oriented rings around p (exact), and p's distance to their edges.
int winding(const std::vector<Polygon>& rings, Vec2 p, double& boundary_distance) {
  int w = 0;
  boundary_distance = std::numeric_limits<double>::infinity();
  for (const Polygon& r : rings) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec2 a = r.at_cyclic(i), b = r.at_cyclic(i + 1);
      boundary_distance = std::min(boundary_distance, segment_distance(p, a, b));
      if (a.y <= p.y) {
        if (b.y > p.y && orient2d(a, b, p) > 0) ++w;
      } else if (b.y <= p.y && orient2d(a, b, p) < 0) {
        --w;
      }
    }
  }
  return w;
}

void check_decomposition(const Polygon& simple, const std::string& what) {
  const Polygon p = normalize(simple);
  fuzz::check_pieces(p, convex_decomposition(p), what + " decomposition");
  const std::vector<Polygon> triangles = triangulate(p);
  if (triangles.empty() || triangles.size() > p.size() - 2)
    fuzz::fail(what + ": triangulation has " + std::to_string(triangles.size()) + " triangles for " +
               std::to_string(p.size()) + " vertices");
  double sum = 0;
  for (const Polygon& t : triangles) {
    if (t.size() != 3 || orient2d(t[0], t[1], t[2]) <= 0)
      fuzz::fail(what + ": a triangle that is not counter-clockwise");
    sum += signed_area(t);
  }
  if (std::abs(sum - signed_area(p)) > fuzz::area_tolerance(p, 3 * triangles.size()))
    fuzz::fail(what + ": triangle areas do not sum to the polygon's");
}

std::string text(const Polygon& p) {
  std::string out = "[";
  for (const Vec2& v : p.vertices) out += "[" + fuzz::num(v.x) + ", " + fuzz::num(v.y) + "]";
  return out + "]";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const Scale scale = pick_scale(in);
  const Polygon a = vertex_list(in, scale, 12);
  const Polygon b = vertex_list(in, scale, 8);
  const std::string operands = " for A = " + text(a) + ", B = " + text(b);
  // Validation and normalisation accept any list.
  const std::string problem_a = polygon_problem(a), problem_b = polygon_problem(b);
  (void)normalize(a);
  (void)normalize(b);
  (void)planner::convex_hull(a.vertices);
  if (!problem_a.empty() || !problem_b.empty()) return 0;
  check_decomposition(a, "A");
  check_decomposition(b, "B");

  const std::vector<Polygon> sum = planner::minkowski_sum(a, b);
  const double area_a = area(a), area_b = area(b), area_sum = total_area(sum);
  const Polygon hull_sum =
      planner::minkowski_sum_convex(planner::convex_hull(a.vertices), planner::convex_hull(b.vertices));
  const double r = extent(hull_sum);
  const double tol = 1e-9 * (r * r);
  // Brunn-Minkowski: sqrt|A + B| >= sqrt|A| + sqrt|B|.
  const double bm = std::sqrt(area_a) + std::sqrt(area_b);
  if (area_sum < bm * bm - tol)
    fuzz::fail("sum area " + fuzz::num(area_sum) + " below Brunn-Minkowski bound " + fuzz::num(bm * bm) + operands);
  if (area_sum > signed_area(hull_sum) + tol)
    fuzz::fail("sum area " + fuzz::num(area_sum) + " above that of the hulls' sum " + fuzz::num(signed_area(hull_sum)) +
               operands);
  // Clipper's own Minkowski sum (the benchmarks' baseline) must cover the same area. The
  // reduced convolution is not compared: near-parallel edges can leave a notch open
  // (docs/testing.md).
  const double area_clipper = total_area(planner::minkowski_sum_clipper(a, b));
  if (std::abs(area_clipper - area_sum) > tol)
    fuzz::fail("Clipper's sum area " + fuzz::num(area_clipper) + " differs from " + fuzz::num(area_sum) + operands);
  // Every vertex sum lies in the sum - unless an operand, or a convex piece of one (a
  // spike), is thinner than about 1e-9 of the extent (three vertices collinear in decimal
  // are rarely collinear in binary): the unions work on an integer grid of about 2^-52 of
  // the extent, where such slivers vanish.
  auto thin = [&](const Polygon& p) {
    const Box bb = bounding_box(p);
    return 2 * area(p) / std::max(1e-300, norm(bb.max - bb.min)) < 1e-9 * r;
  };
  auto has_thin_piece = [&](const Polygon& p) {
    if (thin(p)) return true;
    const std::vector<Polygon> pieces = convex_decomposition(normalize(p));
    return std::any_of(pieces.begin(), pieces.end(), thin);
  };
  if (has_thin_piece(a) || has_thin_piece(b)) return 0;
  for (const Vec2& u : a.vertices) {
    for (const Vec2& v : b.vertices) {
      double d = 0;
      if (winding(sum, u + v, d) <= 0 && d > 1e-9 * r)
        fuzz::fail("vertex sum (" + fuzz::num((u + v).x) + ", " + fuzz::num((u + v).y) + ") outside the sum" +
                   operands);
    }
  }
  return 0;
}
