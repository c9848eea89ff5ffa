// Seeded scenario generators and the scenario -> JSON writer.
//
// Every random number comes from one std::mt19937_64 per scenario, seeded with a hash
// of the generator, its parameters and the instance seed. Raw 64-bit draws are mapped
// to doubles and bounded integers here (not by the standard distributions, whose
// algorithms the standard leaves to the library), so a scenario is the same everywhere.

#include "freeway/scenarios/generators.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"

namespace freeway::scenarios {

using json = nlohmann::json;

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i) {
    out[static_cast<std::size_t>(i)] = digits[v & 0xf];
    v >>= 4;
  }
  return out;
}

namespace {

constexpr double kPi = std::numbers::pi;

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
// Parameter declarations

using K = GeneratorParam::Kind;

GeneratorParam number(std::string name, double def, double min, double max, std::string help) {
  return GeneratorParam{std::move(name), K::number, ParamValue{def}, std::move(help), {}, min, max, false};
}
GeneratorParam integer(std::string name, int def, int min, int max, std::string help) {
  return GeneratorParam{std::move(name),          K::integer, ParamValue{static_cast<double>(def)},
                        std::move(help),          {},         static_cast<double>(min),
                        static_cast<double>(max), false};
}

std::vector<GeneratorParam> with_robot(std::vector<GeneratorParam> params) {
  params.push_back(GeneratorParam{"robot",
                                  K::choice,
                                  ParamValue{std::string("octagon")},
                                  "robot shape: octagon (disk-like), triangle, rectangle (of aspect `aspect`) or L",
                                  {"octagon", "triangle", "rectangle", "L"}});
  params.push_back(number("robot_size", 0.3, 0.01, 100, "robot circumradius (half-diagonal), metres"));
  params.push_back(number("aspect", 2.0, 1.0, 20.0, "rectangle: length / width; L: side / arm width"));
  return params;
}

std::vector<GeneratorInfo> make_generators() {
  std::vector<GeneratorInfo> g;
  g.push_back(
      {"field",
       "random convex and star-shaped polygons, not overlapping, with start (left) and goal (right) kept clear",
       with_robot({
           number("width", 20, 2, 1e4, "world width, metres"),
           number("height", 10, 2, 1e4, "world height, metres"),
           integer("obstacles", 20, 0, 10000, "largest number of obstacles"),
           number("size_min", 0.4, 0.01, 1e3, "smallest obstacle circumradius, metres"),
           number("size_max", 1.2, 0.01, 1e3, "largest obstacle circumradius, metres"),
           number("nonconvex", 0.3, 0, 1, "fraction of star-shaped (non-convex) obstacles"),
           number("density", 0.2, 0, 0.7, "stop once obstacles cover this fraction of the world (0: no target)"),
           number("gap", 0.1, 0, 1e3, "smallest distance between the obstacles' circumcircles, metres"),
           integer("vertices", 6, 3, 8, "most vertices of a convex obstacle"),
       })});
  g.push_back({"rooms", "a grid of rooms; walls with doors along a random spanning tree of the rooms, plus extra doors",
               with_robot({
                   integer("rooms_x", 3, 1, 20, "rooms along x"),
                   integer("rooms_y", 2, 1, 20, "rooms along y"),
                   number("room_size", 4, 1, 100, "side of a room, metres"),
                   number("wall", 0.2, 0.01, 1, "wall thickness, metres"),
                   number("door", 1.0, 0.1, 10, "door width, metres"),
                   number("extra_doors", 0.25, 0, 1, "probability of a door in a wall off the spanning tree"),
               })});
  g.push_back({"maze", "a perfect maze (randomised depth-first search on a cell grid), walls as rectangles",
               with_robot({
                   integer("cols", 6, 1, 100, "cells along x"),
                   integer("rows", 4, 1, 100, "cells along y"),
                   number("cell", 1.5, 0.5, 100, "cell side, metres"),
                   number("wall", 0.15, 0.01, 1, "wall thickness, metres"),
               })});
  g.push_back({"corridor", "a corridor closed by two jaws except for a passage of width `width` at a random height",
               with_robot({
                   number("width", 0.8, 0.01, 100, "passage width, metres"),
                   number("length", 20, 2, 1e4, "corridor length, metres"),
                   number("height", 6, 1, 1e4, "corridor height, metres"),
                   number("jaw", 1.0, 0.05, 100, "jaw thickness along the corridor, metres"),
               })});
  g.push_back({"bugtrap", "a C-shaped cup around the start, open away from the goal, randomly placed and turned",
               with_robot({
                   number("size", 4, 0.5, 100, "outer side of the cup, metres"),
                   number("opening", 1.0, 0.05, 100, "width of the cup's mouth, metres"),
                   number("wall", 0.3, 0.01, 10, "wall thickness, metres"),
                   number("width", 16, 2, 1e4, "world width, metres"),
                   number("height", 10, 2, 1e4, "world height, metres"),
                   number("rotation", 0.35, 0, 3.2, "largest random turn of the cup, radians"),
               })});
  GeneratorParam map{"map", K::path, ParamValue{std::string()}, "MovingAI .map file, relative to the sweep file", {}, 0,
                     0,     true};
  g.push_back({"movingai", "a MovingAI grid map (blocked cells as rectangles) with a random start/goal pair",
               with_robot({
                   map,
                   number("cell", 1.0, 0.01, 100, "side of one grid cell, metres"),
                   number("min_distance", 0.25, 0, 1, "least start-goal distance, as a fraction of the map's diagonal"),
               })});
  return g;
}

std::string format_value(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string in_quotes(const std::string& s) {
  return json(s).dump();
}

double num(const ParamMap& p, const GeneratorInfo& info, const std::string& name) {
  if (auto it = p.find(name); it != p.end()) {
    if (const double* d = std::get_if<double>(&it->second)) return *d;
  }
  for (const auto& spec : info.params) {
    if (spec.name == name) return std::get<double>(spec.default_value);
  }
  throw std::logic_error("undeclared generator parameter " + name);
}

std::string str(const ParamMap& p, const GeneratorInfo& info, const std::string& name) {
  if (auto it = p.find(name); it != p.end()) {
    if (const std::string* s = std::get_if<std::string>(&it->second)) return *s;
  }
  for (const auto& spec : info.params) {
    if (spec.name == name) return std::get<std::string>(spec.default_value);
  }
  throw std::logic_error("undeclared generator parameter " + name);
}

// ---------------------------------------------------------------------------------------
// Geometry helpers

/// Rounds to a micrometre, so that files stay readable; the loader normalises after.
double tidy(double v) {
  return std::round(v * 1e6) / 1e6;
}

Polygon tidy(const Polygon& p) {
  Polygon out;
  for (const Vec2& v : p.vertices) out.vertices.push_back({tidy(v.x), tidy(v.y)});
  return out;
}

Pose tidy(const Pose& p) {
  return Pose{tidy(p.x), tidy(p.y), tidy(p.theta)};
}

/// A rectangle clipped to [0, W] x [0, H]; none when nothing is left.
std::optional<Polygon> clipped_rect(double x0, double y0, double x1, double y1, double W, double H) {
  x0 = std::max(x0, 0.0);
  y0 = std::max(y0, 0.0);
  x1 = std::min(x1, W);
  y1 = std::min(y1, H);
  if (!(x1 - x0 > 1e-6) || !(y1 - y0 > 1e-6)) return std::nullopt;
  return rectangle(x0, y0, x1 - x0, y1 - y0);
}

struct Builder {
  Scenario s;
  void add(const std::string& prefix, const Polygon& p) {
    s.obstacles.push_back(Obstacle{prefix + "-" + std::to_string(s.obstacles.size()), tidy(p), {}});
  }
};

// ---------------------------------------------------------------------------------------
// The generators

void make_field(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng) {
  const double W = num(p, info, "width"), H = num(p, info, "height");
  const int count = static_cast<int>(num(p, info, "obstacles"));
  const double rmin = num(p, info, "size_min"), rmax = num(p, info, "size_max");
  const double nonconvex = num(p, info, "nonconvex"), density = num(p, info, "density");
  const double gap = num(p, info, "gap");
  const int max_vertices = static_cast<int>(num(p, info, "vertices"));
  const double robot_r = b.s.robot.radius();

  b.s.bounds = Box{{0, 0}, {W, H}};
  const double clear = std::min({robot_r + 0.25, W / 4, H / 2});
  b.s.start = Pose{clear, rng.uniform(clear, H - clear), 0};
  b.s.goal = Pose{W - clear, rng.uniform(clear, H - clear), 0};
  const double keep_out = robot_r + std::max(gap, 0.1);

  struct Disk {
    Vec2 c;
    double r;
  };
  std::vector<Disk> placed;
  double covered = 0;
  const long attempts = 200L * count + 1000;
  for (long a = 0; a < attempts && static_cast<int>(placed.size()) < count; ++a) {
    if (density > 0 && covered >= density * W * H) break;
    const double R = rng.uniform(rmin, rmax);
    if (2 * R >= W || 2 * R >= H) continue;
    const Vec2 c{rng.uniform(R, W - R), rng.uniform(R, H - R)};
    bool ok = distance(c, b.s.start.position()) >= R + keep_out && distance(c, b.s.goal.position()) >= R + keep_out;
    for (const Disk& d : placed) {
      if (!ok) break;
      ok = distance(c, d.c) >= R + d.r + gap;
    }
    if (!ok) continue;
    Polygon poly;
    if (rng.chance(nonconvex)) {
      // Star-shaped about c with strictly increasing angles: always simple.
      const int k = 2 * rng.between(3, 5);
      const double step = 2 * kPi / k, phase = rng.uniform(0, 2 * kPi);
      for (int i = 0; i < k; ++i) {
        const double t = phase + step * (i + rng.uniform(-0.25, 0.25));
        const double r = i % 2 == 0 ? R * rng.uniform(0.8, 1.0) : R * rng.uniform(0.3, 0.6);
        poly.vertices.push_back(c + Vec2{r * std::cos(t), r * std::sin(t)});
      }
    } else {
      // Points on an ellipse in angular order: always convex.
      const int k = rng.between(3, max_vertices);
      const double step = 2 * kPi / k, phase = rng.uniform(0, 2 * kPi);
      const double ry = R * rng.uniform(0.5, 1.0), turn = rng.uniform(0, kPi);
      for (int i = 0; i < k; ++i) {
        const double t = phase + step * (i + rng.uniform(-0.3, 0.3));
        poly.vertices.push_back(c + rotate(Vec2{R * std::cos(t), ry * std::sin(t)}, turn));
      }
    }
    placed.push_back({c, R});
    covered += area(poly);
    b.add("field", poly);
  }
}

/// Randomised depth-first search over a cols x rows grid; returns the tree's edges as
/// pairs of cell indices (y * cols + x).
std::vector<std::pair<int, int>> spanning_tree(int cols, int rows, Rng& rng) {
  std::vector<std::pair<int, int>> edges;
  std::vector<char> seen(static_cast<std::size_t>(cols * rows), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    const int x = c % cols, y = c / cols;
    std::vector<int> next;
    if (x > 0 && !seen[static_cast<std::size_t>(c - 1)]) next.push_back(c - 1);
    if (x + 1 < cols && !seen[static_cast<std::size_t>(c + 1)]) next.push_back(c + 1);
    if (y > 0 && !seen[static_cast<std::size_t>(c - cols)]) next.push_back(c - cols);
    if (y + 1 < rows && !seen[static_cast<std::size_t>(c + cols)]) next.push_back(c + cols);
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    const int n = next[rng.below(next.size())];
    seen[static_cast<std::size_t>(n)] = 1;
    edges.emplace_back(std::min(c, n), std::max(c, n));
    stack.push_back(n);
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

bool has_edge(const std::vector<std::pair<int, int>>& edges, int a, int b) {
  return std::binary_search(edges.begin(), edges.end(), std::make_pair(std::min(a, b), std::max(a, b)));
}

void make_rooms(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng) {
  const int rx = static_cast<int>(num(p, info, "rooms_x")), ry = static_cast<int>(num(p, info, "rooms_y"));
  const double S = num(p, info, "room_size"), w = num(p, info, "wall"), d = num(p, info, "door");
  const double extra = num(p, info, "extra_doors");
  const double W = rx * S, H = ry * S;
  b.s.bounds = Box{{0, 0}, {W, H}};
  const auto tree = spanning_tree(rx, ry, rng);
  const double lo_door = w / 2 + d / 2 + 0.1, hi_door = S - w / 2 - d / 2 - 0.1;

  // One wall between two rooms: along `along` from a to a + S, at `at` across; vertical
  // walls have x = at.
  auto wall = [&](bool vertical, double at, double a, bool door) {
    auto add = [&](double from, double to) {
      const auto r = vertical ? clipped_rect(at - w / 2, from, at + w / 2, to, W, H)
                              : clipped_rect(from, at - w / 2, to, at + w / 2, W, H);
      if (r) b.add("wall", *r);
    };
    const double from = a - w / 2, to = a + S + w / 2;
    if (!door) {
      add(from, to);
      return;
    }
    const double c = a + rng.uniform(lo_door, hi_door);
    add(from, c - d / 2);
    add(c + d / 2, to);
  };
  for (int j = 0; j < ry; ++j) {
    for (int i = 1; i < rx; ++i) {
      const int a = j * rx + i - 1, c = j * rx + i;
      const bool door = has_edge(tree, a, c) || rng.chance(extra);
      wall(true, i * S, j * S, door);
    }
  }
  for (int j = 1; j < ry; ++j) {
    for (int i = 0; i < rx; ++i) {
      const int a = (j - 1) * rx + i, c = j * rx + i;
      const bool door = has_edge(tree, a, c) || rng.chance(extra);
      wall(false, j * S, i * S, door);
    }
  }
  const double robot_r = b.s.robot.radius();
  const double room_free = std::max(0.0, S / 2 - w / 2 - robot_r - 0.1);
  auto spot = [&](int i, int j, double side) {
    // side < 0: the left half of the room, > 0: the right half (one room only).
    double x = (i + 0.5) * S, y = (j + 0.5) * S;
    if (side != 0) x += side * room_free * 0.5;
    x += rng.uniform(-0.3, 0.3) * room_free;
    y += rng.uniform(-0.6, 0.6) * room_free;
    return Pose{x, y, 0};
  };
  const bool one_room = rx == 1 && ry == 1;
  b.s.start = spot(0, 0, one_room ? -1.0 : 0.0);
  b.s.goal = spot(rx - 1, ry - 1, one_room ? 1.0 : 0.0);
}

void make_maze(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng) {
  const int cols = static_cast<int>(num(p, info, "cols")), rows = static_cast<int>(num(p, info, "rows"));
  const double C = num(p, info, "cell"), w = num(p, info, "wall");
  const double W = cols * C, H = rows * C;
  b.s.bounds = Box{{0, 0}, {W, H}};
  const auto tree = spanning_tree(cols, rows, rng);
  // Horizontal walls on the line y = (j + 1) C, runs merged along x.
  for (int j = 0; j + 1 < rows; ++j) {
    int run = -1;
    for (int i = 0; i <= cols; ++i) {
      const bool wall = i < cols && !has_edge(tree, j * cols + i, (j + 1) * cols + i);
      if (wall && run < 0) run = i;
      if (!wall && run >= 0) {
        const double y = (j + 1) * C;
        if (auto r = clipped_rect(run * C - w / 2, y - w / 2, i * C + w / 2, y + w / 2, W, H)) b.add("wall", *r);
        run = -1;
      }
    }
  }
  // Vertical walls on the line x = (i + 1) C, runs merged along y.
  for (int i = 0; i + 1 < cols; ++i) {
    int run = -1;
    for (int j = 0; j <= rows; ++j) {
      const bool wall = j < rows && !has_edge(tree, j * cols + i, j * cols + i + 1);
      if (wall && run < 0) run = j;
      if (!wall && run >= 0) {
        const double x = (i + 1) * C;
        if (auto r = clipped_rect(x - w / 2, run * C - w / 2, x + w / 2, j * C + w / 2, W, H)) b.add("wall", *r);
        run = -1;
      }
    }
  }
  b.s.start = Pose{0.5 * C, 0.5 * C, 0};
  b.s.goal = Pose{(cols - 0.5) * C, (rows - 0.5) * C, 0};
}

void make_corridor(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng) {
  const double width = num(p, info, "width"), L = num(p, info, "length"), H = num(p, info, "height");
  const double jaw = num(p, info, "jaw");
  b.s.bounds = Box{{0, 0}, {L, H}};
  const double x0 = rng.uniform(0.4, 0.6) * L - jaw / 2;
  const double lo = std::max(0.3 * H, width / 2 + 0.1), hi = std::min(0.7 * H, H - width / 2 - 0.1);
  const double yc = lo < hi ? rng.uniform(lo, hi) : H / 2;
  if (yc - width / 2 > 1e-6) b.add("jaw", rectangle(x0, 0, jaw, yc - width / 2));
  if (H - (yc + width / 2) > 1e-6) b.add("jaw", rectangle(x0, yc + width / 2, jaw, H - (yc + width / 2)));
  const double clear = std::min(std::max(b.s.robot.radius() + 0.2, 0.05 * L), x0 / 2);
  b.s.start = Pose{clear, H / 2, 0};
  b.s.goal = Pose{L - clear, H / 2, 0};
}

void make_bugtrap(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng) {
  const double s = num(p, info, "size"), o = num(p, info, "opening"), w = num(p, info, "wall");
  const double W = num(p, info, "width"), H = num(p, info, "height"), max_turn = num(p, info, "rotation");
  b.s.bounds = Box{{0, 0}, {W, H}};
  const double half = s / 2, reach = half * std::sqrt(2.0);
  const double cx = 0.45 * W + rng.uniform(-0.05, 0.05) * W;
  const double slack = std::max(0.0, H / 2 - reach - 0.2);
  const double cy = H / 2 + rng.uniform(-0.5, 0.5) * slack;
  const double turn = rng.uniform(-max_turn, max_turn);
  // A square ring with a gap of width o in its left (-x) wall, as one simple polygon.
  const double x0 = -half, x1 = half, y0 = -half, y1 = half, g0 = -o / 2, g1 = o / 2;
  const std::vector<Vec2> local = {{x0, y0},         {x1, y0},         {x1, y1},         {x0, y1},
                                   {x0, g1},         {x0 + w, g1},     {x0 + w, y1 - w}, {x1 - w, y1 - w},
                                   {x1 - w, y0 + w}, {x0 + w, y0 + w}, {x0 + w, g0},     {x0, g0}};
  Polygon cup;
  const Pose place{cx, cy, turn};
  for (const Vec2& v : local) cup.vertices.push_back(place.apply(v));
  b.add("trap", cup);
  b.s.start = Pose{cx, cy, 0};
  const double clear = b.s.robot.radius() + 0.3;
  b.s.goal = Pose{W - clear, rng.uniform(clear, H - clear), 0};
}

void make_movingai(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng, const std::string& base_dir) {
  namespace fs = std::filesystem;
  fs::path path(str(p, info, "map"));
  if (path.is_relative() && !base_dir.empty()) path = fs::path(base_dir) / path;
  const GridMap map = read_movingai_map(path.lexically_normal().string());
  const double cell = num(p, info, "cell"), min_fraction = num(p, info, "min_distance");
  b.s.bounds = Box{{0, 0}, {map.width * cell, map.height * cell}};
  for (const Polygon& r : blocked_cells_as_polygons(map, cell)) b.add("cells", r);

  // 4-connected components of the passable cells.
  const int n = map.width * map.height;
  std::vector<int> component(static_cast<std::size_t>(n), -1);
  std::vector<int> passable;
  int components = 0;
  for (int c = 0; c < n; ++c) {
    if (!map.is_passable(c % map.width, c / map.width)) continue;
    passable.push_back(c);
    if (component[static_cast<std::size_t>(c)] >= 0) continue;
    std::vector<int> queue{c};
    component[static_cast<std::size_t>(c)] = components;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int x = queue[q] % map.width, y = queue[q] / map.width;
      const int nx[4] = {x - 1, x + 1, x, x};
      const int ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (!map.is_passable(nx[k], ny[k])) continue;
        const int m = ny[k] * map.width + nx[k];
        if (component[static_cast<std::size_t>(m)] >= 0) continue;
        component[static_cast<std::size_t>(m)] = components;
        queue.push_back(m);
      }
    }
    ++components;
  }
  if (passable.empty()) throw std::invalid_argument("map " + path.string() + " has no passable cell");
  auto centre = [&](int c) { return Pose{(c % map.width + 0.5) * cell, (c / map.width + 0.5) * cell, 0}; };
  const double wanted = min_fraction * std::hypot(map.width, map.height) * cell;
  int start = -1, goal = -1;
  double best = -1;
  for (int attempt = 0; attempt < 200; ++attempt) {
    const int a = passable[rng.below(passable.size())];
    const int g = passable[rng.below(passable.size())];
    if (a == g || component[static_cast<std::size_t>(a)] != component[static_cast<std::size_t>(g)]) continue;
    const double dist = distance(centre(a).position(), centre(g).position());
    if (dist > best) {
      best = dist;
      start = a;
      goal = g;
    }
    if (dist >= wanted) break;
  }
  if (start < 0) start = goal = passable.front();
  b.s.start = centre(start);
  b.s.goal = centre(goal);
}

std::string name_token(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    out += ok ? c : '_';
  }
  return out;
}

json param_json(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const double* d = std::get_if<double>(&v)) return *d;
  return std::get<std::string>(v);
}

}  // namespace

