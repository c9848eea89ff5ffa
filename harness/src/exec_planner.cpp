// The exec planner: an external program asked for a plan through its standard streams
// (the protocol is docs/external-planners.md), and the exact check of external plans.

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <mutex>
#include <set>
#include <sstream>

#include "external.hpp"
#include "freeway/core/motion_check.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/plan_io.hpp"
#include "harness_detail.hpp"
#include "process.hpp"

namespace freeway::harness::detail {

using nlohmann::json;

namespace {

json points_json(const Polygon& p) {
  json out = json::array();
  for (const Vec2& v : p.vertices) out.push_back(vec_json(v));
  return out;
}

json pieces_json(const std::vector<Polygon>& pieces) {
  json out = json::array();
  for (const Polygon& p : pieces) out.push_back(points_json(p));
  return out;
}

json value_json(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const double* d = std::get_if<double>(&v)) return *d;
  return std::get<std::string>(v);
}

/// The program's environment: the few variables docs/external-planners.md names.
std::vector<std::string> minimal_environment() {
  std::vector<std::string> env;
  const char* path = std::getenv("PATH");
  env.push_back(std::string("PATH=") + (path ? path : "/usr/local/bin:/usr/bin:/bin"));
  for (const char* name : {"HOME", "TMPDIR"}) {
    if (const char* v = std::getenv(name)) env.push_back(std::string(name) + "=" + v);
  }
  env.emplace_back("LANG=C.UTF-8");
  env.emplace_back("LC_ALL=C.UTF-8");
  return env;
}

std::string seconds_text(double s) {
  std::ostringstream o;
  o << std::setprecision(6) << s;
  return o.str();
}

/// "; standard error: LINE | LINE" (the last lines), or "" when it wrote none.
std::string stderr_note(const std::string& text) {
  const std::string tail = last_lines(text, kExecStderrLines);
  if (tail.find_first_not_of(" \t\r\n") == std::string::npos) return "";
  std::string joined;
  std::istringstream lines(tail);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    joined += (joined.empty() ? "" : " | ") + line;
  }
  return "; standard error: " + joined;
}

std::string issues_text(const scenarios::InputError& e) {
  std::string out;
  for (const scenarios::InputIssue& i : e.issues()) out += (out.empty() ? "" : "; ") + i.to_string();
  return out;
}

bool same_pose(const Pose& a, const Pose& b) {
  constexpr double tol = 1e-9;
  const double scale = std::max({1.0, std::fabs(b.x), std::fabs(b.y)});
  const double turn = std::remainder(a.theta - b.theta, 2 * M_PI);
  return std::fabs(a.x - b.x) <= tol * scale && std::fabs(a.y - b.y) <= tol * scale && std::fabs(turn) <= 1e-9;
}

std::string pose_words(const Pose& p) {
  std::ostringstream o;
  o << std::setprecision(10) << "(" << p.x << ", " << p.y << ", " << p.theta << ")";
  return o.str();
}

class ExecPlanner : public planner::Planner {
 public:
  Plan plan(const Scenario& s, const ParamMap& options) override {
    ProcessSpec spec;
    try {
      spec.argv = parse_command(param_string(options, "command", ""));
    } catch (const std::invalid_argument& e) {
      // A well-formed request the planner cannot serve: like a program that cannot start.
      throw ExternalPlannerError(e.what());
    }
    spec.env = minimal_environment();
    spec.input = planner_request(s, options).dump() + "\n";
    const double limit = param_number(options, "time_limit", 0.0);
    if (limit > 0) spec.time_limit = limit;
    spec.output_limit = kExecOutputLimit;
    const std::string program = spec.argv.front();
    const ProcessResult r = run_process(spec);
    const std::string note = stderr_note(r.stderr_);
    Plan plan;
    plan.scenario = s.name;
    plan.method = "exec";
    plan.margin = std::max(0.0, param_number(options, "margin", 0.0));
    plan.stats.query_ms = r.seconds * 1000.0;
    switch (r.end) {
      case ProcessResult::End::not_started:
        throw ExternalPlannerError(r.error);
      case ProcessResult::End::timed_out:
        plan.status = PlanStatus::timeout;
        plan.message = "time limit of " + seconds_text(limit) + " s reached: " + program +
                       " gave no plan and its process group was killed" + note;
        return plan;
      case ProcessResult::End::output_limit:
        throw ExternalPlannerError(program + " wrote more than " + std::to_string(kExecOutputLimit) +
                                   " bytes on its standard output; its process group was killed" + note);
      case ProcessResult::End::signaled:
        throw ExternalPlannerError(program + " was killed by " + signal_text(r.code) + note);
      case ProcessResult::End::exited:
        if (r.code != 0) throw ExternalPlannerError(program + " exited with status " + std::to_string(r.code) + note);
        break;
    }
    const std::string where = "standard output of " + program;
    Plan answer;
    try {
      answer = scenarios::plan_from_json(scenarios::parse_json(r.output, where), where);
    } catch (const scenarios::InputError& e) {
      throw ExternalPlannerError("not a freeway/plan@1 object: " + issues_text(e) + note);
    }
    if (answer.found()) {
      if (!same_pose(answer.waypoints.front(), s.start)) {
        throw ExternalPlannerError(where + ": /waypoints/0: the plan starts at " +
                                   pose_words(answer.waypoints.front()) + ", not at the start " + pose_words(s.start));
      }
      if (!same_pose(answer.waypoints.back(), s.goal)) {
        throw ExternalPlannerError(where + ": /waypoints/" + std::to_string(answer.waypoints.size() - 1) +
                                   ": the plan ends at " + pose_words(answer.waypoints.back()) + ", not at the goal " +
                                   pose_words(s.goal));
      }
    }
    // What freeway reports is measured here, not taken from the program: the length of the
    // translations and the exact clearance of the motion.
    plan.status = answer.status;
    plan.message = answer.message;
    plan.search = answer.search;
    plan.waypoints = std::move(answer.waypoints);
    plan.motions = std::move(answer.motions);
    plan.alternatives = std::move(answer.alternatives);
    plan.stats.nodes = answer.stats.nodes;
    plan.stats.edges = answer.stats.edges;
    plan.stats.expanded = answer.stats.expanded;
    if (plan.found()) {
      plan.length = path_length(plan.waypoints);
      const MotionCheck c = check_motion(s, plan.waypoints, plan.motions);
      if (std::isfinite(c.min_clearance)) plan.min_clearance = c.min_clearance;
    }
    return plan;
  }
};

