// Every declared option (freeway/core/options.hpp) accepts and rejects the same values in
// the same way wherever it is given: `freeway validate FILE`, `freeway plan FILE` (value
// in the file) and `freeway plan FILE --flag VALUE` for planner options; validate and
// `freeway run FILE` for sim and render options, and `freeway run FILE --flag VALUE` for
// the render options `run` takes as flags. The cases come from the option table:
// below min, min, max, above max, a fraction for integers, a wrong kind, the choices and
// an unknown choice.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "freeway/core/options.hpp"
#include "support_cli.hpp"

namespace {

namespace fs = std::filesystem;
namespace fo = freeway::opts;
using nlohmann::json;

using freeway::testing::Result;
using freeway::testing::run;

/// One value to try: as JSON (in the file) and as text (on the command line).
struct Case {
  json value;
  std::string text;
  bool flag = true;  ///< whether the flag can carry it (a presence flag carries only true)
};

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Case number_case(double v) {
  return Case{json(v), number_text(v)};
}

/// The cases of one option, from its declaration.
std::vector<Case> cases_of(const fo::OptionSpec& o) {
  std::vector<Case> out;
  switch (o.kind) {
    case fo::Kind::number:
    case fo::Kind::integer: {
      const bool integer = o.kind == fo::Kind::integer;
      auto delta = [&](double v) { return integer ? 1.0 : std::max(1e-3, std::fabs(v) * 1e-3); };
      if (o.min) {
        const double m = o.min->value;
        out.push_back(number_case(m - delta(m)));                         // below min
        out.push_back(number_case(o.min->inclusive ? m : m + delta(m)));  // min (or just above)
        if (!o.min->inclusive) out.push_back(number_case(m));
        if (integer) out.push_back(number_case(m + 0.5));  // not an integer
      }
      if (o.max) {
        const double m = o.max->value;
        out.push_back(number_case(o.max->inclusive ? m : m - delta(m)));  // max (or just below)
        out.push_back(number_case(m + delta(m)));                         // above max
      }
      if (!o.min && !o.max) {
        out.push_back(number_case(0.0));
        out.push_back(number_case(-2.5));
      }
      out.push_back(Case{json("abc"), "abc"});  // wrong kind
      break;
    }
    case fo::Kind::boolean: {
      const bool presence = o.default_value && *o.default_value == freeway::ParamValue{false};
      out.push_back(Case{json(true), presence ? "" : "true"});
      out.push_back(Case{json(false), "false", !presence});
      out.push_back(Case{json(1), "1", !presence});  // wrong kind
      break;
    }
    case fo::Kind::choice: {
      out.push_back(Case{json(o.choices.front()), o.choices.front()});
      out.push_back(Case{json(o.choices.back()), o.choices.back()});
      const std::string near = o.choices.front().substr(0, o.choices.front().size() - 1);
      out.push_back(Case{json(near), near});                    // a near miss: did you mean
      out.push_back(Case{json("zzz-unknown"), "zzz-unknown"});  // unknown choice
      out.push_back(Case{json(2), "2"});                        // wrong kind
      break;
    }
    case fo::Kind::string:
      out.push_back(Case{json("cso"), "cso"});
      out.push_back(Case{json(2), "2"});  // wrong kind
      break;
  }
  return out;
}

json base_scenario() {
  return json::parse(std::ifstream(std::string(FREEWAY_SCENARIO_DIR) + "/open-space.json"));
}

std::string temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("freeway-option-agreement-" + std::to_string(getpid()));
  fs::create_directories(d);
  return d.string();
}

/// The methods this build has, from `freeway methods` (one "NAME - summary" line each).
bool method_built(const std::string& method) {
  static const std::string listing = run("methods").out;
  return listing.find("\n" + method + " - ") != std::string::npos || listing.rfind(method + " - ", 0) == 0;
}

/// The method an option's plans run with: its first one that this build has.
std::string method_for(const fo::OptionSpec& o) {
  for (std::string m : o.methods) {
    if (m == "ompl-*") m = "ompl-rrtconnect";
    if (method_built(m)) return m;
  }
  return "";
}

