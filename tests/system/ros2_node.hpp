#pragma once
/// @file ros2_node.hpp
/// A stand-in for a ROS 2 node on rmw_cyclonedds, written against the plain Cyclone DDS C
/// API and the C types idlc generates from idl/ros2 (never hppm::ros2, the code under test):
/// it follows rmw_cyclonedds's conventions as rmw_node.cpp implements them.
/// - topics "rt/<name>", services "rq/<name>Request" + "rr/<name>Reply", ROS type names;
/// - a service client: request writer and reply reader with USER_DATA "clientid=<id>;", QoS
///   rmw_qos_profile_services_default (RELIABLE, VOLATILE, KEEP_LAST 10); every request
///   carries {guid = the request writer's instance handle, seq = 1, 2, ...}; replies are
///   taken and only those with our guid kept (rmw_take_response_request's srcfilter);
///   "service available" = a matched request reader and a matched reply writer that carry
///   the same "serviceid" (check_for_service_reader_writer);
/// - the map publisher as Nav2's map_server: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1;
/// - a plan subscriber as RViz's Path display: RELIABLE, VOLATILE, KEEP_LAST 5.
/// Header-only; every call blocks at most its timeout.

#include <dds/dds.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "hppm_ros2/ServiceFrames.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "nav_msgs/msg/Path.h"

namespace hppm::test::ros2node {

using Clock = std::chrono::steady_clock;

// ---- plain values for the test's side (converted to and from the C structs here) ----------

struct Pose2 {
  double x = 0.0, y = 0.0;
  double qz = 0.0, qw = 1.0;  // orientation about z
  std::string frame = "map";
};

struct PathOut {
  std::string frame;
  std::int32_t stamp_sec = 0;
  struct P {
    double x, y, qx, qy, qz, qw;
    std::string frame;
    std::int32_t sec;
  };
  std::vector<P> poses;
};

struct Grid {
  std::uint32_t width = 0, height = 0;
  float resolution = 0.05F;
  double origin_x = 0.0, origin_y = 0.0;
  double origin_qz = 0.0, origin_qw = 1.0;
  std::string frame = "map";
  std::vector<std::int8_t> data;  // row-major, row 0 = smallest y
};

inline std::string idString(const std::uint8_t (&id)[16]) {
  // rmw_cyclonedds's csid_to_string(): hex bytes joined by '.', the first zero-padded.
  std::string s;
  char buf[4];
  std::snprintf(buf, sizeof buf, "%02x", id[0]);
  s += buf;
  for (int i = 1; i < 16; ++i) {
    std::snprintf(buf, sizeof buf, "%x", id[i]);
    s += '.';
    s += buf;
  }
  return s;
}

inline std::optional<std::string> userDataKey(const dds_qos_t* qos, const std::string& key) {
  void* v = nullptr;
  size_t n = 0;
  if (!qos || !dds_qget_userdata(qos, &v, &n) || !v) return std::nullopt;
  const std::string text(static_cast<const char*>(v), n);
  dds_free(v);
  const std::string needle = key + "=";
  const auto at = text.find(needle);
  if (at == std::string::npos || (at > 0 && text[at - 1] != ';')) return std::nullopt;
  const auto end = text.find(';', at);
  return text.substr(at + needle.size(),
                     end == std::string::npos ? std::string::npos : end - at - needle.size());
}

inline void fillPose(geometry_msgs_msg_dds__PoseStamped_& w, const Pose2& p, char* frame) {
  w.header.stamp.sec = 1;
  w.header.stamp.nanosec = 2;
  w.header.frame_id = frame;
  w.pose.position = {p.x, p.y, 0.0};
  w.pose.orientation = {0.0, 0.0, p.qz, p.qw};
}

inline PathOut pathFrom(const nav_msgs_msg_dds__Path_& w) {
  PathOut out;
  out.frame = w.header.frame_id ? w.header.frame_id : "";
  out.stamp_sec = w.header.stamp.sec;
  for (uint32_t i = 0; i < w.poses._length; ++i) {
    const auto& p = w.poses._buffer[i];
    out.poses.push_back({p.pose.position.x, p.pose.position.y, p.pose.orientation.x,
                         p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w,
                         p.header.frame_id ? p.header.frame_id : "", p.header.stamp.sec});
  }
  return out;
}

/// One "node": a participant and the endpoints a navigation stack would have.
class Node {
 public:
  struct Options {
    std::uint32_t domain = 0;
    std::string service = "/hppm/get_plan";
    bool client_id = true;  ///< put "clientid" user data on the client (rmw >= Galactic)
  };