std::mutex& external_mutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& external_names() {
  static std::set<std::string> names{"exec"};
  return names;
}

}  // namespace

std::vector<std::string> parse_command(const std::string& text) {
  if (text.empty()) {
    throw std::invalid_argument(
        "no program to run: give --command PROGRAM [ARG ...] (a sweep entry: \"command\": "
        "[\"PROGRAM\", \"ARG\", ...])");
  }
  if (text.front() != '[') return {text};
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_array()) throw std::invalid_argument("command: not a JSON array of strings: " + text);
  std::vector<std::string> argv;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string()) {
      throw std::invalid_argument("command: element " + std::to_string(i) + " is not a string: " + j[i].dump());
    }
    argv.push_back(j[i].get<std::string>());
  }
  if (argv.empty() || argv.front().empty()) throw std::invalid_argument("command: the program name is empty");
  return argv;
}

json planner_request(const Scenario& s, const ParamMap& options) {
  json scenario;
  scenario["format"] = "freeway/scenario@1";
  scenario["name"] = s.name;
  scenario["bounds"] = {s.bounds.min.x, s.bounds.min.y, s.bounds.max.x, s.bounds.max.y};
  if (!s.robot.is_point()) scenario["robot"] = {{"polygon", points_json(s.robot.polygon)}};
  json obstacles = json::array(), obstacle_pieces = json::array();
  for (const Obstacle& o : s.obstacles) {
    obstacles.push_back({{"name", o.name}, {"polygon", points_json(o.polygon)}});
    obstacle_pieces.push_back(pieces_json(o.pieces));
  }
  scenario["obstacles"] = std::move(obstacles);
  scenario["start"] = pose_json(s.start);
  scenario["goal"] = pose_json(s.goal);
  json opts = json::object();
  for (const auto& [name, value] : options) {
    if (name != "command") opts[name] = value_json(value);
  }
  const double limit = param_number(options, "time_limit", 0.0);
  json request;
  request["format"] = kPlannerRequestFormat;
  request["scenario"] = std::move(scenario);
  request["pieces"] = {{"robot", pieces_json(s.robot.pieces)}, {"obstacles", std::move(obstacle_pieces)}};
  request["options"] = std::move(opts);
  request["time_limit"] = limit > 0 ? json(limit) : json(nullptr);
  request["seed"] = static_cast<std::int64_t>(param_number(options, "seed", 0.0));
  return request;
}

void register_planners() {
  static std::once_flag once;
  std::call_once(once, [] {
    planner::PlannerInfo info;
    info.name = "exec";
    info.summary =
        "an external program: the request (scenario, options, time limit, seed) on its standard input, a "
        "freeway/plan@1 plan on its standard output (docs/external-planners.md)";
    info.params = planner::declared_params("exec", {"command", "margin", "seed", "time_limit", "node_budget"});
    info.make = [] { return std::make_unique<ExecPlanner>(); };
    planner::add_planner(std::move(info));
  });
}

bool external_method(const std::string& method) {
  std::lock_guard<std::mutex> lock(external_mutex());
  return external_names().count(method) != 0;
}

void mark_external(const std::string& method) {
  std::lock_guard<std::mutex> lock(external_mutex());
  external_names().insert(method);
}

std::optional<std::string> external_collision(const Scenario& s, const Plan& plan) {
  if (!plan.found() || plan.waypoints.empty()) return std::nullopt;
  const MotionCheck c = check_motion(s, plan.waypoints, plan.motions);
  if (c.collision_free || c.penetration <= kGrazeTolerance) return std::nullopt;
  const std::size_t k = c.collision_segment.value_or(0);
  std::ostringstream m;
  m << std::setprecision(6) << "exact check: motion " << k << " passes through obstacle \"" << c.collision_obstacle
    << "\" (penetration " << c.penetration << " m)";
  if (k + 1 < plan.waypoints.size()) {
    m << " between " << pose_words(plan.waypoints[k]) << " and " << pose_words(plan.waypoints[k + 1]);
  }
  return m.str();
}

}  // namespace freeway::harness::detail
