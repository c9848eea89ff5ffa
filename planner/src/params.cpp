// Planner parameters as the option table (core/options.hpp) declares them: what every
// planner module's `*_planner_info()` calls, so it lives in the base every module links.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "freeway/core/options.hpp"
#include "freeway/planner/planner.hpp"

namespace freeway::planner {

std::vector<ParamSpec> declared_params(const std::string& method, const std::vector<std::string>& names) {
  using K = ParamSpec::Kind;
  std::vector<ParamSpec> out;
  for (const std::string& name : names) {
    const opts::OptionSpec* o = opts::find_option(opts::Block::planner, name);
    if (o == nullptr || !opts::takes(*o, method)) {
      throw std::logic_error("planner " + method + " names option " + name + " the option table does not give it");
    }
    ParamSpec p;
    p.name = o->name;
    switch (o->kind) {
      case opts::Kind::number:
        p.kind = K::number;
        break;
      case opts::Kind::integer:
        p.kind = K::integer;
        break;
      case opts::Kind::boolean:
        p.kind = K::boolean;
        break;
      case opts::Kind::choice:
      case opts::Kind::string:
        p.kind = K::choice;
        break;
    }
    p.default_value = opts::default_for(*o, method).value_or(ParamValue{0.0});
    p.help = o->doc;
    p.choices = o->choices;
    if (o->min) p.min = o->min->value;
    if (o->max) p.max = o->max->value;
    p.option = o;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace freeway::planner