const std::vector<GeneratorInfo>& generators() {
  static const std::vector<GeneratorInfo> g = make_generators();
  return g;
}

const GeneratorInfo* find_generator(const std::string& name) {
  for (const auto& g : generators()) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

std::string check_generator_value(const GeneratorParam& param, const ParamValue& value) {
  switch (param.kind) {
    case K::path: {
      const std::string* s = std::get_if<std::string>(&value);
      if (!s) return "expected a string (a file path)";
      if (s->empty()) return "path must not be empty";
      return "";
    }
    case K::choice: {
      const std::string* s = std::get_if<std::string>(&value);
      if (!s) return "expected a string";
      if (std::find(param.choices.begin(), param.choices.end(), *s) != param.choices.end()) return "";
      std::string msg = "invalid value " + in_quotes(*s) + "; expected one of ";
      for (std::size_t i = 0; i < param.choices.size(); ++i) msg += (i ? ", " : "") + in_quotes(param.choices[i]);
      const std::string near = nearest_name(*s, param.choices);
      if (!near.empty()) msg += "; did you mean " + in_quotes(near) + "?";
      return msg;
    }
    case K::number:
    case K::integer: {
      const double* d = std::get_if<double>(&value);
      const bool integer = param.kind == K::integer;
      if (!d) return integer ? "expected an integer" : "expected a number";
      if (!std::isfinite(*d)) return "number is not finite";
      if (integer && std::floor(*d) != *d) return "expected an integer, got " + format_value(*d);
      if (*d < param.min) return "must be >= " + format_value(param.min) + ", got " + format_value(*d);
      if (*d > param.max) return "must be <= " + format_value(param.max) + ", got " + format_value(*d);
      return "";
    }
  }
  return "";
}

std::vector<std::pair<std::string, std::string>> check_generator_params(const GeneratorInfo& info, const ParamMap& p) {
  std::vector<std::pair<std::string, std::string>> out;
  auto v = [&](const char* name) { return num(p, info, name); };
  auto fmt = [](double x) { return format_value(x); };
  const double robot = v("robot_size");
  if (info.name == "field") {
    if (v("size_min") > v("size_max")) {
      out.emplace_back("size_min", "size_min " + fmt(v("size_min")) + " must be <= size_max " + fmt(v("size_max")));
    }
    if (4 * robot >= std::min(v("width"), v("height"))) {
      out.emplace_back("robot_size", "robot_size " + fmt(robot) + " is too large for a " + fmt(v("width")) + " x " +
                                         fmt(v("height")) + " world (needs 4 robot sizes in each direction)");
    }
  } else if (info.name == "rooms") {
    if (v("door") + v("wall") + 0.2 > v("room_size")) {
      out.emplace_back("door", "door " + fmt(v("door")) + " plus wall " + fmt(v("wall")) +
                                   " plus 0.2 m must fit in room_size " + fmt(v("room_size")));
    }
  } else if (info.name == "maze") {
    if (2 * v("wall") >= v("cell")) {
      out.emplace_back("wall", "wall " + fmt(v("wall")) + " must be less than half of cell " + fmt(v("cell")));
    }
  } else if (info.name == "corridor") {
    if (v("width") > v("height") - 0.2) {
      out.emplace_back("width", "passage width " + fmt(v("width")) + " must be at most height - 0.2 (" +
                                    fmt(v("height") - 0.2) + ")");
    }
    if (v("jaw") > v("length") / 3) {
      out.emplace_back("jaw", "jaw " + fmt(v("jaw")) + " must be at most a third of length " + fmt(v("length")));
    }
    if (robot + 0.2 > 0.2 * v("length")) {
      out.emplace_back("robot_size",
                       "robot_size " + fmt(robot) + " is too large for a corridor of length " + fmt(v("length")));
    }
  } else if (info.name == "bugtrap") {
    const double s = v("size");
    if (v("opening") > s - 2 * v("wall") - 0.1) {
      out.emplace_back("opening", "opening " + fmt(v("opening")) + " must be at most size - 2 wall - 0.1 (" +
                                      fmt(s - 2 * v("wall") - 0.1) + ")");
    }
    if (v("wall") > s / 4) out.emplace_back("wall", "wall " + fmt(v("wall")) + " must be at most size / 4");
    if (robot >= s / 2 - v("wall")) {
      out.emplace_back("robot_size", "robot_size " + fmt(robot) + " does not fit inside the cup (size / 2 - wall = " +
                                         fmt(s / 2 - v("wall")) + ")");
    }
    const double reach = s / 2 * std::sqrt(2.0);
    if (reach + 0.2 > v("height") / 2) {
      out.emplace_back("size", "a cup of size " + fmt(s) + " does not fit the world height " + fmt(v("height")));
    }
    if (0.5 * v("width") + reach + robot + 0.3 > v("width")) {
      out.emplace_back("size", "a cup of size " + fmt(s) + " leaves no room for the goal in width " + fmt(v("width")));
    }
  }
  return out;
}

Polygon robot_shape(const std::string& kind, double size, double aspect) {
  if (!(size > 0) || !std::isfinite(size)) throw std::invalid_argument("robot size must be > 0");
  if (!(aspect >= 1) || !std::isfinite(aspect)) throw std::invalid_argument("robot aspect must be >= 1");
  Polygon p;
  if (kind == "octagon") {
    for (int i = 0; i < 8; ++i) {
      const double t = kPi / 8 + i * kPi / 4;
      p.vertices.push_back({size * std::cos(t), size * std::sin(t)});
    }
  } else if (kind == "triangle") {
    for (int i = 0; i < 3; ++i) {
      const double t = i * 2 * kPi / 3;
      p.vertices.push_back({size * std::cos(t), size * std::sin(t)});
    }
  } else if (kind == "rectangle") {
    const double n = std::sqrt(1 + aspect * aspect);
    const double hl = size * aspect / n, hw = size / n;
    p.vertices = {{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}};
  } else if (kind == "L") {
    const double a = size / std::sqrt(2.0), t = 2 * a / aspect;
    p.vertices = {{-a, -a}, {a, -a}, {a, -a + t}, {-a + t, -a + t}, {-a + t, a}, {-a, a}};
  } else {
    throw std::invalid_argument("unknown robot shape \"" + kind + "\" (octagon, triangle, rectangle, L)");
  }
  return tidy(p);
}

namespace {

json params_json(const ParamMap& m) {
  json j = json::object();
  for (const auto& [k, v] : m) j[k] = param_json(v);
  return j;
}

json polygon_json(const Polygon& p) {
  json out = json::array();
  for (const Vec2& v : p.vertices) out.push_back(json::array({v.x, v.y}));
  return out;
}

json expectation_json(const Expectation& e, const Expectation* base) {
  json j = json::object();
  auto differs = [&](auto member) { return base == nullptr || e.*member != base->*member; };
  if (e.status && differs(&Expectation::status)) j["status"] = *e.status;
  if (e.length && differs(&Expectation::length)) j["length"] = *e.length;
  if (e.tol != 1e-6 && differs(&Expectation::tol)) j["tol"] = e.tol;
  if (e.min_clearance && differs(&Expectation::min_clearance)) j["min_clearance"] = *e.min_clearance;
  if (e.verdict && differs(&Expectation::verdict)) j["verdict"] = *e.verdict;
  if (base == nullptr && !e.methods.empty()) {
    json methods = json::object();
    for (const auto& [name, m] : e.methods) methods[name] = expectation_json(m, &e);
    j["methods"] = methods;
  }
  return j;
}

}  // namespace

json scenario_to_json(const Scenario& s) {
  json j;
  j["format"] = "freeway/scenario@1";
  j["name"] = s.name;
  j["bounds"] = json::array({s.bounds.min.x, s.bounds.min.y, s.bounds.max.x, s.bounds.max.y});
  if (!s.robot.is_point()) j["robot"] = {{"polygon", polygon_json(s.robot.polygon)}};
  json obstacles = json::array();
  for (const Obstacle& o : s.obstacles) obstacles.push_back({{"name", o.name}, {"polygon", polygon_json(o.polygon)}});
  j["obstacles"] = obstacles;
  j["start"] = json::array({s.start.x, s.start.y, s.start.theta});
  j["goal"] = json::array({s.goal.x, s.goal.y, s.goal.theta});
  if (s.map) j["map"] = {{"movingai", s.map->path}, {"cell", s.map->cell}};
  if (!s.planner.empty()) j["planner"] = params_json(s.planner);
  if (!s.sim.empty()) j["sim"] = params_json(s.sim);
  if (!s.render.empty()) j["render"] = params_json(s.render);
  json expect = expectation_json(s.expect, nullptr);
  if (!expect.empty()) j["expect"] = expect;
  return j;
}

GeneratedScenario generate(const std::string& generator, const ParamMap& params, std::uint64_t seed,
                           const std::string& base_dir) {
  const GeneratorInfo* info = find_generator(generator);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& g : generators()) names.push_back(g.name);
    std::string msg = "unknown generator " + in_quotes(generator);
    const std::string near = nearest_name(generator, names);
    if (!near.empty()) msg += "; did you mean " + in_quotes(near) + "?";
    throw std::invalid_argument(msg);
  }
  for (const auto& [name, value] : params) {
    const auto spec =
        std::find_if(info->params.begin(), info->params.end(), [&n = name](const auto& p) { return p.name == n; });
    if (spec == info->params.end())
      throw std::invalid_argument("unknown parameter " + in_quotes(name) + " of generator " + generator);
    const std::string problem = check_generator_value(*spec, value);
    if (!problem.empty()) throw std::invalid_argument("generator " + generator + " parameter " + name + ": " + problem);
  }
  for (const auto& spec : info->params) {
    if (spec.required && !params.count(spec.name)) {
      throw std::invalid_argument("generator " + generator + " needs parameter " + in_quotes(spec.name));
    }
  }
  if (auto cross = check_generator_params(*info, params); !cross.empty()) {
    throw std::invalid_argument("generator " + generator + ": " + cross.front().second);
  }

  // The instance's name, and its random stream: a hash of everything that defines it.
  std::string name = info->name;
  for (const auto& [key, value] : params) {
    std::string text;
    if (const double* d = std::get_if<double>(&value)) {
      text = format_value(*d);
    } else if (const std::string* s = std::get_if<std::string>(&value)) {
      text = key == "map" ? std::filesystem::path(*s).stem().string() : *s;
    } else {
      text = std::get<bool>(value) ? "true" : "false";
    }
    name += "-" + name_token(key == "map" ? text : key + text);
  }
  name += "-s" + std::to_string(seed);
  Rng rng(fnv1a64(info->name + "\n" + params_json(params).dump() + "\n" + std::to_string(seed)));

  Builder b;
  b.s.name = name;
  b.s.robot.polygon =
      robot_shape(str(params, *info, "robot"), num(params, *info, "robot_size"), num(params, *info, "aspect"));
  if (info->name == "field")
    make_field(b, *info, params, rng);
  else if (info->name == "rooms")
    make_rooms(b, *info, params, rng);
  else if (info->name == "maze")
    make_maze(b, *info, params, rng);
  else if (info->name == "corridor")
    make_corridor(b, *info, params, rng);
  else if (info->name == "bugtrap")
    make_bugtrap(b, *info, params, rng);
  else
    make_movingai(b, *info, params, rng, base_dir);
  b.s.start = tidy(b.s.start);
  b.s.goal = tidy(b.s.goal);

  json doc = scenario_to_json(b.s);
  std::string description =
      "Generated by " + info->name + " with " + params_json(params).dump() + ", seed " + std::to_string(seed) + ".";
  doc["description"] = description;
  GeneratedScenario out;
  try {
    out.scenario = parse_scenario(doc.dump(), name, base_dir);
  } catch (const InputError& e) {
    throw std::invalid_argument("generated scenario " + name + " is not valid: " + e.what());
  }
  out.scenario.source = "";
  out.document = std::move(doc);
  out.family = info->name;
  return out;
}

}  // namespace freeway::scenarios
