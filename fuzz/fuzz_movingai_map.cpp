// MovingAI `.map` reader: any bytes as a map file. On success the blocked cells, merged
// into rectangles, cover exactly the blocked cells without overlapping.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "freeway/scenarios/load.hpp"
#include "freeway/scenarios/movingai.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace freeway;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const scenarios::GridMap map = scenarios::parse_movingai_map(text, "fuzz.map");
    if (map.width < 1 || map.height < 1 ||
        map.passable.size() != static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height))
      fuzz::fail("map size does not match its header");
    const std::vector<Polygon> rects = scenarios::blocked_cells_as_polygons(map, 1.0);
    // Mark every cell each rectangle covers: each blocked cell exactly once, no passable one.
    std::vector<std::uint8_t> covered(map.passable.size(), 0);
    for (const Polygon& r : rects) {
      if (r.size() != 4 || !(signed_area(r) > 0)) fuzz::fail("a blocked-cell rectangle that is not counter-clockwise");
      const Box b = bounding_box(r);
      for (int y = static_cast<int>(b.min.y); y < static_cast<int>(b.max.y); ++y) {
        for (int x = static_cast<int>(b.min.x); x < static_cast<int>(b.max.x); ++x) {
          if (x < 0 || y < 0 || x >= map.width || y >= map.height) fuzz::fail("a rectangle outside the map");
          std::uint8_t& c =
              covered[static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width) + static_cast<std::size_t>(x)];
          if (c != 0) fuzz::fail("two blocked-cell rectangles overlap");
          if (map.is_passable(x, y)) fuzz::fail("a rectangle covers a passable cell");
          c = 1;
        }
      }
    }
    for (std::size_t i = 0; i < covered.size(); ++i) {
      if (map.passable[i] == 0 && covered[i] == 0) fuzz::fail("a blocked cell left uncovered");
    }
  } catch (const scenarios::InputError& e) {
    if (e.issues().empty()) fuzz::fail("InputError without issues");
  }
  return 0;
}
