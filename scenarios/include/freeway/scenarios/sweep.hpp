#pragma once
/// Sweep files (format "freeway/sweep@1"): which scenarios (files, globs and generated
/// ones), which planner configurations, seeds and repeats a sweep runs, with which sim
/// and picture options. Read with the same strictness as scenario files: every problem
/// is an InputIssue with the file, the JSON pointer and the reason.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "freeway/core/scenario.hpp"
#include "freeway/scenarios/load.hpp"

namespace freeway::scenarios {

/// Which runs get a still image or a video.
enum class PictureMode { none, failures, all };
/// "none", "failures" or "all".
std::string to_string(PictureMode m);

/// One planner configuration of a sweep: `{"method": "cso", "margin": 0.05}`.
struct SweepPlanner {
  std::string method;    ///< registered planner name
  std::string label;     ///< unique in the sweep: the entry's "label", else e.g. "cso(margin=0.05)"
  ParamMap options;      ///< every key of the entry but "method" and "label"
  nlohmann::json entry;  ///< the entry as written
  std::string pointer;   ///< its JSON pointer in the sweep file, e.g. "/planners/1"
};

/// One scenario of a sweep, loaded or generated, and validated.
struct SweepScenario {
  Scenario scenario;
  std::string family;                 ///< e.g. "field" (generators), the entry's "family" (files), else "file"
  std::string origin;                 ///< the file path, or "generator NAME {params} seed S"
  nlohmann::json content;             ///< the scenario's JSON (file content or generated document)
  std::string pointer;                ///< where the sweep file asks for it, e.g. "/generators/0"
  std::size_t obstacle_vertices = 0;  ///< sum of the obstacles' polygon vertex counts
};

/// A parsed sweep file.
struct SweepSpec {
  std::string file;      ///< the file as named
  std::string base_dir;  ///< its folder: relative paths inside it start here
  std::string name;      ///< the "name" key, else the file's stem
  std::string description;
  std::vector<SweepScenario> scenarios;  ///< files (in listing order, globs sorted), then generated
  std::vector<SweepPlanner> planners;
  std::vector<std::int64_t> seeds{0};                  ///< run seeds
  int repeats = 1;                                     ///< identical repetitions of each run
  ParamMap sim;                                        ///< sim options overriding each scenario's sim block
  nlohmann::json sim_json = nlohmann::json::object();  ///< the sim block as written
  PictureMode video = PictureMode::none;
  PictureMode stills = PictureMode::failures;
  double video_sample = 0.0;      ///< fraction of the other runs that get a video too (by run id)
  int width = 640;                ///< picture width, pixels
  int height = 360;               ///< picture height, pixels
  double fps = 30.0;              ///< video frames per simulated second
  std::optional<double> timeout;  ///< seconds per run
};

/// Checks one planner entry (e.g. against a planner registry): returns the problems as
/// (JSON pointer, reason) pairs, empty when the entry is fine.
using PlannerEntryCheck = std::function<std::vector<std::pair<std::string, std::string>>(const SweepPlanner&)>;

/// Reads and validates a sweep file: its keys, the scenario files it names (each
/// validated as a scenario), the generator entries (generated and validated), the
/// planner entries (with `check`, when given), seeds, sim and output options. Throws
/// InputError listing every problem found.
SweepSpec load_sweep(const std::string& path, const PlannerEntryCheck& check = {});

/// Parses sweep JSON text; `file` names the source in messages and `base_dir` resolves
/// relative paths. Throws InputError.
SweepSpec parse_sweep(std::string_view text, const std::string& file, const std::string& base_dir,
                      const PlannerEntryCheck& check = {});

/// The parameter combinations of a generator entry's "params" object: every array value
/// is an axis, and the combinations are the cartesian product, in key order with the
/// last key varying fastest. Scalars are fixed. Values are not checked here.
std::vector<ParamMap> expand_grid(const nlohmann::json& params);

}  // namespace freeway::scenarios
