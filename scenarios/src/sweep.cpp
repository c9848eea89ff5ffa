// Reading sweep files (format "freeway/sweep@1") with strict validation.

#include "freeway/scenarios/sweep.hpp"

#include <glob.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "freeway/core/options.hpp"
#include "freeway/scenarios/generators.hpp"
#include "json_issues.hpp"

namespace freeway::scenarios {

using json = nlohmann::json;
using detail::child;
using detail::describe;
using detail::format_number;
using detail::in_quotes;
using detail::join_quoted;
namespace fs = std::filesystem;

std::string to_string(PictureMode m) {
  switch (m) {
    case PictureMode::none:
      return "none";
    case PictureMode::failures:
      return "failures";
    case PictureMode::all:
      return "all";
  }
  return "none";
}

namespace {

constexpr std::string_view kSweepFormat = "freeway/sweep@1";

class Issues : public detail::JsonIssues {
 public:
  using JsonIssues::JsonIssues;

  std::optional<std::int64_t> integer(const json& j, const std::string& p, double min, double max) {
    if (!j.is_number()) {
      add(p, "expected an integer, got " + describe(j));
      return std::nullopt;
    }
    const double v = j.get<double>();
    if (!std::isfinite(v)) {
      add(p, "number is not finite");
      return std::nullopt;
    }
    if (std::floor(v) != v) {
      add(p, "expected an integer, got " + format_number(v));
      return std::nullopt;
    }
    if (v < min) {
      add(p, "must be >= " + format_number(min) + ", got " + format_number(v));
      return std::nullopt;
    }
    if (v > max) {
      add(p, "must be <= " + format_number(max) + ", got " + format_number(v));
      return std::nullopt;
    }
    return static_cast<std::int64_t>(v);
  }
  std::optional<PictureMode> mode(const json& j, const std::string& p) {
    auto s = string(j, p);
    if (!s) return std::nullopt;
    if (*s == "none") return PictureMode::none;
    if (*s == "failures") return PictureMode::failures;
    if (*s == "all") return PictureMode::all;
    const std::vector<std::string> names = {"none", "failures", "all"};
    std::string msg = "invalid value " + in_quotes(*s) + "; expected one of " + join_quoted(names);
    const std::string near = nearest_name(*s, names);
    if (!near.empty()) msg += "; did you mean " + in_quotes(near) + "?";
    add(p, msg);
    return std::nullopt;
  }
};

const std::vector<std::string>& top_level_keys() {
  static const std::vector<std::string> keys = {"format",       "name",   "description", "scenarios", "generators",
                                                "planners",     "seeds",  "repeats",     "sim",       "video",
                                                "video_sample", "stills", "output",      "timeout"};
  return keys;
}

/// Runs an option block through the scenario loader, so that it is checked by the same
/// rules with the same messages; `block` is the scenario's block name and `pointer` the
/// sweep's pointer of the block.
ParamMap check_option_block(Issues& issues, const json& block, const std::string& scenario_block,
                            const std::string& pointer) {
  json doc = {{"format", "freeway/scenario@1"},
              {"name", "sweep"},
              {"bounds", {0, 0, 1, 1}},
              {"start", {0, 0}},
              {"goal", {0, 0}},
              {scenario_block, block}};
  try {
    const Scenario s = parse_scenario(doc.dump(), issues.file(), "");
    return scenario_block == "sim" ? s.sim : s.render;
  } catch (const InputError& e) {
    const std::string prefix = "/" + scenario_block;
    for (InputIssue issue : e.issues()) {
      if (issue.pointer.rfind(prefix, 0) == 0) issue.pointer = pointer + issue.pointer.substr(prefix.size());
      issue.file = issues.file();
      issues.add(std::move(issue));
    }
  }
  return {};
}

std::optional<ParamValue> scalar(const json& v) {
  if (v.is_boolean()) return ParamValue(v.get<bool>());
  if (v.is_number()) return ParamValue(v.get<double>());
  if (v.is_string()) return ParamValue(v.get<std::string>());
  return std::nullopt;
}

std::string value_text(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const double* d = std::get_if<double>(&v)) return format_number(*d);
  return std::get<std::string>(v);
}

std::size_t vertex_total(const Scenario& s) {
  std::size_t n = 0;
  for (const Obstacle& o : s.obstacles) n += o.polygon.size();
  return n;
}

bool has_wildcard(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}

/// The files a pattern names, sorted; a pattern without wildcards names itself.
std::vector<std::string> expand_pattern(const std::string& pattern) {
  if (!has_wildcard(pattern)) return {pattern};
  glob_t g{};
  std::vector<std::string> out;
  if (::glob(pattern.c_str(), 0, nullptr, &g) == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i) {
      std::error_code ec;
      if (fs::is_regular_file(g.gl_pathv[i], ec)) out.emplace_back(g.gl_pathv[i]);
    }
  }
  globfree(&g);
  std::sort(out.begin(), out.end());
  return out;
}

