#pragma once
/// @file messages.hpp
/// The ROS 2 messages hppmd speaks, as plain C++ values (no DDS, no generated C types). Each
/// struct mirrors one ROS 2 (Humble and later) definition field for field; the wire types are
/// the idlc-generated ones of idl/ros2/<package>/<msg|srv>/<Type>.idl, and hppm::ros2's
/// readers and writers convert between the two (endpoints.hpp).
///
/// Units and frames are ROS's (REP 103): metres, radians, right-handed, z up; a pose's frame
/// is its header.frame_id.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hppm::ros2 {

/// builtin_interfaces/msg/Time: seconds and nanoseconds since the epoch (ROS time).
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;  ///< [0, 1e9)
};

/// std_msgs/msg/Header.
struct Header {
  Time stamp;
  std::string frame_id;
};

/// geometry_msgs/msg/Point [m].
struct Point {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/// geometry_msgs/msg/Quaternion (ROS default: the identity rotation).
struct Quaternion {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
};

/// geometry_msgs/msg/Pose.
struct Pose {
  Point position;
  Quaternion orientation;
};

/// geometry_msgs/msg/PoseStamped.
struct PoseStamped {
  Header header;
  Pose pose;
};

/// geometry_msgs/msg/PoseWithCovarianceStamped (its PoseWithCovariance flattened into `pose`
/// and `covariance`, which is what travels: Header, Pose, float64[36]).
struct PoseWithCovarianceStamped {
  Header header;
  Pose pose;
  std::array<double, 36> covariance{};  ///< row-major 6x6 (x, y, z, rot X, rot Y, rot Z)
};

/// nav_msgs/msg/MapMetaData.
struct MapMetaData {
  Time map_load_time;
  float resolution = 0.0F;   ///< [m/cell]
  std::uint32_t width = 0;   ///< [cells]
  std::uint32_t height = 0;  ///< [cells]
  Pose origin;               ///< pose of cell (0,0)'s lower-left corner in header.frame_id
};

/// nav_msgs/msg/OccupancyGrid. data is row-major from the origin cell: data[row * width +
/// col], row 0 = smallest y. Values 0..100 (occupancy probability in percent), -1 unknown.
struct OccupancyGrid {
  Header header;
  MapMetaData info;
  std::vector<std::int8_t> data;
};

/// nav_msgs/msg/Path.
struct Path {
  Header header;
  std::vector<PoseStamped> poses;
};

/// The 16 bytes rmw_cyclonedds writes in front of every service request and reply
/// (cdds_request_header_t, see idl/ros2/hppm_ros2/ServiceFrames.idl): guid identifies the
/// client (its request writer's instance handle), seq the request; a reply echoes both.
struct RequestHeader {
  std::uint64_t guid = 0;
  std::int64_t seq = 0;
};

/// One rq/<service>Request sample of nav_msgs/srv/GetPlan.
struct GetPlanRequest {
  RequestHeader header;
  PoseStamped start;
  PoseStamped goal;
  /// "If the goal is obstructed, how many meters the planner can relax the constraint in x
  /// and y before failing." (nav_msgs/srv/GetPlan.srv)
  float tolerance = 0.0F;
};

/// One rr/<service>Reply sample of nav_msgs/srv/GetPlan. An empty plan means failure.
struct GetPlanResponse {
  RequestHeader header;
  Path plan;
};

}  // namespace hppm::ros2
