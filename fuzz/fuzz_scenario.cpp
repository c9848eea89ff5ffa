// Scenario loader: any bytes as a scenario file. The loader either throws InputError or
// returns a scenario whose polygons are normalised and decomposed correctly.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "freeway/scenarios/load.hpp"
#include "fuzz_checks.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace freeway;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string& dir = fuzz::scratch_dir();
  try {
    if (fuzz::names_outside_files(scenarios::parse_json(text, "fuzz.json"))) return -1;
  } catch (const scenarios::InputError&) {
  }
  try {
    const Scenario s = scenarios::parse_scenario(text, "fuzz.json", dir);
    fuzz::check_scenario(s);
  } catch (const scenarios::InputError& e) {
    if (e.issues().empty()) fuzz::fail("InputError without issues");
  }
  return 0;
}