void read_scenario_files(Issues& issues, const json& list, const std::string& base_dir, SweepSpec& spec,
                         std::set<std::string>& seen_files) {
  const std::string lp = "/scenarios";
  if (!issues.array(list, lp)) return;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ep = child(lp, i);
    const json& e = list[i];
    std::optional<std::string> pattern;
    std::string family = "file";
    std::string pattern_pointer = ep;
    if (e.is_string()) {
      pattern = issues.string(e, ep, true);
    } else if (e.is_object()) {
      issues.keys(e, ep, {"files", "family"});
      if (auto it = e.find("files"); it != e.end()) {
        pattern_pointer = child(ep, "files");
        pattern = issues.string(*it, pattern_pointer, true);
      } else {
        issues.add(ep, "missing required key \"files\"");
      }
      if (auto it = e.find("family"); it != e.end()) {
        if (auto f = issues.string(*it, child(ep, "family"), true)) family = *f;
      }
    } else {
      issues.add(ep,
                 "expected a file path or glob, or an object {\"files\": ..., \"family\": ...}, got " + describe(e));
    }
    if (!pattern) continue;
    fs::path full(*pattern);
    if (full.is_relative() && !base_dir.empty()) full = fs::path(base_dir) / full;
    const std::string resolved = full.lexically_normal().string();
    const std::vector<std::string> files = expand_pattern(resolved);
    if (files.empty()) {
      issues.add(pattern_pointer, "pattern " + in_quotes(*pattern) + " matches no file (looked for " + resolved + ")");
      continue;
    }
    for (const std::string& f : files) {
      if (!seen_files.insert(fs::path(f).lexically_normal().string()).second) continue;
      try {
        const std::string text = read_text_file(f);
        SweepScenario sc;
        sc.content = parse_json(text, f);
        sc.scenario = parse_scenario(text, f, fs::path(f).parent_path().string());
        sc.family = family;
        sc.origin = f;
        sc.pointer = ep;
        sc.obstacle_vertices = vertex_total(sc.scenario);
        spec.scenarios.push_back(std::move(sc));
      } catch (const InputError& err) {
        if (!has_wildcard(*pattern) && err.issues().size() == 1 && err.issues()[0].pointer.empty() &&
            err.issues()[0].line == 0) {
          // The file itself is missing or unreadable: say where the sweep names it.
          issues.add(pattern_pointer, err.issues()[0].message + " (" + f + ")");
          continue;
        }
        for (const InputIssue& issue : err.issues()) issues.add(issue);
      }
    }
  }
}

}  // namespace

std::vector<ParamMap> expand_grid(const json& params) {
  std::vector<ParamMap> combos{ParamMap{}};
  if (!params.is_object()) return combos;
  for (const auto& [key, value] : params.items()) {
    std::vector<ParamValue> values;
    if (value.is_array()) {
      for (const json& v : value) {
        if (auto s = scalar(v)) values.push_back(*s);
      }
    } else if (auto s = scalar(value)) {
      values.push_back(*s);
    }
    if (values.empty()) continue;
    std::vector<ParamMap> next;
    next.reserve(combos.size() * values.size());
    for (const ParamMap& c : combos) {
      for (const ParamValue& v : values) {
        ParamMap m = c;
        m[key] = v;
        next.push_back(std::move(m));
      }
    }
    combos = std::move(next);
  }
  return combos;
}

