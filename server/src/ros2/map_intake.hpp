#pragma once
// Private: a nav_msgs/OccupancyGrid received on the map topic, checked and converted into an
// hppm grid map (common::GridMap: the grid -> circles cover, the exact grid-side checker that
// judges every path planned on it, planning with common::planOnGrid). Pure (no DDS, no
// logging).

#include <memory>

#include "hppm/common/grid_cover.hpp"
#include "hppm/common/grid_map.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/status.hpp"
#include "hppm/ros2/messages.hpp"
#include "hppm/server/ros2_config.hpp"

namespace hppm::server::ros2face {

/// A converted map.
struct ConvertedMap {
  /// name = config.map_id, bounds = the grid's extent, circles, robot radius; the grid for
  /// planning and the path check.
  std::shared_ptr<const common::GridMap> grid;
  common::GridCoverStats stats;
};

/// Checks and converts one OccupancyGrid:
/// - header.frame_id the map frame (request_check.hpp isMapFrame), else InvalidMap;
/// - width * height at most config.max_cells, else RequestTooLarge;
/// - info.origin a pure translation (orientation the identity to 1e-9, the grid axis-aligned
///   with the frame; a rotated grid is not supported), origin and resolution finite,
///   resolution > 0, data.size() == width * height, values -1 or 0..100, else InvalidMap
///   naming the field;
/// - cells: >= occupied_threshold occupied, <= free_threshold free, the rest and -1 unknown
///   (config.unknown says what unknown is); row 0 is the smallest y, no flip;
/// - cover: common::GridMap::build (coverGrid) with config.cover_tolerance_m and
///   config.robot_radius_m.
/// @return the map, or the refusal (also InvalidOption from the cover for a tolerance below
/// its minimum).
common::Result<ConvertedMap> convertOccupancyGrid(const ros2::OccupancyGrid& msg,
                                                  const Ros2Config& config);

}  // namespace hppm::server::ros2face
