// The seeded world generators: obstacle fields, rooms, mazes, corridors, bug traps and
// MovingAI map regions (generator_worlds.hpp).

#include "generator_worlds.hpp"

#include <filesystem>
#include <stdexcept>

#include "freeway/scenarios/movingai.hpp"

namespace freeway::scenarios::gen {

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
  // The map by reference, as a scenario file's "map" key: its blocked cells become the
  // obstacles map-0, map-1, ... when the scenario is read (absolute: the generated
  // document is read again from other folders).
  b.s.map = GridMapRef{fs::absolute(path).lexically_normal().string(), cell};
  auto centre = [&](int x, int y) { return Pose{(x + 0.5) * cell, (y + 0.5) * cell, 0}; };
  if (const int query = static_cast<int>(num(p, info, "query")); query >= 0) {
    const std::string scen = path.lexically_normal().string() + ".scen";
    const std::vector<MovingAIQuery> queries = read_movingai_scen(scen);
    if (static_cast<std::size_t>(query) >= queries.size()) {
      throw std::invalid_argument("query " + std::to_string(query) + " is not in " + scen + ", which has " +
                                  std::to_string(queries.size()) + " queries (0 to " +
                                  std::to_string(static_cast<long>(queries.size()) - 1) + ")");
    }
    const MovingAIQuery& q = queries[static_cast<std::size_t>(query)];
    if (q.map_width != map.width || q.map_height != map.height) {
      throw std::invalid_argument(scen + " line " + std::to_string(q.line) + " is for a " +
                                  std::to_string(q.map_width) + " x " + std::to_string(q.map_height) + " map, not " +
                                  std::to_string(map.width) + " x " + std::to_string(map.height));
    }
    b.s.start = centre(q.sx, q.sy);
    b.s.goal = centre(q.gx, q.gy);
    return;
  }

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
  auto cell_centre = [&](int c) { return centre(c % map.width, c / map.width); };
  const double wanted = min_fraction * std::hypot(map.width, map.height) * cell;
  int start = -1, goal = -1;
  double best = -1;
  for (int attempt = 0; attempt < 200; ++attempt) {
    const int a = passable[rng.below(passable.size())];
    const int g = passable[rng.below(passable.size())];
    if (a == g || component[static_cast<std::size_t>(a)] != component[static_cast<std::size_t>(g)]) continue;
    const double dist = distance(cell_centre(a).position(), cell_centre(g).position());
    if (dist > best) {
      best = dist;
      start = a;
      goal = g;
    }
    if (dist >= wanted) break;
  }
  if (start < 0) start = goal = passable.front();
  b.s.start = cell_centre(start);
  b.s.goal = cell_centre(goal);
}

void make_traffic(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng) {
  const double W = num(p, info, "width"), H = num(p, info, "height"), size = num(p, info, "size");
  const double vmin = num(p, info, "speed_min"), vmax = num(p, info, "speed_max");
  const int n = static_cast<int>(num(p, info, "obstacles"));
  b.s.bounds = Box{{0, 0}, {W, H}};
  // One lane per obstacle across [3, W - 3]; each block goes up and down its lane (a loop
  // from its file pose: to one end, to the other, back), at a random speed, from a random
  // height, first up or first down.
  const double lane = (W - 6) / std::max(n, 1), top = H - size;
  for (int i = 0; i < n; ++i) {
    const double x = 3 + i * lane + rng.uniform(0, lane - size);
    const double y0 = rng.uniform(0.1 * top, 0.9 * top);
    const double v = rng.uniform(vmin, vmax);
    const double first = rng.chance(0.5) ? top - y0 : -y0;  // the first leg's dy
    const double second = first > 0 ? -y0 : top - y0;
    const double t1 = std::abs(first) / v, t2 = t1 + top / v, t3 = t2 + std::abs(second) / v;
    b.add_moving("car", rectangle(x, y0, size, size),
                 {{0, 0, 0, 0}, {t1, 0, first, 0}, {t2, 0, second, 0}, {t3, 0, 0, 0}}, Repeat::loop);
  }
  b.s.start = Pose{1.5, H / 2, 0};
  b.s.goal = Pose{W - 1.5, H / 2, 0};
}

void make_doors(Builder& b, const GeneratorInfo& info, const ParamMap& p, Rng& rng) {
  const double W = num(p, info, "width"), H = num(p, info, "height"), wall = num(p, info, "wall");
  const double door = num(p, info, "door"), pmin = num(p, info, "period_min"), pmax = num(p, info, "period_max");
  const double open = num(p, info, "open");
  const int n = static_cast<int>(num(p, info, "doors"));
  b.s.bounds = Box{{0, 0}, {W, H}};
  // A wall across the middle with n openings, one centred in each n-th of the height; each
  // opening's door slides up by its width to open and back to close, over a loop of a random
  // period: closed, sliding (a tenth of the period, at most 1 s), open (`open` of the period),
  // sliding back, closed, the closed time split at random between the loop's ends.
  const double x = W / 2 - wall / 2, seg = H / n;
  double below = 0;
  std::vector<std::pair<double, double>> openings;
  for (int k = 0; k < n; ++k) {
    const double yc = (k + 0.5) * seg;
    openings.emplace_back(yc - door / 2, yc + door / 2);
  }
  for (const auto& [y0, y1] : openings) {
    if (y0 - below > 1e-6) b.add("wall", rectangle(x, below, wall, y0 - below));
    below = y1;
  }
  if (H - below > 1e-6) b.add("wall", rectangle(x, below, wall, H - below));
  for (const auto& [y0, y1] : openings) {
    const double period = rng.uniform(pmin, pmax);
    const double slide = std::min(1.0, period / 10), shown = open * period;
    const double closed = period - 2 * slide - shown, c1 = closed * rng.uniform(0.05, 0.95);
    const double t1 = c1, t2 = t1 + slide, t3 = t2 + shown, t4 = t3 + slide;
    b.add_moving("door", rectangle(x, y0, wall, y1 - y0),
                 {{0, 0, 0, 0}, {t1, 0, 0, 0}, {t2, 0, door, 0}, {t3, 0, door, 0}, {t4, 0, 0, 0}, {period, 0, 0, 0}},
                 Repeat::loop);
  }
  const double clear = std::max(b.s.robot.radius() + 0.3, 1.0);
  b.s.start = Pose{clear, H / 2, 0};
  b.s.goal = Pose{W - clear, H / 2, 0};
}

}  // namespace freeway::scenarios::gen