namespace {

void read_generators(Issues& issues, const json& list, const std::string& base_dir, SweepSpec& spec) {
  const std::string lp = "/generators";
  if (!issues.array(list, lp)) return;
  std::vector<std::string> generator_names;
  for (const auto& g : generators()) generator_names.push_back(g.name);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ep = child(lp, i);
    const json& e = list[i];
    if (!issues.object(e, ep)) continue;
    const std::size_t before = issues.count();
    issues.keys(e, ep, {"generator", "params", "count", "seed", "family"});
    const GeneratorInfo* info = nullptr;
    if (auto it = e.find("generator"); it == e.end()) {
      issues.add(ep, "missing required key \"generator\"");
    } else if (auto name = issues.string(*it, child(ep, "generator"))) {
      info = find_generator(*name);
      if (!info) {
        std::string msg = "unknown generator " + in_quotes(*name);
        const std::string near = nearest_name(*name, generator_names);
        msg += near.empty() ? "; known generators: " + join_quoted(generator_names)
                            : "; did you mean " + in_quotes(near) + "?";
        issues.add(child(ep, "generator"), msg);
      }
    }
    std::int64_t count = 1, seed = 1;
    if (auto it = e.find("count"); it != e.end()) {
      if (auto v = issues.integer(*it, child(ep, "count"), 1, 100000)) count = *v;
    }
    if (auto it = e.find("seed"); it != e.end()) {
      if (auto v = issues.integer(*it, child(ep, "seed"), 0, 9007199254740992.0)) seed = *v;
    }
    std::string family;
    if (auto it = e.find("family"); it != e.end()) {
      if (auto f = issues.string(*it, child(ep, "family"), true)) family = *f;
    }
    json params = json::object();
    const std::string pp = child(ep, "params");
    if (auto it = e.find("params"); it != e.end()) {
      if (issues.object(*it, pp)) params = *it;
    }
    if (!info) continue;
    if (family.empty()) family = info->name;
    std::vector<std::string> param_names;
    for (const auto& p : info->params) param_names.push_back(p.name);
    issues.keys(params, pp, param_names, "parameter");
    for (const auto& spec_param : info->params) {
      if (spec_param.required && !params.contains(spec_param.name)) {
        issues.add(
            pp, "missing required parameter " + in_quotes(spec_param.name) + " of generator " + in_quotes(info->name));
      }
    }
    for (const auto& [key, value] : params.items()) {
      const auto sp =
          std::find_if(info->params.begin(), info->params.end(), [&k = key](const auto& p) { return p.name == k; });
      if (sp == info->params.end()) continue;
      const std::string vp = child(pp, key);
      auto check_one = [&](const json& v, const std::string& p) {
        const auto s = scalar(v);
        if (!s) {
          issues.add(p, "expected a number, string or boolean (or an array of them), got " + describe(v));
          return;
        }
        const std::string problem = check_generator_value(*sp, *s);
        if (!problem.empty()) issues.add(p, problem);
      };
      if (value.is_array()) {
        if (value.empty()) issues.add(vp, "an empty array gives no combination; give at least one value");
        for (std::size_t k = 0; k < value.size(); ++k) check_one(value[k], child(vp, k));
      } else {
        check_one(value, vp);
      }
    }
    if (issues.count() != before) continue;
    for (const ParamMap& combo : expand_grid(params)) {
      const auto cross = check_generator_params(*info, combo);
      if (!cross.empty()) {
        std::string where;
        for (const auto& [k, v] : combo) where += (where.empty() ? "" : ", ") + k + " " + value_text(v);
        for (const auto& [name, message] : cross) {
          issues.add(child(pp, name), message + (where.empty() ? "" : " (combination " + where + ")"));
        }
        continue;
      }
      for (std::int64_t k = 0; k < count; ++k) {
        const auto instance_seed = static_cast<std::uint64_t>(seed + k);
        try {
          GeneratedScenario g = generate(info->name, combo, instance_seed, base_dir);
          SweepScenario sc;
          sc.scenario = std::move(g.scenario);
          sc.content = std::move(g.document);
          sc.family = family;
          json pj = json::object();
          for (const auto& [pk, pv] : combo) {
            if (const double* d = std::get_if<double>(&pv))
              pj[pk] = *d;
            else if (const bool* b = std::get_if<bool>(&pv))
              pj[pk] = *b;
            else
              pj[pk] = std::get<std::string>(pv);
          }
          sc.origin = "generator " + info->name + " " + pj.dump() + " seed " + std::to_string(instance_seed);
          sc.pointer = ep;
          sc.obstacle_vertices = vertex_total(sc.scenario);
          spec.scenarios.push_back(std::move(sc));
        } catch (const InputError& err) {
          for (const InputIssue& issue : err.issues())
            issues.add(child(pp, "map"), "cannot read the map: " + issue.to_string());
          break;
        } catch (const std::exception& err) {
          issues.add(ep, err.what());
          break;
        }
      }
    }
  }
}

/// Whether planner option `key` is a string that a sweep entry may give as an array of
/// strings (the exec planner's `command`).
bool string_list_option(const std::string& key) {
  const opts::OptionSpec* o = opts::find_option(opts::Block::planner, key);
  return o != nullptr && o->kind == opts::Kind::string;
}

