#pragma once
/// @file map.hpp
/// The map model of map-v1.md and its configuration space (circles grown and bounds shrunk
/// by the robot radius). Plain values; thread-safe to share once built.

#include <cstddef>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// A map as map-v1.md defines it (workspace: circles not yet grown).
struct Map {
  std::string name;
  Bounds bounds;
  double robot_radius = 0.0;  ///< robot disk radius, >= 0, map units
  std::vector<Circle> circles;
};

/// One start/goal pair of a query file.
struct Query {
  Vec2 start;
  Vec2 goal;
};

/// A query file (map-v1.md "Query file").
struct QuerySet {
  std::string map;  ///< name of the map the queries are for
  std::vector<Query> queries;
};

/// Validates a map completely (map-v1.md rules): finite numbers, r > 0, min < max on both
/// axes, robot_radius >= 0 and the shrunk bounds non-empty. The message names the field and
/// index, e.g. "circles[17].r: must be > 0 (got -0.1)".
/// @return Ok or InvalidMap.
Status validateMap(const Map& map);

/// The configuration space of a map: every circle grown by robot_radius, the bounds shrunk
/// by it. All planning and validation happens here.
struct ConfigSpace {
  Bounds bounds;                ///< shrunk bounds
  std::vector<Circle> circles;  ///< grown circles
};

/// Builds the configuration space. Precondition: validateMap(map) is Ok.
ConfigSpace toConfigSpace(const Map& map);

/// True when p is free (map-v1.md): inside the shrunk bounds and strictly outside every grown
/// circle. O(number of circles); use a spatial index (PreparedMap) on hot paths.
bool isFree(const ConfigSpace& space, Vec2 p);

}  // namespace hppm::common
