#pragma once
/// The run record (format "freeway/run@1"): what `freeway run` prints, what a sweep
/// appends to DIR/results.jsonl one line per run, and what the reports, `merge`,
/// `--resume` and the OMPL logs read back. to_json and from_json here are the one place
/// that knows the record's keys and layout; everything else uses the fields.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::sim {
struct Execution;
}

namespace freeway::harness {

/// Which run this is. `freeway run` fills only `scenario`; the rest is a sweep's.
struct RunIdentity {
  std::size_t index = 0;  ///< position in the sweep's run list
  std::string id;         ///< 16 hex digits
  std::string scenario;   ///< the scenario's name
  std::string family;
  std::string origin;   ///< the scenario's file, or "generator NAME {params} seed S"
  std::string planner;  ///< the planner configuration's label
  std::string method;
  ParamMap options;  ///< the configuration's options as written in the sweep file
  std::int64_t seed = 0;
  int repeat = 0;
};

/// Size of the world, for the reports' charts and the OMPL experiment properties.
struct WorldSize {
  std::size_t obstacles = 0;
  std::size_t obstacle_vertices = 0;
  std::size_t robot_vertices = 0;
  double robot_radius = 0.0;
  std::size_t moving_obstacles = 0;  ///< obstacles that move (written only when some do)
};

/// The plan: its JSON as scenarios::plan_to_json writes it (format freeway/plan@1; the
/// plan's own layout, kept whole), and the values the reports read from it.
struct PlanRecord {
  nlohmann::json document;
  std::string status;                         ///< "found", "no_path", ...
  std::optional<double> length;               ///< when a number
  std::optional<double> min_clearance;        ///< when a number
  std::optional<std::size_t> waypoints;       ///< number of waypoints, when an array
  std::optional<double> arrival_time;         ///< s, the last of a timed plan's times
  std::optional<std::uint64_t> nodes, edges;  ///< stats, when numbers

  bool found() const { return status == "found"; }
  static PlanRecord of(const Plan& plan);
};

/// The execution: its JSON (the `sim` object, written from sim::Execution here) and the
/// values the reports read from it.
/// The closest the robot came to one moving obstacle in a run.
struct ApproachRecord {
  std::string name;
  double distance = 0.0;  ///< m
  double t = 0.0;         ///< s
  bool operator==(const ApproachRecord&) const = default;
};

struct SimRecord {
  nlohmann::json document;
  std::optional<double> min_clearance;
  std::optional<std::uint64_t> contacts;
  std::optional<bool> reached_goal;
  std::optional<double> max_tracking_error;
  /// A run among moving obstacles or of a timed plan: s to the goal (none when it did
  /// not get there), s waiting before it, and the closest approach to each moving
  /// obstacle.
  std::optional<double> time_to_goal;
  std::optional<double> waiting_time;
  std::vector<ApproachRecord> closest_approach;

  static SimRecord of(const sim::Execution& e);
};

/// The scenario's expectations for the run's method, checked.
struct ExpectationCheck {
  bool checked = false;
  bool met = false;
  std::vector<std::string> failures;
};

/// Wall-clock milliseconds of a sweep run.
struct RunTimings {
  std::optional<double> plan_ms;  ///< none when the run crashed or timed out
  std::optional<double> sim_ms;   ///< none when nothing was executed
  double render_ms = 0.0;
  double total_ms = 0.0;
};

/// Pictures a sweep wrote for the run, paths relative to the sweep folder.
struct RunArtefacts {
  std::optional<std::string> still;
  std::optional<std::string> video;
  std::optional<std::vector<std::string>> picture_problems;
};

struct RunRecord {
  /// A sweep's record (index, id, family, ..., timings): false for `freeway run`'s,
  /// which holds the scenario, plan, sim, verdict and reasons only.
  bool sweep = false;
  RunIdentity run;
  WorldSize world;
  std::string status = "ok";           ///< "ok", "error", "timeout" or "crashed"
  std::optional<std::string> message;  ///< the error, timeout or crash
  std::optional<PlanRecord> plan;      ///< none: planning failed (null in the JSON)
  std::optional<SimRecord> sim;        ///< none: nothing was executed
  std::string verdict = "fail";        ///< "pass" or "fail"
  std::vector<std::string> reasons;
  ExpectationCheck expect;
  RunTimings timings;
  RunArtefacts pictures;

  bool ok() const { return status == "ok"; }
  bool passed() const { return ok() && verdict == "pass"; }
  bool found() const { return plan && plan->found(); }
};

/// A record that is not one: where (FILE:LINE, when known), the JSON pointer of the bad
/// value and why.
class BadRecord : public std::runtime_error {
 public:
  BadRecord(const std::string& where, const std::string& pointer, const std::string& reason)
      : std::runtime_error((where.empty() ? "" : where + ": ") + (pointer.empty() ? "" : pointer + ": ") + reason),
        pointer_(pointer),
        reason_(reason) {}
  const std::string& pointer() const { return pointer_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string pointer_, reason_;
};

/// The record's JSON. Keys a record does not have are not written (a sweep's keys for
/// `freeway run`'s record, message, still, video and picture_problems when absent).
void to_json(nlohmann::json& j, const RunRecord& r);

/// Reads a record; throws BadRecord (with the JSON pointer) on a value of the wrong
/// kind. A sweep record is one with an `id`; absent keys keep their defaults.
void from_json(const nlohmann::json& j, RunRecord& r);

/// One line of a results file: nullopt when it is not a run record at all (not an
/// object, no string `id` or no unsigned `index`); throws BadRecord with
/// "FILE:LINE: POINTER: reason" when it is one with a bad value.
std::optional<RunRecord> record_from_line(std::string_view line, const std::string& file, std::size_t line_no);

/// The record's JSON without its wall-clock measurements (timings, and the plan's
/// stats.preprocess_ms and stats.query_ms), for comparing runs.
nlohmann::json strip_timings(nlohmann::json record);

}  // namespace freeway::harness
