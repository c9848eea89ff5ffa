#pragma once
/// The interface of a planner plugin: a shared library that `freeway --plugin FILE` loads
/// (dlopen) and whose planners it registers beside its own. A plugin is written against
/// this header and planner.hpp (the `Planner` interface, `Scenario`, `Plan`, `ParamMap`)
/// and built with the CMake target `freeway::plugin` of an installed freeway; the
/// functions it calls (core's) are the freeway executable's own. See
/// docs/external-planners.md and examples/plugin/.
///
///     #include "freeway/planner/plugin.hpp"
///     class Mine : public freeway::planner::Planner { ... };
///     FREEWAY_PLUGIN(registrar) {
///       registrar.add("mine", "my planner", [] { return std::make_unique<Mine>(); });
///     }

#include <functional>
#include <memory>
#include <string>

#include "freeway/planner/planner.hpp"

namespace freeway::planner {

/// The version of the interface between freeway and its plugins: this header, planner.hpp
/// and the value types they pass (Scenario, Plan, ParamMap and what they hold). Raised
/// whenever any of them changes; freeway refuses a plugin built with another version.
inline constexpr int kPluginInterfaceVersion = 1;

/// What a plugin registers its planners with (freeway implements it).
class PluginRegistrar {
 public:
  virtual ~PluginRegistrar() = default;
  /// A planner named `name` (unique among all planners) made by `make`. It takes the
  /// options margin, seed, time_limit and node_budget (those of the exec planner but
  /// `command`); freeway runs it under those limits like its own planners, checks its
  /// plans exactly and reports a std::exception it throws as an error of the run.
  virtual void add(const std::string& name, const std::string& summary,
                   std::function<std::unique_ptr<Planner>()> make) = 0;
};

}  // namespace freeway::planner

/// The two entry points freeway looks up in a plugin (C names, so dlsym finds them):
/// the interface version it was built with, and the registration function, whose body
/// follows the macro.
#define FREEWAY_PLUGIN(registrar)                                                            \
  static void freeway_plugin_register_planners(::freeway::planner::PluginRegistrar&);        \
  extern "C" __attribute__((visibility("default"))) int freeway_plugin_interface_version() { \
    return ::freeway::planner::kPluginInterfaceVersion;                                      \
  }                                                                                          \
  extern "C" __attribute__((visibility("default"))) void freeway_plugin_register(            \
      ::freeway::planner::PluginRegistrar& r) {                                              \
    freeway_plugin_register_planners(r);                                                     \
  }                                                                                          \
  static void freeway_plugin_register_planners(::freeway::planner::PluginRegistrar& registrar)
