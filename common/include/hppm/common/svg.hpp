#pragma once
/// @file svg.hpp
/// SVG pictures of a map and what the planner did on it: optionally the occupancy grid it came
/// from (underneath, as an embedded PNG), bounds (walls), circles (and the
/// circles grown by the robot radius, lightly), start and goal of each query, each planned
/// path in its own colour, and the failed partial tracks (PlanResult::failed_tracks) dashed
/// and marked with a cross at their end. Pure text output; thread-safe.

#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// One query to draw. `result` may be null (draw only start and goal).
struct SvgQuery {
  Vec2 start;
  Vec2 goal;
  const PlanResult* result = nullptr;
};

/// Drawing options.
struct SvgOptions {
  /// Size of the longer side of the drawing area, pixels (the picture keeps the map's
  /// aspect ratio; y points up as in the map frame).
  double size_px = 900.0;
  /// Caption drawn at the top (e.g. the map name and the strategy); empty = map name.
  std::string title;
  /// Draw failed partial tracks.
  bool show_failed_tracks = true;
  /// An occupancy grid drawn underneath everything (e.g. the grid the map was converted
  /// from): free white, occupied black, unknown grey (lighter when `grid_unknown` is Free);
  /// the circles are then drawn translucent so the grid shows through. Null = none.
  const OccupancyGrid* grid = nullptr;
  UnknownPolicy grid_unknown = UnknownPolicy::Obstacle;
};

/// Renders the map and the queries as a standalone SVG document (UTF-8 text).
std::string renderSvg(const Map& map, const std::vector<SvgQuery>& queries,
                      const SvgOptions& options = {});

/// Writes text to a file (replacing it). @return Ok, or InvalidRequest naming the path.
Status writeTextFile(const std::string& path, const std::string& text);

}  // namespace hppm::common
