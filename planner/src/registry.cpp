#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "freeway/planner/budget.hpp"
#include "freeway/planner/cso/cso.hpp"
#include "freeway/planner/ep/ep.hpp"
#include "freeway/planner/grid/grid.hpp"
#include "freeway/planner/ompl/ompl_planners.hpp"
#include "freeway/planner/planner.hpp"

namespace freeway::planner {
namespace detail {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// The closest of `known` to `word`, or "" when none is within a third of its length
/// (at least 2 edits).
std::string nearest(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, (word.size() + 2) / 3) + 1;
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

std::string describe(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const double* d = std::get_if<double>(&v)) {
    std::ostringstream os;
    os << *d;
    return os.str();
  }
  return "\"" + std::get<std::string>(v) + "\"";
}

std::string range_text(const ParamSpec& s) {
  std::ostringstream os;
  if (s.min > -1e300 && s.max < 1e300) {
    os << " in [" << s.min << ", " << s.max << "]";
  } else if (s.min > -1e300) {
    os << " >= " << s.min;
  } else if (s.max < 1e300) {
    os << " <= " << s.max;
  }
  return os.str();
}

/// A number from a double or from a string holding one (command lines, sweep files).
std::optional<double> as_number(const ParamValue& v) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const std::string* s = std::get_if<std::string>(&v)) {
    double x = 0;
    const char* b = s->data();
    const char* e = b + s->size();
    const auto [ptr, ec] = std::from_chars(b, e, x);
    if (ec == std::errc() && ptr == e) return x;
  }
  return std::nullopt;
}

ParamValue checked(const ParamSpec& spec, const ParamValue& v, const std::string& where) {
  const std::string name = where + " \"" + spec.name + "\"";
  using K = ParamSpec::Kind;
  switch (spec.kind) {
    case K::boolean: {
      if (std::holds_alternative<bool>(v)) return v;
      if (const std::string* s = std::get_if<std::string>(&v)) {
        if (*s == "true") return true;
        if (*s == "false") return false;
      }
      throw std::invalid_argument(name + ": expected true or false, got " + describe(v));
    }
    case K::choice: {
      const std::string* s = std::get_if<std::string>(&v);
      if (!s) throw std::invalid_argument(name + ": expected one of its choices as a string, got " + describe(v));
      if (std::find(spec.choices.begin(), spec.choices.end(), *s) != spec.choices.end()) return v;
      std::string msg = name + ": \"" + *s + "\" is not one of";
      for (const std::string& c : spec.choices) msg += " " + c;
      const std::string near = nearest(*s, spec.choices);
      if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
      throw std::invalid_argument(msg);
    }
    case K::number:
    case K::integer: {
      const std::optional<double> x = as_number(v);
      const char* what = spec.kind == K::integer ? "an integer" : "a number";
      if (!x || !std::isfinite(*x))
        throw std::invalid_argument(name + ": expected " + std::string(what) + range_text(spec) + ", got " +
                                    describe(v));
      if (spec.kind == K::integer && std::floor(*x) != *x) {
        throw std::invalid_argument(name + ": expected an integer" + range_text(spec) + ", got " + describe(v));
      }
      if (*x < spec.min || *x > spec.max) {
        throw std::invalid_argument(name + ": expected " + std::string(what) + range_text(spec) + ", got " +
                                    describe(v));
      }
      return *x;
    }
  }
  return v;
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

/// Declares the resource limits every planner honours (unless it declares its own
/// parameter of that name, as the sampling planners do for their time budget).
std::vector<PlannerInfo> with_resource_limits(std::vector<PlannerInfo> r) {
  using K = ParamSpec::Kind;
  for (PlannerInfo& info : r) {
    auto declared = [&](const std::string& n) {
      return std::any_of(info.params.begin(), info.params.end(), [&](const ParamSpec& s) { return s.name == n; });
    };
    if (!declared("time_limit")) {
      info.params.push_back(ParamSpec{"time_limit",
                                      K::number,
                                      ParamValue{0.0},
                                      "seconds of wall-clock time before the planner gives up with status "
                                      "timeout (0: no limit)",
                                      {},
                                      0.0,
                                      1e9});
    }
    if (!declared("node_budget")) {
      info.params.push_back(ParamSpec{"node_budget",
                                      K::integer,
                                      ParamValue{0.0},
                                      "graph nodes built plus search expansions before the planner gives up "
                                      "with status timeout (0: no limit)",
                                      {},
                                      0.0,
                                      1e15});
    }
  }
  return r;
}

}  // namespace detail

const std::vector<PlannerInfo>& registry() {
  static const std::vector<PlannerInfo> r = detail::with_resource_limits(detail::make_registry());
  return r;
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
    plan.margin = std::max(0.0, param_number(options, "margin", param_number(scenario.planner, "margin", 0.0)));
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
      const std::string near = detail::nearest(name, names);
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
