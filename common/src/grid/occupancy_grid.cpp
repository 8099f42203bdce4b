// The occupancy-grid model: validation, counts and the ROS message value mapping.
#include "hppm/common/occupancy_grid.hpp"

#include <cmath>
#include <string>

#include "core/number_text.hpp"

namespace hppm::common {

using detail::numberText;

const char* unknownPolicyName(UnknownPolicy policy) noexcept {
  return policy == UnknownPolicy::Free ? "free" : "obstacle";
}

GridCounts countCells(const OccupancyGrid& grid) noexcept {
  GridCounts c;
  for (CellState s : grid.cells) {
    switch (s) {
      case CellState::Free:
        ++c.free;
        break;
      case CellState::Occupied:
        ++c.occupied;
        break;
      default:
        ++c.unknown;
        break;
    }
  }
  return c;
}

Status validateGrid(const OccupancyGrid& grid) {
  auto bad = [](const std::string& field, const std::string& what) {
    return Status{StatusCode::InvalidMap, field + ": " + what};
  };
  if (grid.width < 1 || grid.width > kMaxGridSide) {
    return bad("width", "must be in 1.." + std::to_string(kMaxGridSide) + " (got " +
                            std::to_string(grid.width) + ")");
  }
  if (grid.height < 1 || grid.height > kMaxGridSide) {
    return bad("height", "must be in 1.." + std::to_string(kMaxGridSide) + " (got " +
                             std::to_string(grid.height) + ")");
  }
  const std::size_t n = static_cast<std::size_t>(grid.width) * grid.height;
  if (n > kMaxGridCells) {
    return bad("cells", "at most " + std::to_string(kMaxGridCells) + " cells allowed (got " +
                            std::to_string(grid.width) + " x " + std::to_string(grid.height) + ")");
  }
  if (grid.cells.size() != n) {
    return bad("cells", "expected width * height = " + std::to_string(n) + " cells (got " +
                            std::to_string(grid.cells.size()) + ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<std::uint8_t>(grid.cells[i]) > static_cast<std::uint8_t>(CellState::Unknown)) {
      return bad(
          "cells[" + std::to_string(i) + "]",
          "not a cell state (got " + std::to_string(static_cast<unsigned>(grid.cells[i])) + ")");
    }
  }
  if (!std::isfinite(grid.resolution) || grid.resolution <= 0.0) {
    return bad("resolution", "must be finite and > 0 (got " + numberText(grid.resolution) + ")");
  }
  if (!std::isfinite(grid.origin.x) || !std::isfinite(grid.origin.y)) {
    return bad("origin", "must be finite (got [" + numberText(grid.origin.x) + ", " +
                             numberText(grid.origin.y) + "])");
  }
  const Bounds e = grid.extent();
  if (!std::isfinite(e.max.x) || !std::isfinite(e.max.y) || !(e.max.x > e.min.x) ||
      !(e.max.y > e.min.y)) {
    return bad("resolution", "the grid's extent is not representable (origin + size * " +
                                 numberText(grid.resolution) + ")");
  }
  return Status::ok();
}

Result<OccupancyGrid> gridFromOccupancyValues(std::uint32_t width, std::uint32_t height,
                                              double resolution, Vec2 origin,
                                              std::span<const std::int8_t> data,
                                              const OccupancyThresholds& thresholds) {
  if (thresholds.occupied < 1 || thresholds.occupied > 100) {
    return Status{StatusCode::InvalidMap, "thresholds.occupied: must be in 1..100 (got " +
                                              std::to_string(thresholds.occupied) + ")"};
  }
  if (thresholds.free < 0 || thresholds.free >= thresholds.occupied) {
    return Status{StatusCode::InvalidMap, "thresholds.free: must be in 0.." +
                                              std::to_string(thresholds.occupied - 1) + " (got " +
                                              std::to_string(thresholds.free) + ")"};
  }
  OccupancyGrid grid;
  grid.width = width;
  grid.height = height;
  grid.resolution = resolution;
  grid.origin = origin;
  // Check the size before allocating anything for it.
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (width >= 1 && height >= 1 && width <= kMaxGridSide && height <= kMaxGridSide &&
      n <= kMaxGridCells && data.size() != n) {
    return Status{StatusCode::InvalidMap, "data: expected width * height = " + std::to_string(n) +
                                              " values (got " + std::to_string(data.size()) + ")"};
  }
  if (width >= 1 && height >= 1 && width <= kMaxGridSide && height <= kMaxGridSide &&
      n <= kMaxGridCells) {
    grid.cells.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int v = data[i];
      if (v < -1 || v > 100) {
        return Status{StatusCode::InvalidMap, "data[" + std::to_string(i) +
                                                  "]: occupancy must be -1 or 0..100 (got " +
                                                  std::to_string(v) + ")"};
      }
      grid.cells[i] = v == -1                    ? CellState::Unknown
                      : v >= thresholds.occupied ? CellState::Occupied
                      : v <= thresholds.free     ? CellState::Free
                                                 : CellState::Unknown;
    }
  }
  if (Status s = validateGrid(grid); !s) return s;
  return grid;
}

std::vector<std::int8_t> occupancyValues(const OccupancyGrid& grid) {
  std::vector<std::int8_t> out(grid.cells.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = grid.cells[i] == CellState::Free ? 0 : grid.cells[i] == CellState::Occupied ? 100 : -1;
  }
  return out;
}

}  // namespace hppm::common
