// The one table of planner, sim and render options, and the one check of their values.

#include "freeway/core/options.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace freeway::opts {

namespace {

constexpr unsigned kPlannerPlaces = in_scenario | as_flag | in_sweep;
constexpr double kLargestInt = 2147483647.0;  // 2^31 - 1

Bound at_least(double v) {
  return Bound{v, true};
}
Bound above(double v) {
  return Bound{v, false};
}
Bound at_most(double v) {
  return Bound{v, true};
}

const std::vector<std::string> kSearches = {"astar", "dijkstra", "bfs", "best-first"};
const std::vector<std::string> kGraphPlanners = {"cso", "ep", "grid"};
const std::vector<std::string> kAllPlanners = {"cso", "ep", "grid", "ompl-*"};
const std::vector<std::string> kOmpl = {"ompl-*"};
/// The planners an option is passed to as is, the external ones (`exec`) among them.
const std::vector<std::string> kAllAndExec = {"cso", "ep", "grid", "ompl-*", "exec"};
/// Every planner name, in registry order; the ompl-* ones exist when OMPL is built, exec
/// (an external program, registered by the harness) always.
const std::vector<std::string> kMethodNames = {"cso",          "ep",           "grid",         "ompl-rrtconnect",
                                               "ompl-rrtstar", "ompl-prmstar", "ompl-bitstar", "exec"};

OptionSpec planner(std::string name, Kind kind, std::optional<ParamValue> def, std::optional<Bound> min,
                   std::optional<Bound> max, std::string unit, std::string doc, std::vector<std::string> methods,
                   std::vector<std::string> choices = {}) {
  OptionSpec s;
  s.block = Block::planner;
  s.name = std::move(name);
  s.kind = kind;
  s.default_value = std::move(def);
  s.min = min;
  s.max = max;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  s.places = kPlannerPlaces;
  s.methods = std::move(methods);
  s.choices = std::move(choices);
  return s;
}

OptionSpec other(Block block, std::string name, Kind kind, std::optional<ParamValue> def, std::string default_text,
                 std::optional<Bound> min, std::optional<Bound> max, std::string unit, std::string doc,
                 unsigned places = in_scenario, std::vector<std::string> choices = {}) {
  OptionSpec s;
  s.block = block;
  s.name = std::move(name);
  s.kind = kind;
  s.default_value = std::move(def);
  s.default_text = std::move(default_text);
  s.min = min;
  s.max = max;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  s.places = places;
  s.choices = std::move(choices);
  return s;
}

std::vector<OptionSpec> make_table() {
  using K = Kind;
  const Block sim = Block::sim;
  const Block render = Block::render;
  const unsigned sim_places = in_scenario | in_sweep;
  std::vector<OptionSpec> t;
  // --- planner ---------------------------------------------------------------------------
  {
    OptionSpec m = planner("method", K::choice, std::nullopt, {}, {}, "",
                           "planner name (see `freeway methods`; ompl-* when built with OMPL); the command line's "
                           "--method wins",
                           {}, kMethodNames);
    m.default_text = "cso";
    m.places = in_scenario | in_sweep;  // --method is the command line's planner choice, not an option flag
    t.push_back(std::move(m));
  }
  t.push_back(planner("search", K::choice, ParamValue{std::string("astar")}, {}, {}, "",
                      "graph search over the roadmap, EP graph or grid", kGraphPlanners, kSearches));
  t.push_back(planner("margin", K::number, ParamValue{0.0}, at_least(0), at_most(1e6), "m",
                      "safety margin kept from obstacles and walls", kAllAndExec));
  t.push_back(planner("alternatives", K::integer, ParamValue{0.0}, at_least(0), at_most(1000), "",
                      "number of further distinct routes to report besides the best", {"cso"}));
  t.push_back(planner("geometry", K::boolean, ParamValue{false}, {}, {}, "",
                      "include C-obstacles, the roadmap, the EP graph or the sampling tree in the plan (for pictures)",
                      kAllPlanners));
  t.push_back(planner("rotation", K::boolean, ParamValue{true}, {}, {}, "",
                      "plan in SE(2): translations at K orientations joined by checked rotations in place (false: "
                      "translate at the start orientation only)",
                      {"cso"}));
  t.push_back(planner("theta_slices", K::integer, ParamValue{32.0}, at_least(1), at_most(4096), "",
                      "K, the orientations theta_start + 2 pi k / K the robot translates at (rotation on)", {"cso"}));
  {
    OptionSpec w = planner("rotation_weight", K::number, ParamValue{-1.0}, at_least(-1), at_most(1e6), "m/rad",
                           "metres of cost per radian turned; -1 (any negative value): the robot's radius about its "
                           "reference point",
                           {"cso", "ep", "ompl-*"});
    w.default_text = "-1 (the robot's radius)";
    t.push_back(std::move(w));
  }
  t.push_back(planner("objective", K::choice, ParamValue{std::string("shortest")}, {}, {}, "",
                      "EP route objective: shortest length, largest bottleneck clearance, or length + "
                      "clearance_weight * integral of 1/clearance",
                      {"ep"}, {"shortest", "max-clearance", "weighted"}));
  t.push_back(planner("clearance_weight", K::number, ParamValue{1.0}, at_least(0), at_most(1e6), "m",
                      "weight of the integral of 1/clearance in the EP weighted objective", {"ep"}));
  t.push_back(planner("arc_tolerance", K::number, ParamValue{1e-3}, at_least(1e-6), at_most(1e3), "m",
                      "largest distance between a sampled parabolic EP arc and the true curve", {"ep"}));
  t.push_back(planner("mode", K::choice, ParamValue{std::string("rotate-anywhere")}, {}, {}, "",
                      "EP mode: prune the EP so the robot may rotate anywhere (it turns at the goal), or build it on "
                      "the C-obstacles at the start orientation",
                      {"ep"}, {"rotate-anywhere", "fixed"}));
  t.push_back(planner("resolution", K::number, ParamValue{0.0}, at_least(0), at_most(1e6), "m",
                      "grid cell size; 0: automatic (L/200 for the larger bounds side L, at most half the robot "
                      "radius, the map cell and a quarter of the narrowest free gap, at least L/2000)",
                      {"grid"}));
  t.push_back(planner("moving", K::choice, ParamValue{std::string("plan")}, {}, {}, "",
                      "moving obstacles: plan the path among the static obstacles and time it past the moving ones "
                      "(waiting where it must), or ignore the motion (plan in the world frozen at t = 0, untimed)",
                      kGraphPlanners, {"plan", "ignore"}));
  t.push_back(planner("timing", K::choice, ParamValue{std::string("decomposition")}, {}, {}, "",
                      "how the grid plans in time (moving plan): time the static grid path exactly "
                      "(path-velocity decomposition), or search space-time cells with waiting (space-time A*)",
                      {"grid"}, {"decomposition", "spacetime"}));
  {
    OptionSpec s = planner("time_limit", K::number, ParamValue{0.0}, above(0), at_most(1e9), "s",
                           "seconds of wall-clock planning before giving up with status timeout (sampling planners "
                           "refine until then)",
                           kAllAndExec);
    s.default_text = "no limit; ompl-*: 1; exec: 60";
    s.method_defaults = {{"ompl-*", ParamValue{1.0}}, {"exec", ParamValue{60.0}}};
    t.push_back(std::move(s));
  }
  t.push_back(planner("node_budget", K::integer, ParamValue{0.0}, at_least(0), at_most(1e15), "",
                      "graph nodes built plus search expansions (sampling planners: states checked for validity) "
                      "before giving up with status timeout; 0: no limit",
                      kAllAndExec));
  t.push_back(planner("seed", K::integer, ParamValue{1.0}, at_least(0), at_most(4294967294.0), "",
                      "seed of a sampling planner's random generators (sweeps pass their run seed)",
                      {"ompl-*", "exec"}));
  t.push_back(planner("simplify", K::boolean, ParamValue{true}, {}, {}, "",
                      "shorten a sampling planner's solution with OMPL's vertex reduction and shortcuts", kOmpl));
  t.push_back(planner("iterations", K::integer, ParamValue{0.0}, at_least(0), at_most(4e9), "",
                      "stop a sampling planner after this many iterations if the time limit has not come first; 0: "
                      "no limit",
                      kOmpl));
  t.push_back(planner("range", K::number, ParamValue{0.0}, at_least(0), at_most(1e6), "",
                      "longest edge a sampling tree grows in one step, in SE(2) distance (0: OMPL's default, a fifth "
                      "of the space's extent)",
                      {"ompl-rrtconnect", "ompl-rrtstar"}));
  t.push_back(planner("first_solution", K::boolean, ParamValue{false}, {}, {}, "",
                      "stop an optimising sampling planner at its first solution instead of refining it until the "
                      "time limit",
                      {"ompl-rrtstar", "ompl-prmstar", "ompl-bitstar"}));
  {
    // The program of the exec planner (docs/external-planners.md). Its one text is either a
    // program name alone or a JSON array of strings: a sweep entry's array is kept as that
    // text, and `--command PROGRAM [ARG ...]` is turned into it by the command line.
    OptionSpec c = planner("command", K::string, ParamValue{std::string()}, {}, {}, "",
                           "the external planner's program and arguments, run without a shell (sweeps: an array of "
                           "strings; command line: --command PROGRAM [ARG ...], last)",
                           {"exec"});
    c.default_text = "none (required)";
    t.push_back(std::move(c));
  }
  // --- sim -------------------------------------------------------------------------------
  t.push_back(
      other(sim, "dt", K::number, ParamValue{1.0 / 120.0}, "1/120", above(0), {}, "s", "time step", sim_places));
  t.push_back(other(sim, "control", K::choice, ParamValue{std::string("velocity")}, "", {}, {}, "",
                    "drive the body by setting velocities, or by forces and torques", sim_places,
                    {"velocity", "force"}));
  t.push_back(other(sim, "max_speed", K::number, std::nullopt,
                    "k m/s, k = min(max(r, 0.1 m) / 0.3 m, 3) for the robot's radius r (0 for a point)", above(0), {},
                    "m/s", "speed limit of the reference motion", sim_places));
  t.push_back(other(sim, "max_accel", K::number, std::nullopt, "2k m/s^2 (k as for max_speed)", above(0), {}, "m/s^2",
                    "acceleration limit of the reference motion", sim_places));
  t.push_back(other(sim, "max_turn_rate", K::number, std::nullopt, "max_speed / (2 max(r, 0.1 m)) rad/s", above(0), {},
                    "rad/s", "turn rate limit of the reference motion", sim_places));
  t.push_back(other(sim, "max_turn_accel", K::number, std::nullopt, "2 max_turn_rate rad/s^2", above(0), {}, "rad/s^2",
                    "angular acceleration limit of the reference motion", sim_places));
  t.push_back(other(sim, "density", K::number, ParamValue{1.0}, "", at_least(0), {}, "kg/m^2",
                    "density of the robot's pieces", sim_places));
  t.push_back(other(sim, "friction", K::number, ParamValue{0.3}, "", at_least(0), {}, "",
                    "Coulomb friction coefficient of the robot", sim_places));
  t.push_back(other(sim, "required_clearance", K::number, std::nullopt, "margin - tracking allowance", at_least(0), {},
                    "m", "smallest acceptable clearance during the run", sim_places));
  t.push_back(other(sim, "time_limit", K::number, std::nullopt, "reference duration + 5 s", above(0), {}, "s",
                    "simulated seconds before the run stops", sim_places));
  t.push_back(other(sim, "position_tolerance", K::number, std::nullopt, "0.02k m (k as for max_speed)", above(0), {},
                    "m", "distance from the goal position that counts as arrived", sim_places));
  t.push_back(other(sim, "angle_tolerance", K::number, ParamValue{0.02}, "", above(0), {}, "rad",
                    "difference from the goal heading that counts as arrived", sim_places));
  t.push_back(other(sim, "disturbance", K::choice, ParamValue{std::string("none")}, "", {}, {}, "",
                    "external force on the robot every step", sim_places, {"none", "constant", "noise"}));
  t.push_back(other(sim, "disturbance_force_x", K::number, ParamValue{0.0}, "", {}, {}, "N",
                    "x of the constant disturbance force", sim_places));
  t.push_back(other(sim, "disturbance_force_y", K::number, ParamValue{0.0}, "", {}, {}, "N",
                    "y of the constant disturbance force", sim_places));
  t.push_back(other(sim, "disturbance_noise", K::number, ParamValue{0.0}, "", at_least(0), {}, "N",
                    "standard deviation per axis of the noise disturbance", sim_places));
  t.push_back(other(sim, "disturbance_seed", K::integer, ParamValue{0.0}, "", at_least(0), at_most(kLargestInt), "",
                    "random seed of the noise disturbance (runs are reproducible)", sim_places));
  // --- render ----------------------------------------------------------------------------
  t.push_back(other(render, "width", K::integer, ParamValue{1280.0}, "", at_least(16), at_most(16384), "px",
                    "image width", in_scenario | as_flag | in_sweep));
  t.push_back(other(render, "height", K::integer, ParamValue{720.0}, "", at_least(16), at_most(16384), "px",
                    "image height", in_scenario | as_flag | in_sweep));
  t.push_back(other(render, "fps", K::number, ParamValue{30.0}, "", above(0), {}, "1/s",
                    "video frames per simulated second", in_scenario | as_flag | in_sweep));
  t.push_back(other(render, "every", K::integer, ParamValue{1.0}, "", at_least(1), at_most(kLargestInt), "",
                    "keep every n-th frame only", in_scenario | as_flag));
  t.push_back(other(render, "names", K::boolean, std::nullopt,
                    "auto: the names the scenario gives its obstacles, where they fit", {}, {}, "",
                    "label obstacles with their names (true: every obstacle's, generated ones too, where it fits; "
                    "false: none)",
                    in_scenario | as_flag));
  t.push_back(other(render, "view", K::choice, ParamValue{std::string("whole")}, "", {}, {}, "",
                    "video frames: the whole world, or a camera following the robot (about 40 px across) with the "
                    "world as an inset map",
                    in_scenario | as_flag, {"whole", "follow"}));
  t.push_back(other(render, "layers", K::string, ParamValue{std::string("auto")}, "", {}, {}, "",
                    "the layers drawn, a comma-separated list; auto: every layer the pictures have, the roadmap "
                    "faded or left out where it is dense",
                    in_scenario | as_flag,
                    {"auto", "obstacles", "cso", "roadmap", "alternatives", "path", "endpoints", "trail", "robot",
                     "clearance", "overlay", "scale", "legend", "inset"}));
  t.push_back(other(render, "speed", K::number, std::nullopt, "auto: 1, or faster so that a video lasts at most 20 s",
                    above(0), at_most(1e6), "", "video speed-up: simulated seconds per second of video",
                    in_scenario | as_flag));
  return t;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// Optimal string alignment distance: insertions, deletions, substitutions and swaps of
/// two neighbouring characters each cost 1.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

bool matches(const std::string& pattern, std::string_view method) {
  if (!pattern.empty() && pattern.back() == '*') {
    return method.substr(0, pattern.size() - 1) == std::string_view(pattern).substr(0, pattern.size() - 1);
  }
  return pattern == method;
}

std::string quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  out += s;
  out += '"';
  return out;
}

}  // namespace

