#pragma once
/// @file client.hpp
/// hppm::client::Client: the C++ client of the hppm planning service (hppmd) over DDS.
/// Public types are plain hppm values (hppm::common); DDS stays behind the pimpl.
///
///   auto client = hppm::client::Client::create({.domain_id = 7});
///   if (!client) ... client.status() ...
///   Client& c = client.value();
///   if (Status s = c.connect(std::chrono::seconds(5)); !s) ...
///   auto version = c.uploadMap(map);                       // Result<uint32_t>
///   PlanResult r = c.plan({map.name, 0, {0.0, 0.0}, {1.0, 1.0}, {}});
///
/// Thread-safety: every member function may be called from any number of threads at once.
/// One internal receive thread takes replies and completes the waiting calls by sequence
/// number; each client receives only its own replies (content filter on its client id).
///
/// Server liveness: the server's writers have a 1 s liveliness lease, so the client notices
/// a killed server within about a second, and a restarted server (new writer) at once.
///
/// Several servers (docs/multi-server.md): the client follows every hppmd on the domain by
/// its status (id, load, maps and versions). Each request goes to one server: the least
/// loaded of those that list the map at the wanted version (version 0: the newest any
/// server lists), counting this client's own unanswered requests; the request names it
/// (PlanRequest.target_server) so that only it computes. When that server is lost (kill -9:
/// liveliness, about 1 s; clean stop or restart: at once) its unanswered requests are resent
/// (same client id and sequence number) to another server before their deadline
/// (ClientOptions::failover); a reply is accepted only from the server the request was last
/// sent to. One server restarting never makes the client take another for it. A busy reply
/// (that server's queue full) is failed over the same way, to another server listing the
/// map version that has not answered busy for that request; the busy answer is returned
/// only when there is none.
///
/// Defence without DDS Security (ClientOptions::verify_paths): a reply is accepted only for
/// a request this client sent, from the participant of the server it was sent to, for the
/// map it asked for; every ok path is checked against the map entry this client holds from
/// the registry topic (common::validatePath: ends at the query's start and goal, every
/// segment clear of every grown circle) before it is returned; a path that fails is
/// InvalidPath "client check: ...". Dropped replies are counted (droppedReplies()).
///
/// Status codes returned by the client itself (besides whatever the server answers):
///  - Timeout:      no reply within the call's timeout, or no server became available in it
///                  (the message says which);
///  - ShuttingDown: the server was lost (liveliness expired, or it restarted) after the
///                  request was sent and before it replied, and no other server could take
///                  it (or failover is off): "server lost (<reason>) before replying: ...";
///                  retrying may succeed once connected() is true again. Also what a
///                  cleanly stopping server replies (resent elsewhere first when possible);
///  - Cancelled:    the Client was destroyed while the call waited;
///  - UnknownMap:   getMap() of an id the server does not hold;
///  - InvalidRequest / RequestTooLarge: the request does not fit the wire types, or its map
///                  id breaks the map-id rule (common::validateMapId; checked before sending);
///  - Internal:     a DDS error, or a malformed reply (message says which field).
/// Requests sent while no server is available wait (within their timeout) and are sent as
/// soon as a server appears: reconnection is automatic.

#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/limits.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/status.hpp"

namespace hppm::client {

/// A server coming or going, as the client sees it (ClientOptions::on_server_event).
struct ServerEvent {
  enum class Kind { Joined, Lost, Restarted };
  Kind kind = Kind::Joined;
  std::string server_id;
  /// Lost/Restarted: "liveliness expired", "stopped", "restarted (new process)".
  std::string reason;
  /// Lost/Restarted: this client's requests that were waiting for that server's reply,
  /// and how many of them were resent to another server (the rest completed ShuttingDown).
  std::size_t requests_outstanding = 0;
  std::size_t requests_resent = 0;
};

/// Construction options.
struct ClientOptions {
  /// DDS domain id of the server. The DDS configuration comes from CYCLONEDDS_URI.
  std::uint32_t domain_id = 0;
  /// Timeout used by the calls that do not take one (plan/planAsync without a timeout,
  /// uploadMap, listMaps, getMap, serverStatus).
  std::chrono::milliseconds default_timeout{30000};
  /// Largest path accepted in a reply (points); a bigger reply completes as Internal.
  std::size_t max_path_points = common::kMaxWirePathPoints;
  /// Resend a request whose server was lost to another server (before its deadline). Off:
  /// such a call completes at once with ShuttingDown "server lost (...) before replying".
  bool failover = true;
  /// Check every ok path against the registry's map before returning it (see above). Only
  /// for tests against stand-in servers that publish no registry may it be turned off.
  bool verify_paths = true;
  /// Called on the client's receive thread for every server that joins, is lost or
  /// restarts (must not block; exceptions are dropped).
  std::function<void(const ServerEvent&)> on_server_event;
};

/// One planning query: plan on map `map_id` (version `map_version`, 0 = newest) from
/// `start` to `goal` (map frame) with `options`.
struct PlanQuery {
  std::string map_id;
  std::uint32_t map_version = 0;
  common::Vec2 start;
  common::Vec2 goal;
  common::PlannerOptions options;
};

/// A map the server holds (from its registry).
struct MapInfo {
  std::string id;
  std::uint32_t version = 0;
  common::Bounds bounds;
  double robot_radius = 0.0;
  std::size_t circles = 0;
};

/// The server's last published status.
struct ServerInfo {
  std::string server_id;
  std::string version;
  double uptime_s = 0.0;
  std::uint32_t maps_held = 0;
  std::uint32_t workers = 0;
  std::uint32_t queue_depth = 0;
  std::uint32_t queue_capacity = 0;
  std::uint64_t requests_served = 0;
  std::uint64_t requests_failed = 0;
  std::uint64_t requests_rejected = 0;
  std::uint64_t samples_dropped = 0;
  double latency_p50_ms = 0.0;
  double latency_p90_ms = 0.0;
  double latency_p99_ms = 0.0;
  bool shutting_down = false;
  std::uint32_t in_flight = 0;  ///< jobs running
  /// The maps it holds (newest version each) and their content identity (mapDigest).
  struct Held {
    std::string id;
    std::uint32_t version = 0;
    std::uint64_t digest = 0;
  };
  std::vector<Held> maps;
  bool maps_listed_all = true;  ///< false: it holds more maps than its status lists
  bool alive = true;   ///< servers(): false once lost (kept until it comes back or restarts)
  bool ready = false;  ///< servers(): takes requests now (alive, not stopping, matched)
};

/// Client of hppmd. Move-only; destroying it completes every waiting call with Cancelled.
class Client {
 public:
  /// Creates the DDS entities and starts the receive thread (does not wait for a server).
  /// @return the client, or Internal naming the DDS error.
  static common::Result<Client> create(ClientOptions options);

