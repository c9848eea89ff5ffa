#include "freeway/harness/commands.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "external.hpp"
#include "freeway/core/options.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "harness_detail.hpp"

namespace freeway::harness {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string pose_text(const Pose& p) {
  std::ostringstream s;
  s << std::setprecision(6) << '(' << p.x << ", " << p.y << ", " << p.theta << ')';
  return s.str();
}

nlohmann::ordered_json number_json(double v) {
  if (std::floor(v) == v && std::fabs(v) < 9e15) return static_cast<std::int64_t>(v);
  return v;
}

nlohmann::ordered_json value_json(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const double* d = std::get_if<double>(&v)) return number_json(*d);
  return std::get<std::string>(v);
}

}  // namespace

namespace detail {

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

bool write_file(const std::string& path, const std::string& text, std::ostream& err) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f || !(f << text) || !f.flush()) {
      err << "freeway: cannot write " << path << "\n";
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    err << "freeway: cannot write " << path << "\n";
    return false;
  }
  return true;
}

std::optional<Plan> make_plan(const Scenario& s, const std::optional<std::string>& method_arg, ParamMap overrides,
                              bool with_geometry, std::string& error, bool* external_failure) {
  register_planners();
  const std::string method = method_arg ? *method_arg : param_string(s.planner, "method", std::string("cso"));
  const planner::PlannerInfo* info = planner::find_planner(method);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& p : planner::registry()) names.push_back(p.name);
    std::string near = scenarios::nearest_name(method, names);
    error = "unknown method \"" + method + "\"";
    if (!near.empty()) error += "; did you mean \"" + near + "\"?";
    error += " (see `freeway methods`)";
    return std::nullopt;
  }
  if (with_geometry && !overrides.count("geometry")) {
    for (const auto& spec : info->params) {
      if (spec.name == "geometry") overrides["geometry"] = true;
    }
  }
  ParamMap options;
  try {
    options = planner::resolve_options(*info, s.planner, overrides);
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return std::nullopt;
  }
  try {
    return planner::run_planner(*info, s, options);
  } catch (const ExternalPlannerError& e) {
    error = "method " + method + " failed: " + e.what();
    if (external_failure) *external_failure = true;
    return std::nullopt;
  } catch (const std::exception& e) {
    // Planners report expected outcomes as statuses; what they throw is a request they
    // cannot serve (for example a grid resolution too fine for memory).
    error = "method " + method + " cannot plan this request: " + e.what();
    return std::nullopt;
  }
}

std::string plan_text(const Plan& p) {
  return scenarios::plan_to_json(p).dump(2) + "\n";
}

}  // namespace detail

std::string summary_line(const Scenario& s) {
  std::size_t obstacle_vertices = 0, pieces = 0;
  for (const Obstacle& o : s.obstacles) {
    obstacle_vertices += o.polygon.size();
    pieces += o.pieces.size();
  }
  std::ostringstream line;
  line << s.name << ": " << s.obstacles.size() << " obstacles (" << obstacle_vertices << " vertices, " << pieces
       << " convex pieces), robot ";
  if (s.robot.is_point()) {
    line << "point";
  } else {
    line << "polygon (" << s.robot.polygon.size() << " vertices, radius " << fmt(s.robot.radius()) << " m)";
  }
  line << ", bounds [" << fmt(s.bounds.min.x) << ", " << fmt(s.bounds.min.y) << ", " << fmt(s.bounds.max.x) << ", "
       << fmt(s.bounds.max.y) << "], start " << pose_text(s.start) << ", goal " << pose_text(s.goal);
  return line.str();
}

int validate(const std::vector<std::string>& files, std::ostream& out, std::ostream& err) {
  int code = exit_ok;
  for (const std::string& f : files) {
    try {
      Scenario s = scenarios::load_scenario(f);
      out << f << ": ok: " << summary_line(s) << "\n";
    } catch (const scenarios::InputError& e) {
      for (const auto& issue : e.issues()) err << issue.to_string() << "\n";
      code = exit_bad_input;
    }
  }
  return code;
}

