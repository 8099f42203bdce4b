#pragma once
/// @file messages.hpp
/// The hppm wire messages as plain C++ values (no DDS, no generated C types). One struct per
/// IDL type of idl/hppm.idl; hppm::dds::Reader / Writer convert to and from the wire,
/// validating on receipt (see convert.hpp for the rules).
///
/// Correlation: every request-like message carries (client_id, seq); the reply to it carries
/// the same pair. client_id is 16 bytes (the GUID of the client's request writer, see
/// Writer::guid()); seq is chosen by the client, unique per client.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hppm/common/limits.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/status.hpp"

namespace hppm::dds {

/// 16-byte client identity (the key of replies). Value type, comparable, hashable (below).
using ClientId = std::array<std::uint8_t, 16>;

/// Lower-case hex of a client id (32 characters), for logs.
std::string toHex(const ClientId& id);

/// Hash functor so ClientId can key unordered containers.
struct ClientIdHash {
  std::size_t operator()(const ClientId& id) const noexcept;
};

/// Size limits applied on receipt. The IDL bounds (MAX_CIRCLES, MAX_PATH_POINTS, MAX_SUBMAPS,
/// string bounds) are hard limits enforced by the deserializer; these are the configured,
/// tighter ones. A message over a limit converts to StatusCode::RequestTooLarge, its message
/// naming the field, the size and the limit.
struct Limits {
  std::size_t max_circles = common::kMaxWireCircles;            ///< circles per map upload / entry
  std::size_t max_path_points = common::kMaxWirePathPoints;     ///< points per plan reply path
  std::size_t max_submaps = common::kMaxWireSubmaps;            ///< submap statistics per reply
  std::size_t max_map_id_length = common::kMaxWireMapIdLength;  ///< bytes of a map id
};

/// hppm/map_upload (client -> server). map.name is the map id (non-empty, <= 128 bytes).
struct MapUploadMsg {
  ClientId client_id{};
  std::uint64_t seq = 0;
  std::uint32_t version = 0;  ///< 0 = let the server assign previous + 1
  common::Map map;
};

/// hppm/map_ack (server -> the uploading client): the answer to one MapUploadMsg.
struct MapUploadAckMsg {
  ClientId client_id{};
  std::uint64_t seq = 0;
  std::string map_id;
  std::uint32_t version = 0;  ///< the version now held (rejected: the newest held, 0 = none)
  common::Status status;      ///< Ok, or why the upload was rejected (message <= 1024 bytes)
  std::string server_id;      ///< the answering server (<= 128 bytes)
};

/// hppm/map_registry (server -> all, TRANSIENT_LOCAL): a map the server holds.
/// map.name is the map id.
struct MapEntryMsg {
  std::uint32_t version = 0;
  common::Map map;
  bool grid_cover = false;  ///< the circles cover a grid the server checks paths on
};

/// hppm/plan_request (client -> server).
struct PlanRequestMsg {
  ClientId client_id{};
  std::uint64_t seq = 0;
  std::string map_id;
  std::uint32_t map_version = 0;  ///< 0 = the newest version held
  common::PlanRequest request;    ///< start, goal, options
  std::string target_server;      ///< the server to compute it (server_id); empty = any
};

/// hppm/plan_reply (server -> the requesting client).
/// result.time_ms travels as planning_time_ms (time inside the planner); failed_tracks do
/// not travel. A non-Ok result carries no path. result.message is cut to 4096 bytes.
struct PlanReplyMsg {
  ClientId client_id{};
  std::uint64_t seq = 0;
  std::string map_id;
  std::uint32_t map_version = 0;
  double total_time_ms = 0.0;  ///< receipt to reply inside the server (queueing included)
  common::PlanResult result;
};

/// Most maps a ServerStatus lists (IDL MAX_STATUS_MAPS).
inline constexpr std::size_t kMaxStatusMaps = 4096;

/// One map a server holds (its newest version) with its content identity.
struct HeldMapMsg {
  std::string map_id;
  std::uint32_t version = 0;
  std::uint64_t digest = 0;
};

/// hppm/server_status (server -> all, TRANSIENT_LOCAL, keyed by server_id).
struct ServerStatusMsg {
  std::string server_id;  ///< <= 128 bytes
  std::string version;    ///< <= 64 bytes
  double uptime_s = 0.0;
  std::uint32_t maps_held = 0;
  std::uint32_t workers = 0;
  std::uint32_t queue_depth = 0;
  std::uint32_t queue_capacity = 0;
  std::uint64_t requests_served = 0;
  std::uint64_t requests_failed = 0;
  std::uint64_t requests_rejected = 0;
  std::uint64_t samples_dropped = 0;  ///< malformed samples dropped on receipt
  double latency_p50_ms = 0.0;
  double latency_p90_ms = 0.0;
  double latency_p99_ms = 0.0;
  bool shutting_down = false;
  /// The latest failure without an hppm reply to report it (a ROS 2 request answered with an
  /// empty path, a refused ROS 2 map); empty when none. Cut to 1024 bytes.
  std::string last_failure;
  std::uint32_t in_flight = 0;   ///< jobs running now
  std::vector<HeldMapMsg> maps;  ///< newest version of every map held (at most 4096)
  bool maps_listed_all = true;   ///< false when more maps are held than listed
};

}  // namespace hppm::dds
