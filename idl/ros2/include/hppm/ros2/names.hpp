#pragma once
/// @file names.hpp
/// ROS 2 names as rmw_cyclonedds maps them onto DDS, and the user-data conventions it uses to
/// pair a service's (or client's) request and reply endpoints. Pure functions, no DDS.
///
/// From ros2/rmw_cyclonedds, rmw_cyclonedds_cpp/src/rmw_node.cpp:
/// - topics: make_fqtopic(ROS_TOPIC_PREFIX "rt", name, "") -> "rt/map" for "/map";
/// - services: rmw_init_cs() builds make_fqtopic("rq", name, "Request") for the requests and
///   make_fqtopic("rr", name, "Reply") for the replies: "/hppm/get_plan" ->
///   "rq/hppm/get_planRequest" and "rr/hppm/get_planReply";
/// - rmw_init_cs() also puts "serviceid=<id>;" (service) or "clientid=<id>;" (client) into the
///   USER_DATA QoS of both endpoints of a pair, <id> printed by csid_to_string(); a client
///   counts a service as available when a matched request reader and a matched reply writer
///   carry the same serviceid (check_for_service_reader_writer), and a service answers once
///   its reply writer has matched a reader with the request writer's clientid
///   (check_for_response_reader).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hppm/common/status.hpp"

namespace hppm::ros2 {

/// Checks a ROS 2 topic or service name and returns its fully qualified form ("/a/b").
/// Accepted: tokens of ASCII letters, digits and '_' separated by single '/', no token
/// starting with a digit, no trailing '/', at most 200 bytes. A relative name ("plan") is
/// resolved in the root namespace ("/plan"): hppmd is not a node with a namespace. Tildes
/// and substitutions ("~", "{node}") are refused.
/// @return the name, or InvalidRequest whose message starts with `what` and says why.
common::Result<std::string> fullyQualifiedName(std::string_view name, std::string_view what);

/// DDS topic of a ROS 2 topic: "rt" + fully qualified name ("/plan" -> "rt/plan").
/// Precondition: `fq_name` came from fullyQualifiedName().
std::string topicDdsName(std::string_view fq_name);
/// DDS topic of a service's requests: "rq" + name + "Request".
std::string requestDdsName(std::string_view fq_name);
/// DDS topic of a service's replies: "rr" + name + "Reply".
std::string replyDdsName(std::string_view fq_name);

/// A 16-byte client/service id (rmw_cyclonedds's client_service_id_t).
using ServiceId = std::array<std::uint8_t, 16>;

/// rmw_cyclonedds's id construction (get_unique_csid): the first 12 bytes of the
/// participant's GUID (its prefix), then `counter` big-endian.
ServiceId makeServiceId(const std::array<std::uint8_t, 16>& participant_guid,
                        std::uint32_t counter);

/// csid_to_string(): lower-case hex bytes joined by '.', only the first byte zero-padded to
/// two digits (it is what std::setw(2) applied to the first output does), e.g. "01.f.0.a0".
std::string serviceIdString(const ServiceId& id);

/// The USER_DATA text of a service's endpoints: "serviceid=<serviceIdString(id)>;".
std::string serviceUserData(const ServiceId& id);
/// The USER_DATA text of a client's endpoints: "clientid=<serviceIdString(id)>;".
std::string clientUserData(const ServiceId& id);

/// The value of `key` in a USER_DATA text of "key=value;" pairs (rmw's parse_key_value
/// format), or nullopt when the key is absent.
std::optional<std::string> userDataValue(std::string_view user_data, std::string_view key);

}  // namespace hppm::ros2
