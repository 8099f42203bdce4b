#pragma once
/// @file grid_png.hpp
/// Private: an occupancy grid as an 8-bit grey PNG (libpng), top row = largest y, for the SVG
/// grid layer. Free 255, unknown 200 (232 when unknown cells are free), occupied 40.

#include <string>

#include "hppm/common/occupancy_grid.hpp"

namespace hppm::common::detail {

/// The PNG file's bytes; empty when libpng fails (out of memory).
std::string encodeGridPng(const OccupancyGrid& grid, UnknownPolicy policy);

/// RFC 4648 base64 of `bytes`.
std::string base64(const std::string& bytes);

}  // namespace hppm::common::detail
