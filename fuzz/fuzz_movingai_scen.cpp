// MovingAI `.scen` reader: any bytes as a query list. On success every query names
// cells inside its map and a finite, non-negative optimum.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace freeway;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    for (const scenarios::MovingAIQuery& q : scenarios::parse_movingai_scen(text, "fuzz.scen")) {
      if (q.map_width < 1 || q.map_height < 1) fuzz::fail("a query on an empty map");
      if (q.sx < 0 || q.sy < 0 || q.sx >= q.map_width || q.sy >= q.map_height) fuzz::fail("start cell outside the map");
      if (q.gx < 0 || q.gy < 0 || q.gx >= q.map_width || q.gy >= q.map_height) fuzz::fail("goal cell outside the map");
      if (!std::isfinite(q.optimal_length) || q.optimal_length < 0) fuzz::fail("bad optimal length accepted");
      if (!(q.optimal_tolerance >= 0) || !std::isfinite(q.optimal_tolerance)) fuzz::fail("bad optimum tolerance");
      if (q.line < 2) fuzz::fail("a query on the version line");
    }
  } catch (const scenarios::InputError& e) {
    if (e.issues().empty()) fuzz::fail("InputError without issues");
  }
  return 0;
}
