#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "freeway/core/options.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/ep/ep.hpp"
#include "freeway/planner/grid/grid.hpp"
#include "freeway/planner/ompl/ompl_planners.hpp"
#include "freeway/planner/planner.hpp"

namespace freeway::planner {
namespace detail {

/// `v` checked against `spec`'s declaration; text is read as a command line's value.
ParamValue checked(const ParamSpec& spec, const ParamValue& v, const std::string& where) {
  ParamValue value = v;
  if (const std::string* text = std::get_if<std::string>(&v);
      text && spec.option->kind != opts::Kind::choice && spec.option->kind != opts::Kind::string) {
    value = opts::parse_text(*text);
  }
  const std::string reason = opts::check_option(*spec.option, value);
  if (!reason.empty()) throw std::invalid_argument(where + " \"" + spec.name + "\": " + reason);
  return value;
}

std::vector<PlannerInfo> make_registry() {
  std::vector<PlannerInfo> r;
  r.push_back(cso_planner_info());
  r.push_back(ep_planner_info());
  r.push_back(grid_planner_info());
#ifdef FREEWAY_WITH_OMPL
  for (PlannerInfo& info : ompl_planner_infos()) r.push_back(std::move(info));
#endif
  return r;
}

/// Declares the resource limits every planner honours (unless it names them itself, as
/// the sampling planners do, to list them first).
std::vector<PlannerInfo> with_resource_limits(std::vector<PlannerInfo> r) {
  for (PlannerInfo& info : r) {
    for (const std::string name : {"time_limit", "node_budget"}) {
      const bool named =
          std::any_of(info.params.begin(), info.params.end(), [&](const ParamSpec& s) { return s.name == name; });
      if (!named) info.params.push_back(declared_params(info.name, {name}).front());
    }
  }
  return r;
}

}  // namespace detail

namespace {
/// Room for planners added later (exec, plugins): reserved up front, so adding one never
/// moves the others and the pointers find_planner returned stay valid.
constexpr std::size_t kAddedPlanners = 64;

std::vector<PlannerInfo>& the_registry() {
  static std::vector<PlannerInfo> r = [] {
    std::vector<PlannerInfo> built = detail::with_resource_limits(detail::make_registry());
    built.reserve(built.size() + kAddedPlanners);
    return built;
  }();
  return r;
}
}  // namespace

const std::vector<PlannerInfo>& registry() {
  return the_registry();
}

void add_planner(PlannerInfo info) {
  if (info.name.empty() || !info.make) throw std::invalid_argument("a planner needs a name and a factory");
  if (find_planner(info.name))
    throw std::invalid_argument("a planner named \"" + info.name + "\" is registered already");
  if (the_registry().size() == the_registry().capacity()) {
    throw std::invalid_argument("no room for planner \"" + info.name + "\": " + std::to_string(kAddedPlanners) +
                                " planners are added at most");
  }
  std::vector<PlannerInfo> one;
  one.push_back(std::move(info));
  the_registry().push_back(std::move(detail::with_resource_limits(std::move(one)).front()));
}

Plan run_planner(const PlannerInfo& info, const Scenario& scenario, const ParamMap& options) {
  BudgetLimits limits;
  limits.time_limit_s = std::max(0.0, param_number(options, "time_limit", 0.0));
  limits.node_budget = static_cast<std::uint64_t>(std::max(0.0, param_number(options, "node_budget", 0.0)));
  ScopedBudget budget(limits);
  try {
    return info.make()->plan(scenario, options);
  } catch (const BudgetExceeded& e) {
    Plan plan;
    plan.scenario = scenario.name;
    plan.method = info.name;
    plan.search = param_string(options, "search", "");
    plan.status = PlanStatus::timeout;
    plan.margin = std::max(0.0, param_number(options, "margin", 0.0));
    std::ostringstream os;
    os << e.what() << " after " << budget.elapsed_s() << " s and " << budget.work()
       << " nodes built or expanded; no plan";
    plan.message = os.str();
    plan.stats.expanded = static_cast<std::size_t>(budget.work());
    return plan;
  }
}

const PlannerInfo* find_planner(const std::string& name) {
  for (const PlannerInfo& p : registry()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

ParamMap resolve_options(const PlannerInfo& info, const ParamMap& scenario_defaults, const ParamMap& overrides) {
  auto spec_of = [&](const std::string& name) -> const ParamSpec* {
    for (const ParamSpec& s : info.params) {
      if (s.name == name) return &s;
    }
    return nullptr;
  };
  ParamMap out;
  for (const ParamSpec& s : info.params) out[s.name] = s.default_value;
  // The scenario's planner block may hold keys for other methods: only declared ones count.
  for (const auto& [name, value] : scenario_defaults) {
    if (const ParamSpec* s = spec_of(name)) out[name] = detail::checked(*s, value, "scenario planner option");
  }
  for (const auto& [name, value] : overrides) {
    const ParamSpec* s = spec_of(name);
    if (!s) {
      std::vector<std::string> names;
      for (const ParamSpec& p : info.params) names.push_back(p.name);
      std::string msg = "unknown option \"" + name + "\" for method \"" + info.name + "\"";
      const std::string near = opts::nearest_name(name, names);
      if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
      msg += " (options:";
      for (const std::string& n : names) msg += " " + n;
      msg += ")";
      throw std::invalid_argument(msg);
    }
    out[name] = detail::checked(*s, value, "option");
  }
  return out;
}

}  // namespace freeway::planner