  explicit Node(Options o) : o_(std::move(o)) {
    pp_ = dds_create_participant(o_.domain, nullptr, nullptr);
    if (pp_ < 0) return;
    // rmw_cyclonedds's get_unique_csid(): the participant GUID prefix + a counter.
    dds_guid_t g;
    dds_get_guid(pp_, &g);
    std::memcpy(client_id_, g.v, 12);
    client_id_[12] = client_id_[13] = client_id_[14] = 0;
    client_id_[15] = 1;

    // Service client. The frame types are registered under the ROS type names.
    static const dds_topic_descriptor_t rq_desc =
        renamed(hppm_ros2_GetPlanRequestFrame_desc, "nav_msgs::srv::dds_::GetPlan_Request_");
    static const dds_topic_descriptor_t rr_desc =
        renamed(hppm_ros2_GetPlanResponseFrame_desc, "nav_msgs::srv::dds_::GetPlan_Response_");
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
    if (o_.client_id) {
      const std::string ud = "clientid=" + idString(client_id_) + ";";
      dds_qset_userdata(q, ud.data(), ud.size());
    }
    const std::string rq = "rq" + o_.service + "Request";
    const std::string rr = "rr" + o_.service + "Reply";
    request_writer_ = dds_create_writer(
        pp_, dds_create_topic(pp_, &rq_desc, rq.c_str(), nullptr, nullptr), q, nullptr);
    reply_reader_ = dds_create_reader(
        pp_, dds_create_topic(pp_, &rr_desc, rr.c_str(), nullptr, nullptr), q, nullptr);
    dds_delete_qos(q);
    dds_get_instance_handle(request_writer_, &guid_);

    q = dds_create_qos();  // map_server's map publisher
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    map_writer_ = dds_create_writer(
        pp_,
        dds_create_topic(pp_, &nav_msgs_msg_dds__OccupancyGrid__desc, "rt/map", nullptr, nullptr),
        q, nullptr);
    dds_delete_qos(q);

    q = dds_create_qos();  // RViz's Path display
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_INFINITY);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
    plan_reader_ = dds_create_reader(
        pp_, dds_create_topic(pp_, &nav_msgs_msg_dds__Path__desc, "rt/plan", nullptr, nullptr), q,
        nullptr);
    // RViz's tools (goal, pose estimate): RELIABLE, VOLATILE.
    goal_writer_ =
        dds_create_writer(pp_,
                          dds_create_topic(pp_, &geometry_msgs_msg_dds__PoseStamped__desc,
                                           "rt/goal_pose", nullptr, nullptr),
                          q, nullptr);
    start_writer_ = dds_create_writer(
        pp_,
        dds_create_topic(pp_, &geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc,
                         "rt/initialpose", nullptr, nullptr),
        q, nullptr);
    dds_delete_qos(q);
  }
  ~Node() {
    if (pp_ > 0) dds_delete(pp_);
  }
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  bool ok() const {
    return pp_ > 0 && request_writer_ > 0 && reply_reader_ > 0 && map_writer_ > 0 &&
           plan_reader_ > 0 && goal_writer_ > 0 && start_writer_ > 0;
  }
  dds_instance_handle_t guid() const { return guid_; }