int plan(const PlanCommand& cmd, std::ostream& out, std::ostream& err) {
  Scenario s;
  try {
    s = scenarios::load_scenario(cmd.scenario_path);
  } catch (const scenarios::InputError& e) {
    for (const auto& issue : e.issues()) err << issue.to_string() << "\n";
    return exit_bad_input;
  }
  std::string error;
  bool external_failure = false;
  std::optional<Plan> p =
      detail::make_plan(s, cmd.method, cmd.overrides, !cmd.visuals.still.empty(), error, &external_failure);
  if (!p) {
    err << cmd.scenario_path << ": " << (external_failure ? "error: " : "") << error << "\n";
    return external_failure ? exit_negative : exit_bad_input;
  }
  const std::string text = detail::plan_text(*p);
  if (cmd.output.empty()) {
    out << text;
  } else if (!detail::write_file(cmd.output, text, err)) {
    return exit_bad_input;
  }
  render_plan_still(s, *p, cmd.visuals, err);
  if (!p->found()) {
    err << s.name << ": " << to_string(p->status);
    if (!p->message.empty()) err << ": " << p->message;
    err << "\n";
    return exit_negative;
  }
  return exit_ok;
}

namespace {

nlohmann::ordered_json bound_json(const std::optional<opts::Bound>& b) {
  if (!b) return nullptr;
  return {{"value", b->value}, {"inclusive", b->inclusive}};
}

}  // namespace

nlohmann::ordered_json methods_json() {
  detail::register_planners();
  nlohmann::ordered_json planners = nlohmann::ordered_json::array();
  for (const auto& info : planner::registry()) {
    nlohmann::ordered_json params = nlohmann::ordered_json::array();
    for (const auto& spec : info.params) {
      const opts::OptionSpec& o = *spec.option;
      nlohmann::ordered_json p;
      p["name"] = o.name;
      p["kind"] = o.kind == opts::Kind::choice    ? "choice"
                  : o.kind == opts::Kind::integer ? "integer"
                                                  : std::string(opts::json_type(o.kind));
      const std::optional<ParamValue> def = opts::default_for(o, info.name);
      p["default"] = def ? value_json(*def) : nlohmann::ordered_json(nullptr);
      p["default_words"] = opts::default_words(o, info.name);
      p["min"] = bound_json(o.min);
      p["max"] = bound_json(o.max);
      p["choices"] = o.choices;
      p["unit"] = o.unit;
      p["doc"] = o.doc;
      p["flag"] = o.flag();
      params.push_back(std::move(p));
    }
    planners.push_back({{"name", info.name}, {"summary", info.summary}, {"params", std::move(params)}});
  }
  return {{"format", "freeway/methods@1"}, {"planners", std::move(planners)}};
}

int list_methods(std::ostream& out) {
  detail::register_planners();
  for (const auto& info : planner::registry()) {
    out << info.name << " - " << info.summary << "\n";
    for (const auto& spec : info.params) {
      const opts::OptionSpec& o = *spec.option;
      out << "    " << o.name << " (" << opts::json_type(o.kind);
      if (!o.choices.empty()) {
        out << " one of";
        for (const auto& c : o.choices) out << " " << c;
      }
      const std::string range = opts::range_text(o);
      if (!range.empty()) out << " " << range;
      if (!o.unit.empty()) out << ", " << o.unit;
      out << ", default " << opts::default_words(o, info.name) << "): " << o.doc << "\n";
    }
  }
  return exit_ok;
}

