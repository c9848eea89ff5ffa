// Sweep results as OMPL benchmark logs (the grammar of OMPL's doc/markdown/benchmark.md).

#include "freeway/harness/ompl_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include "harness_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// One word: whitespace becomes '_' (the log's experiment name and host are single tokens).
std::string one_word(const std::string& s, const std::string& fallback) {
  std::string out;
  for (char c : s) out += std::isspace(static_cast<unsigned char>(c)) ? '_' : c;
  return out.empty() ? fallback : out;
}

/// A single line (no newline), for names and settings.
std::string one_line(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '\n' || c == '\r') ? ' ' : c;
  return out;
}

std::string real(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string real_or_empty(const std::optional<double>& v) {
  return v ? real(*v) : std::string();
}
template <typename Int>
std::string integer_or_empty(const std::optional<Int>& v) {
  return v ? std::to_string(*v) : std::string();
}

std::string boolean(bool b) {
  return b ? "1" : "0";
}

/// OMPL's PlannerStatus values for a record.
int status_value(const RunRecord& rec) {
  if (rec.status == "timeout") return 4;
  if (rec.status != "ok") return 7;  // error, crashed: Crash
  const std::string plan = rec.plan ? rec.plan->status : "";
  if (plan == "found") return 6;
  if (plan == "invalid_start") return 1;
  if (plan == "invalid_goal") return 2;
  if (plan == "timeout") return 4;
  if (plan == "no_path") return 8;  // Abort: no solution for another reason than time
  return 0;
}

std::vector<std::string> run_values(const RunRecord& rec) {
  const std::optional<PlanRecord>& plan = rec.plan;
  const std::optional<SimRecord>& sim = rec.sim;
  const bool found = rec.found();
  std::vector<std::string> v;
  const RunTimings& t = rec.timings;
  v.push_back(t.plan_ms ? real(*t.plan_ms / 1000.0) : real(t.total_ms / 1000.0));  // time
  v.push_back(boolean(found));                                                     // solved
  v.push_back(boolean(false));                                                     // approximate solution
  v.push_back(found ? real_or_empty(plan->length) : "");                           // solution length
  v.push_back(found ? real_or_empty(plan->min_clearance) : "");                    // solution clearance
  v.push_back(found && plan->waypoints ? std::to_string(std::max<std::size_t>(1, *plan->waypoints) - 1)
                                       : "");                                // solution segments
  v.push_back(std::to_string(status_value(rec)));                            // status
  v.push_back(rec.verdict == "pass" ? "0" : "1");                            // verdict
  v.push_back(sim ? real_or_empty(sim->min_clearance) : "");                 // simulated clearance
  v.push_back(sim ? integer_or_empty(sim->contacts) : "");                   // contacts
  v.push_back(sim && sim->reached_goal ? boolean(*sim->reached_goal) : "");  // reached goal
  v.push_back(sim ? real_or_empty(sim->max_tracking_error) : "");            // max tracking error
  v.push_back(t.sim_ms ? real(*t.sim_ms / 1000.0) : "");                     // execution time
  v.push_back(plan ? integer_or_empty(plan->nodes) : "");                    // graph states
  v.push_back(plan ? integer_or_empty(plan->edges) : "");                    // graph motions
  v.push_back(std::to_string(rec.run.seed));                                 // seed
  return v;
}

std::string setting(const ParamValue& v) {
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return json(std::get<double>(v)).dump();
}

}  // namespace

const std::vector<std::string>& ompl_run_properties() {
  static const std::vector<std::string> p = {"time REAL",
                                             "solved BOOLEAN",
                                             "approximate solution BOOLEAN",
                                             "solution length REAL",
                                             "solution clearance REAL",
                                             "solution segments INTEGER",
                                             "status ENUM",
                                             "verdict ENUM",
                                             "simulated clearance REAL",
                                             "contacts INTEGER",
                                             "reached goal BOOLEAN",
                                             "max tracking error REAL",
                                             "execution time REAL",
                                             "graph states INTEGER",
                                             "graph motions INTEGER",
                                             "seed INTEGER"};
  return p;
}

