#pragma once
/// @file ros2_config.hpp
/// The `"ros2"` section of the daemon configuration: hppmd's ROS 2 face (map in on a ROS
/// topic, nav_msgs/srv/GetPlan service, nav_msgs/Path out), off unless enabled here or with
/// `hppmd --ros2`. Names are ROS 2 names ("/map"); hppm::ros2 maps them onto DDS topics the
/// way rmw_cyclonedds does ("rt/map", "rq/hppm/get_planRequest", "rr/hppm/get_planReply").

#include <cstdint>
#include <string>

#include "hppm/common/planner_options.hpp"
#include "hppm/common/status.hpp"

namespace hppm::server {

/// Defaults are the values of the `"ros2"` section of `config/hppmd.json`.
struct Ros2Config {
  bool enabled = false;  ///< the ROS 2 face runs (also `--ros2`)

  // --- map in ---
  std::string map_topic = "/map";  ///< nav_msgs/OccupancyGrid, RELIABLE + TRANSIENT_LOCAL
  std::string map_id = "ros/map";  ///< id of the held map; every message is a new version
  std::string frame_id = "map";    ///< the one frame maps and requests must be in (no tf)
  double robot_radius_m = 0.2;     ///< robot disk radius [m], >= 0, < 100
  /// OccupancyGrid value (percent) at or above which a cell is occupied, [1, 100].
  std::uint32_t occupied_threshold = 65;
  /// Value (percent) at or below which a cell is free, [0, occupied_threshold - 1]; values in
  /// between and -1 are unknown.
  std::uint32_t free_threshold = 25;
  /// What unknown cells are: "obstacle" (the default) or "free".
  std::string unknown = "obstacle";
  /// How far the circles that cover blocked cells may reach into free space [m]; 0 = half a
  /// cell (the converter's default).
  double cover_tolerance_m = 0.0;
  /// Largest map accepted (cells); a bigger one is refused with a logged reason.
  std::uint32_t max_cells = 16777216;

  // --- GetPlan service ---
  std::string plan_service = "/hppm/get_plan";  ///< nav_msgs/srv/GetPlan; "" = no service
  /// Strategy of every ROS 2 request (GetPlan has no field for it).
  common::Strategy strategy = common::Strategy::Robust;
  /// Deadline of a ROS 2 request [ms]; 0 = planner.deadline_ms. Capped by
  /// limits.max_deadline_ms like every request.
  double deadline_ms = 0.0;
  /// How long a reply may wait for the client's reply reader to be matched (rmw_cyclonedds's
  /// service waits 100 ms, check_for_response_reader) before it is dropped [ms].
  std::uint32_t reply_wait_ms = 1000;

  // --- paths out ---
  std::string plan_topic = "/plan";  ///< nav_msgs/Path of every ROS 2 plan; "" = not published
  /// Also publish the paths of hppm-protocol requests planned on map_id (paths on other maps
  /// have no ROS frame and are never published).
  bool publish_all_plans = false;
  /// Largest distance between consecutive poses of a published path [m] (straight segments
  /// are subdivided); 0 = only the path's vertices.
  double path_spacing_m = 0.05;

  // --- RViz goal flow ---
  /// geometry_msgs/PoseStamped goals (RViz "2D Goal Pose": "/goal_pose"); "" = off.
  std::string goal_topic;
  /// geometry_msgs/PoseWithCovarianceStamped start poses (RViz "2D Pose Estimate":
  /// "/initialpose", or AMCL's "/amcl_pose"); used only with goal_topic.
  std::string start_topic = "/initialpose";
  /// The GetPlan tolerance applied to goals from goal_topic [m], >= 0.
  double goal_tolerance_m = 0.0;
};

/// Checks every field (names are ROS 2 names, see hppm::ros2::fullyQualifiedName).
/// `max_map_id_bytes` is limits.max_string_length. @return Ok or InvalidRequest whose
/// message starts with the JSON path, e.g. "ros2.map_topic: ...".
common::Status validateRos2Config(const Ros2Config& config, std::uint32_t max_map_id_bytes);

}  // namespace hppm::server