/// The reason after "POINTER: " on the line of `out` that names `file`, or "".
std::string file_reason(const std::string& out, const std::string& file, const std::string& pointer) {
  const std::string head = file + ": " + pointer + ": ";
  const auto at = out.find(head);
  if (at == std::string::npos) return "";
  const auto start = at + head.size();
  return out.substr(start, out.find('\n', start) - start);
}

struct Written {
  const fo::OptionSpec* option;
  Case c;
  std::string file;
};

/// Writes one scenario file per case of every option of `block` into `dir`.
std::vector<Written> write_cases(fo::Block block, const std::string& dir) {
  std::vector<Written> out;
  for (const fo::OptionSpec* o : fo::block_options(block)) {
    const std::vector<Case> cases = cases_of(*o);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      json doc = base_scenario();
      doc[std::string(fo::to_string(block))][o->name] = cases[i].value;
      // Keep accepted runs short: a simulated time limit unless that is the option tried.
      if (block != fo::Block::planner && !(block == fo::Block::sim && o->name == "time_limit")) {
        doc["sim"]["time_limit"] = 0.5;
      }
      const std::string file = dir + "/" + o->name + "-" + std::to_string(i) + ".json";
      std::ofstream(file) << doc.dump(2);
      out.push_back(Written{o, cases[i], file});
    }
  }
  return out;
}

/// One `freeway validate` over every file: the reason for each rejected one.
std::map<std::string, std::string> validate_all(const std::vector<Written>& written, std::string& listing) {
  std::string args = "validate";
  for (const Written& w : written) args += " " + w.file;
  listing = run(args).out;
  std::map<std::string, std::string> rejected;
  for (const Written& w : written) {
    const std::string reason = file_reason(listing, w.file, w.option->pointer());
    if (!reason.empty()) rejected[w.file] = reason;
  }
  return rejected;
}

std::string describe(const Written& w) {
  return w.option->pointer() + " = " + w.c.value.dump();
}

}  // namespace

TEST(OptionAgreement, EveryOptionHasCases) {
  for (const fo::OptionSpec& o : fo::option_table()) {
    EXPECT_GE(cases_of(o).size(), 2u) << o.name;
    if (o.block == fo::Block::planner && o.name != "method") {
      EXPECT_TRUE(o.allowed(fo::as_flag)) << o.name;
      EXPECT_FALSE(o.methods.empty()) << o.name;
    }
  }
}

TEST(OptionAgreement, PlannerOptionsAgreeInTheFileAndAsFlags) {
  const std::string dir = temp_dir() + "/planner";
  fs::create_directories(dir);
  const std::vector<Written> written = write_cases(fo::Block::planner, dir);
  std::string listing;
  const std::map<std::string, std::string> rejected = validate_all(written, listing);
  for (const Written& w : written) {
    SCOPED_TRACE(describe(w));
    const fo::OptionSpec& o = *w.option;
    const bool ok = listing.find(w.file + ": ok: ") != std::string::npos;
    ASSERT_NE(ok, rejected.count(w.file) != 0) << listing;
    // The reason is the table's own check of the value.
    freeway::ParamValue v = w.c.value.is_boolean()  ? freeway::ParamValue(w.c.value.get<bool>())
                            : w.c.value.is_number() ? freeway::ParamValue(w.c.value.get<double>())
                                                    : freeway::ParamValue(w.c.value.get<std::string>());
    EXPECT_EQ(fo::check_option(o, v), ok ? "" : rejected.at(w.file));

    std::string method_args;
    if (o.name != "method") {
      const std::string method = method_for(o);
      if (method.empty()) continue;  // none of its planners is built
      method_args = " --method " + method;
    } else if (ok && !method_built(w.c.value.get<std::string>())) {
      continue;  // a planner name this build does not have
    }
    // Accepted plans stay cheap (e.g. 4096 orientations); values are checked before planning.
    if (o.name != "time_limit") method_args += " --time-limit 0.05";
    const Result in_file = run("plan " + w.file + method_args + " -o " + dir + "/out.json");
    if (ok) {
      EXPECT_NE(in_file.code, 2) << in_file.out;
    } else {
      EXPECT_EQ(in_file.code, 2) << in_file.out;
      EXPECT_NE(in_file.out.find(w.file + ": " + o.pointer() + ": " + rejected.at(w.file)), std::string::npos)
          << in_file.out;
    }
    if (!o.allowed(fo::as_flag) || !w.c.flag) continue;
    const std::string flag = o.flag() + (w.c.text.empty() ? "" : "='" + w.c.text + "'");
    const std::string plain = std::string(FREEWAY_SCENARIO_DIR) + "/open-space.json";
    const Result as_flag = run("plan " + plain + method_args + " " + flag + " -o " + dir + "/out.json");
    if (ok) {
      EXPECT_NE(as_flag.code, 2) << flag << ": " << as_flag.out;
    } else {
      EXPECT_EQ(as_flag.code, 2) << flag << ": " << as_flag.out;
      EXPECT_NE(as_flag.out.find("option " + o.flag() + ": " + rejected.at(w.file)), std::string::npos)
          << flag << ": " << as_flag.out;
    }
  }
  fs::remove_all(dir);
}