std::string ompl_log(const std::string& experiment, const std::vector<const RunRecord*>& records,
                     const OmplLogInfo& info) {
  std::ostringstream o;
  // Planners in order of first appearance (records come sorted by run index).
  std::vector<std::string> labels;
  std::map<std::string, std::vector<const RunRecord*>> by_label;
  double total_seconds = 0;
  for (const RunRecord* r : records) {
    const std::string label = one_line(r->run.planner);
    if (!by_label.count(label)) labels.push_back(label);
    by_label[label].push_back(r);
    total_seconds += r->timings.total_ms / 1000.0;
  }
  std::size_t runs_per_planner = 0;
  for (const auto& [label, rs] : by_label) runs_per_planner = std::max(runs_per_planner, rs.size());
  static const RunRecord none;
  const RunRecord& first = records.empty() ? none : *records.front();
  const WorldSize& world = first.world;

  o << "freeway version " << one_word(info.version.empty() ? "0" : info.version, "0") << "\n";
  o << "Experiment " << one_word(experiment, "experiment") << "\n";
  o << "3 experiment properties\n";
  o << "obstacles INTEGER = " << world.obstacles << "\n";
  o << "obstacle_vertices INTEGER = " << world.obstacle_vertices << "\n";
  o << "robot_vertices INTEGER = " << world.robot_vertices << "\n";
  o << "Running on " << one_word(info.hostname, "localhost") << "\n";
  o << "Starting at " << one_line(info.date.empty() ? "1970-01-01T00:00:00Z" : info.date) << "\n";
  o << "<<<|\n";
  o << "freeway sweep run: scenario " << one_line(experiment) << ", family " << one_line(first.run.family) << "\n";
  o << "origin " << one_line(first.run.origin) << "\n";
  o << "planning in Cartesian space, execution checked in Box2D\n";
  o << "|>>>\n";
  o << "<<<|\n" << (info.cpuinfo.empty() ? "unknown" : one_line(info.cpuinfo)) << "\n|>>>\n";
  o << (records.empty() ? std::string("0") : std::to_string(first.run.seed)) << " is the random seed\n";
  o << real(info.time_limit) << " seconds per run\n";
  o << "0 MB per run\n";
  o << runs_per_planner << " runs per planner\n";
  o << real(total_seconds) << " seconds spent to collect the data\n";
  o << "2 enum types\n";
  o << "status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|Approximate solution|"
       "Exact solution|Crash|Abort\n";
  o << "verdict|pass|fail\n";
  o << labels.size() << " planners\n";
  const auto& props = ompl_run_properties();
  for (const std::string& label : labels) {
    const auto& rs = by_label[label];
    o << label << "\n";
    std::vector<std::string> settings;
    settings.push_back("method = " + one_line(rs.front()->run.method));
    for (const auto& [k, v] : rs.front()->run.options) settings.push_back(one_line(k) + " = " + one_line(setting(v)));
    o << settings.size() << " common properties\n";
    for (const auto& s : settings) o << s << "\n";
    o << props.size() << " properties for each run\n";
    for (const auto& p : props) o << p << "\n";
    o << rs.size() << " runs\n";
    for (const RunRecord* r : rs) {
      for (const std::string& value : run_values(*r)) o << value << "; ";
      o << "\n";
    }
    o << ".\n";
  }
  return o.str();
}

bool write_ompl_logs(const std::string& dir, const std::vector<RunRecord>& records, const OmplLogInfo& info,
                     std::ostream& err) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const RunRecord*>> by_scenario;
  for (const RunRecord& r : records) {
    const std::string& s = r.run.scenario;
    if (!by_scenario.count(s)) order.push_back(s);
    by_scenario[s].push_back(&r);
  }
  const fs::path folder = fs::path(dir) / "ompl";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) {
    err << "freeway: cannot create " << folder.string() << ": " << ec.message() << "\n";
    return false;
  }
  bool ok = true;
  for (const std::string& s : order) {
    std::string file;
    for (char c : s)
      file += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
    ok = detail::write_file((folder / (file + ".log")).string(), ompl_log(s, by_scenario[s], info), err) && ok;
  }
  return ok;
}

OmplLogInfo local_ompl_info() {
  OmplLogInfo info;
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) == 0 && host[0] != 0) info.hostname = one_word(host, "localhost");
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) info.cpuinfo = line.substr(colon + 2);
      break;
    }
  }
  return info;
}

}  // namespace freeway::harness
