// Reading scenario files (format "freeway/scenario@1") with strict validation.
//
// Every problem becomes an InputIssue (json_input.cpp) naming the file, the JSON pointer of the offending
// value and a reason; all problems found in one pass are reported together.

#include "freeway/scenarios/load.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "freeway/core/options.hpp"
#include "freeway/scenarios/movingai.hpp"
#include "json_issues.hpp"

namespace freeway::scenarios {

using json = nlohmann::json;
using detail::child;
using detail::describe;
using detail::format_number;
using detail::in_quotes;

// ---------------------------------------------------------------------------------------
// Validation helpers

namespace {

constexpr double kCoordinateLimit = 1e6;

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += sep;
    out += item;
  }
  return out;
}

/// The option blocks ("planner", "sim", "render") other than `except` that know `key`.
std::vector<std::string> option_blocks_with(std::string_view key, std::string_view except);

class Issues : public detail::JsonIssues {
 public:
  using JsonIssues::JsonIssues;

  // --- shapes of values -----------------------------------------------------------------

  /// Reports every key of `obj` not in `known`: with the option block it belongs to when it
  /// is an option of another block, else with the nearest known key, else with the list.
  void keys(const json& obj, const std::string& pointer, const std::vector<std::string>& known,
            std::string_view block = {}) {
    JsonIssues::keys(obj, pointer, known, "key", [&](const std::string& key) {
      const std::vector<std::string> homes = option_blocks_with(key, block);
      if (homes.empty()) return std::string();
      std::vector<std::string> q;
      for (const auto& h : homes) q.push_back(in_quotes(h));
      return "it is an option of " + join(q, " and ");
    });
  }

  std::optional<double> coordinate(const json& j, const std::string& pointer) {
    auto v = number(j, pointer);
    if (v && std::fabs(*v) > kCoordinateLimit) {
      add(pointer, "coordinate " + format_number(*v) + " is beyond ±1e6");
      return std::nullopt;
    }
    return v;
  }

