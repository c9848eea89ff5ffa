#pragma once
// Pieces shared by the harness's commands (not installed, not for other modules).

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"
#include "freeway/harness/run.hpp"
#include "freeway/render/frame.hpp"
#include "freeway/render/renderer.hpp"
#include "freeway/sim/execute.hpp"

namespace freeway::harness::detail {

/// Plans with the named method (default: the scenario's planner.method, else "cso").
/// `with_geometry` asks planners that declare a `geometry` option for their C-obstacles
/// and roadmap (for pictures). On bad input returns nullopt and sets `error`.
std::optional<Plan> make_plan(const Scenario& s, const std::optional<std::string>& method, ParamMap overrides,
                              bool with_geometry, std::string& error);

/// Writes `text` to `path` through a temporary file renamed into place, so a failed
/// write never leaves half a file. Reports failure on `err`.
bool write_file(const std::string& path, const std::string& text, std::ostream& err);

/// The `sim` object of a run record (format freeway/run@1).
nlohmann::json execution_json(const sim::Execution& e);
nlohmann::json vec_json(Vec2 v);
nlohmann::json pose_json(const Pose& p);

/// Closest robot and obstacle points at a pose, over all pieces (for video frames: the
/// simulator measured the run's minimum with its own witness).
std::optional<std::pair<Vec2, Vec2>> witness_at(const Scenario& s, const Pose& pose);

render::FrameLayers plan_layers(const Scenario& s, const Plan& plan);
render::RenderOptions render_options(const Scenario& s, const VisualOutputs& v);

}  // namespace freeway::harness::detail