std::string_view to_string(Block b) {
  switch (b) {
    case Block::planner:
      return "planner";
    case Block::sim:
      return "sim";
    case Block::render:
      return "render";
  }
  return "planner";
}

std::string_view json_type(Kind k) {
  switch (k) {
    case Kind::number:
      return "number";
    case Kind::integer:
      return "integer";
    case Kind::boolean:
      return "boolean";
    case Kind::choice:
    case Kind::string:
      return "string";
  }
  return "string";
}

std::string OptionSpec::flag() const {
  std::string f = "--" + name;
  std::replace(f.begin(), f.end(), '_', '-');
  return f;
}

std::string OptionSpec::pointer() const {
  std::string out = "/";
  out += to_string(block);
  out += '/';
  out += name;
  return out;
}

const std::vector<OptionSpec>& option_table() {
  static const std::vector<OptionSpec> table = make_table();
  return table;
}

const OptionSpec* find_option(Block block, std::string_view name) {
  for (const OptionSpec& s : option_table()) {
    if (s.block == block && s.name == name) return &s;
  }
  return nullptr;
}

std::vector<const OptionSpec*> block_options(Block block) {
  std::vector<const OptionSpec*> out;
  for (const OptionSpec& s : option_table()) {
    if (s.block == block) out.push_back(&s);
  }
  return out;
}

