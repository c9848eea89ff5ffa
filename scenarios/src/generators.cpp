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
#include "generator_worlds.hpp"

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

using gen::Builder;
using gen::kPi;
using gen::num;
using gen::Rng;
using gen::str;
using gen::tidy;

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
  g.push_back(
      {"movingai",
       "a MovingAI grid map (blocked cells as rectangles) with a random start/goal pair or a query of its .scen file",
       with_robot({
           map,
           number("cell", 1.0, 0.01, 100, "side of one grid cell, metres"),
           number("min_distance", 0.25, 0, 1, "least start-goal distance, as a fraction of the map's diagonal"),
           integer("query", -1, -1, 100000000,
                   "index (from 0) of a query of the map's .scen file (the map's path + .scen): its start and "
                   "goal at the cells' centres; -1: a random pair"),
       })});
  g.push_back({"traffic",
               "square blocks crossing the way from start (left) to goal (right), each up and down its own lane at a "
               "random speed (moving obstacles)",
               with_robot({
                   number("width", 20, 8, 1e4, "world width, metres"),
                   number("height", 8, 2, 1e4, "world height, metres"),
                   integer("obstacles", 6, 1, 1000, "number of moving blocks (one lane each)"),
                   number("size", 0.6, 0.05, 100, "side of a block, metres"),
                   number("speed_min", 0.3, 0.01, 100, "slowest block speed, m/s"),
                   number("speed_max", 1.5, 0.01, 100, "fastest block speed, m/s"),
               })});
  g.push_back({"doors",
               "a wall across the world with sliding doors that open and close, each on its own period (moving "
               "obstacles)",
               with_robot({
                   number("width", 16, 4, 1e4, "world width, metres"),
                   number("height", 8, 2, 1e4, "world height, metres"),
                   integer("doors", 3, 1, 100, "number of doors, one centred in each equal part of the height"),
                   number("door", 1.2, 0.1, 100, "door width (the opening), metres"),
                   number("wall", 0.3, 0.01, 10, "wall and door thickness, metres"),
                   number("period_min", 4, 0.5, 1e4, "shortest open-and-close period of a door, s"),
                   number("period_max", 10, 0.5, 1e4, "longest open-and-close period of a door, s"),
                   number("open", 0.4, 0.05, 0.75, "fraction of its period a door stays fully open"),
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
  } else if (info.name == "traffic") {
    if (v("speed_min") > v("speed_max")) {
      out.emplace_back("speed_min",
                       "speed_min " + fmt(v("speed_min")) + " must be <= speed_max " + fmt(v("speed_max")));
    }
    if (v("obstacles") * v("size") > v("width") - 6) {
      out.emplace_back("obstacles", fmt(v("obstacles")) + " lanes of size " + fmt(v("size")) +
                                        " do not fit in width - 6 (" + fmt(v("width") - 6) + ")");
    }
    if (v("size") + 0.2 > v("height")) {
      out.emplace_back("size", "size " + fmt(v("size")) + " plus 0.2 m must fit in height " + fmt(v("height")));
    }
    if (4 * robot >= v("height")) {
      out.emplace_back("robot_size", "robot_size " + fmt(robot) + " is too large for height " + fmt(v("height")));
    }
  } else if (info.name == "doors") {
    if (v("period_min") > v("period_max")) {
      out.emplace_back("period_min",
                       "period_min " + fmt(v("period_min")) + " must be <= period_max " + fmt(v("period_max")));
    }
    if (v("door") + 0.2 > v("height") / v("doors")) {
      out.emplace_back("door", "door " + fmt(v("door")) + " plus 0.2 m must fit in height / doors (" +
                                   fmt(v("height") / v("doors")) + ")");
    }
    if (2 * robot + 0.1 > v("door")) {
      out.emplace_back("robot_size", "robot_size " + fmt(robot) + " does not pass a door of " + fmt(v("door")) +
                                         " (needs 2 robot_size + 0.1)");
    }
    if (4 * robot + v("wall") >= v("width") / 2) {
      out.emplace_back("robot_size", "robot_size " + fmt(robot) + " is too large for width " + fmt(v("width")));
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

json motion_json(const ObstacleMotion& m) {
  json keyframes = json::array();
  for (const Keyframe& k : m.keyframes) keyframes.push_back(json::array({k.t, k.dx, k.dy, k.dtheta}));
  return {{"keyframes", std::move(keyframes)},
          {"repeat", std::string(to_string(m.repeat))},
          {"pivot", json::array({m.pivot.x, m.pivot.y})}};
}

json expectation_json(const Expectation& e, const Expectation* base) {
  json j = json::object();
  auto differs = [&](auto member) { return base == nullptr || e.*member != base->*member; };
  if (e.status && differs(&Expectation::status)) j["status"] = *e.status;
  if (e.length && differs(&Expectation::length)) j["length"] = *e.length;
  if (e.tol != 1e-6 && differs(&Expectation::tol)) j["tol"] = e.tol;
  if (e.min_clearance && differs(&Expectation::min_clearance)) j["min_clearance"] = *e.min_clearance;
  if (e.verdict && differs(&Expectation::verdict)) j["verdict"] = *e.verdict;
  if (e.arrival_time && differs(&Expectation::arrival_time)) j["arrival_time"] = *e.arrival_time;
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
  for (const Obstacle& o : s.obstacles) {
    json ob = {{"name", o.name}, {"polygon", polygon_json(o.polygon)}};
    if (o.motion) ob["motion"] = motion_json(*o.motion);
    obstacles.push_back(std::move(ob));
  }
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
    name += '-';
    name += name_token(key == "map" ? text : key + text);
  }
  name += "-s" + std::to_string(seed);
  Rng rng(fnv1a64(info->name + "\n" + params_json(params).dump() + "\n" + std::to_string(seed)));

  Builder b;
  b.s.name = name;
  b.s.robot.polygon =
      robot_shape(str(params, *info, "robot"), num(params, *info, "robot_size"), num(params, *info, "aspect"));
  if (info->name == "field")
    gen::make_field(b, *info, params, rng);
  else if (info->name == "rooms")
    gen::make_rooms(b, *info, params, rng);
  else if (info->name == "maze")
    gen::make_maze(b, *info, params, rng);
  else if (info->name == "corridor")
    gen::make_corridor(b, *info, params, rng);
  else if (info->name == "bugtrap")
    gen::make_bugtrap(b, *info, params, rng);
  else if (info->name == "traffic")
    gen::make_traffic(b, *info, params, rng);
  else if (info->name == "doors")
    gen::make_doors(b, *info, params, rng);
  else
    gen::make_movingai(b, *info, params, rng, base_dir);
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
