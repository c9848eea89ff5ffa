#pragma once
// What the sweep reports (report.cpp: CSV and JSON summaries; report_html.cpp: the HTML
// page and its SVG charts) read off run records.

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "freeway/harness/run_record.hpp"

namespace freeway::harness::report_detail {

using json = nlohmann::json;

inline std::optional<double> num(const json& j) {
  if (j.is_number()) return j.get<double>();
  return std::nullopt;
}

inline std::optional<double> length_of(const RunRecord& r) {
  return r.found() ? r.plan->length : std::nullopt;
}
inline std::optional<double> planned_clearance(const RunRecord& r) {
  return r.found() ? r.plan->min_clearance : std::nullopt;
}
inline std::optional<double> sim_clearance(const RunRecord& r) {
  return r.sim ? r.sim->min_clearance : std::nullopt;
}
inline std::optional<double> plan_ms(const RunRecord& r) {
  return r.timings.plan_ms;
}
inline std::optional<double> sim_ms(const RunRecord& r) {
  return r.timings.sim_ms;
}
inline std::optional<double> vertices(const RunRecord& r) {
  return static_cast<double>(r.world.obstacle_vertices);
}
inline std::string plan_status(const RunRecord& r) {
  return r.plan ? r.plan->status : std::string();
}
inline std::string contacts_text(const RunRecord& r) {
  return r.sim && r.sim->contacts ? std::to_string(*r.sim->contacts) : std::string();
}

inline std::optional<double> time_to_goal(const RunRecord& r) {
  return r.sim ? r.sim->time_to_goal : std::nullopt;
}
inline std::optional<double> waiting_time(const RunRecord& r) {
  return r.sim ? r.sim->waiting_time : std::nullopt;
}
/// A run among moving obstacles: the reports' time-to-goal and waiting columns and
/// charts are there only when a sweep has one.
inline bool moving_run(const RunRecord& r) {
  return r.world.moving_obstacles > 0 || waiting_time(r).has_value();
}
inline bool has_moving_runs(const std::vector<RunRecord>& records) {
  for (const RunRecord& r : records)
    if (moving_run(r)) return true;
  return false;
}

/// Planner labels, or families, in order of first appearance.
template <typename Key>
std::vector<std::string> ordered(const std::vector<RunRecord>& records, Key key) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const RunRecord& r : records) {
    const std::string& k = key(r);
    if (seen.insert(k).second) out.push_back(k);
  }
  return out;
}
inline const std::string& planner_of(const RunRecord& r) {
  return r.run.planner;
}
inline const std::string& family_of(const RunRecord& r) {
  return r.run.family;
}

}  // namespace freeway::harness::report_detail