namespace {

/// The scenario schema without its option blocks ($defs planner, sim and render are
/// null here and generated from the option table) and without expectOverride (`expect`'s
/// fields, made from it).
constexpr std::string_view kScenarioSchemaFrame = R"json({
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "$id": "https://freeway.invalid/schemas/scenario@1.json",
  "title": "freeway scenario (format freeway/scenario@1)",
  "description": "A robot, a 2D polygonal world and a start/goal query. Lengths in metres, angles in radians.",
  "type": "object",
  "additionalProperties": false,
  "required": [
    "format",
    "name",
    "bounds",
    "start",
    "goal"
  ],
  "properties": {
    "format": {
      "const": "freeway/scenario@1"
    },
    "name": {
      "type": "string",
      "minLength": 1
    },
    "description": {
      "type": "string"
    },
    "bounds": {
      "description": "[xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax (not expressible here; the loader checks it).",
      "type": "array",
      "prefixItems": [
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "$ref": "#/$defs/coordinate"
        }
      ],
      "items": false,
      "minItems": 4
    },
    "robot": {
      "$ref": "#/$defs/robot"
    },
    "obstacles": {
      "type": "array",
      "items": {
        "$ref": "#/$defs/obstacle"
      },
      "default": []
    },
    "start": {
      "$ref": "#/$defs/pose"
    },
    "goal": {
      "$ref": "#/$defs/pose"
    },
    "map": {
      "$ref": "#/$defs/map"
    },
    "planner": {
      "$ref": "#/$defs/planner"
    },
    "sim": {
      "$ref": "#/$defs/sim"
    },
    "render": {
      "$ref": "#/$defs/render"
    },
    "expect": {
      "$ref": "#/$defs/expect"
    }
  },
  "$defs": {
    "coordinate": {
      "type": "number",
      "minimum": -1000000.0,
      "maximum": 1000000.0,
      "description": "A coordinate, metres, within ±1e6."
    },
    "point": {
      "type": "array",
      "prefixItems": [
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "$ref": "#/$defs/coordinate"
        }
      ],
      "items": false,
      "minItems": 2
    },
    "pose": {
      "description": "[x, y, theta] or [x, y] (theta = 0); metres and radians. Must lie inside the closed bounds.",
      "type": "array",
      "prefixItems": [
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "type": "number"
        }
      ],
      "items": false,
      "minItems": 2
    },
    "polygon": {
      "description": "Vertices of a simple polygon of positive area, in either orientation, first vertex not repeated.",
      "type": "array",
      "items": {
        "$ref": "#/$defs/point"
      },
      "minItems": 3
    },
    "rect": {
      "description": "[x, y, w, h]: the rectangle [x, x+w] x [y, y+h], w and h > 0.",
      "type": "array",
      "prefixItems": [
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "type": "number",
          "exclusiveMinimum": 0,
          "maximum": 1000000.0
        },
        {
          "type": "number",
          "exclusiveMinimum": 0,
          "maximum": 1000000.0
        }
      ],
      "items": false,
      "minItems": 4
    },
    "robot": {
      "type": "object",
      "additionalProperties": false,
      "required": [
        "polygon"
      ],
      "properties": {
        "polygon": {
          "$ref": "#/$defs/polygon",
          "description": "Robot outline in its own frame at theta = 0; the reference point is the origin."
        }
      }
    },
    "obstacle": {
      "type": "object",
      "additionalProperties": false,
      "properties": {
        "name": {
          "type": "string",
          "minLength": 1,
          "description": "Unique; default \"obstacle-<index>\"."
        },
        "polygon": {
          "$ref": "#/$defs/polygon"
        },
        "rect": {
          "$ref": "#/$defs/rect"
        },
        "motion": {
          "$ref": "#/$defs/motion"
        }
      },
      "oneOf": [
        {
          "required": [
            "polygon"
          ]
        },
        {
          "required": [
            "rect"
          ]
        }
      ]
    },
    "motion": {
      "description": "A keyframed rigid motion: at time t the obstacle is its polygon rotated by dtheta(t) about the pivot, then translated by (dx(t), dy(t)), each interpolated linearly between keyframes.",
      "type": "object",
      "additionalProperties": false,
      "required": [
        "keyframes"
      ],
      "properties": {
        "keyframes": {
          "description": "[t, dx, dy, dtheta] rows (s, m, m, rad), times strictly increasing (not expressible here; the loader checks it); [0, 0, 0, 0] is put first when the first time is later than 0.",
          "type": "array",
          "minItems": 1,
          "items": {
            "$ref": "#/$defs/keyframe"
          }
        },
        "repeat": {
          "description": "After the last keyframe: hold it (once), jump back to the first (loop: the first and last poses must be equal) or play backwards and forwards (ping-pong).",
          "type": "string",
          "enum": [
            "once",
            "loop",
            "ping-pong"
          ],
          "default": "once"
        },
        "pivot": {
          "$ref": "#/$defs/point",
          "description": "Centre of the rotation, world coordinates; default: the polygon's area centroid."
        }
      }
    },
    "keyframe": {
      "type": "array",
      "prefixItems": [
        {
          "type": "number",
          "minimum": 0,
          "maximum": 1000000.0
        },
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "$ref": "#/$defs/coordinate"
        },
        {
          "type": "number"
        }
      ],
      "items": false,
      "minItems": 4
    },
    "map": {
      "type": "object",
      "additionalProperties": false,
      "required": [
        "movingai"
      ],
      "properties": {
        "movingai": {
          "type": "string",
          "minLength": 1,
          "description": "MovingAI .map file, relative to the scenario's folder; must exist."
        },
        "cell": {
          "type": "number",
          "exclusiveMinimum": 0,
          "default": 1.0,
          "description": "Cell size, metres."
        }
      }
    },
    "planner": null,
    "sim": null,
    "render": null,
    "expect": {
      "type": "object",
      "additionalProperties": false,
      "properties": {
        "status": {
          "description": "Expected planner status.",
          "type": "string",
          "enum": [
            "found",
            "no_path",
            "invalid_start",
            "invalid_goal",
            "timeout"
          ]
        },
        "length": {
          "type": "number",
          "minimum": 0,
          "description": "Expected path length, metres."
        },
        "tol": {
          "type": "number",
          "exclusiveMinimum": 0,
          "description": "Absolute tolerance on length (metres) and arrival_time (s), default 1e-6."
        },
        "min_clearance": {
          "type": "number",
          "description": "Expected lower bound of the path clearance, metres."
        },
        "verdict": {
          "description": "Expected execution verdict.",
          "type": "string",
          "enum": [
            "pass",
            "fail"
          ]
        },
        "arrival_time": {
          "type": "number",
          "minimum": 0,
          "description": "Expected arrival time of the timed plan at the goal (its last time), s."
        },
        "methods": {
          "type": "object",
          "description": "Per-method overrides: each starts from the fields above and replaces those it names.",
          "propertyNames": {
            "minLength": 1
          },
          "additionalProperties": {
            "$ref": "#/$defs/expectOverride"
          }
        }
      }
    },
    "expectOverride": null
  }
})json";

