#pragma once
/// The one planner interface. Planners are registered by name with declared
/// parameters; `--method NAME` and sweep files refer to those names.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "freeway/core/plan.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::opts {
struct OptionSpec;  // freeway/core/options.hpp
}

namespace freeway::planner {

/// A planner's view of one declared option (freeway/core/options.hpp): its name, kind,
/// default for this planner, doc, choices and range, derived from the option table.
struct ParamSpec {
  enum class Kind { number, integer, boolean, choice };
  std::string name;
  Kind kind = Kind::number;
  ParamValue default_value;
  std::string help;
  std::vector<std::string> choices;  ///< for Kind::choice
  double min = -1e300;               ///< for number/integer (see `option` for exclusive ends)
  double max = 1e300;
  const opts::OptionSpec* option = nullptr;  ///< the declaration
};

/// The ParamSpecs of planner `method` for the named options of the option table, in that
/// order. Throws std::logic_error for a name the table does not declare for `method`.
std::vector<ParamSpec> declared_params(const std::string& method, const std::vector<std::string>& names);

class Planner {
 public:
  virtual ~Planner() = default;
  /// Plans from scenario.start to scenario.goal. `options` holds the declared
  /// parameters (defaults filled in by resolve_options). Never throws for expected
  /// outcomes: those are statuses in the Plan.
  virtual Plan plan(const Scenario& scenario, const ParamMap& options) = 0;
};

struct PlannerInfo {
  std::string name;
  std::string summary;
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Planner>()> make;
};

/// Every registered planner, in a stable order.
const std::vector<PlannerInfo>& registry();
/// The planner with that name, or nullptr.
const PlannerInfo* find_planner(const std::string& name);
/// Adds a planner to the registry, after the built-in ones (the harness's `exec` planner,
/// plugins). The resource limits are declared for it as for every planner. Call it before
/// any worker thread starts; the pointers find_planner returned stay valid. Throws
/// std::invalid_argument when the name is taken, the factory is missing or 64 planners
/// were added already, and std::logic_error when the option table does not give it
/// `time_limit` and `node_budget`.
void add_planner(PlannerInfo info);

/// Runs one request of `info`'s planner under the resource limits in `options`
/// (`time_limit` seconds and `node_budget`, declared for every planner; 0 means none):
/// when they are exhausted the answer is a Plan with status timeout and a message
/// saying which limit was reached, after how long and how much work.
Plan run_planner(const PlannerInfo& info, const Scenario& scenario, const ParamMap& options);

/// Merges scenario defaults (scenario.planner) and explicit overrides over the declared
/// defaults, checking every value with opts::check_option (text values, as from a
/// command line or sweep file, are read with opts::parse_text first). Throws
/// std::invalid_argument with a message naming the parameter on a bad value or unknown name.
ParamMap resolve_options(const PlannerInfo& info, const ParamMap& scenario_defaults, const ParamMap& overrides);

}  // namespace freeway::planner