std::string default_label(const SweepPlanner& p) {
  if (p.options.empty()) return p.method;
  std::string out = p.method + "(";
  bool first = true;
  for (const auto& [k, v] : p.options) {
    out += (first ? "" : ",") + k + "=" + value_text(v);
    first = false;
  }
  return out + ")";
}

void read_planners(Issues& issues, const json& list, SweepSpec& spec, const PlannerEntryCheck& check) {
  const std::string lp = "/planners";
  if (!issues.array(list, lp)) return;
  if (list.empty()) issues.add(lp, "a sweep needs at least one planner");
  std::map<std::string, std::string> labels;  // label -> pointer of its first use
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ep = child(lp, i);
    const json& e = list[i];
    if (!issues.object(e, ep)) continue;
    const std::size_t before = issues.count();
    SweepPlanner p;
    p.entry = e;
    p.pointer = ep;
    std::string label;
    for (const auto& [key, value] : e.items()) {
      const std::string kp = child(ep, key);
      if (key == "method") {
        if (auto s = issues.string(value, kp, true)) p.method = *s;
      } else if (key == "label") {
        if (auto s = issues.string(value, kp, true)) label = *s;
      } else if (auto s = scalar(value)) {
        if (value.is_number() && !std::isfinite(value.get<double>())) {
          issues.add(kp, "number is not finite");
        } else {
          p.options[key] = *s;
        }
      } else if (string_list_option(key) && value.is_array()) {
        // An argument vector (the exec planner's command): kept as its JSON text, which
        // is what the option's string holds wherever it is written.
        bool strings = !value.empty();
        for (std::size_t k = 0; k < value.size(); ++k) {
          if (!value[k].is_string()) {
            issues.add(child(kp, k), "expected a string, got " + describe(value[k]));
            strings = false;
          }
        }
        if (value.empty()) issues.add(kp, "expected the program and its arguments, got an empty array");
        if (strings) p.options[key] = value.dump();
      } else {
        issues.add(kp, "expected a number, string or boolean, got " + describe(value));
      }
    }
    if (!e.contains("method")) issues.add(ep, "missing required key \"method\"");
    if (issues.count() != before) continue;
    if (check) {
      for (const auto& [pointer, message] : check(p)) issues.add(pointer, message);
    }
    p.label = label.empty() ? default_label(p) : label;
    auto [it, inserted] = labels.emplace(p.label, ep);
    if (!inserted) {
      issues.add(ep, "planner label " + in_quotes(p.label) + " is used twice (first at " + it->second +
                         "); give one of them a \"label\"");
      continue;
    }
    spec.planners.push_back(std::move(p));
  }
}

void read_seeds(Issues& issues, const json& j, SweepSpec& spec) {
  const std::string sp = "/seeds";
  constexpr double kMaxSeed = 4294967295.0;
  spec.seeds.clear();
  if (j.is_array()) {
    if (j.empty()) issues.add(sp, "a sweep needs at least one seed");
    std::map<std::int64_t, std::size_t> seen;
    for (std::size_t i = 0; i < j.size(); ++i) {
      auto v = issues.integer(j[i], child(sp, i), 0, kMaxSeed);
      if (!v) continue;
      if (auto [it, inserted] = seen.emplace(*v, i); !inserted) {
        issues.add(child(sp, i),
                   "seed " + std::to_string(*v) + " is listed twice (first at " + child(sp, it->second) + ")");
        continue;
      }
      spec.seeds.push_back(*v);
    }
  } else if (j.is_object()) {
    issues.keys(j, sp, {"count", "start"});
    std::int64_t count = 0, start = 0;
    if (auto it = j.find("count"); it != j.end()) {
      if (auto v = issues.integer(*it, child(sp, "count"), 1, 1000000)) count = *v;
    } else {
      issues.add(sp, "missing required key \"count\"");
    }
    if (auto it = j.find("start"); it != j.end()) {
      if (auto v = issues.integer(*it, child(sp, "start"), 0, kMaxSeed)) start = *v;
    }
    if (start + count - 1 > static_cast<std::int64_t>(kMaxSeed)) {
      issues.add(sp, "the last seed " + std::to_string(start + count - 1) + " is beyond 4294967295");
    }
    for (std::int64_t k = 0; k < count; ++k) spec.seeds.push_back(start + k);
  } else {
    issues.add(sp, "expected an array of integers or {\"count\": N, \"start\": S}, got " + describe(j));
  }
}