  /// rmw_service_server_is_available(), polled until true or `timeout`.
  bool waitForService(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (serviceAvailable()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  /// The "serviceid" of the matched request readers and reply writers (for the test).
  std::vector<std::string> matchedServiceIds(bool readers) {
    std::vector<std::string> ids;
    dds_instance_handle_t hs[16];
    const dds_entity_t e = readers ? request_writer_ : reply_reader_;
    const dds_return_t n = readers ? dds_get_matched_subscriptions(e, hs, 16)
                                   : dds_get_matched_publications(e, hs, 16);
    for (dds_return_t i = 0; i < n && i < 16; ++i) {
      dds_builtintopic_endpoint_t* ep = readers ? dds_get_matched_subscription_data(e, hs[i])
                                                : dds_get_matched_publication_data(e, hs[i]);
      if (!ep) continue;
      ids.push_back(userDataKey(ep->qos, "serviceid").value_or(""));
      dds_builtintopic_free_endpoint(ep);
    }
    return ids;
  }

  bool publishMap(const Grid& g) {
    nav_msgs_msg_dds__OccupancyGrid_ w{};
    std::string frame = g.frame;
    w.header.stamp = {100, 0};
    w.header.frame_id = frame.data();
    w.info.map_load_time = {100, 0};
    w.info.resolution = g.resolution;
    w.info.width = g.width;
    w.info.height = g.height;
    w.info.origin.position = {g.origin_x, g.origin_y, 0.0};
    w.info.origin.orientation = {0.0, 0.0, g.origin_qz, g.origin_qw};
    std::vector<std::int8_t> cells = g.data;
    w.data._length = w.data._maximum = static_cast<uint32_t>(cells.size());
    w.data._buffer = cells.data();
    w.data._release = false;
    return dds_write(map_writer_, &w) == DDS_RETCODE_OK;
  }

  bool publishStart(const Pose2& p) {
    geometry_msgs_msg_dds__PoseWithCovarianceStamped_ w{};
    std::string frame = p.frame;
    w.header.frame_id = frame.data();
    w.pose.pose.position = {p.x, p.y, 0.0};
    w.pose.pose.orientation = {0.0, 0.0, p.qz, p.qw};
    w.pose.covariance[0] = w.pose.covariance[7] = 0.25;
    return dds_write(start_writer_, &w) == DDS_RETCODE_OK;
  }

  bool publishGoal(const Pose2& p) {
    geometry_msgs_msg_dds__PoseStamped_ w{};
    std::string frame = p.frame;
    fillPose(w, p, frame.data());
    return dds_write(goal_writer_, &w) == DDS_RETCODE_OK;
  }

  /// Sends one GetPlan request. @return its sequence number (0 on a write error).
  std::int64_t sendRequest(const Pose2& start, const Pose2& goal, float tolerance) {
    hppm_ros2_GetPlanRequestFrame w{};
    std::string sf = start.frame, gf = goal.frame;
    w.header.guid = guid_;
    w.header.seq = ++seq_;
    fillPose(w.request.start, start, sf.data());
    fillPose(w.request.goal, goal, gf.data());
    w.request.tolerance = tolerance;
    return dds_write(request_writer_, &w) == DDS_RETCODE_OK ? seq_ : 0;
  }

  /// Waits for the reply to `seq` (others of ours are kept; other clients' are skipped).
  std::optional<PathOut> awaitReply(std::int64_t seq, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    for (;;) {
      for (auto it = replies_.begin(); it != replies_.end(); ++it) {
        if (it->first == seq) {
          PathOut p = std::move(it->second);
          replies_.erase(it);
          return p;
        }
      }
      if (Clock::now() >= end) return std::nullopt;
      drainReplies();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  /// Takes every reply received so far: ours are kept for awaitReply(), other clients' are
  /// counted (foreignReplies()) and dropped, as rmw_take_response_request() does.
  void drainReplies() {
    void* samples[1] = {nullptr};
    dds_sample_info_t info;
    while (dds_take(reply_reader_, samples, &info, 1, 1) == 1) {
      const auto* r = static_cast<const hppm_ros2_GetPlanResponseFrame*>(samples[0]);
      if (info.valid_data && r->header.guid == guid_) {
        replies_.emplace_back(r->header.seq, pathFrom(r->response.plan));
      } else if (info.valid_data) {
        ++foreign_replies_;
      }
      dds_return_loan(reply_reader_, samples, 1);
      samples[0] = nullptr;
    }
  }

  /// One call: send, then wait.
  std::optional<PathOut> call(const Pose2& start, const Pose2& goal, float tolerance,
                              std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    const std::int64_t seq = sendRequest(start, goal, tolerance);
    if (seq == 0) return std::nullopt;
    return awaitReply(seq, timeout);
  }

  /// Takes every path published on rt/plan so far.
  std::vector<PathOut> takePlans() {
    std::vector<PathOut> out;
    void* samples[1] = {nullptr};
    dds_sample_info_t info;
    while (dds_take(plan_reader_, samples, &info, 1, 1) == 1) {
      if (info.valid_data)
        out.push_back(pathFrom(*static_cast<const nav_msgs_msg_dds__Path_*>(samples[0])));
      dds_return_loan(plan_reader_, samples, 1);
      samples[0] = nullptr;
    }
    return out;
  }

  /// Waits until `count` plans arrived on rt/plan (all of them returned) or `timeout`.
  std::vector<PathOut> awaitPlans(std::size_t count, std::chrono::milliseconds timeout) {
    std::vector<PathOut> all;
    const auto end = Clock::now() + timeout;
    while (all.size() < count && Clock::now() < end) {
      for (auto& p : takePlans()) all.push_back(std::move(p));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return all;
  }

  std::uint32_t planPublishers() const {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(plan_reader_, &st);
    return st.current_count;
  }
  std::uint32_t mapReaders() const {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(map_writer_, &st);
    return st.current_count;
  }
  std::size_t foreignReplies() const { return foreign_replies_; }

 private:
  static dds_topic_descriptor_t renamed(const dds_topic_descriptor_t& b, const char* name) {
    return {b.m_size, b.m_align,          b.m_flagset,    b.m_nkeys,
            name,     b.m_keys,           b.m_nops,       b.m_ops,
            b.m_meta, b.type_information, b.type_mapping, b.restrict_data_representation};
  }

  bool serviceAvailable() {
    const auto readers = matchedServiceIds(true);
    const auto writers = matchedServiceIds(false);
    if (readers.empty() || writers.empty()) return false;
    for (const auto& r : readers) {
      for (const auto& w : writers) {
        if (!r.empty() && r == w) return true;
      }
    }
    // Services without ids: rmw falls back to "both matched".
    bool any_id = false;
    for (const auto& r : readers) any_id = any_id || !r.empty();
    return !any_id;
  }

  Options o_;
  dds_entity_t pp_ = 0;
  dds_entity_t request_writer_ = 0, reply_reader_ = 0;
  dds_entity_t map_writer_ = 0, plan_reader_ = 0, goal_writer_ = 0, start_writer_ = 0;
  std::uint8_t client_id_[16] = {};
  dds_instance_handle_t guid_ = 0;
  std::int64_t seq_ = 0;
  std::vector<std::pair<std::int64_t, PathOut>> replies_;
  std::size_t foreign_replies_ = 0;
};

}  // namespace hppm::test::ros2node
