#pragma once
/// The declarations of every planner, sim and render option: name, kind, range, choices,
/// default, unit, a one-line doc and where the option may appear. The scenario loader,
/// the planner registry and resolve_options, the command-line flags, the sweep checks,
/// `freeway methods` and the JSON Schema all derive from this one table, and every value
/// is checked by the one function check_option.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "freeway/core/scenario.hpp"

namespace freeway::opts {

/// The scenario block an option belongs to.
enum class Block { planner, sim, render };
/// "planner", "sim" or "render".
std::string_view to_string(Block b);

/// integer: a whole number (stored as a double); choice: one of `choices` (a string);
/// string: any string, or, when `choices` is not empty, a comma-separated list of them
/// ("obstacles,path"). The planner option `method` is a choice of every planner name.
enum class Kind { number, integer, boolean, choice, string };
/// "number", "integer", "boolean", "string" (choice and string), as in JSON Schema.
std::string_view json_type(Kind k);

/// Where an option may be written (bits of OptionSpec::places).
enum Place : unsigned {
  in_scenario = 1u,  ///< the scenario file's block
  /// a `plan`/`run` command-line flag: `--` + name with '_' -> '-' (planner options; the
  /// render options `run` takes for its pictures, `plan` only those of a still's size)
  as_flag = 2u,
  in_sweep = 4u,  ///< a sweep file (planner entries; the sweep's sim block; output width/height/fps)
};

/// One end of a range: the value and whether it is allowed itself.
struct Bound {
  double value = 0.0;
  bool inclusive = true;
};

struct OptionSpec {
  Block block = Block::planner;
  std::string name;
  Kind kind = Kind::number;
  /// The default when the option is left out; absent when it depends on the scenario
  /// (then default_text says how).
  std::optional<ParamValue> default_value;
  std::string default_text;  ///< the default in words, when default_value is not the whole story
  std::optional<Bound> min, max;
  std::vector<std::string> choices;  ///< Kind::choice
  std::string unit;                  ///< "m", "s", "rad/s", ...; "" for none
  std::string doc;                   ///< one line
  unsigned places = in_scenario;
  /// Planner options: the methods that take it, in registry order; an entry ending in
  /// '*' is a prefix ("ompl-*").
  std::vector<std::string> methods;
  /// Planner options whose default differs for some methods: (method pattern, default).
  std::vector<std::pair<std::string, ParamValue>> method_defaults;

  bool allowed(Place p) const { return (places & p) != 0; }
  /// The command-line flag: "--theta-slices".
  std::string flag() const;
  /// The JSON pointer in a scenario file: "/planner/theta_slices".
  std::string pointer() const;
};

/// Every option, planner options first (in the order `freeway methods` lists them),
/// then sim, then render.
const std::vector<OptionSpec>& option_table();
/// The option of that block and name, or nullptr.
const OptionSpec* find_option(Block block, std::string_view name);
/// The options of one block, in table order.
std::vector<const OptionSpec*> block_options(Block block);
/// The names of the options of one block, in table order.
std::vector<std::string> block_option_names(Block block);

/// The declared default of an option with a constant default (std::logic_error when the
/// option is unknown, has no constant default or is of another kind). The sim and the
/// renderer read their defaults here.
double default_number(Block block, std::string_view name);
bool default_bool(Block block, std::string_view name);
std::string default_string(Block block, std::string_view name);

/// Whether planner `method` takes planner option `spec`.
bool takes(const OptionSpec& spec, std::string_view method);
/// The default of `spec` for `method` (its method_defaults entry, else default_value).
std::optional<ParamValue> default_for(const OptionSpec& spec, std::string_view method);

/// Checks one value of `spec`. On success returns "" and leaves the normalised value in
/// `value`; otherwise returns the reason ("must be <= 4096, got 5000", "expected an
/// integer, got 2.5", "invalid value \"astr\"; expected one of ...; did you mean
/// \"astar\"?"). Every reader of options (files, flags, sweep entries) calls this.
std::string check_option(const OptionSpec& spec, ParamValue& value);
/// The reason for a value of the wrong kind, `got` naming what was given ("string",
/// "an array of 2 elements").
std::string wrong_kind(const OptionSpec& spec, std::string_view got);
/// A value written as text (a command line): a number when the whole text is one,
/// true/false as booleans, anything else a string, so the flag and the file meet the
/// same check.
ParamValue parse_text(std::string_view text);
/// "boolean", "number" or "string": what kind of value `v` is, as a message names it.
std::string_view kind_name(const ParamValue& v);

/// The range in words: "in [1, 4096]", ">= 0", "> 0", "" for none.
std::string range_text(const OptionSpec& spec);
/// The default in words: the value, or default_text.
std::string default_words(const OptionSpec& spec, std::string_view method = {});
/// A number for a message: fixed notation for 1e-4 <= |v| < 1e6, else "2e6", "1.5e-7".
std::string format_number(double v);
/// A value for a message or listing: true, 0.05, astar.
std::string value_text(const ParamValue& v);
/// The closest of `known` to `word` (case-insensitive edit distance with swaps), or ""
/// when none is close enough to suggest.
std::string nearest_name(const std::string& word, const std::vector<std::string>& known);

}  // namespace freeway::opts
