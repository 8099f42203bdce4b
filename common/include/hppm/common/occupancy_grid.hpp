#pragma once
/// @file occupancy_grid.hpp
/// The occupancy-grid model: what every robot map is before it becomes circles
/// (docs/formats/occupancy-grids.md). Plain values; thread-safe to share once built.
///
/// Cell order is the ROS `nav_msgs/OccupancyGrid` order: row-major, row 0 is the row of the
/// smallest y (the opposite of a map_server image, whose top row is the largest y). Cell
/// (col, row) is the closed square
///   x in [origin.x + col * resolution, origin.x + (col + 1) * resolution],
///   y in [origin.y + row * resolution, origin.y + (row + 1) * resolution]
/// in the map frame (metres for robot maps; cells for MovingAI maps, resolution 1).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// The state of one grid cell.
enum class CellState : std::uint8_t {
  Free = 0,
  Occupied = 1,
  Unknown = 2,
};

/// What unknown cells are when planning. Blocked = occupied, plus unknown unless Free.
enum class UnknownPolicy : std::uint8_t {
  Obstacle = 0,  ///< the default: a robot must not drive where nobody has looked
  Free = 1,
};

/// "obstacle" | "free".
const char* unknownPolicyName(UnknownPolicy policy) noexcept;

/// The largest grid the importers and fromOccupancyValues() accept (cells). 2^26 cells is an
/// 8192 x 8192 map (410 m square at 5 cm): far beyond any shared real map, and small enough
/// that the converter's working memory (about 20 bytes per cell) stays near a gigabyte.
inline constexpr std::size_t kMaxGridCells = std::size_t{1} << 26;
/// The largest side of a grid (cells).
inline constexpr std::uint32_t kMaxGridSide = 1u << 16;

/// An occupancy grid. `cells.size() == width * height` (checked by validateGrid()).
struct OccupancyGrid {
  std::uint32_t width = 0;       ///< columns (x direction)
  std::uint32_t height = 0;      ///< rows (y direction)
  double resolution = 1.0;       ///< side of a cell, map units (metres), > 0
  Vec2 origin;                   ///< map-frame position of the lower-left corner of cell (0, 0)
  std::vector<CellState> cells;  ///< row-major, row 0 = smallest y

  std::size_t index(std::uint32_t col, std::uint32_t row) const noexcept {
    return static_cast<std::size_t>(row) * width + col;
  }
  CellState at(std::uint32_t col, std::uint32_t row) const noexcept {
    return cells[index(col, row)];
  }
  /// True when the cell is an obstacle under `policy`.
  bool blocked(std::uint32_t col, std::uint32_t row, UnknownPolicy policy) const noexcept {
    const CellState s = at(col, row);
    return s == CellState::Occupied ||
           (s == CellState::Unknown && policy == UnknownPolicy::Obstacle);
  }
  /// The closed square of cell (col, row), map frame.
  Bounds cellBounds(std::uint32_t col, std::uint32_t row) const noexcept {
    return {{origin.x + col * resolution, origin.y + row * resolution},
            {origin.x + (col + 1.0) * resolution, origin.y + (row + 1.0) * resolution}};
  }
  /// The whole grid's rectangle, map frame.
  Bounds extent() const noexcept {
    return {origin, {origin.x + width * resolution, origin.y + height * resolution}};
  }
};

/// Cell counts of a grid.
struct GridCounts {
  std::size_t free = 0;
  std::size_t occupied = 0;
  std::size_t unknown = 0;
  /// Occupied, plus unknown under UnknownPolicy::Obstacle.
  std::size_t blocked(UnknownPolicy policy) const noexcept {
    return occupied + (policy == UnknownPolicy::Obstacle ? unknown : 0);
  }
};
GridCounts countCells(const OccupancyGrid& grid) noexcept;

/// Checks a grid completely: 1 <= width, height <= kMaxGridSide, width * height <=
/// kMaxGridCells, cells.size() == width * height, every cell a CellState value, resolution
/// finite and > 0, origin finite, and the extent finite.
/// @return Ok or InvalidMap naming the field ("resolution: must be > 0 (got 0)").
Status validateGrid(const OccupancyGrid& grid);

/// Thresholds that turn `nav_msgs/OccupancyGrid` values (0..100 occupancy percent, -1
/// unknown) into cell states: value >= occupied -> Occupied, value <= free -> Free, anything
/// else in between -> Unknown. The defaults are map_server's usual 0.65 / 0.25 in percent;
/// map_server's trinary output (0, 100, -1) reads the same under any thresholds with
/// 0 <= free < occupied <= 100.
struct OccupancyThresholds {
  int occupied = 65;  ///< percent, in [1, 100]
  int free = 25;      ///< percent, in [0, occupied - 1]
};

/// Builds a grid from ROS `nav_msgs/OccupancyGrid` content: `data` row-major with row 0 the
/// smallest y (exactly the message's order; no flip), values -1 (unknown) or 0..100.
/// `origin` is the message's info.origin.position (x, y); a rotated origin must be refused by
/// the caller (the grid is axis-aligned).
/// @return the grid, or InvalidMap naming the field: "data: expected width * height = 12
/// values (got 11)", "data[17]: occupancy must be -1 or 0..100 (got -5)", thresholds out of
/// range, or anything validateGrid() refuses.
Result<OccupancyGrid> gridFromOccupancyValues(std::uint32_t width, std::uint32_t height,
                                              double resolution, Vec2 origin,
                                              std::span<const std::int8_t> data,
                                              const OccupancyThresholds& thresholds = {});

/// The inverse for publishing (e.g. the ROS `map` topic): Free -> 0, Occupied -> 100,
/// Unknown -> -1, in the grid's own (ROS) order.
std::vector<std::int8_t> occupancyValues(const OccupancyGrid& grid);

}  // namespace hppm::common
