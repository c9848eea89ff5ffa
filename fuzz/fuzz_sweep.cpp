// Sweep-file loader: any bytes as a sweep file, in a scratch folder holding a scenario
// (`s.json`) and a MovingAI map (`tiny.map`) that the input may name. Generator entries
// are kept small (see below) so every input runs in milliseconds.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/sweep.hpp"
#include "fuzz_checks.hpp"
#include "fuzz_support.hpp"

namespace {

/// True when the generator entries ask for more than a handful of small worlds: counts
/// above 2, more than 4 combinations, or sizes above 40 (a 1e4 m maze is valid but slow).
bool too_much_generation(const nlohmann::json& doc) {
  if (!doc.is_object()) return false;
  const auto g = doc.find("generators");
  if (g == doc.end() || !g->is_array()) return false;
  for (const auto& e : *g) {
    if (!e.is_object()) continue;
    if (auto c = e.find("count"); c != e.end() && c->is_number() && c->get<double>() > 2) return true;
    const auto p = e.find("params");
    if (p == e.end() || !p->is_object()) continue;
    std::size_t combos = 1;
    for (const auto& [key, value] : p->items()) {
      if (value.is_array()) combos *= std::max<std::size_t>(1, value.size());
      for (const auto& v : value.is_array() ? value : nlohmann::json::array({value})) {
        if (v.is_number() && std::abs(v.get<double>()) > 40) return true;
      }
    }
    if (combos > 4) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace freeway;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string& dir = fuzz::scratch_dir();
  try {
    const nlohmann::json doc = scenarios::parse_json(text, "fuzz.json");
    if (fuzz::names_outside_files(doc) || too_much_generation(doc)) return -1;
  } catch (const scenarios::InputError&) {
  }
  try {
    const scenarios::SweepSpec spec = scenarios::parse_sweep(text, "fuzz.json", dir);
    for (const scenarios::SweepScenario& sc : spec.scenarios) fuzz::check_scenario(sc.scenario);
    if (spec.planners.empty()) fuzz::fail("a sweep without planners accepted");
    if (spec.seeds.empty() || spec.repeats < 1) fuzz::fail("a sweep without seeds or repeats accepted");
  } catch (const scenarios::InputError& e) {
    if (e.issues().empty()) fuzz::fail("InputError without issues");
  }
  return 0;
}
