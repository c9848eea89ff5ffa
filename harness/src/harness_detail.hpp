#pragma once
// Pieces shared by the harness's commands (not installed, not for other modules).

#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/harness/run.hpp"
#include "freeway/harness/run_record.hpp"
#include "freeway/sim/execute.hpp"

namespace freeway::harness::detail {

/// Plans with the named method (default: the scenario's planner.method, else "cso").
/// `with_geometry` asks planners that declare a `geometry` option for their C-obstacles
/// and roadmap (for pictures). On bad input returns nullopt and sets `error`; when the
/// reason is a planner outside freeway that misbehaved (external.hpp), also sets
/// `*external_failure` (when given).
std::optional<Plan> make_plan(const Scenario& s, const std::optional<std::string>& method, ParamMap overrides,
                              bool with_geometry, std::string& error, bool* external_failure = nullptr);

/// The plan JSON text of `freeway plan` (and of `POST /api/plan`).
std::string plan_text(const Plan& p);

/// A plan executed in Box2D and judged: the run record of `freeway run` and the
/// execution (none when the plan found no path).
struct RunResult {
  RunRecord record;
  std::optional<sim::Execution> execution;
  int code = 1;  ///< exit code: 0 pass, 1 fail or no plan
};

/// Executes a found plan with the scenario's sim options and judges it (an external
/// planner's plan is also checked exactly). Throws std::invalid_argument when the
/// scenario cannot be executed.
RunResult execute_run(const Scenario& s, const Plan& plan);

/// The run JSON text of `freeway run` (and of `POST /api/run`, which adds the trajectory).
std::string run_text(const RunRecord& record);

/// The columns of a trajectory, as the CSV of `freeway run --trajectory` heads them.
inline constexpr const char* kTrajectoryColumns[] = {"t", "x", "y", "theta", "clearance", "contacts"};

/// The trajectory as JSON: {"columns": kTrajectoryColumns, "rows": [[t, x, y, theta,
/// clearance, contacts], ...]}, one row per step.
nlohmann::json trajectory_json(const sim::Execution& e);

/// m: how deep a motion may overlap an obstacle and still count as touching it. A plan
/// that touches an obstacle exactly overlaps it by rounding (~1e-15 m) once its waypoints
/// are doubles.
inline constexpr double kGrazeTolerance = 1e-9;

/// Writes `text` to `path` through a temporary file renamed into place, so a failed
/// write never leaves half a file. Reports failure on `err`.
bool write_file(const std::string& path, const std::string& text, std::ostream& err);

/// The current time in UTC, ISO 8601 to the second ("2026-12-21T07:24:05Z").
std::string iso_now();

/// [x, y] and [x, y, theta], as the JSON outputs write points and poses.
nlohmann::json vec_json(Vec2 v);
nlohmann::json pose_json(const Pose& p);

/// "METHOD" or "METHOD (SEARCH)": a plan's planner, for the pictures' overlay.
std::string planner_label(const Plan& p);

/// What could not be drawn, for the caller to report in its own words.
enum class PictureProblem { renderer, still, video_open, video, video_close, frame };
using PictureProblems = std::function<void(PictureProblem, const std::string& what)>;

/// The one pictures routine of `freeway run`, `freeway plan` and the sweeps. With an
/// execution: the still (every layer and the whole trajectory), the video and the PNG
/// frames that `v` asks for; without one (`e` null): a still of the plan alone. `label`
/// names the planner in the overlay. Each problem is passed to `problem` and skipped (a
/// failed video write stops the video, frames go on); nothing throws but a frames folder
/// that cannot be created.
void draw_pictures(const Scenario& s, const Plan& plan, const sim::Execution* e, const std::string& label,
                   const VisualOutputs& v, const PictureProblems& problem);

}  // namespace freeway::harness::detail
