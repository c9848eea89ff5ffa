#pragma once
/// Seeded scenario generators: random polygon fields, rooms and doors, mazes, a corridor
/// with a passage, bug traps and MovingAI maps with random start/goal pairs, with robots
/// from a small library. The same generator, parameters and seed give the same scenario
/// (bit for bit) on every run and platform: the random numbers come from std::mt19937_64
/// seeded explicitly, mapped to doubles and integers by the generator itself.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "freeway/core/polygon.hpp"
#include "freeway/core/scenario.hpp"

namespace freeway::scenarios {

/// A declared generator parameter.
struct GeneratorParam {
  /// number: any finite value in [min, max]; integer: also whole; choice: one of
  /// `choices`; path: a non-empty file path.
  enum class Kind { number, integer, choice, path };
  std::string name;  ///< the key in a sweep entry's "params"
  Kind kind = Kind::number;
  ParamValue default_value;  ///< unused for a required parameter
  std::string help;
  std::vector<std::string> choices;  ///< for Kind::choice
  double min = -1e300;               ///< inclusive, for number/integer
  double max = 1e300;                ///< inclusive, for number/integer
  bool required = false;             ///< no default: the sweep entry must give it
};

/// A registered generator: its name (also the family of the scenarios it makes) and
/// declared parameters.
struct GeneratorInfo {
  std::string name;                    ///< e.g. "field"; the family of its scenarios
  std::string summary;                 ///< one line for humans
  std::vector<GeneratorParam> params;  ///< declared parameters, robot parameters last
};

/// Every generator, in a stable order: field, rooms, maze, corridor, bugtrap, movingai.
const std::vector<GeneratorInfo>& generators();
/// The generator with that name, or nullptr.
const GeneratorInfo* find_generator(const std::string& name);

/// Checks one parameter value against its declaration; returns "" when it is fine, else
/// the reason (e.g. `must be >= 0, got -1`, `invalid value "hexagon"; expected one of
/// ...; did you mean ...?`). Integers accept 2 and 2.0.
std::string check_generator_value(const GeneratorParam& param, const ParamValue& value);

/// Problems that involve several parameters of one combination (e.g. size_min above
/// size_max), as (parameter name, reason) pairs; empty when there are none. Expects
/// every single value to have passed check_generator_value.
std::vector<std::pair<std::string, std::string>> check_generator_params(const GeneratorInfo& info,
                                                                        const ParamMap& params);

/// One generated scenario.
struct GeneratedScenario {
  Scenario scenario;        ///< validated like a loaded file (parse_scenario)
  nlohmann::json document;  ///< the same scenario as freeway/scenario@1 JSON
  std::string family;       ///< the generator's name: "field", "rooms", ...
};

/// Generates one scenario. `params` holds the values given (declared defaults fill the
/// rest); `seed` picks the instance; `base_dir` resolves a relative `map` path. The
/// scenario's name is "<family>-<given parameters>-s<seed>", e.g.
/// "corridor-width0.8-s3". The result is serialised to JSON and read back through
/// parse_scenario, so it passes the same validation as a scenario file. Throws
/// std::invalid_argument for an unknown generator or a bad parameter, InputError when a
/// MovingAI map cannot be read.
GeneratedScenario generate(const std::string& generator, const ParamMap& params, std::uint64_t seed,
                           const std::string& base_dir = "");

/// Robot shapes of the generators' library, in the robot frame at theta = 0 with the
/// reference point at the origin: "octagon" (regular, circumradius `size`), "triangle"
/// (equilateral, circumradius `size`, pointing along +x), "rectangle" (half-diagonal
/// `size`, length / width = `aspect`, long side along x) and "L" (an L in the square of
/// half-diagonal `size`, arm width = side / `aspect`). Throws std::invalid_argument for
/// another name or a size or aspect out of range (size > 0, aspect >= 1).
Polygon robot_shape(const std::string& kind, double size, double aspect = 2.0);

/// A scenario as freeway/scenario@1 JSON: format, name, description (when set), bounds,
/// robot (unless a point), obstacles (as polygons), start, goal, map, planner, sim,
/// render and expect blocks (when not empty). parse_scenario of its dump gives the
/// scenario back.
nlohmann::json scenario_to_json(const Scenario& s);

/// FNV-1a 64-bit hash of a byte string.
std::uint64_t fnv1a64(std::string_view bytes);
/// Lower-case hexadecimal, 16 digits.
std::string hex64(std::uint64_t v);

}  // namespace freeway::scenarios