std::vector<std::string> block_option_names(Block block) {
  std::vector<std::string> out;
  for (const OptionSpec* s : block_options(block)) out.push_back(s->name);
  return out;
}

namespace {
template <class T>
const T& declared_default(Block block, std::string_view name) {
  const OptionSpec* spec = find_option(block, name);
  const T* v = spec && spec->default_value ? std::get_if<T>(&*spec->default_value) : nullptr;
  if (v == nullptr) {
    throw std::logic_error("option " + std::string(to_string(block)) + "." + std::string(name) +
                           " has no constant default of that kind");
  }
  return *v;
}
}  // namespace

double default_number(Block block, std::string_view name) {
  return declared_default<double>(block, name);
}
bool default_bool(Block block, std::string_view name) {
  return declared_default<bool>(block, name);
}
std::string default_string(Block block, std::string_view name) {
  return declared_default<std::string>(block, name);
}

bool takes(const OptionSpec& spec, std::string_view method) {
  return std::any_of(spec.methods.begin(), spec.methods.end(),
                     [&](const std::string& p) { return matches(p, method); });
}

std::optional<ParamValue> default_for(const OptionSpec& spec, std::string_view method) {
  for (const auto& [pattern, value] : spec.method_defaults) {
    if (matches(pattern, method)) return value;
  }
  return spec.default_value;
}