SweepSpec read_sweep(Issues& issues, const json& doc, const std::string& file, const std::string& base_dir,
                     const PlannerEntryCheck& check) {
  SweepSpec spec;
  spec.file = file;
  spec.base_dir = base_dir;
  spec.name = fs::path(file).stem().string();
  if (!issues.object(doc, "")) return spec;
  issues.keys(doc, "", top_level_keys());
  if (auto it = doc.find("format"); it == doc.end()) {
    issues.add("", "missing required key \"format\"");
  } else if (auto f = issues.string(*it, "/format"); f && *f != kSweepFormat) {
    issues.add("/format", "unsupported format " + in_quotes(*f) + "; expected " + in_quotes(kSweepFormat));
  }
  if (auto it = doc.find("name"); it != doc.end()) {
    if (auto n = issues.string(*it, "/name", true)) spec.name = *n;
  }
  if (auto it = doc.find("description"); it != doc.end()) {
    if (auto d = issues.string(*it, "/description")) spec.description = *d;
  }
  std::set<std::string> seen_files;
  const bool has_files = doc.contains("scenarios"), has_generators = doc.contains("generators");
  if (has_files) read_scenario_files(issues, doc["scenarios"], base_dir, spec, seen_files);
  if (has_generators) read_generators(issues, doc["generators"], base_dir, spec);
  if (!has_files && !has_generators) issues.add("", "a sweep needs \"scenarios\" or \"generators\" (or both)");

  std::map<std::string, const SweepScenario*> names;
  for (const SweepScenario& s : spec.scenarios) {
    auto [it, inserted] = names.emplace(s.scenario.name, &s);
    if (!inserted) {
      issues.add(s.pointer, "scenario name " + in_quotes(s.scenario.name) + " is used twice (" + it->second->origin +
                                " and " + s.origin + "); names identify scenarios in the reports");
    }
  }

  if (auto it = doc.find("planners"); it == doc.end()) {
    issues.add("", "missing required key \"planners\"");
  } else {
    read_planners(issues, *it, spec, check);
  }
  if (auto it = doc.find("seeds"); it != doc.end()) read_seeds(issues, *it, spec);
  if (auto it = doc.find("repeats"); it != doc.end()) {
    if (auto v = issues.integer(*it, "/repeats", 1, 100000)) spec.repeats = static_cast<int>(*v);
  }
  if (auto it = doc.find("sim"); it != doc.end()) {
    if (issues.object(*it, "/sim")) {
      spec.sim = check_option_block(issues, *it, "sim", "/sim");
      spec.sim_json = *it;
    }
  }
  if (auto it = doc.find("video"); it != doc.end()) {
    if (auto m = issues.mode(*it, "/video")) spec.video = *m;
  }
  if (auto it = doc.find("stills"); it != doc.end()) {
    if (auto m = issues.mode(*it, "/stills")) spec.stills = *m;
  }
  if (auto it = doc.find("video_sample"); it != doc.end()) {
    if (auto v = issues.number(*it, "/video_sample")) {
      if (*v < 0 || *v > 1) {
        issues.add("/video_sample", "must be between 0 and 1, got " + format_number(*v));
      } else {
        spec.video_sample = *v;
      }
    }
  }
  if (auto it = doc.find("output"); it != doc.end()) {
    if (issues.object(*it, "/output")) {
      issues.keys(*it, "/output", {"width", "height", "fps"});
      json known = json::object();
      for (const char* k : {"width", "height", "fps"}) {
        if (it->contains(k)) known[k] = (*it)[k];
      }
      const ParamMap out = check_option_block(issues, known, "render", "/output");
      spec.width = static_cast<int>(param_number(out, "width", spec.width));
      spec.height = static_cast<int>(param_number(out, "height", spec.height));
      spec.fps = param_number(out, "fps", spec.fps);
    }
  }
  if (auto it = doc.find("timeout"); it != doc.end()) {
    if (auto v = issues.number(*it, "/timeout")) {
      if (!(*v > 0)) {
        issues.add("/timeout", "must be > 0, got " + format_number(*v));
      } else {
        spec.timeout = *v;
      }
    }
  }
  return spec;
}

}  // namespace

SweepSpec parse_sweep(std::string_view text, const std::string& file, const std::string& base_dir,
                      const PlannerEntryCheck& check) {
  const json doc = parse_json(text, file);
  Issues issues(file);
  SweepSpec spec = read_sweep(issues, doc, file, base_dir, check);
  issues.throw_if_any();
  return spec;
}

SweepSpec load_sweep(const std::string& path, const PlannerEntryCheck& check) {
  const std::string text = read_text_file(path);
  return parse_sweep(text, path, fs::path(path).parent_path().string(), check);
}

}  // namespace freeway::scenarios
