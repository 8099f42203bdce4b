#pragma once
/// @file path_validator.hpp
/// Independent check that a path is valid as map-v1.md defines it. Shares no code with the
/// tracker: exact segment-disk distances against every grown circle, bounds, endpoints.

#include <cstddef>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

class PreparedMap;

/// Ok when `path` has >= 2 vertices, all finite, path.front() == start and path.back() ==
/// goal exactly, every vertex inside the (shrunk) bounds and every segment strictly outside
/// every grown circle. Otherwise InvalidPath; the message names the segment (or vertex)
/// index and the circle index, e.g. "segment 12 (vertex 12 -> 13) intersects circle 17".
Status validatePath(const PreparedMap& map, const Polyline& path, Vec2 start, Vec2 goal);

/// The same check on a bare configuration space, O(segments x circles) (for tests/tools).
Status validatePath(const ConfigSpace& space, const Polyline& path, Vec2 start, Vec2 goal);

/// Squared distance from point c to the closed segment [a, b].
double segmentPointDistanceSquared(Vec2 a, Vec2 b, Vec2 c) noexcept;

}  // namespace hppm::common
