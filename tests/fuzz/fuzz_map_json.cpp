// libFuzzer harness: the map JSON parser (hppm-map/1, common::parseMap). Any input must give
// a map or a Status, never a crash, an exception, a hang or unbounded memory; an accepted map
// is valid (validateMap) and round-trips exactly through serializeMap.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "fuzz_check.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/map_io.hpp"

namespace {

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hppm::common;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Result<Map> map = parseMap(text);
  if (!map) {
    FUZZ_CHECK(!map.status().message().empty());
    return 0;
  }
  FUZZ_CHECK(validateMap(map.value()).isOk());
  Result<Map> again = parseMap(serializeMap(map.value()));
  FUZZ_CHECK(again.isOk());
  const Map& a = map.value();
  const Map& b = again.value();
  FUZZ_CHECK(a.name == b.name);
  FUZZ_CHECK(a.circles.size() == b.circles.size());
  FUZZ_CHECK(sameBits(a.robot_radius, b.robot_radius));
  FUZZ_CHECK(sameBits(a.bounds.min.x, b.bounds.min.x) && sameBits(a.bounds.max.y, b.bounds.max.y));
  for (std::size_t i = 0; i < a.circles.size(); ++i) {
    FUZZ_CHECK(sameBits(a.circles[i].x, b.circles[i].x));
    FUZZ_CHECK(sameBits(a.circles[i].y, b.circles[i].y));
    FUZZ_CHECK(sameBits(a.circles[i].r, b.circles[i].r));
  }
  return 0;
}
