// Planner plugins: dlopen, the interface version check, and their planners registered
// (planner::add_planner) as planners from outside freeway.

#include "freeway/harness/plugins.hpp"

#include <dlfcn.h>

#include <stdexcept>

#include "external.hpp"
#include "freeway/core/options.hpp"
#include "freeway/planner/budget.hpp"
#include "freeway/planner/plugin.hpp"

namespace freeway::harness {

namespace {

/// A plugin's planner as freeway runs it: its plans carry the registered name, and what
/// it throws (but the budget's own signal) is an error of the run.
class PluginPlanner : public planner::Planner {
 public:
  PluginPlanner(std::string name, std::unique_ptr<planner::Planner> inner)
      : name_(std::move(name)), inner_(std::move(inner)) {}

  Plan plan(const Scenario& scenario, const ParamMap& options) override {
    Plan p;
    try {
      p = inner_->plan(scenario, options);
    } catch (const planner::BudgetExceeded&) {
      throw;
    } catch (const std::exception& e) {
      throw detail::ExternalPlannerError("plugin planner " + name_ + " threw: " + e.what());
    } catch (...) {
      throw detail::ExternalPlannerError("plugin planner " + name_ + " threw something that is not a std::exception");
    }
    p.method = name_;
    if (p.scenario.empty()) p.scenario = scenario.name;
    return p;
  }

 private:
  std::string name_;
  std::unique_ptr<planner::Planner> inner_;
};

class Registrar : public planner::PluginRegistrar {
 public:
  explicit Registrar(std::string file) : file_(std::move(file)) {}

  void add(const std::string& name, const std::string& summary,
           std::function<std::unique_ptr<planner::Planner>()> make) override {
    planner::PlannerInfo info;
    info.name = name;
    info.summary = summary + " (plugin " + file_ + ")";
    info.params = planner::declared_params("exec", {"margin", "seed", "time_limit", "node_budget"});
    for (planner::ParamSpec& p : info.params) {
      p.default_value = opts::default_for(*p.option, name).value_or(p.default_value);  // not exec's time limit
    }
    if (!make) throw std::invalid_argument("planner " + name + " has no factory");
    info.make = [name, make] { return std::make_unique<PluginPlanner>(name, make()); };
    planner::add_planner(std::move(info));
    detail::mark_external(name);
  }

 private:
  std::string file_;
};

}  // namespace

std::string load_plugin(const std::string& path) {
  detail::register_planners();  // freeway's own first, so a plugin cannot take their names
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    return path + ": cannot load the plugin: " + (why ? why : "unknown reason");
  }
  using VersionFn = int (*)();
  using RegisterFn = void (*)(planner::PluginRegistrar&);
  auto version = reinterpret_cast<VersionFn>(::dlsym(handle, "freeway_plugin_interface_version"));
  auto do_register = reinterpret_cast<RegisterFn>(::dlsym(handle, "freeway_plugin_register"));
  if (version == nullptr || do_register == nullptr) {
    ::dlclose(handle);
    return path +
           ": not a freeway plugin (no freeway_plugin_interface_version and freeway_plugin_register; see "
           "freeway/planner/plugin.hpp)";
  }
  const int v = version();
  if (v != planner::kPluginInterfaceVersion) {
    ::dlclose(handle);
    return path + ": built against plugin interface version " + std::to_string(v) + ", this freeway has version " +
           std::to_string(planner::kPluginInterfaceVersion) + ": rebuild the plugin against this freeway";
  }
  Registrar registrar(path);
  try {
    do_register(registrar);
  } catch (const std::exception& e) {
    return path + ": the plugin's planners cannot be registered: " + e.what();
  }
  // The library stays loaded: the registry holds its planners until the process ends.
  return "";
}

}  // namespace freeway::harness