std::string_view kind_name(const ParamValue& v) {
  if (std::holds_alternative<bool>(v)) return "boolean";
  if (std::holds_alternative<double>(v)) return "number";
  return "string";
}

std::string wrong_kind(const OptionSpec& spec, std::string_view got) {
  switch (spec.kind) {
    case Kind::number:
      return "expected a number, got " + std::string(got);
    case Kind::integer:
      return "expected an integer, got " + std::string(got);
    case Kind::boolean:
      return "expected a boolean, got " + std::string(got);
    case Kind::choice:
    case Kind::string:
      break;
  }
  return "expected a string, got " + std::string(got);
}

std::string check_option(const OptionSpec& spec, ParamValue& value) {
  switch (spec.kind) {
    case Kind::boolean:
      if (!std::holds_alternative<bool>(value)) return wrong_kind(spec, kind_name(value));
      return "";
    case Kind::string: {
      const std::string* s = std::get_if<std::string>(&value);
      if (s == nullptr) return wrong_kind(spec, kind_name(value));
      if (spec.choices.empty()) return "";
      // A comma-separated list of choices: each item checked like a choice.
      for (std::size_t begin = 0; begin <= s->size();) {
        const std::size_t end = std::min(s->find(',', begin), s->size());
        const std::string item = s->substr(begin, end - begin);
        if (std::find(spec.choices.begin(), spec.choices.end(), item) == spec.choices.end()) {
          std::string message =
              "invalid item " + quoted(item) + " in " + quoted(*s) + "; expected a comma-separated list of ";
          for (std::size_t i = 0; i < spec.choices.size(); ++i) message += (i ? ", " : "") + quoted(spec.choices[i]);
          const std::string near = nearest_name(item, spec.choices);
          if (!near.empty()) message += "; did you mean " + quoted(near) + "?";
          return message;
        }
        begin = end + 1;
      }
      return "";
    }
    case Kind::choice: {
      const std::string* s = std::get_if<std::string>(&value);
      if (s == nullptr) return wrong_kind(spec, kind_name(value));
      if (std::find(spec.choices.begin(), spec.choices.end(), *s) != spec.choices.end()) return "";
      std::string message = "invalid value " + quoted(*s) + "; expected one of ";
      for (std::size_t i = 0; i < spec.choices.size(); ++i) message += (i ? ", " : "") + quoted(spec.choices[i]);
      const std::string near = nearest_name(*s, spec.choices);
      if (!near.empty()) message += "; did you mean " + quoted(near) + "?";
      return message;
    }
    case Kind::number:
    case Kind::integer: {
      const double* x = std::get_if<double>(&value);
      if (x == nullptr) return wrong_kind(spec, kind_name(value));
      if (!std::isfinite(*x)) return "number is not finite";
      if (spec.kind == Kind::integer && std::floor(*x) != *x) return "expected an integer, got " + format_number(*x);
      if (spec.min) {
        if (spec.min->inclusive && !(*x >= spec.min->value)) {
          return "must be >= " + format_number(spec.min->value) + ", got " + format_number(*x);
        }
        if (!spec.min->inclusive && !(*x > spec.min->value)) {
          return "must be > " + format_number(spec.min->value) + ", got " + format_number(*x);
        }
      }
      if (spec.max) {
        if (spec.max->inclusive && !(*x <= spec.max->value)) {
          return "must be <= " + format_number(spec.max->value) + ", got " + format_number(*x);
        }
        if (!spec.max->inclusive && !(*x < spec.max->value)) {
          return "must be < " + format_number(spec.max->value) + ", got " + format_number(*x);
        }
      }
      if (*x == 0.0) value = 0.0;  // -0 -> 0
      return "";
    }
  }
  return "";
}

