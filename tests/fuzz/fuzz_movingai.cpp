// libFuzzer harness: the MovingAI .map parser (common::parseMovingAiMap). Any input gives a
// grid or InvalidMap naming the file; an accepted grid has width * height cells.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "hppm/common/grid_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hppm::common;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Result<OccupancyGrid> grid = parseMovingAiMap(text, "fuzz.map");
  if (!grid) {
    FUZZ_CHECK(grid.status().message().rfind("fuzz.map", 0) == 0);
    return 0;
  }
  const OccupancyGrid& g = grid.value();
  FUZZ_CHECK(g.width > 0 && g.height > 0);
  FUZZ_CHECK(g.cells.size() == static_cast<std::size_t>(g.width) * g.height);
  return 0;
}
