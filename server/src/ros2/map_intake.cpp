#include "map_intake.hpp"

#include <cmath>
#include <cstdio>

#include "hppm/common/occupancy_grid.hpp"
#include "request_check.hpp"
#include "text.hpp"

namespace hppm::server::ros2face {

namespace {

using common::Status;
using common::StatusCode;

// An origin whose orientation differs from the identity by more than this (quaternion
// components) is a rotated grid.
constexpr double kIdentityTolerance = 1e-9;

Status invalidMap(const std::string& text) {
  return {StatusCode::InvalidMap, text};
}

}  // namespace

common::Result<ConvertedMap> convertOccupancyGrid(const ros2::OccupancyGrid& msg,
                                                  const Ros2Config& config) {
  if (!isMapFrame(msg.header.frame_id, config.frame_id)) {
    return invalidMap("header.frame_id is \"" + msg.header.frame_id + "\"; hppmd takes maps in \"" +
                      config.frame_id + "\" only (ros2.frame_id)");
  }
  const auto& info = msg.info;
  const std::uint64_t cells = static_cast<std::uint64_t>(info.width) * info.height;
  if (cells > config.max_cells) {
    return Status{StatusCode::RequestTooLarge,
                  "info.width x info.height = " + std::to_string(info.width) + " x " +
                      std::to_string(info.height) + " cells exceeds ros2.max_cells (" +
                      std::to_string(config.max_cells) + ")"};
  }
  const auto& o = info.origin;
  for (double v : {o.position.x, o.position.y, o.position.z, o.orientation.x, o.orientation.y,
                   o.orientation.z, o.orientation.w}) {
    if (!std::isfinite(v)) return invalidMap("info.origin: every number must be finite");
  }
  // q and -q are the same rotation.
  const double sign = o.orientation.w < 0.0 ? -1.0 : 1.0;
  if (std::abs(o.orientation.x) > kIdentityTolerance ||
      std::abs(o.orientation.y) > kIdentityTolerance ||
      std::abs(o.orientation.z) > kIdentityTolerance ||
      std::abs(sign * o.orientation.w - 1.0) > kIdentityTolerance) {
    return invalidMap("info.origin.orientation (" + numberText(o.orientation.x) + ", " +
                      numberText(o.orientation.y) + ", " + numberText(o.orientation.z) + ", " +
                      numberText(o.orientation.w) +
                      ") is not the identity: rotated grids are not supported");
  }
  if (!std::isfinite(info.resolution) || !(info.resolution > 0.0F)) {
    return invalidMap("info.resolution: must be a finite number > 0 (got " +
                      numberText(info.resolution, 6) + ")");
  }
  common::OccupancyThresholds thresholds;
  thresholds.occupied = static_cast<int>(config.occupied_threshold);
  thresholds.free = static_cast<int>(config.free_threshold);
  auto grid =
      common::gridFromOccupancyValues(info.width, info.height, static_cast<double>(info.resolution),
                                      {o.position.x, o.position.y}, msg.data, thresholds);
  if (!grid) return grid.status();

  common::GridMapOptions options;
  options.unknown =
      config.unknown == "free" ? common::UnknownPolicy::Free : common::UnknownPolicy::Obstacle;
  options.tolerance = config.cover_tolerance_m;
  options.robot_radius = config.robot_radius_m;
  options.name = config.map_id;
  auto map = common::GridMap::build(std::move(grid).value(), options);
  if (!map) return map.status();

  ConvertedMap out;
  out.grid = std::move(map).value();
  out.stats = out.grid->coverStats();
  return out;
}

}  // namespace hppm::server::ros2face
