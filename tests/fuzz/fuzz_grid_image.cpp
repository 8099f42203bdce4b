// libFuzzer harness: the map_server image decoders, PGM (P2/P5, our strict reader) and PNG
// (libpng through our wrapper). Byte 0 picks the decoder and the pixel rule (mode, negate);
// the rest is the image file. Any input gives a grid or InvalidMap/RequestTooLarge with a
// message naming the file; an accepted grid has exactly width * height cells.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "grid/map_image.hpp"

namespace {

// PNG is decoded from a file (as map_server reads it): one scratch file per process.
const std::string& scratchPng() {
  static const std::string path = "/tmp/hppm-fuzz-" + std::to_string(::getpid()) + ".png";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hppm::common;
  if (size == 0) return 0;
  detail::PixelRule rule;
  rule.mode = static_cast<MapServerMode>((data[0] >> 1) % 3);
  rule.negate = (data[0] & 8) != 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  Result<OccupancyGrid> grid = Status{StatusCode::Internal, "unset"};
  std::string file;
  if ((data[0] & 1) == 0) {
    file = "fuzz.pgm";
    grid = detail::decodePgm(bytes, file, rule);
  } else {
    file = scratchPng();
    std::FILE* f = std::fopen(file.c_str(), "wb");
    FUZZ_CHECK(f != nullptr);
    FUZZ_CHECK(std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size());
    std::fclose(f);
    grid = detail::decodePng(file, rule);
  }
  if (!grid) {
    FUZZ_CHECK(grid.status().message().find(file) != std::string::npos);
    return 0;
  }
  const OccupancyGrid& g = grid.value();
  FUZZ_CHECK(g.cells.size() == static_cast<std::size_t>(g.width) * g.height);
  return 0;
}