ParamValue parse_text(std::string_view text) {
  if (text == "true") return true;
  if (text == "false") return false;
  double x = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;  // "+1" as a number too
  const auto [ptr, ec] = std::from_chars(b, e, x);
  if (b != e && ec == std::errc() && ptr == e && std::isfinite(x)) return x;
  return std::string(text);
}

std::string range_text(const OptionSpec& spec) {
  const auto& lo = spec.min;
  const auto& hi = spec.max;
  if (lo && hi) {
    return std::string("in ") + (lo->inclusive ? "[" : "(") + format_number(lo->value) + ", " +
           format_number(hi->value) + (hi->inclusive ? "]" : ")");
  }
  if (lo) return std::string(lo->inclusive ? ">= " : "> ") + format_number(lo->value);
  if (hi) return std::string(hi->inclusive ? "<= " : "< ") + format_number(hi->value);
  return "";
}

std::string value_text(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const double* d = std::get_if<double>(&v)) return format_number(*d);
  return std::get<std::string>(v);
}

std::string default_words(const OptionSpec& spec, std::string_view method) {
  if (!method.empty()) {
    for (const auto& [pattern, value] : spec.method_defaults) {
      if (matches(pattern, method)) return value_text(value);
    }
  }
  if (!spec.default_text.empty()) return spec.default_text;
  if (spec.default_value) return value_text(*spec.default_value);
  return "";
}

std::string format_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "infinity" : "-infinity";
  char buf[64];
  const double a = std::fabs(v);
  if (v == 0.0 || (a >= 1e-4 && a < 1e6)) {
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
    return std::string(buf, r.ptr);
  }
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  std::string s(buf, r.ptr);
  // "2e+06" -> "2e6", "1.5e-07" -> "1.5e-7"
  const auto e = s.find('e');
  std::string mantissa = s.substr(0, e);
  std::string exponent = s.substr(e + 1);
  bool neg = false;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    neg = exponent[0] == '-';
    exponent.erase(0, 1);
  }
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return mantissa + "e" + (neg ? "-" : "") + exponent;
}

std::string nearest_name(const std::string& word, const std::vector<std::string>& known) {
  const std::string w = lower(word);
  const std::size_t threshold = std::max<std::size_t>(2, w.size() / 3);
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : known) {
    const std::size_t d = edit_distance(w, lower(candidate));
    // Replacing every character of a short word is no suggestion at all.
    if (d > threshold || (d >= w.size() && d > 0)) continue;
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

}  // namespace freeway::opts
