#pragma once
/// The command-line jobs, as functions: each takes plain arguments and streams, returns
/// the process exit code (0 success, 1 a negative outcome, 2 bad input or usage), and
/// never throws for bad input.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "freeway/core/scenario.hpp"
#include "freeway/harness/run.hpp"

namespace freeway::harness {

enum ExitCode : int { exit_ok = 0, exit_negative = 1, exit_bad_input = 2 };

/// `freeway validate FILE...`: one summary line per valid file on `out`, every problem
/// of an invalid one on `err`. Exit 0 when all are valid, 2 otherwise.
int validate(const std::vector<std::string>& files, std::ostream& out, std::ostream& err);

/// One line describing a loaded scenario: obstacles, vertices, robot, bounds, query.
std::string summary_line(const Scenario& s);

struct PlanCommand {
  std::string scenario_path;
  std::optional<std::string> method;  ///< default: the scenario's planner.method, else "cso"
  ParamMap overrides;                 ///< planner options given on the command line
  std::string output;                 ///< plan JSON file; "" writes to `out`
  VisualOutputs visuals;              ///< only `still` applies to a plan
};

/// `freeway plan`: loads, plans and writes the plan JSON. Exit 0 when a path was found,
/// 1 for another status, 2 on bad input (file, method or option).
int plan(const PlanCommand& cmd, std::ostream& out, std::ostream& err);

/// `freeway methods`: the registered planners with their declared parameters (kind,
/// range, unit, default and doc from the option table).
int list_methods(std::ostream& out);

/// What `freeway methods` lists, as JSON (format "freeway/methods@1"): each registered
/// planner with its summary and declared parameters (name, kind, the planner's default,
/// range, choices, unit, doc and flag, all from the option table). `GET /api/methods`.
nlohmann::ordered_json methods_json();

/// The scenario file's JSON Schema: the structure (robot, obstacles, bounds, map, expect)
/// and the planner, sim and render blocks generated from the option table.
/// scenarios/data/scenario.schema.json is this text.
std::string scenario_schema();
/// `freeway schema`: prints scenario_schema().
int print_schema(std::ostream& out);

}  // namespace freeway::harness