TEST(OptionAgreement, SimAndRenderOptionsAgreeInValidateAndRun) {
  const std::string dir = temp_dir() + "/sim-render";
  fs::create_directories(dir);
  std::vector<Written> written = write_cases(fo::Block::sim, dir);
  for (Written& w : write_cases(fo::Block::render, dir)) written.push_back(std::move(w));
  json fast = base_scenario();
  fast["sim"]["time_limit"] = 0.5;
  const std::string plain = dir + "/plain.json";
  std::ofstream(plain) << fast.dump(2);
  std::string listing;
  const std::map<std::string, std::string> rejected = validate_all(written, listing);
  for (const Written& w : written) {
    SCOPED_TRACE(describe(w));
    const bool ok = listing.find(w.file + ": ok: ") != std::string::npos;
    ASSERT_NE(ok, rejected.count(w.file) != 0) << listing;
    const Result r = run("run " + w.file + " -o " + dir + "/out.json");
    if (ok) {
      EXPECT_NE(r.code, 2) << r.out;
    } else {
      EXPECT_EQ(r.code, 2) << r.out;
      EXPECT_NE(r.out.find(w.file + ": " + w.option->pointer() + ": " + rejected.at(w.file)), std::string::npos)
          << r.out;
    }
    // The render options `run` takes as flags (--width, --height, --fps, --every): the same
    // verdict and reason on a short run of the plain scenario.
    if (!w.option->allowed(fo::as_flag) || !w.c.flag) continue;
    const std::string flag = w.option->flag() + "='" + w.c.text + "'";
    const Result as_flag = run("run " + plain + " " + flag + " -o " + dir + "/out.json");
    if (ok) {
      EXPECT_NE(as_flag.code, 2) << flag << ": " << as_flag.out;
    } else {
      EXPECT_EQ(as_flag.code, 2) << flag << ": " << as_flag.out;
      EXPECT_NE(as_flag.out.find("option " + w.option->flag() + ": " + rejected.at(w.file)), std::string::npos)
          << flag << ": " << as_flag.out;
    }
  }
  fs::remove_all(dir);
}

TEST(OptionAgreement, RenderFlagsAreTheTablesOptions) {
  const std::string help = run("run --help").out;
  for (const fo::OptionSpec* o : fo::block_options(fo::Block::render)) {
    EXPECT_EQ(help.find(o->flag() + " ") != std::string::npos, o->allowed(fo::as_flag)) << o->name << help;
  }
  // A plan writes at most a still: only its size.
  const std::string plan_help = run("plan --help").out;
  EXPECT_NE(plan_help.find("--width "), std::string::npos) << plan_help;
  EXPECT_NE(plan_help.find("--height "), std::string::npos) << plan_help;
  EXPECT_EQ(plan_help.find("--fps "), std::string::npos) << plan_help;
  EXPECT_EQ(plan_help.find("--every "), std::string::npos) << plan_help;
}