  Client(Client&&) noexcept;
  Client& operator=(Client&&) noexcept;
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  ~Client();

  /// Waits until a server is available: its status seen, alive (liveliness), the request
  /// writer and reply reader matched. @return Ok, or Timeout.
  common::Status connect(std::chrono::milliseconds timeout);
  /// Whether a server is available right now (non-blocking).
  bool connected() const;
  /// How many times a server became available (1 after the first connect; +1 per server
  /// that joins or restarts). Lets callers notice a restart.
  std::uint64_t serverGeneration() const;
  /// Every server seen (sorted by id), with its latest status; lost ones have alive false.
  std::vector<ServerInfo> servers() const;
  /// Replies dropped: not for a request of this client in flight, from another participant
  /// than the server the request went to, or for another map (forged or stray).
  std::uint64_t droppedReplies() const;
  /// Requests resent to another server after theirs was lost, stopped or busy (failover).
  std::uint64_t resentRequests() const;
  /// Of those, the ones resent because their server answered busy (its queue was full).
  std::uint64_t busyResentRequests() const;

  /// Uploads (or replaces) a map; map.name is its id. Returns a version only when every
  /// server that was ready when it was sent acknowledged that same version (docs/
  /// multi-server.md "Racing uploads": servers that took different content under one
  /// version converge on one of them, which no uploader was told). The version is the newest
  /// any server lists + 1, named by the client so that every server stores it under the same
  /// number; when a server already holds that version with other content (a concurrent
  /// upload), the upload is retried with the next number (at most 6 tries, random back-off).
  /// @return the version the servers now hold, or a server's rejection (InvalidMap,
  /// RequestTooLarge, MapVersionMismatch after the tries), ShuttingDown when one of those
  /// servers was lost before acknowledging (upload again), or Timeout. An id that breaks
  /// common::validateMapId is refused as the server would (InvalidMap / RequestTooLarge)
  /// without waiting for one.
  common::Result<std::uint32_t> uploadMap(const common::Map& map);
  common::Result<std::uint32_t> uploadMap(const common::Map& map,
                                          std::chrono::milliseconds timeout);

  /// The maps the server holds, sorted by id. The registry is complete when the server's
  /// status published after the first registry call (hppmd publishes one every
  /// status_period_ms) counts no more maps than were received, and every map this client
  /// uploaded is there at its acknowledged version; otherwise it returns what it has when
  /// the timeout passes. @return the list, or Timeout when no server is available.
  common::Result<std::vector<MapInfo>> listMaps();
  common::Result<std::vector<MapInfo>> listMaps(std::chrono::milliseconds timeout);

  /// One map the server holds, with its circles. @return the map, UnknownMap, or Timeout.
  common::Result<common::Map> getMap(const std::string& map_id);
  common::Result<common::Map> getMap(const std::string& map_id, std::chrono::milliseconds timeout);

  /// Plans through the server and blocks for the reply (at most `timeout`). Never throws.
  /// result.time_ms is the planner's time inside the server.
  common::PlanResult plan(const PlanQuery& query);
  common::PlanResult plan(const PlanQuery& query, std::chrono::milliseconds timeout);

  /// Like plan() but returns at once; the future becomes ready with the same result.
  [[nodiscard]] std::future<common::PlanResult> planAsync(const PlanQuery& query);
  [[nodiscard]] std::future<common::PlanResult> planAsync(const PlanQuery& query,
                                                          std::chrono::milliseconds timeout);

  /// Callback variant: `done` runs exactly once, on the client's receive thread (or on the
  /// calling thread when the request cannot be sent at all). It must not block for long;
  /// exceptions it throws are caught and dropped.
  void planAsync(const PlanQuery& query, std::chrono::milliseconds timeout,
                 std::function<void(common::PlanResult)> done);

  /// The latest status of the connected server (waits up to the timeout for one).
  /// @return the status, or Timeout.
  common::Result<ServerInfo> serverStatus();
  common::Result<ServerInfo> serverStatus(std::chrono::milliseconds timeout);

  /// The client's 16-byte id (hex), as the server logs it.
  std::string clientId() const;

 private:
  struct Impl;
  explicit Client(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hppm::client
