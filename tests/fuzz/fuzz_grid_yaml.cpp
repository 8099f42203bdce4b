// libFuzzer harness: the map_server YAML parser (common::parseMapServerYaml, yaml-cpp
// underneath). Any input gives the content or InvalidMap with a message naming the file;
// accepted content satisfies the documented ranges.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "hppm/common/grid_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hppm::common;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Result<MapServerYaml> yaml = parseMapServerYaml(text, "fuzz.yaml");
  if (!yaml) {
    FUZZ_CHECK(yaml.status().message().rfind("fuzz.yaml", 0) == 0);
    return 0;
  }
  const MapServerYaml& y = yaml.value();
  FUZZ_CHECK(std::isfinite(y.resolution) && y.resolution > 0);
  FUZZ_CHECK(y.free_thresh >= 0 && y.free_thresh <= y.occupied_thresh);
  return 0;
}