TEST(OptionAgreement, MethodChoicesAreThePlanners) {
  const fo::OptionSpec* method = fo::find_option(fo::Block::planner, "method");
  ASSERT_NE(method, nullptr);
  ASSERT_EQ(method->kind, fo::Kind::choice);
  // Every planner `freeway methods` lists is a choice, and every choice is listed when built.
  const std::string listing = run("methods").out;
  std::istringstream lines(listing);
  std::string line;
  std::size_t listed = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == ' ') continue;
    const std::string name = line.substr(0, line.find(" - "));
    ++listed;
    EXPECT_NE(std::find(method->choices.begin(), method->choices.end(), name), method->choices.end()) << name;
  }
  for (const std::string& c : method->choices) {
    if (c.rfind("ompl-", 0) != 0) {
      EXPECT_TRUE(method_built(c)) << c;
    }
  }
  if (method_built("ompl-rrtconnect")) {
    EXPECT_EQ(listed, method->choices.size()) << listing;
  }
  // Every method an option names is a choice.
  for (const fo::OptionSpec* o : fo::block_options(fo::Block::planner)) {
    for (const std::string& m : o->methods) {
      const bool known = m.back() == '*'
                             ? std::any_of(method->choices.begin(), method->choices.end(),
                                           [&](const std::string& c) { return fo::takes(*o, c); })
                             : std::find(method->choices.begin(), method->choices.end(), m) != method->choices.end();
      EXPECT_TRUE(known) << o->name << ": " << m;
    }
  }
}

// The sim and the renderer use the table's constant defaults: a run whose file writes every
// constant-default sim option with its declared value equals the run that leaves them out,
// and so do the stills of a plan with and without the render defaults written out.
TEST(OptionAgreement, SimAndRenderUseTheDeclaredDefaults) {
  const std::string dir = temp_dir() + "/defaults";
  fs::create_directories(dir);
  json bare = base_scenario();
  bare["sim"] = {{"time_limit", 1.0}};
  json full = bare;
  std::size_t written = 0;
  for (const fo::Block b : {fo::Block::sim, fo::Block::render}) {
    for (const fo::OptionSpec* o : fo::block_options(b)) {
      if (!o->default_value) continue;
      const freeway::ParamValue& v = *o->default_value;
      json j = std::holds_alternative<bool>(v)     ? json(std::get<bool>(v))
               : std::holds_alternative<double>(v) ? json(std::get<double>(v))
                                                   : json(std::get<std::string>(v));
      full[std::string(fo::to_string(b))][o->name] = j;
      ++written;
    }
  }
  EXPECT_GE(written, 10u);
  std::ofstream(dir + "/bare.json") << bare.dump(2);
  std::ofstream(dir + "/full.json") << full.dump(2);
  const Result a = run("run " + dir + "/bare.json -o " + dir + "/bare-run.json --still " + dir + "/bare.png");
  const Result b = run("run " + dir + "/full.json -o " + dir + "/full-run.json --still " + dir + "/full.png");
  ASSERT_NE(a.code, 2) << a.out;
  ASSERT_NE(b.code, 2) << b.out;
  json ra = json::parse(std::ifstream(dir + "/bare-run.json"));
  json rb = json::parse(std::ifstream(dir + "/full-run.json"));
  ra["plan"].erase("stats");  // wall-clock times
  rb["plan"].erase("stats");
  EXPECT_EQ(ra.at("sim"), rb.at("sim"));
  EXPECT_EQ(ra.at("plan"), rb.at("plan"));
  EXPECT_EQ(ra.at("verdict"), rb.at("verdict"));
  EXPECT_EQ(ra.at("sim").at("dt"), json(fo::default_number(fo::Block::sim, "dt")));
  EXPECT_EQ(ra.at("sim").at("control"), json(fo::default_string(fo::Block::sim, "control")));
  EXPECT_EQ(ra.at("sim").at("disturbance"), json(fo::default_string(fo::Block::sim, "disturbance")));
  auto bytes = [](const std::string& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  if (fs::exists(dir + "/bare.png") || fs::exists(dir + "/full.png")) {
    EXPECT_EQ(bytes(dir + "/bare.png"), bytes(dir + "/full.png"));
  }
  fs::remove_all(dir);
}
