// Reports of a sweep folder: summary.csv, summary.json, report.html (report_html.cpp) and
// the OMPL logs.

#include "freeway/harness/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include "freeway/harness/commands.hpp"
#include "freeway/harness/ompl_log.hpp"
#include "freeway/harness/sweep.hpp"
#include "freeway/scenarios/load.hpp"
#include "harness_detail.hpp"
#include "report_detail.hpp"

namespace freeway::harness {

using json = nlohmann::json;
namespace fs = std::filesystem;

std::optional<double> quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

namespace {

using namespace report_detail;

// ---------------------------------------------------------------------------------------
// CSV

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// A number as the record's JSON writes it; empty when absent.
std::string cell(const std::optional<double>& v) {
  return v ? json(*v).dump() : std::string();
}
template <typename Int>
std::string cell(const std::optional<Int>& v) {
  return v ? std::to_string(*v) : std::string();
}
std::string cell(const std::optional<bool>& v) {
  return v ? (*v ? "true" : "false") : std::string();
}
std::string cell(const std::optional<std::string>& v) {
  return v.value_or(std::string());
}

// ---------------------------------------------------------------------------------------
// Aggregates

json stats_of(const std::vector<double>& v) {
  if (v.empty()) return {{"n", 0}, {"median", nullptr}, {"p95", nullptr}, {"min", nullptr}, {"max", nullptr}};
  return {{"n", v.size()},
          {"median", *quantile(v, 0.5)},
          {"p95", *quantile(v, 0.95)},
          {"min", *std::min_element(v.begin(), v.end())},
          {"max", *std::max_element(v.begin(), v.end())}};
}

json aggregate(const std::vector<const RunRecord*>& rs, bool moving) {
  std::size_t ok = 0, error = 0, timeout = 0, crashed = 0, nfound = 0, npass = 0, nsim = 0, nfree = 0, checked = 0,
              met = 0;
  std::vector<double> len, pc, sc, pm, sm, ttg, wait;
  for (const RunRecord* r : rs) {
    const std::string& st = r->status;
    if (st == "ok")
      ++ok;
    else if (st == "timeout")
      ++timeout;
    else if (st == "crashed")
      ++crashed;
    else
      ++error;
    if (r->found()) ++nfound;
    if (r->passed()) ++npass;
    if (r->sim) {
      ++nsim;
      if (r->sim->contacts == std::uint64_t{0}) ++nfree;
    }
    if (r->expect.checked) {
      ++checked;
      if (r->expect.met) ++met;
    }
    if (auto v = length_of(*r)) len.push_back(*v);
    if (auto v = planned_clearance(*r)) pc.push_back(*v);
    if (auto v = sim_clearance(*r)) sc.push_back(*v);
    if (auto v = plan_ms(*r)) pm.push_back(*v);
    if (auto v = sim_ms(*r)) sm.push_back(*v);
    if (auto v = time_to_goal(*r)) ttg.push_back(*v);
    if (auto v = waiting_time(*r)) wait.push_back(*v);
  }
  const double n = static_cast<double>(rs.size());
  auto rate = [](std::size_t a, double b) { return b > 0 ? json(static_cast<double>(a) / b) : json(nullptr); };
  json a = {{"runs", rs.size()},
            {"status", {{"ok", ok}, {"error", error}, {"timeout", timeout}, {"crashed", crashed}}},
            {"found", nfound},
            {"success_rate", rate(nfound, n)},
            {"pass", npass},
            {"pass_rate", rate(npass, n)},
            {"simulated", nsim},
            {"collision_free", nfree},
            {"collision_free_rate", rate(nfree, static_cast<double>(nsim))},
            {"expectations", {{"checked", checked}, {"met", met}}},
            {"length", stats_of(len)},
            {"planned_clearance", stats_of(pc)},
            {"sim_clearance", stats_of(sc)},
            {"plan_ms", stats_of(pm)},
            {"sim_ms", stats_of(sm)}};
  if (moving) {
    a["time_to_goal"] = stats_of(ttg);
    a["waiting_time"] = stats_of(wait);
  }
  return a;
}

}  // namespace

std::string summary_csv(const std::vector<RunRecord>& records) {
  const bool moving = has_moving_runs(records);
  std::ostringstream o;
  o << "index,id,scenario,family,planner,method,seed,repeat,status,plan_status,verdict,expect,length,"
       "planned_clearance,sim_clearance,contacts,reached_goal,max_tracking_error,"
    << (moving ? "time_to_goal,waiting_time," : "")
    << "plan_ms,sim_ms,total_ms,obstacles,obstacle_vertices,nodes,edges,still,video,message\n";
  for (const RunRecord& r : records) {
    const std::optional<PlanRecord>& plan = r.plan;
    const std::optional<SimRecord>& sim = r.sim;
    const std::string expect = r.expect.checked ? (r.expect.met ? "met" : "not met") : "";
    std::vector<std::string> cells = {
        std::to_string(r.run.index),
        r.run.id,
        r.run.scenario,
        r.run.family,
        r.run.planner,
        r.run.method,
        std::to_string(r.run.seed),
        std::to_string(r.run.repeat),
        r.status,
        plan_status(r),
        r.verdict,
        expect,
        cell(length_of(r)),
        cell(planned_clearance(r)),
        cell(sim_clearance(r)),
        contacts_text(r),
        cell(sim ? sim->reached_goal : std::nullopt),
        cell(sim ? sim->max_tracking_error : std::nullopt),
        cell(r.timings.plan_ms),
        cell(r.timings.sim_ms),
        cell(std::optional<double>(r.timings.total_ms)),
        std::to_string(r.world.obstacles),
        std::to_string(r.world.obstacle_vertices),
        cell(plan ? plan->nodes : std::nullopt),
        cell(plan ? plan->edges : std::nullopt),
        cell(r.pictures.still),
        cell(r.pictures.video),
        cell(r.message),
    };
    if (moving) cells.insert(cells.begin() + 18, {cell(time_to_goal(r)), cell(waiting_time(r))});
    for (std::size_t i = 0; i < cells.size(); ++i) o << (i ? "," : "") << csv_cell(cells[i]);
    o << "\n";
  }
  return o.str();
}

json summary_json(const std::vector<RunRecord>& records, const json& manifest) {
  std::vector<const RunRecord*> all;
  for (const RunRecord& r : records) all.push_back(&r);
  const bool moving = has_moving_runs(records);
  json s;
  s["format"] = "freeway/sweep-summary@1";
  s["sweep"] = manifest.value("name", "");
  s["runs"] = records.size();
  s["expected_runs"] = manifest.contains("selected") ? manifest["selected"] : json(records.size());
  s["quantiles"] = "linear interpolation between closest ranks (position q (n - 1) of the sorted values)";
  s["overall"] = aggregate(all, moving);
  const auto planners = ordered(records, planner_of);
  const auto families = ordered(records, family_of);
  json by_planner = json::array(), by_family = json::array(), by_both = json::array();
  for (const auto& p : planners) {
    std::vector<const RunRecord*> rs;
    for (const RunRecord& r : records) {
      if (r.run.planner == p) rs.push_back(&r);
    }
    json a = aggregate(rs, moving);
    a["planner"] = p;
    by_planner.push_back(a);
  }
  for (const auto& f : families) {
    std::vector<const RunRecord*> rs;
    for (const RunRecord& r : records) {
      if (r.run.family == f) rs.push_back(&r);
    }
    json a = aggregate(rs, moving);
    a["family"] = f;
    by_family.push_back(a);
  }
  for (const auto& p : planners) {
    for (const auto& f : families) {
      std::vector<const RunRecord*> rs;
      for (const RunRecord& r : records) {
        if (r.run.planner == p && r.run.family == f) rs.push_back(&r);
      }
      if (rs.empty()) continue;
      json a = aggregate(rs, moving);
      a["planner"] = p;
      a["family"] = f;
      by_both.push_back(a);
    }
  }
  s["by_planner"] = by_planner;
  s["by_family"] = by_family;
  s["by_planner_family"] = by_both;
  return s;
}

bool write_reports(const std::string& dir, const std::vector<RunRecord>& records, const json& manifest,
                   std::ostream& err) {
  const fs::path d(dir);
  const json summary = summary_json(records, manifest);
  bool ok = detail::write_file((d / "summary.csv").string(), summary_csv(records), err);
  ok = detail::write_file((d / "summary.json").string(), summary.dump(2) + "\n", err) && ok;
  ok = detail::write_file((d / "report.html").string(), report_html(records, summary, manifest), err) && ok;
  OmplLogInfo info = local_ompl_info();
  info.version = manifest.value("version", "");
  info.date = manifest.value("started", "");
  if (manifest.contains("timeout") && manifest["timeout"].is_number())
    info.time_limit = manifest["timeout"].get<double>();
  ok = write_ompl_logs(dir, records, info, err) && ok;
  return ok;
}

int report(const std::string& dir, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / "results.jsonl", ec)) {
    err << "freeway report: " << (fs::path(dir) / "results.jsonl").string() << " not found\n";
    return exit_bad_input;
  }
  const std::vector<RunRecord> records = read_results(dir, err);
  json manifest = json::object();
  if (fs::exists(fs::path(dir) / "manifest.json", ec)) {
    try {
      manifest = json::parse(scenarios::read_text_file((fs::path(dir) / "manifest.json").string()));
    } catch (const std::exception& e) {
      err << "freeway report: manifest.json ignored: " << e.what() << "\n";
    }
  }
  if (!write_reports(dir, records, manifest, err)) return exit_bad_input;
  out << "report: " << records.size() << " runs; wrote " << (fs::path(dir) / "report.html").string()
      << ", summary.csv, summary.json and ompl/*.log\n";
  return exit_ok;
}

}  // namespace freeway::harness
