#include "outlines.hpp"

#include <bit>
#include <clipper.hpp>
#include <cmath>

namespace freeway::render::detail {
namespace {

constexpr double kScale = 1e6;  // Clipper's integer units per metre

}  // namespace

std::vector<std::vector<Vec2>> obstacle_outlines(const Scenario& s) {
  ClipperLib::Paths in;
  in.reserve(s.obstacles.size());
  for (const Obstacle& ob : s.obstacles) {
    if (ob.polygon.size() < 3 || ob.moves()) continue;  // moving ones are drawn per frame
    ClipperLib::Path p;
    p.reserve(ob.polygon.size());
    for (Vec2 v : ob.polygon.vertices) {
      p.push_back({ClipperLib::cInt(std::llround(v.x * kScale)), ClipperLib::cInt(std::llround(v.y * kScale))});
    }
    in.push_back(std::move(p));
  }
  std::vector<std::vector<Vec2>> out;
  if (in.empty()) return out;
  // Clipper 6 leaves some rings that share an edge unmerged after one union of many
  // touching rectangles (the rows of a map); a further union of its output merges them.
  // Repeat while that changes the ring count (twice is enough for the bundled maps).
  ClipperLib::Paths merged = std::move(in);
  for (std::size_t pass = 0, before = merged.size() + 1; pass < 4 && merged.size() < before; ++pass) {
    before = merged.size();
    ClipperLib::Clipper c;
    c.AddPaths(merged, ClipperLib::ptSubject, true);
    ClipperLib::Paths next;
    c.Execute(ClipperLib::ctUnion, next, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    merged = std::move(next);
  }
  out.reserve(merged.size());
  for (const ClipperLib::Path& p : merged) {
    std::vector<Vec2> ring;
    ring.reserve(p.size());
    for (const ClipperLib::IntPoint& q : p) ring.push_back({double(q.X) / kScale, double(q.Y) / kScale});
    out.push_back(std::move(ring));
  }
  return out;
}

std::uint64_t obstacles_fingerprint(const Scenario& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the vertex bits
  auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 1099511628211ull;
  };
  mix(s.obstacles.size());
  for (const Obstacle& ob : s.obstacles) {
    mix(ob.polygon.size());
    for (Vec2 v : ob.polygon.vertices) {
      mix(std::bit_cast<std::uint64_t>(v.x));
      mix(std::bit_cast<std::uint64_t>(v.y));
    }
  }
  return h;
}

}  // namespace freeway::render::detail
