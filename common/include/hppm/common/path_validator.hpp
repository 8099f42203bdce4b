#pragma once
/// @file path_validator.hpp
/// The final check of every path (map-v1.md "valid path"): plan() runs it on every Ok path
/// before returning it. Independent of the planner: it grows the map's circles by the robot
/// radius itself, indexes them in its own grid and tests every vertex and segment with its
/// own disk test; it shares no code with the tracker, the field, the strategies or their
/// circle index, only the plain value types (Vec2, Circle, Bounds, Polyline, Map) and Status.
/// Tests are closed-disk tests in double precision: a segment counts as free only when it
/// stays farther than r + robot_radius from every centre, up to the rounding of a few
/// products (~1e-16 of the map's size). The paper and robust strategies' own checks add
/// tuning::kStrategyClearance (1e-9 of the map's size) to every radius, far above that; a
/// direct-strategy curve is checked by its field without clearance (normalised frame), so
/// a chord grazing a circle to within rounding can fail here: plan() then answers
/// InvalidPath instead of returning it.

#include <cstddef>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

class PreparedMap;

/// Ok when `path` has >= 2 vertices, all finite, path.front() == start and path.back() ==
/// goal exactly, every vertex inside the bounds shrunk by the robot radius and every segment
/// strictly outside every circle grown by it. Otherwise InvalidPath; the message names the
/// first failing vertex or segment and the lowest-numbered circle it meets, e.g.
/// "segment 12 (vertex 12 -> 13) intersects circle 17".
Status validatePath(const PreparedMap& map, const Polyline& path, Vec2 start, Vec2 goal);

/// The same check against `space` as given (bounds and circles taken as already shrunk and
/// grown), by brute force, O(segments x circles): for tests and tools.
Status validatePath(const ConfigSpace& space, const Polyline& path, Vec2 start, Vec2 goal);

}  // namespace hppm::common
