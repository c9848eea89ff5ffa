#pragma once
// Planners from outside freeway (not installed): the `exec` planner, which runs a program
// (docs/external-planners.md), and plugins loaded with dlopen. Both are registered in the
// planner registry by the harness; their plans are checked exactly before they count.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::harness::detail {

/// A planner outside freeway misbehaved (did not start, exited non-zero, crashed, wrote
/// something that is not a plan): the run is an `error` with this reason.
class ExternalPlannerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The format of the request the exec planner writes on the program's standard input.
inline constexpr const char* kPlannerRequestFormat = "freeway/planner-request@1";
/// Bytes of standard output an external program may write (its plan).
inline constexpr std::size_t kExecOutputLimit = std::size_t{16} << 20;
/// Lines of an external program's standard error quoted in an error message.
inline constexpr std::size_t kExecStderrLines = 5;

/// Registers the exec planner (once; every harness entry point calls it).
void register_planners();

/// Whether `method` is a planner from outside freeway: exec or a loaded plugin.
bool external_method(const std::string& method);
/// Marks a plugin's planner as external (plugin loader).
void mark_external(const std::string& method);

/// The exec planner's argument vector from its `command` option: a program name alone, or
/// a JSON array of strings. Throws std::invalid_argument saying what is wrong.
std::vector<std::string> parse_command(const std::string& text);

/// The request written to the program: the scenario as loaded (normalised polygons, map
/// cells as obstacles, `rect` as polygons) with its convex pieces, the resolved options
/// (but `command`), the time limit and the seed.
nlohmann::json planner_request(const Scenario& s, const ParamMap& options);

/// The exact check (check_motion) of a found plan from a planner outside freeway: the
/// reason the run fails when the motion passes through an obstacle (deeper than a
/// rounding graze), else nullopt.
std::optional<std::string> external_collision(const Scenario& s, const Plan& plan);

}  // namespace freeway::harness::detail
