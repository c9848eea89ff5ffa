#pragma once
/// `freeway run` and `freeway check`: a plan executed in Box2D and judged, and the
/// physics-free exact check of a plan. Visual outputs (frames, video, still) are
/// optional and never stop the run record from being written.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::harness {

/// Pictures of a run or a plan; empty strings switch an output off.
struct VisualOutputs {
  std::string frames_dir;  ///< PNG frames (created when missing)
  int every = 0;           ///< keep every N-th video frame as a PNG; 0: the scenario's render.every, else 1
  std::string video;       ///< mp4 path
  double fps = 0;          ///< frames per simulated second; 0: the scenario's render.fps, else 30
  std::string still;       ///< one PNG with every layer and the whole trajectory
  int width = 0;           ///< pixels; 0: the scenario's render.width, else 1280
  int height = 0;          ///< pixels; 0: the scenario's render.height, else 720
  /// Further render options given on the command line (names, view, layers, speed, checked
  /// against the option table); they win over the scenario's render block.
  ParamMap render;
};

struct RunCommand {
  std::string scenario_path;
  std::optional<std::string> method;  ///< planner; ignored with plan_path
  ParamMap overrides;                 ///< planner options from the command line
  std::string plan_path;              ///< execute this plan instead of planning
  std::string output;                 ///< run JSON file; "" writes to `out`
  std::string trajectory_csv;         ///< t,x,y,theta,clearance,contacts per step
  VisualOutputs visuals;
};

/// Plans (or reads the plan), executes it in Box2D and writes the run JSON
/// (format "freeway/run@1"). Exit 0 on a pass, 1 on a fail or no plan, 2 on bad input.
int run(const RunCommand& cmd, std::ostream& out, std::ostream& err);

/// Exact continuous check of a plan file against a scenario: prints a JSON verdict with
/// the exact minimum clearance and its witness. Exit 0 when collision-free, 1 when not,
/// 2 on bad input.
int check(const std::string& scenario_path, const std::string& plan_path, std::ostream& out, std::ostream& err);

/// Writes a still image of a plan (no execution). Returns false and writes the reason to
/// `err` when rendering is not possible; the caller carries on.
bool render_plan_still(const Scenario& s, const Plan& plan, const VisualOutputs& v, std::ostream& err);

}  // namespace freeway::harness
