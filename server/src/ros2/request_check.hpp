#pragma once
// Private: a ROS 2 plan request (GetPlan, or an RViz goal) checked against the held map and
// turned into hppm's 2-D start and goal. Pure; the server's admission then validates the
// result like any hppm request (start/goal free, options), so nothing here is the only check.

#include <string>

#include "hppm/common/geometry.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/status.hpp"
#include "hppm/ros2/messages.hpp"

namespace hppm::server::ros2face {

/// A request ready for admission.
struct RosPlanQuery {
  common::Vec2 start;
  common::Vec2 goal;                  ///< after the tolerance search
  common::Vec2 requested_goal;        ///< as asked
  ros2::Quaternion goal_orientation;  ///< the requested one, normalised
  bool goal_moved = false;            ///< goal != requested_goal (tolerance applied)
};

/// True when a header's frame_id names the map frame: equal to `map_frame`, also with one
/// leading '/' (tf2 ignores it), or empty (callers that leave the header default mean the
/// planner's frame; the README says so).
bool isMapFrame(const std::string& frame_id, const std::string& map_frame);

/// Checks a start/goal pair:
/// - both frames are the map frame (isMapFrame), else InvalidRequest ("goal.header.frame_id
///   is \"odom\"; hppmd plans in the \"map\" frame only (no tf)");
/// - every number finite and the tolerance >= 0, else InvalidRequest naming the field;
/// - the goal orientation a rotation (unitOrientation), else InvalidRequest;
/// - start and goal inside the map's rectangle, else StartNotFree / GoalNotFree ("... is
///   outside the map [x0, x1] x [y0, y1]");
/// - a goal that is not free is moved to nearestFreeWithin(tolerance, goal_clearance), else
///   GoalNotFree ("goal (x, y) is not free ... and no free point lies within the tolerance
///   of t m").
/// A start that is not free is left to admission (StartNotFree names the obstacle).
common::Result<RosPlanQuery> checkPlanRequest(const ros2::PoseStamped& start,
                                              const ros2::PoseStamped& goal, double tolerance,
                                              const common::PreparedMap& map,
                                              const std::string& map_frame,
                                              double goal_clearance = 0.0);

}  // namespace hppm::server::ros2face
