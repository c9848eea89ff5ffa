#pragma once
/// Reports of a sweep folder, rebuilt from DIR/results.jsonl: summary.csv (one row per
/// run), summary.json (aggregates per planner and per scenario family), report.html (one
/// self-contained page with tables, SVG charts and the failing runs) and the OMPL
/// benchmark logs under ompl/ (see ompl_log.hpp). Runs are ordered by run index, so the
/// reports do not depend on the number of workers or the completion order.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "freeway/harness/run_record.hpp"

namespace freeway::harness {

/// The q-quantile (0 <= q <= 1) by linear interpolation between closest ranks (the
/// "type 7" rule: position q (n - 1) in the sorted values); none when `values` is empty.
std::optional<double> quantile(std::vector<double> values, double q);

/// One row per record, with a header: index, id, scenario, family, planner, method,
/// seed, repeat, status, plan_status, verdict, expect, length, planned_clearance,
/// sim_clearance, contacts, reached_goal, max_tracking_error, plan_ms, sim_ms, total_ms,
/// obstacles, obstacle_vertices, nodes, edges, still, video, message. Empty cells for
/// values a run does not have; RFC 4180 quoting.
std::string summary_csv(const std::vector<RunRecord>& records);

/// Aggregates (format "freeway/sweep-summary@1"): overall, by_planner, by_family and
/// by_planner_family, each with runs, status counts, found, pass and collision-free
/// counts and rates, expectations met, and median / 95th percentile / min / max of
/// length, planned and simulated clearance, planning and simulation time.
nlohmann::json summary_json(const std::vector<RunRecord>& records, const nlohmann::json& manifest);

/// The HTML report: the aggregate tables, SVG charts (planning time and simulated
/// clearance per planner as box plots, pass rate per family and planner, planning time
/// against obstacle vertex count), the failing runs with their still images (relative
/// links into stills/), reasons and video links, and the sampled videos.
std::string report_html(const std::vector<RunRecord>& records, const nlohmann::json& summary,
                        const nlohmann::json& manifest);

/// Writes summary.csv, summary.json, report.html and ompl/<scenario>.log into `dir`.
/// Returns false (reasons on `err`) when a file cannot be written.
bool write_reports(const std::string& dir, const std::vector<RunRecord>& records, const nlohmann::json& manifest,
                   std::ostream& err);

/// `freeway report DIR`: rebuilds the reports from DIR/results.jsonl and
/// DIR/manifest.json. Exit 0, or 2 when DIR holds no results.
int report(const std::string& dir, std::ostream& out, std::ostream& err);

}  // namespace freeway::harness
