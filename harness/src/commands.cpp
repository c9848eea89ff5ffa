#include "freeway/harness/commands.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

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

std::string param_text(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const double* d = std::get_if<double>(&v)) return fmt(*d);
  return std::get<std::string>(v);
}

}  // namespace

namespace detail {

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
                              bool with_geometry, std::string& error) {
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
  } catch (const std::exception& e) {
    // Planners report expected outcomes as statuses; what they throw is a request they
    // cannot serve (for example a grid resolution too fine for memory).
    error = "method " + method + " cannot plan this request: " + e.what();
    return std::nullopt;
  }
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
  std::optional<Plan> p = detail::make_plan(s, cmd.method, cmd.overrides, !cmd.visuals.still.empty(), error);
  if (!p) {
    err << cmd.scenario_path << ": " << error << "\n";
    return exit_bad_input;
  }
  const std::string text = scenarios::plan_to_json(*p).dump(2) + "\n";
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

int list_methods(std::ostream& out) {
  for (const auto& info : planner::registry()) {
    out << info.name << " - " << info.summary << "\n";
    for (const auto& spec : info.params) {
      out << "    " << spec.name << " (default " << param_text(spec.default_value) << ")";
      if (!spec.choices.empty()) {
        out << " one of";
        for (const auto& c : spec.choices) out << " " << c;
      }
      out << ": " << spec.help << "\n";
    }
  }
  return exit_ok;
}

}  // namespace freeway::harness
