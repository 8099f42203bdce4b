#include "wire.hpp"

#include <algorithm>
#include <cstring>

namespace hppm::ros2::detail {

using common::Status;
using common::StatusCode;

namespace {

// A copy of `base` under another type name. The topic descriptor's m_typename is what
// discovery announces and what a ROS 2 peer matches on (no type information is sent).
dds_topic_descriptor_t renamed(const dds_topic_descriptor_t& base, const char* type_name) {
  return dds_topic_descriptor_t{
      base.m_size, base.m_align,          base.m_flagset,    base.m_nkeys,
      type_name,   base.m_keys,           base.m_nops,       base.m_ops,
      base.m_meta, base.type_information, base.type_mapping, base.restrict_data_representation};
}

Status nulInString(const char* field) {
  return {StatusCode::InvalidRequest, std::string(field) + ": contains a NUL byte"};
}

template <typename H>
Status putHeader(const Header& h, std_msgs_msg_dds__Header_& w, H& holder, const char* field) {
  w.stamp.sec = h.stamp.sec;
  w.stamp.nanosec = h.stamp.nanosec;
  w.frame_id = holder.keep(h.frame_id);
  if (!w.frame_id) return nulInString(field);
  return {};
}

void putPose(const Pose& p, geometry_msgs_msg_dds__Pose_& w) {
  w.position = {p.position.x, p.position.y, p.position.z};
  w.orientation = {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w};
}

template <typename H>
Status putPoseStamped(const PoseStamped& p, geometry_msgs_msg_dds__PoseStamped_& w, H& holder,
                      const char* field) {
  if (Status s = putHeader(p.header, w.header, holder, field); !s) return s;
  putPose(p.pose, w.pose);
  return {};
}

Header getHeader(const std_msgs_msg_dds__Header_& w) {
  Header h;
  h.stamp = {w.stamp.sec, w.stamp.nanosec};
  if (w.frame_id) h.frame_id = w.frame_id;
  return h;
}

Pose getPose(const geometry_msgs_msg_dds__Pose_& w) {
  Pose p;
  p.position = {w.position.x, w.position.y, w.position.z};
  p.orientation = {w.orientation.x, w.orientation.y, w.orientation.z, w.orientation.w};
  return p;
}

PoseStamped getPoseStamped(const geometry_msgs_msg_dds__PoseStamped_& w) {
  return {getHeader(w.header), getPose(w.pose)};
}

template <typename H>
Status putPath(const Path& m, nav_msgs_msg_dds__Path_& w, H& holder) {
  if (Status s = putHeader(m.header, w.header, holder, "header.frame_id"); !s) return s;
  holder.poses.resize(m.poses.size());
  // Poses share their frame id with the path in every path hppmd writes: keep each distinct
  // string once.
  char* last_frame = nullptr;
  const std::string* last_text = nullptr;
  for (std::size_t i = 0; i < m.poses.size(); ++i) {
    const PoseStamped& p = m.poses[i];
    auto& wp = holder.poses[i];
    wp.header.stamp.sec = p.header.stamp.sec;
    wp.header.stamp.nanosec = p.header.stamp.nanosec;
    if (last_text && *last_text == p.header.frame_id) {
      wp.header.frame_id = last_frame;
    } else {
      wp.header.frame_id = holder.keep(p.header.frame_id);
      if (!wp.header.frame_id) return nulInString("poses[].header.frame_id");
      last_frame = wp.header.frame_id;
      last_text = &p.header.frame_id;
    }
    putPose(p.pose, wp.pose);
  }
  w.poses._maximum = static_cast<std::uint32_t>(holder.poses.size());
  w.poses._length = static_cast<std::uint32_t>(holder.poses.size());
  w.poses._buffer = holder.poses.empty() ? nullptr : holder.poses.data();
  w.poses._release = false;
  return {};
}

void getPath(const nav_msgs_msg_dds__Path_& w, Path& out) {
  out.header = getHeader(w.header);
  out.poses.clear();
  out.poses.reserve(w.poses._length);
  for (std::uint32_t i = 0; i < w.poses._length; ++i) {
    out.poses.push_back(getPoseStamped(w.poses._buffer[i]));
  }
}

}  // namespace

template <typename W>
char* WireHolder<W>::keep(const std::string& s) {
  if (s.find('\0') != std::string::npos) return nullptr;
  strings.push_back(s);
  return strings.back().data();
}

template struct WireHolder<nav_msgs_msg_dds__OccupancyGrid_>;
template struct WireHolder<geometry_msgs_msg_dds__PoseStamped_>;
template struct WireHolder<geometry_msgs_msg_dds__PoseWithCovarianceStamped_>;
template struct WireHolder<nav_msgs_msg_dds__Path_>;
template struct WireHolder<hppm_ros2_GetPlanRequestFrame>;
template struct WireHolder<hppm_ros2_GetPlanResponseFrame>;

const dds_topic_descriptor_t* WireTraits<OccupancyGrid>::descriptor() {
  return &nav_msgs_msg_dds__OccupancyGrid__desc;
}
const dds_topic_descriptor_t* WireTraits<PoseStamped>::descriptor() {
  return &geometry_msgs_msg_dds__PoseStamped__desc;
}
const dds_topic_descriptor_t* WireTraits<PoseWithCovarianceStamped>::descriptor() {
  return &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc;
}
const dds_topic_descriptor_t* WireTraits<Path>::descriptor() {
  return &nav_msgs_msg_dds__Path__desc;
}
const dds_topic_descriptor_t* WireTraits<GetPlanRequest>::descriptor() {
  static const dds_topic_descriptor_t d =
      renamed(hppm_ros2_GetPlanRequestFrame_desc, "nav_msgs::srv::dds_::GetPlan_Request_");
  return &d;
}
const dds_topic_descriptor_t* WireTraits<GetPlanResponse>::descriptor() {
  static const dds_topic_descriptor_t d =
      renamed(hppm_ros2_GetPlanResponseFrame_desc, "nav_msgs::srv::dds_::GetPlan_Response_");
  return &d;
}

// ---- toWire -------------------------------------------------------------------------------

Status toWire(const OccupancyGrid& m, WireHolder<nav_msgs_msg_dds__OccupancyGrid_>& out) {
  auto& w = out.sample;
  if (Status s = putHeader(m.header, w.header, out, "header.frame_id"); !s) return s;
  w.info.map_load_time = {m.info.map_load_time.sec, m.info.map_load_time.nanosec};
  w.info.resolution = m.info.resolution;
  w.info.width = m.info.width;
  w.info.height = m.info.height;
  putPose(m.info.origin, w.info.origin);
  out.cells = m.data;
  w.data._maximum = static_cast<std::uint32_t>(out.cells.size());
  w.data._length = static_cast<std::uint32_t>(out.cells.size());
  w.data._buffer = out.cells.empty() ? nullptr : out.cells.data();
  w.data._release = false;
  return {};
}

Status toWire(const PoseStamped& m, WireHolder<geometry_msgs_msg_dds__PoseStamped_>& out) {
  return putPoseStamped(m, out.sample, out, "header.frame_id");
}

Status toWire(const PoseWithCovarianceStamped& m,
              WireHolder<geometry_msgs_msg_dds__PoseWithCovarianceStamped_>& out) {
  auto& w = out.sample;
  if (Status s = putHeader(m.header, w.header, out, "header.frame_id"); !s) return s;
  putPose(m.pose, w.pose.pose);
  std::copy(m.covariance.begin(), m.covariance.end(), w.pose.covariance);
  return {};
}

Status toWire(const Path& m, WireHolder<nav_msgs_msg_dds__Path_>& out) {
  return putPath(m, out.sample, out);
}

Status toWire(const GetPlanRequest& m, WireHolder<hppm_ros2_GetPlanRequestFrame>& out) {
  auto& w = out.sample;
  w.header.guid = m.header.guid;
  w.header.seq = m.header.seq;
  if (Status s = putPoseStamped(m.start, w.request.start, out, "start.header.frame_id"); !s) {
    return s;
  }
  if (Status s = putPoseStamped(m.goal, w.request.goal, out, "goal.header.frame_id"); !s) {
    return s;
  }
  w.request.tolerance = m.tolerance;
  return {};
}

Status toWire(const GetPlanResponse& m, WireHolder<hppm_ros2_GetPlanResponseFrame>& out) {
  auto& w = out.sample;
  w.header.guid = m.header.guid;
  w.header.seq = m.header.seq;
  return putPath(m.plan, w.response.plan, out);
}

// ---- fromWire -----------------------------------------------------------------------------

void fromWire(const nav_msgs_msg_dds__OccupancyGrid_& w, OccupancyGrid& out) {
  out.header = getHeader(w.header);
  out.info.map_load_time = {w.info.map_load_time.sec, w.info.map_load_time.nanosec};
  out.info.resolution = w.info.resolution;
  out.info.width = w.info.width;
  out.info.height = w.info.height;
  out.info.origin = getPose(w.info.origin);
  out.data.assign(w.data._buffer, w.data._buffer + w.data._length);
}

void fromWire(const geometry_msgs_msg_dds__PoseStamped_& w, PoseStamped& out) {
  out = getPoseStamped(w);
}

void fromWire(const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& w,
              PoseWithCovarianceStamped& out) {
  out.header = getHeader(w.header);
  out.pose = getPose(w.pose.pose);
  std::copy(std::begin(w.pose.covariance), std::end(w.pose.covariance), out.covariance.begin());
}

void fromWire(const nav_msgs_msg_dds__Path_& w, Path& out) {
  getPath(w, out);
}

void fromWire(const hppm_ros2_GetPlanRequestFrame& w, GetPlanRequest& out) {
  out.header = {w.header.guid, w.header.seq};
  out.start = getPoseStamped(w.request.start);
  out.goal = getPoseStamped(w.request.goal);
  out.tolerance = w.request.tolerance;
}

void fromWire(const hppm_ros2_GetPlanResponseFrame& w, GetPlanResponse& out) {
  out.header = {w.header.guid, w.header.seq};
  getPath(w.response.plan, out.plan);
}

}  // namespace hppm::ros2::detail
