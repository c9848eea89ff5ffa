#pragma once
/// Planner plugins (freeway/planner/plugin.hpp): shared libraries whose planners are
/// registered beside freeway's own, for every command (`freeway --plugin FILE ...`).

#include <string>

namespace freeway::harness {

/// Loads the plugin `path` (dlopen) and registers its planners. Refuses a file that is
/// not a freeway plugin or was built against another interface version. Returns "" on
/// success, else the reason ("FILE: built against plugin interface version 0, this
/// freeway has version 1: rebuild it against this freeway"). Call before any command runs.
std::string load_plugin(const std::string& path);

}  // namespace freeway::harness
