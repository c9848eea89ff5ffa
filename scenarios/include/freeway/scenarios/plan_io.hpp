#pragma once
/// Plan JSON (format "freeway/plan@1"): writing, and reading back for `freeway check`
/// and `freeway run --plan`.

#include <nlohmann/json.hpp>
#include <string>

#include "freeway/core/plan.hpp"

namespace freeway::scenarios {

/// The plan as JSON: format, scenario, method, search, status, length, waypoints,
/// motions, margin, min_clearance, stats, alternatives and (when present) geometry.
nlohmann::json plan_to_json(const Plan& plan);

/// Parses plan JSON; throws InputError (see load.hpp) naming file and JSON pointer.
Plan plan_from_json(const nlohmann::json& j, const std::string& file);
Plan load_plan(const std::string& path);

}  // namespace freeway::scenarios
