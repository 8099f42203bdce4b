#pragma once
// Private: nav_msgs/srv/GetPlan's `tolerance` ("If the goal is obstructed, how many meters
// the planner can relax the constraint in x and y before failing").

#include <optional>

#include "hppm/common/geometry.hpp"
#include "hppm/common/planner.hpp"

namespace hppm::server::ros2face {

/// The free point nearest (Euclidean) to `goal` among the points p with |p.x - goal.x| <=
/// tolerance and |p.y - goal.y| <= tolerance (a square window, as "in x and y" says and as
/// Nav2's NavFn searches it) that keep `clearance` (map units, >= 0) from every obstacle:
/// farther than r + clearance from every grown circle and inside the bounds shrunk by
/// clearance (free = PreparedMap::isFree: configuration space). A moved goal needs some: a
/// point on an obstacle's rim is free, but nothing can plan to it robustly, and a robot
/// would not stop there; the ROS face passes half a grid cell, what NavFn's cell centres
/// keep. `goal` itself, unmoved, when it is free.
///
/// Exact up to a nudge: the nearest point of the closed region lies on its boundary, which
/// is made of circle arcs (radius r + clearance) and the edges of (window intersected with
/// the shrunk bounds); the candidates are the radial projections onto the circles, the
/// projections onto the edges, the corners, and every circle-edge and circle-circle
/// intersection. Each candidate is moved off the circles it touches by 1e-9 of their radius
/// (free means strictly outside), and the nearest candidate that is then free and in the
/// window wins (ties: the first). O(k^2) in the k circles meeting the window, pruned by
/// distance.
/// @return the point, or nullopt when no such point lies in the window (or tolerance is not
/// a finite number >= 0).
std::optional<common::Vec2> nearestFreeWithin(const common::PreparedMap& map, common::Vec2 goal,
                                              double tolerance, double clearance = 0.0);

}  // namespace hppm::server::ros2face