  /// An array of exactly `n` coordinates (n = 2 for a point).
  std::optional<std::vector<double>> coordinates(const json& j, const std::string& pointer, std::size_t n,
                                                 const std::string& expected) {
    if (!j.is_array() || j.size() != n) {
      add(pointer, "expected " + expected + ", got " + describe(j));
      return std::nullopt;
    }
    std::vector<double> out;
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) {
      auto v = coordinate(j[i], child(pointer, i));
      if (v) {
        out.push_back(*v);
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return out;
  }

  std::optional<Vec2> point(const json& j, const std::string& pointer) {
    auto c = coordinates(j, pointer, 2, "a point [x, y]");
    if (!c) return std::nullopt;
    return Vec2{(*c)[0], (*c)[1]};
  }

  std::optional<Pose> pose(const json& j, const std::string& pointer) {
    if (!j.is_array() || (j.size() != 2 && j.size() != 3)) {
      add(pointer, "expected a pose [x, y] or [x, y, theta], got " + describe(j));
      return std::nullopt;
    }
    auto x = coordinate(j[0], child(pointer, 0));
    auto y = coordinate(j[1], child(pointer, 1));
    std::optional<double> theta = 0.0;
    if (j.size() == 3) theta = number(j[2], child(pointer, 2));
    if (!x || !y || !theta) return std::nullopt;
    return Pose{*x, *y, *theta};
  }

  /// A polygon: an array of [x, y] points forming a simple polygon of positive area.
  std::optional<Polygon> polygon(const json& j, const std::string& pointer) {
    if (!j.is_array()) {
      add(pointer, "expected a polygon (an array of [x, y] points), got " + describe(j));
      return std::nullopt;
    }
    Polygon p;
    bool ok = true;
    for (std::size_t i = 0; i < j.size(); ++i) {
      auto v = point(j[i], child(pointer, i));
      if (v) {
        p.vertices.push_back(*v);
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    const std::string problem = polygon_problem(p);
    if (!problem.empty()) {
      add(pointer, problem);  // e.g. "polygon has zero area (...)"
      return std::nullopt;
    }
    return p;
  }
};

// ---------------------------------------------------------------------------------------
// The planner, sim and render blocks are checked with the option table of core
// (freeway/core/options.hpp); this table holds the keys of the map and expect blocks
// (stored in their structs). Extend here.

enum class Kind { boolean, number, integer, string };
enum class Lower { none, at_least, above };

struct KeyRule {
  std::string_view block;
  std::string_view key;
  Kind kind;
  Lower lower = Lower::none;
  double bound = 0.0;
  std::vector<std::string_view> choices = {};  // allowed strings; empty = any string
  /// Largest value allowed; integers are also at most 2^31 - 1 (they become ints).
  double upper = std::numeric_limits<double>::infinity();
};

constexpr double kLargestInteger = 2147483647.0;

const std::vector<KeyRule>& key_rules() {
  static const std::vector<KeyRule> rules = {
      // map
      {"map", "movingai", Kind::string},
      {"map", "cell", Kind::number, Lower::above, 0},
      // expect (and each entry of expect.methods)
      {"expect",
       "status",
       Kind::string,
       Lower::none,
       0,
       {"found", "no_path", "invalid_start", "invalid_goal", "timeout"}},
      {"expect", "length", Kind::number, Lower::at_least, 0},
      {"expect", "tol", Kind::number, Lower::above, 0},
      {"expect", "min_clearance", Kind::number},
      {"expect", "verdict", Kind::string, Lower::none, 0, {"pass", "fail"}},
      {"expect", "arrival_time", Kind::number, Lower::at_least, 0},
  };
  return rules;
}

const KeyRule* find_rule(std::string_view block, std::string_view key) {
  for (const auto& r : key_rules()) {
    if (r.block == block && r.key == key) return &r;
  }
  return nullptr;
}

std::optional<opts::Block> option_block(std::string_view block) {
  if (block == "planner") return opts::Block::planner;
  if (block == "sim") return opts::Block::sim;
  if (block == "render") return opts::Block::render;
  return std::nullopt;
}

std::vector<std::string> rule_keys(std::string_view block) {
  if (const auto b = option_block(block)) return opts::block_option_names(*b);
  std::vector<std::string> out;
  for (const auto& r : key_rules()) {
    if (r.block == block) out.emplace_back(r.key);
  }
  return out;
}

std::vector<std::string> option_blocks_with(std::string_view key, std::string_view except) {
  std::vector<std::string> out;
  for (std::string_view block : {"planner", "sim", "render"}) {
    if (block != except && opts::find_option(*option_block(block), key) != nullptr) out.emplace_back(block);
  }
  return out;
}

/// One option of a planner, sim or render block, checked by the option table's check.
std::optional<ParamValue> read_option(Issues& issues, const opts::OptionSpec& spec, const json& v,
                                      const std::string& pointer) {
  ParamValue value;
  if (v.is_boolean()) {
    value = v.get<bool>();
  } else if (v.is_number()) {
    value = v.get<double>();
  } else if (v.is_string()) {
    value = v.get<std::string>();
  } else {
    issues.add(pointer, opts::wrong_kind(spec, describe(v)));
    return std::nullopt;
  }
  std::string reason = opts::check_option(spec, value);
  if (!reason.empty()) {
    issues.add(pointer, std::move(reason));
    return std::nullopt;
  }
  return value;
}

std::optional<ParamValue> read_value(Issues& issues, const KeyRule& rule, const json& v, const std::string& pointer) {
  switch (rule.kind) {
    case Kind::boolean:
      if (!v.is_boolean()) {
        issues.add(pointer, "expected a boolean, got " + describe(v));
        return std::nullopt;
      }
      return ParamValue(v.get<bool>());
    case Kind::string: {
      auto s = issues.string(v, pointer);
      if (!s) return std::nullopt;
      if (!rule.choices.empty() && std::find(rule.choices.begin(), rule.choices.end(), *s) == rule.choices.end()) {
        std::vector<std::string> names(rule.choices.begin(), rule.choices.end());
        std::vector<std::string> q;
        for (const auto& n : names) q.push_back(in_quotes(n));
        std::string message = "invalid value " + in_quotes(*s) + "; expected one of " + join(q, ", ");
        const std::string near = nearest_name(*s, names);
        if (!near.empty()) message += "; did you mean " + in_quotes(near) + "?";
        issues.add(pointer, std::move(message));
        return std::nullopt;
      }
      return ParamValue(std::move(*s));
    }
    case Kind::number:
    case Kind::integer: {
      if (rule.kind == Kind::integer && v.is_number() && std::isfinite(v.get<double>()) &&
          std::floor(v.get<double>()) != v.get<double>()) {
        issues.add(pointer, "expected an integer, got " + format_number(v.get<double>()));
        return std::nullopt;
      }
      if (rule.kind == Kind::integer && !v.is_number()) {
        issues.add(pointer, "expected an integer, got " + describe(v));
        return std::nullopt;
      }
      auto x = issues.number(v, pointer);
      if (!x) return std::nullopt;
      if (rule.lower == Lower::at_least && !(*x >= rule.bound)) {
        issues.add(pointer, "must be >= " + format_number(rule.bound) + ", got " + format_number(*x));
        return std::nullopt;
      }
      if (rule.lower == Lower::above && !(*x > rule.bound)) {
        issues.add(pointer, "must be > " + format_number(rule.bound) + ", got " + format_number(*x));
        return std::nullopt;
      }
      const double upper = rule.kind == Kind::integer ? std::min(rule.upper, kLargestInteger) : rule.upper;
      if (!(*x <= upper)) {
        issues.add(pointer, "must be <= " + format_number(upper) + ", got " + format_number(*x));
        return std::nullopt;
      }
      return ParamValue(*x);
    }
  }
  return std::nullopt;
}

/// A flat block of options checked against the table; `extra` keys are allowed but left
/// to the caller.
ParamMap read_flat(Issues& issues, const json& obj, const std::string& pointer, std::string_view block,
                   const std::vector<std::string>& extra = {}) {
  ParamMap out;
  std::vector<std::string> known = rule_keys(block);
  known.insert(known.end(), extra.begin(), extra.end());
  issues.keys(obj, pointer, known, block);
  const std::optional<opts::Block> ob = option_block(block);
  for (const auto& [key, value] : obj.items()) {
    if (ob) {
      if (const opts::OptionSpec* spec = opts::find_option(*ob, key)) {
        if (auto v = read_option(issues, *spec, value, child(pointer, key))) out[key] = std::move(*v);
      }
      continue;
    }
    const KeyRule* rule = find_rule(block, key);
    if (rule == nullptr) continue;
    if (auto v = read_value(issues, *rule, value, child(pointer, key))) out[key] = std::move(*v);
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Blocks of the scenario

/// Overwrites the fields of `e` that `values` names.
void apply_expectation(const ParamMap& values, Expectation& e) {
  if (auto it = values.find("status"); it != values.end()) e.status = std::get<std::string>(it->second);
  if (auto it = values.find("length"); it != values.end()) e.length = std::get<double>(it->second);
  if (auto it = values.find("tol"); it != values.end()) e.tol = std::get<double>(it->second);
  if (auto it = values.find("min_clearance"); it != values.end()) {
    e.min_clearance = std::get<double>(it->second);
  }
  if (auto it = values.find("verdict"); it != values.end()) e.verdict = std::get<std::string>(it->second);
  if (auto it = values.find("arrival_time"); it != values.end()) e.arrival_time = std::get<double>(it->second);
}

Expectation read_expectation(Issues& issues, const json& j, const std::string& pointer) {
  Expectation e;
  if (!issues.object(j, pointer)) return e;
  apply_expectation(read_flat(issues, j, pointer, "expect", {"methods"}), e);
  const json* methods = Issues::optional(j, "methods");
  if (methods == nullptr) return e;
  const std::string mp = child(pointer, "methods");
  if (!issues.object(*methods, mp)) return e;
  for (const auto& [name, block] : methods->items()) {
    const std::string bp = child(mp, name);
    if (name.empty()) {
      issues.add(bp, "method name must not be empty");
      continue;
    }
    if (!issues.object(block, bp)) continue;
    if (block.contains("methods")) {
      issues.add(child(bp, "methods"), "\"methods\" cannot be nested inside a method's expectation");
    }
    // A method's block starts from the top-level expectation and replaces what it names.
    Expectation m = e;
    m.methods.clear();
    json flat = block;
    flat.erase("methods");
    apply_expectation(read_flat(issues, flat, bp, "expect"), m);
    e.methods[name] = std::move(m);
  }
  return e;
}

std::optional<GridMapRef> read_map(Issues& issues, const json& j, const std::string& pointer,
                                   const std::string& base_dir) {
  if (!issues.object(j, pointer)) return std::nullopt;
  const std::size_t before = issues.count();
  ParamMap values = read_flat(issues, j, pointer, "map");
  const json* path = issues.required(j, pointer, "movingai");
  if (issues.count() != before || path == nullptr) return std::nullopt;
  GridMapRef ref;
  const std::string given = std::get<std::string>(values.at("movingai"));
  const std::string pp = child(pointer, "movingai");
  if (given.empty()) {
    issues.add(pp, "map path must not be empty");
    return std::nullopt;
  }
  namespace fs = std::filesystem;
  fs::path resolved(given);
  if (resolved.is_relative() && !base_dir.empty()) resolved = fs::path(base_dir) / resolved;
  ref.path = resolved.lexically_normal().string();
  if (auto it = values.find("cell"); it != values.end()) ref.cell = std::get<double>(it->second);
  std::error_code ec;
  const auto status = fs::status(ref.path, ec);
  if (!fs::exists(status)) {
    issues.add(pp, "map file not found: " + ref.path);
    return std::nullopt;
  }
  if (!fs::is_regular_file(status)) {
    issues.add(pp, "map path is not a file: " + ref.path);
    return std::nullopt;
  }
  return ref;
}

std::optional<Polygon> read_rect(Issues& issues, const json& j, const std::string& pointer) {
  auto c = issues.coordinates(j, pointer, 4, "a rect [x, y, w, h]");
  if (!c) return std::nullopt;
  const double x = (*c)[0], y = (*c)[1], w = (*c)[2], h = (*c)[3];
  bool ok = true;
  if (!(w > 0)) {
    issues.add(child(pointer, 2), "rect width must be > 0, got " + format_number(w));
    ok = false;
  }
  if (!(h > 0)) {
    issues.add(child(pointer, 3), "rect height must be > 0, got " + format_number(h));
    ok = false;
  }
  if (!ok) return std::nullopt;
  if (std::fabs(x + w) > kCoordinateLimit) {
    issues.add(pointer, "coordinate " + format_number(x + w) + " (x + w) is beyond ±1e6");
    ok = false;
  }
  if (std::fabs(y + h) > kCoordinateLimit) {
    issues.add(pointer, "coordinate " + format_number(y + h) + " (y + h) is beyond ±1e6");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return rectangle(x, y, w, h);
}

// ---------------------------------------------------------------------------------------
// An obstacle's motion (the optional key "motion")

constexpr double kTimeLimit = 1e6;  // s, the largest keyframe time

/// One keyframe row [t, dx, dy, dtheta] of four finite numbers, t in [0, 1e6] s, dx and dy
/// within ±1e6 m.
std::optional<Keyframe> read_keyframe(Issues& issues, const json& row, const std::string& pointer) {
  if (!row.is_array() || row.size() != 4) {
    issues.add(pointer, "expected a keyframe [t, dx, dy, dtheta], got " + describe(row));
    return std::nullopt;
  }
  const std::optional<double> t = issues.number(row[0], child(pointer, 0));
  bool ok = t.has_value();
  const double time = t.value_or(0.0);
  if (ok && !(time >= 0)) {
    issues.add(child(pointer, 0), "keyframe time must be >= 0, got " + format_number(time));
    ok = false;
  } else if (ok && time > kTimeLimit) {
    issues.add(child(pointer, 0), "keyframe time " + format_number(time) + " s is beyond 1e6 s");
    ok = false;
  }
  const auto dx = issues.coordinate(row[1], child(pointer, 1));
  const auto dy = issues.coordinate(row[2], child(pointer, 2));
  const auto dtheta = issues.number(row[3], child(pointer, 3));
  if (!ok || !dx || !dy || !dtheta) return std::nullopt;
  return Keyframe{time, *dx, *dy, *dtheta};
}

/// Whether two keyframes put the obstacle in the same pose (headings equal up to whole turns).
bool same_pose(const Keyframe& a, const Keyframe& b) {
  return a.dx == b.dx && a.dy == b.dy && std::fabs(wrap_angle(a.dtheta - b.dtheta)) <= 1e-9;
}

/// The value of "motion" of an obstacle whose file polygon is `shape`: keyframes (a
/// [0, 0, 0, 0] row first when the file's first time is later), repeat, pivot (default: the
/// polygon's area centroid).
std::optional<ObstacleMotion> read_motion(Issues& issues, const json& j, const std::string& pointer,
                                          const std::optional<Polygon>& shape) {
  if (!issues.object(j, pointer)) return std::nullopt;
  issues.keys(j, pointer, {"keyframes", "repeat", "pivot"});
  const std::size_t before = issues.count();
  ObstacleMotion m;
  if (const json* k = issues.required(j, pointer, "keyframes")) {
    const std::string kp = child(pointer, "keyframes");
    if (!k->is_array()) {
      issues.add(kp, "expected an array of keyframes [t, dx, dy, dtheta], got " + describe(*k));
    } else if (k->empty()) {
      issues.add(kp, "a motion needs at least one keyframe");
    } else {
      bool have_last = false;  // whether the previous row was read (its time is the last one)
      for (std::size_t i = 0; i < k->size(); ++i) {
        const std::string rp = child(kp, i);
        const std::optional<Keyframe> f = read_keyframe(issues, (*k)[i], rp);
        if (!f) {
          have_last = false;
          continue;
        }
        if (have_last && !(f->t > m.keyframes.back().t)) {
          issues.add(child(rp, 0), "keyframe times must be strictly increasing: " + format_number(f->t) +
                                       " s follows " + format_number(m.keyframes.back().t) + " s");
        }
        have_last = true;
        m.keyframes.push_back(*f);
      }
    }
  }
  if (const json* r = Issues::optional(j, "repeat")) {
    const std::string rp = child(pointer, "repeat");
    if (auto s = issues.string(*r, rp)) {
      if (auto repeat = parse_repeat(*s)) {
        m.repeat = *repeat;
      } else {
        std::vector<std::string> names;
        for (Repeat x : {Repeat::once, Repeat::loop, Repeat::ping_pong}) names.emplace_back(to_string(x));
        std::string message = "invalid value " + in_quotes(*s) + "; expected one of " + detail::join_quoted(names);
        const std::string near = nearest_name(*s, names);
        if (!near.empty()) message += "; did you mean " + in_quotes(near) + "?";
        issues.add(rp, std::move(message));
      }
    }
  }
  std::optional<Vec2> pivot;
  if (const json* p = Issues::optional(j, "pivot")) {
    pivot = issues.point(*p, child(pointer, "pivot"));
    if (!pivot) return std::nullopt;
  }
  if (issues.count() != before || !shape) return std::nullopt;
  if (m.keyframes.front().t > 0) m.keyframes.insert(m.keyframes.begin(), Keyframe{});
  if (m.repeat == Repeat::loop && !same_pose(m.keyframes.front(), m.keyframes.back())) {
    const Keyframe& a = m.keyframes.front();
    const Keyframe& b = m.keyframes.back();
    issues.add(child(pointer, "keyframes"),
               "a \"loop\" motion must end where it starts: the first pose [" + format_number(a.dx) + ", " +
                   format_number(a.dy) + ", " + format_number(a.dtheta) + "] differs from the last [" +
                   format_number(b.dx) + ", " + format_number(b.dy) + ", " + format_number(b.dtheta) + "]");
    return std::nullopt;
  }
  m.pivot = pivot ? *pivot : centroid(*shape);
  return m;
}

std::vector<Obstacle> read_obstacles(Issues& issues, const json& j, const std::string& pointer) {
  std::vector<Obstacle> out;
  if (!j.is_array()) {
    issues.add(pointer, "expected an array of obstacles, got " + describe(j));
    return out;
  }
  std::map<std::string, std::string> seen;  // name -> pointer of its first use
  for (std::size_t i = 0; i < j.size(); ++i) {
    const json& o = j[i];
    const std::string op = child(pointer, i);
    if (!issues.object(o, op)) continue;
    issues.keys(o, op, {"name", "polygon", "rect", "motion"});

    Obstacle ob;
    std::string name_pointer = op;
    bool ok = true;
    if (const json* name = Issues::optional(o, "name")) {
      name_pointer = child(op, "name");
      if (auto s = issues.string(*name, name_pointer)) {
        if (s->empty()) {
          issues.add(name_pointer, "obstacle name must not be empty");
          ok = false;
        }
        ob.name = *s;
      } else {
        ok = false;
      }
    } else {
      ob.name = "obstacle-" + std::to_string(i);
      ob.generated_name = true;
    }
    if (ok) {
      auto [it, inserted] = seen.emplace(ob.name, name_pointer);
      if (!inserted) {
        issues.add(name_pointer,
                   "duplicate obstacle name " + in_quotes(ob.name) + " (first used at " + it->second + ")");
      }
    }

    const json* poly = Issues::optional(o, "polygon");
    const json* rect = Issues::optional(o, "rect");
    std::optional<Polygon> shape;
    if (poly != nullptr && rect != nullptr) {
      issues.add(op, "an obstacle needs exactly one of \"polygon\" or \"rect\", not both");
    } else if (poly != nullptr) {
      shape = issues.polygon(*poly, child(op, "polygon"));
    } else if (rect != nullptr) {
      shape = read_rect(issues, *rect, child(op, "rect"));
    } else {
      issues.add(op, "missing required key \"polygon\" or \"rect\"");
    }
    if (const json* motion = Issues::optional(o, "motion")) {
      ob.motion = read_motion(issues, *motion, child(op, "motion"), shape);
      if (ob.motion && ob.motion->is_static()) {
        // A motion that never leaves its first pose is a static obstacle at that pose.
        const Keyframe& k = ob.motion->keyframes.front();
        if (k.dx != 0.0 || k.dy != 0.0 || k.dtheta != 0.0) shape = ob.motion->polygon_at(*shape, 0.0);
        ob.motion.reset();
      }
    }
    if (shape) {
      ob.polygon = std::move(*shape);
      out.push_back(std::move(ob));
    }
  }
  return out;
}

std::optional<Box> read_bounds(Issues& issues, const json& j, const std::string& pointer) {
  auto c = issues.coordinates(j, pointer, 4, "an array of 4 numbers");
  if (!c) return std::nullopt;
  Box b{{(*c)[0], (*c)[1]}, {(*c)[2], (*c)[3]}};
  bool ok = true;
  if (!(b.min.x < b.max.x)) {
    issues.add(pointer, "xmin " + format_number(b.min.x) + " must be less than xmax " + format_number(b.max.x));
    ok = false;
  }
  if (!(b.min.y < b.max.y)) {
    issues.add(pointer, "ymin " + format_number(b.min.y) + " must be less than ymax " + format_number(b.max.y));
    ok = false;
  }
  if (!ok) return std::nullopt;
  return b;
}

std::string describe_box(const Box& b) {
  return "[" + format_number(b.min.x) + ", " + format_number(b.min.y) + ", " + format_number(b.max.x) + ", " +
         format_number(b.max.y) + "]";
}

const std::vector<std::string>& top_level_keys() {
  static const std::vector<std::string> keys = {"format",    "name",   "description", "bounds", "robot",
                                                "obstacles", "start",  "goal",        "map",    "planner",
                                                "sim",       "render", "expect"};
  return keys;
}

constexpr std::string_view kScenarioFormat = "freeway/scenario@1";

Scenario read_scenario(Issues& issues, const json& doc, const std::string& base_dir) {
  Scenario s;
  const std::string root;
  if (!issues.object(doc, root)) return s;
  issues.keys(doc, root, top_level_keys());

  if (const json* f = issues.required(doc, root, "format")) {
    if (auto v = issues.string(*f, "/format"); v && *v != kScenarioFormat) {
      issues.add("/format",
                 "unsupported format " + in_quotes(*v) + "; expected " + in_quotes(std::string(kScenarioFormat)));
    }
  }
  if (const json* n = issues.required(doc, root, "name")) {
    if (auto v = issues.string(*n, "/name")) {
      if (v->empty()) issues.add("/name", "name must not be empty");
      s.name = *v;
    }
  }
  if (const json* d = Issues::optional(doc, "description")) issues.string(*d, "/description");

  std::optional<Box> bounds;
  if (const json* b = issues.required(doc, root, "bounds")) {
    bounds = read_bounds(issues, *b, "/bounds");
    if (bounds) s.bounds = *bounds;
  }

  if (const json* r = Issues::optional(doc, "robot")) {
    if (issues.object(*r, "/robot")) {
      issues.keys(*r, "/robot", {"polygon"});
      if (const json* p = issues.required(*r, "/robot", "polygon")) {
        if (auto poly = issues.polygon(*p, "/robot/polygon")) s.robot.polygon = std::move(*poly);
      }
    }
  }

  if (const json* o = Issues::optional(doc, "obstacles")) s.obstacles = read_obstacles(issues, *o, "/obstacles");

  for (const auto* which : {"start", "goal"}) {
    const std::string pp = std::string("/") + which;
    const json* p = issues.required(doc, root, which);
    if (p == nullptr) continue;
    auto pose = issues.pose(*p, pp);
    if (!pose) continue;
    (std::string_view(which) == "start" ? s.start : s.goal) = *pose;
    if (bounds && !bounds->contains(pose->position())) {
      issues.add(pp, std::string(which) + " (" + format_number(pose->x) + ", " + format_number(pose->y) +
                         ") is outside the bounds " + describe_box(*bounds));
    }
  }

  if (const json* m = Issues::optional(doc, "map")) s.map = read_map(issues, *m, "/map", base_dir);

  for (const auto* block : {"planner", "sim", "render"}) {
    const json* b = Issues::optional(doc, block);
    if (b == nullptr) continue;
    const std::string bp = std::string("/") + block;
    if (!issues.object(*b, bp)) continue;
    ParamMap values = read_flat(issues, *b, bp, block);
    const std::string_view name(block);
    (name == "planner" ? s.planner : name == "sim" ? s.sim : s.render) = std::move(values);
  }

  if (const json* e = Issues::optional(doc, "expect")) s.expect = read_expectation(issues, *e, "/expect");
  return s;
}

}  // namespace

Scenario parse_scenario(std::string_view text, const std::string& file, const std::string& base_dir) {
  const json doc = parse_json(text, file);
  Issues issues(file);
  Scenario s = read_scenario(issues, doc, base_dir);
  issues.throw_if_any();
  s.source = file;
  if (s.map) {
    // The grid's blocked cells become obstacles, merged into rectangles; a malformed map
    // file throws its own InputError naming that file and line.
    const GridMap grid = read_movingai_map(s.map->path);
    std::size_t i = 0;
    for (Polygon& cells : blocked_cells_as_polygons(grid, s.map->cell)) {
      s.obstacles.push_back({"map-" + std::to_string(i++), std::move(cells), {}, true});
    }
  }
  finalize(s);
  return s;
}

Scenario load_scenario(const std::string& path) {
  const std::string text = read_text_file(path);
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  return parse_scenario(text, path, base_dir);
}

}  // namespace freeway::scenarios
