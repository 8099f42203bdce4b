#pragma once
// What PreparedMap precomputes (private): configuration space, the normalised frame, the
// map's one spatial index and the strategies' per-map caches. Strategies read it through
// PreparedMap::data(). Immutable after PreparedMap::build except the lazily filled caches,
// which are thread-safe (std::call_once); a PreparedMap is shared by concurrent queries.

#include <memory>
#include <vector>

#include "hppm/common/map.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common::detail {

/// Lazily built free-space grids per resolution (strategy_grid.cpp).
struct FreeSpaceGridCache;
std::shared_ptr<FreeSpaceGridCache> makeFreeSpaceGridCache();

/// Normalised frame: u = (p - origin) / scale, with origin = the shrunk bounds' min corner
/// and scale = their longer side, so the configuration-space bounds become
/// [0, w/scale] x [0, h/scale] inside the unit square and circles stay circles.
struct PreparedMapData {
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
  /// clearance 0 (validator, isFree) or strategy_clearance (strategies).
  CircleGrid grid;
  /// Over norm_circles (normalised frame, no pad): the segment test of every field built on
  /// the whole map (the direct strategy, whole-map legs), shared instead of rebuilt per query.
  std::shared_ptr<const CircleGrid> norm_grid;
  /// Free-space grids of the robust strategy, built on first use per resolution.
  std::shared_ptr<FreeSpaceGridCache> free_space_grids;

  PreparedMapData(const std::vector<Circle>& grown, double clearance)
      : strategy_clearance(clearance), grid(grown, clearance) {}

  /// The strategies' view: space + grid + strategy_clearance.
  CircleIndex strategyIndex() const noexcept { return {space, grid, strategy_clearance}; }

  Vec2 toNormalised(Vec2 p) const noexcept {
    return {(p.x - origin.x) / scale, (p.y - origin.y) / scale};
  }
  Vec2 toMap(Vec2 u) const noexcept { return {origin.x + u.x * scale, origin.y + u.y * scale}; }
};

}  // namespace hppm::common::detail
