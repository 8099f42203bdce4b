#pragma once
/// @file map_image.hpp
/// Private: map_server image decoding. The decoders hand each pixel to a PixelRule, which
/// turns it into a cell state, and write the grid directly in ROS order (row 0 = the image's
/// bottom row), so no full-size intermediate image is held.

#include <cstdint>
#include <string>
#include <string_view>

#include "hppm/common/grid_import.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common::detail {

/// map_server's pixel rule (issue 8): v = mean of the colour channels.
struct PixelRule {
  MapServerMode mode = MapServerMode::Trinary;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.25;

  /// `sum` is the sum of `channels` colour samples, each in [0, maxval].
  CellState classify(std::uint64_t sum, std::uint32_t channels, std::uint32_t maxval,
                     bool transparent) const noexcept;
};

/// Decodes a PGM (P2 or P5) held in `bytes`. `file` names it in errors.
Result<OccupancyGrid> decodePgm(std::string_view bytes, const std::string& file,
                                const PixelRule& rule);

/// Decodes a PNG file through libpng.
Result<OccupancyGrid> decodePng(const std::string& file, const PixelRule& rule);

/// Reads a whole file (at most `max_bytes`). @return InvalidRequest naming the file when it
/// cannot be read, RequestTooLarge when it is bigger than max_bytes.
Result<std::string> readWholeFile(const std::string& file, std::size_t max_bytes);

}  // namespace hppm::common::detail
