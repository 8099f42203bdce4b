#pragma once
// Private: poses and paths between hppm's 2-D planar world and ROS 2 messages. Pure.
//
// Symbols: yaw psi [rad] is the rotation about z (REP 103: counter-clockwise from +x); the
// unit quaternion of a pure yaw is q = (0, 0, sin(psi/2), cos(psi/2)).

#include <cstddef>
#include <string>

#include "hppm/common/geometry.hpp"
#include "hppm/common/status.hpp"
#include "hppm/ros2/messages.hpp"

namespace hppm::server::ros2face {

/// The quaternion of a rotation by `yaw` [rad] about z.
ros2::Quaternion yawToQuaternion(double yaw) noexcept;

/// The yaw of a (unit) quaternion, atan2(2(wz + xy), 1 - 2(y^2 + z^2)) [rad].
double quaternionYaw(const ros2::Quaternion& q) noexcept;

/// Checks an orientation and normalises it: every component finite and the norm > 1e-9.
/// @return the unit quaternion, or InvalidRequest naming `field` ("goal.pose.orientation: the
/// zero quaternion is not a rotation").
common::Result<ros2::Quaternion> unitOrientation(const ros2::Quaternion& q,
                                                 const std::string& field);

/// Current system time as ROS time (what rclcpp's default clock stamps).
ros2::Time rosNow() noexcept;

/// A planned path as a nav_msgs/Path in `frame_id`, every pose stamped `stamp`:
/// - poses at the path's vertices, with each straight segment subdivided into equal parts no
///   longer than `spacing_m` when spacing_m > 0 (the added poses lie on the segment);
/// - every pose but the last oriented along the direction of travel (the segment it
///   starts; zero-length segments take the next segment's direction);
/// - the last pose (the goal) with `goal_orientation`, as GetPlan callers expect.
/// At most `max_poses` poses: the spacing is widened when the subdivision would exceed it.
/// Precondition: path has >= 2 finite vertices; max_poses >= path.size().
ros2::Path toRosPath(const common::Polyline& path, const ros2::Quaternion& goal_orientation,
                     const std::string& frame_id, ros2::Time stamp, double spacing_m,
                     std::size_t max_poses);

/// The 2-D polyline of a nav_msgs/Path's positions (for checking what was published).
common::Polyline positionsOf(const ros2::Path& path);

}  // namespace hppm::server::ros2face