/// The JSON Schema of one option block, from the option table.
nlohmann::ordered_json block_schema(opts::Block block) {
  nlohmann::ordered_json props = nlohmann::ordered_json::object();
  for (const opts::OptionSpec* o : opts::block_options(block)) {
    nlohmann::ordered_json p;
    p["type"] = std::string(opts::json_type(o->kind));
    if (!o->choices.empty() && o->kind == opts::Kind::string) {
      // A comma-separated list of the choices.
      std::string item;
      for (const std::string& c : o->choices) item += (item.empty() ? "" : "|") + c;
      p["pattern"] = "^(" + item + ")(,(" + item + "))*$";
    } else if (!o->choices.empty()) {
      p["enum"] = o->choices;
    }
    if (o->min) p[o->min->inclusive ? "minimum" : "exclusiveMinimum"] = number_json(o->min->value);
    if (o->max) p[o->max->inclusive ? "maximum" : "exclusiveMaximum"] = number_json(o->max->value);
    if (o->default_value && o->default_text.empty() && o->method_defaults.empty()) {
      p["default"] = value_json(*o->default_value);
    }
    std::string description = o->doc;
    if (!o->unit.empty()) description += " (" + o->unit + ")";
    if (!o->default_text.empty()) description += "; default: " + o->default_text;
    if (!o->methods.empty()) {
      std::string methods;
      for (const std::string& m : o->methods) methods += (methods.empty() ? "" : ", ") + m;
      description += "; methods: " + methods;
    }
    p["description"] = description;
    props[o->name] = std::move(p);
  }
  nlohmann::ordered_json def;
  def["type"] = "object";
  def["additionalProperties"] = false;
  def["properties"] = std::move(props);
  return def;
}

}  // namespace

std::string scenario_schema() {
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(kScenarioSchemaFrame);
  for (const opts::Block b : {opts::Block::planner, opts::Block::sim, opts::Block::render}) {
    doc["$defs"][std::string(opts::to_string(b))] = block_schema(b);
  }
  // A per-method override names the same fields as `expect`, without further overrides.
  nlohmann::ordered_json override_def = doc["$defs"]["expect"];
  override_def["properties"].erase("methods");
  doc["$defs"]["expectOverride"] = std::move(override_def);
  return doc.dump(2) + "\n";
}

int print_schema(std::ostream& out) {
  out << scenario_schema();
  return exit_ok;
}

}  // namespace freeway::harness
