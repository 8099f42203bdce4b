#pragma once
// What PreparedMap precomputes (private): configuration space, the normalised frame and a
// spatial index. Strategies read it through PreparedMap::data().

#include <vector>

#include "hppm/common/map.hpp"
#include "spatial_grid.hpp"

namespace hppm::common::detail {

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
  CircleGrid grid;                   ///< over space.circles (map frame), exact queries

  explicit PreparedMapData(std::vector<Circle> grown) : grid(grown) {}

  Vec2 toNormalised(Vec2 p) const noexcept {
    return {(p.x - origin.x) / scale, (p.y - origin.y) / scale};
  }
  Vec2 toMap(Vec2 u) const noexcept { return {origin.x + u.x * scale, origin.y + u.y * scale}; }
};

}  // namespace hppm::common::detail
