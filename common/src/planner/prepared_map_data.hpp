#pragma once
// What PreparedMap::build computes once per map (private to hppm::common): configuration
// space, the normalised frame, the map's circle index, the strategies' per-map cache and
// the final path check's own index.
// The core's own code reaches it through PreparedMapAccess: plan() unwraps the PreparedMap
// once and hands the strategies this struct, so no strategy depends on the public façade.
// Immutable after construction except the lazily filled cache, which is thread-safe
// (std::call_once); a PreparedMap is shared by concurrent queries.

#include <memory>
#include <vector>

#include "hppm/common/map.hpp"
#include "hppm/common/prepared_map.hpp"
#include "numerics/spatial_grid.hpp"
#include "validation/disk_index.hpp"

namespace hppm::common::detail {

class RoadmapCache;  // the robust strategy's free-space grids (strategies/strategy_grid.hpp)

/// Normalised frame: u = (p - origin) / scale, with origin = the shrunk bounds' min corner
/// and scale = their longer side, so the configuration-space bounds become
/// [0, w/scale] x [0, h/scale] inside the unit square and circles stay circles.
struct PreparedMapData {
  /// Prepares `space` (toConfigSpace(map) of a valid map).
  PreparedMapData(Map map, ConfigSpace space);
  ~PreparedMapData();
  PreparedMapData(const PreparedMapData&) = delete;
  PreparedMapData& operator=(const PreparedMapData&) = delete;

  Map map;                           ///< as given
  ConfigSpace space;                 ///< grown circles, shrunk bounds (map frame)
  Vec2 origin;                       ///< normalisation origin (map frame)
  double scale = 1.0;                ///< normalisation scale (map units per normalised unit)
  std::vector<Circle> norm_circles;  ///< space.circles in the normalised frame
  Bounds norm_bounds;                ///< space.bounds in the normalised frame
  /// The strategies' clearance (map units): tuning::kStrategyClearance x the longer side of
  /// the shrunk bounds. The grid is padded by it.
  double strategy_clearance = 0.0;
  /// Over space.circles (map frame), padded by strategy_clearance: exact queries with
  /// clearance 0 (validateRequest, isFree) or strategy_clearance (strategies).
  CircleGrid grid;
  /// Over norm_circles (normalised frame, no pad): the segment test of every field built on
  /// the whole map (the direct strategy), shared instead of rebuilt per query. Null when the
  /// map has no circles.
  std::shared_ptr<const CircleGrid> norm_grid;
  /// The robust strategy's free-space grids and base resolution, built on first use.
  std::unique_ptr<RoadmapCache> roadmaps;
  /// The final path check's own index over `map` (validatePath), independent of `grid`.
  DiskIndex validation;

  /// The strategies' view: space + grid + strategy_clearance.
  CircleIndex strategyIndex() const noexcept { return {space, grid, strategy_clearance}; }

  Vec2 toNormalised(Vec2 p) const noexcept {
    return {(p.x - origin.x) / scale, (p.y - origin.y) / scale};
  }
  Vec2 toMap(Vec2 u) const noexcept { return {origin.x + u.x * scale, origin.y + u.y * scale}; }
};

/// The one way into a PreparedMap's data (PreparedMap befriends it); for common/src only.
struct PreparedMapAccess {
  static const PreparedMapData& data(const PreparedMap& map) noexcept { return *map.data_; }
};

}  // namespace hppm::common::detail
