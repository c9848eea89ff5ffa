// The run list of a sweep file: planner entries checked, runs listed with their ids,
// and the pictures the file asks for.

#include <map>
#include <stdexcept>

#include "external.hpp"
#include "freeway/harness/sweep.hpp"
#include "freeway/planner/planner.hpp"
#include "freeway/scenarios/generators.hpp"
#include "freeway/scenarios/load.hpp"

namespace freeway::harness {

using json = nlohmann::json;
using scenarios::SweepPlanner;
using scenarios::SweepSpec;

std::vector<std::pair<std::string, std::string>> check_planner_entry(const SweepPlanner& entry) {
  std::vector<std::pair<std::string, std::string>> out;
  detail::register_planners();
  const planner::PlannerInfo* info = planner::find_planner(entry.method);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& p : planner::registry()) names.push_back(p.name);
    std::string msg = "unknown method \"" + entry.method + "\"";
    const std::string near = scenarios::nearest_name(entry.method, names);
    if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
    msg += " (registered:";
    for (const auto& n : names) msg += " " + n;
    msg += ")";
    out.emplace_back(entry.pointer + "/method", msg);
    return out;
  }
  if (entry.method == "exec") {
    // The program is named when the file is read, not found missing in every run.
    const auto command = entry.options.find("command");
    if (command == entry.options.end()) {
      out.emplace_back(entry.pointer,
                       "missing required key \"command\" (the program and its arguments) for method exec");
    } else if (const std::string* text = std::get_if<std::string>(&command->second)) {
      try {
        detail::parse_command(*text);
      } catch (const std::invalid_argument& e) {
        out.emplace_back(entry.pointer + "/command", e.what());
      }
    }
  }
  for (const auto& [key, value] : entry.options) {
    try {
      planner::resolve_options(*info, {}, {{key, value}});
    } catch (const std::invalid_argument& e) {
      std::string token;
      for (char c : key) token += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
      out.emplace_back(entry.pointer + "/" + token, e.what());
    }
  }
  return out;
}

std::vector<SweepRun> list_runs(const SweepSpec& spec) {
  std::vector<SweepRun> runs;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    for (std::size_t p = 0; p < spec.planners.size(); ++p) {
      for (std::int64_t seed : spec.seeds) {
        for (int r = 0; r < spec.repeats; ++r) {
          SweepRun run;
          run.index = runs.size();
          run.scenario = s;
          run.planner = p;
          run.seed = seed;
          run.repeat = r;
          const json key = {{"scenario", spec.scenarios[s].content},
                            {"planner", spec.planners[p].entry},
                            {"sim", spec.sim_json},
                            {"seed", seed},
                            {"repeat", r}};
          run.id = scenarios::hex64(scenarios::fnv1a64(key.dump()));
          runs.push_back(std::move(run));
        }
      }
    }
  }
  return runs;
}

Sweep load_sweep(const std::string& path) {
  detail::register_planners();  // the registry is complete here, before any worker thread or child process exists
  Sweep sw;
  sw.spec = scenarios::load_sweep(path, check_planner_entry);
  sw.runs = list_runs(sw.spec);
  std::map<std::string, std::size_t> ids;
  for (const SweepRun& r : sw.runs) {
    if (auto [it, inserted] = ids.emplace(r.id, r.index); !inserted) {
      throw scenarios::InputError(
          {scenarios::InputIssue{path, "",
                                 "runs " + std::to_string(it->second) + " and " + std::to_string(r.index) +
                                     " are the same run (id " + r.id + ")"}});
    }
  }
  return sw;
}

RunPictures pictures_of(const SweepSpec& spec, const std::string& out_dir) {
  RunPictures p;
  p.out_dir = out_dir;
  p.stills = spec.stills;
  p.video = spec.video;
  p.video_sample = spec.video_sample;
  p.width = spec.width;
  p.height = spec.height;
  p.fps = spec.fps;
  return p;
}

std::optional<std::pair<int, int>> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  try {
    std::size_t a = 0, b = 0;
    const int k = std::stoi(text.substr(0, slash), &a);
    const int n = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) return std::nullopt;
    if (n < 1 || k < 1 || k > n) return std::nullopt;
    return std::make_pair(k, n);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace freeway::harness
