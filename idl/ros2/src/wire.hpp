#pragma once
// Private: ROS 2 wire structs (idlc-generated C of idl/ros2/...) <-> messages.hpp values, and
// the topic descriptor of each message type. Strings and sequences of a toWire() result point
// into buffers the holder owns: keep the holder alive and unmoved until the write returns.

#include <dds/dds.h>

#include <deque>
#include <string>
#include <vector>

#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "hppm/common/status.hpp"
#include "hppm/ros2/messages.hpp"
#include "hppm_ros2/ServiceFrames.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace hppm::ros2::detail {

/// A wire sample and the buffers it points into. Not copyable or movable.
template <typename W>
struct WireHolder {
  W sample{};
  std::deque<std::string> strings;  // deque: push_back never moves earlier elements
  std::vector<geometry_msgs_msg_dds__PoseStamped_> poses;
  std::vector<std::int8_t> cells;

  WireHolder() = default;
  WireHolder(const WireHolder&) = delete;
  WireHolder& operator=(const WireHolder&) = delete;

  /// Keeps a NUL-free copy of `s` and returns its C string.
  /// @return nullptr when `s` contains a NUL byte (cannot travel as a CDR string).
  char* keep(const std::string& s);
};

/// Per message type: its wire struct and topic descriptor.
template <typename M>
struct WireTraits;

template <>
struct WireTraits<OccupancyGrid> {
  using Wire = nav_msgs_msg_dds__OccupancyGrid_;
  static const dds_topic_descriptor_t* descriptor();
};
template <>
struct WireTraits<PoseStamped> {
  using Wire = geometry_msgs_msg_dds__PoseStamped_;
  static const dds_topic_descriptor_t* descriptor();
};
template <>
struct WireTraits<PoseWithCovarianceStamped> {
  using Wire = geometry_msgs_msg_dds__PoseWithCovarianceStamped_;
  static const dds_topic_descriptor_t* descriptor();
};
template <>
struct WireTraits<Path> {
  using Wire = nav_msgs_msg_dds__Path_;
  static const dds_topic_descriptor_t* descriptor();
};
template <>
struct WireTraits<GetPlanRequest> {
  using Wire = hppm_ros2_GetPlanRequestFrame;
  /// hppm_ros2::GetPlanRequestFrame registered as "nav_msgs::srv::dds_::GetPlan_Request_".
  static const dds_topic_descriptor_t* descriptor();
};
template <>
struct WireTraits<GetPlanResponse> {
  using Wire = hppm_ros2_GetPlanResponseFrame;
  /// hppm_ros2::GetPlanResponseFrame registered as "nav_msgs::srv::dds_::GetPlan_Response_".
  static const dds_topic_descriptor_t* descriptor();
};

common::Status toWire(const OccupancyGrid& m, WireHolder<nav_msgs_msg_dds__OccupancyGrid_>& out);
common::Status toWire(const PoseStamped& m, WireHolder<geometry_msgs_msg_dds__PoseStamped_>& out);
common::Status toWire(const PoseWithCovarianceStamped& m,
                      WireHolder<geometry_msgs_msg_dds__PoseWithCovarianceStamped_>& out);
common::Status toWire(const Path& m, WireHolder<nav_msgs_msg_dds__Path_>& out);
common::Status toWire(const GetPlanRequest& m, WireHolder<hppm_ros2_GetPlanRequestFrame>& out);
common::Status toWire(const GetPlanResponse& m, WireHolder<hppm_ros2_GetPlanResponseFrame>& out);

void fromWire(const nav_msgs_msg_dds__OccupancyGrid_& w, OccupancyGrid& out);
void fromWire(const geometry_msgs_msg_dds__PoseStamped_& w, PoseStamped& out);
void fromWire(const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& w,
              PoseWithCovarianceStamped& out);
void fromWire(const nav_msgs_msg_dds__Path_& w, Path& out);
void fromWire(const hppm_ros2_GetPlanRequestFrame& w, GetPlanRequest& out);
void fromWire(const hppm_ros2_GetPlanResponseFrame& w, GetPlanResponse& out);

}  // namespace hppm::ros2::detail
