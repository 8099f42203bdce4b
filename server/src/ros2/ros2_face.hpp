#pragma once
// Private: hppmd's ROS 2 face. It speaks ROS 2's conventions on the server's own DDS
// participant, next to the hppm topics, and hands every plan to the server's machinery
// (admission, queue, workers, output checks) through Ros2Host, like any hppm request.
//
//   map topic (nav_msgs/OccupancyGrid)   -> convertOccupancyGrid -> host.storeMap (a version)
//   rq/<service>Request (GetPlan)        -> checkPlanRequest -> host.submit -> worker
//   worker result -> this face's thread  -> rr/<service>Reply (empty path = failure)
//                                        -> plan topic (nav_msgs/Path)
//   goal topic (PoseStamped) + latest start pose -> the same, plan topic only
//
// One thread of its own (a waitset): map conversion and reply writing never block the hppm
// intake thread or a worker. Replies wait, as rmw_cyclonedds's services do, until the
// reply writer has matched the client's reply reader (by the "clientid" user data).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "hppm/common/grid_map.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/status.hpp"
#include "hppm/dds/entities.hpp"
#include "hppm/server/config.hpp"
#include "hppm/server/map_registry.hpp"
#include "hppm/server/plan_job.hpp"
#include "hppm/server/request_id.hpp"

namespace spdlog {
class logger;
}

namespace hppm::server::ros2face {

/// What the face needs from the server. Every call is thread-safe.
class Ros2Host {
 public:
  using Done = std::function<void(const PlanJob&, common::PlanResult&&)>;
  virtual ~Ros2Host() = default;

  /// Stores the grid map as a new version of its name (the registry, and the
  /// hppm/map_registry entry every hppm client sees): plans on that version go through
  /// common::planOnGrid and every path is checked on the grid too (MapVersion::grid).
  /// @return the stored version, or the registry's refusal.
  virtual common::Result<MapVersion> storeMap(std::shared_ptr<const common::GridMap> grid) = 0;
  /// The held version of `id` (0 = newest). @return as MapRegistry::find.
  virtual common::Result<MapVersion> findMap(const std::string& id, std::uint32_t version) = 0;
  /// Admits and queues one request exactly as an hppm request: admission (map lookup,
  /// options completed and capped, validateRequest), then the bounded queue. On Ok, `done`
  /// is called exactly once, on a worker thread, with the checked result. Counts the
  /// request in the server's counters either way.
  /// @return Ok, or the refusal (UnknownMap, StartNotFree, Busy, ShuttingDown ...).
  virtual common::Status submit(const RequestId& id, const std::string& map_id,
                                std::uint32_t map_version, const common::PlanRequest& request,
                                Done done) = 0;
  /// A ROS 2 request answered with an empty path before reaching admission (frame, NaN, no
  /// map yet ...): counted as rejected; `text` becomes the status topic's last failure.
  virtual void recordRejected(const std::string& text) = 0;
  /// The last failure of a ROS 2 request (refused or failed planning), for the status topic.
  virtual void recordFailure(const std::string& text) = 0;
};

class Ros2Face {
 public:
  /// Creates every ROS 2 endpoint on `participant` (config.ros2 says which).
  /// @return Internal naming the DDS call that failed.
  static common::Result<std::unique_ptr<Ros2Face>> create(const ServerConfig& config,
                                                          const dds::Participant& participant,
                                                          Ros2Host& host,
                                                          std::shared_ptr<spdlog::logger> log);
  ~Ros2Face();  ///< stop() if still running
  Ros2Face(const Ros2Face&) = delete;
  Ros2Face& operator=(const Ros2Face&) = delete;

  /// Starts the face's thread.
  void start();
  /// Refuses new requests from now on (shutting_down), keeps delivering the replies of
  /// requests already accepted.
  void stopAccepting() noexcept;
  /// Writes what is still pending (up to reply_wait_ms each), then ends the thread. Call
  /// after every accepted job has completed.
  void stop();

  /// Publishes the path of an hppm-protocol request on the plan topic when
  /// ros2.publish_all_plans is set and the job planned on ros2.map_id. Any thread.
  void onHppmPlan(const PlanJob& job, const common::PlanResult& result);

  /// Counters (for tests and the log).
  struct Counters {
    std::uint64_t maps_stored = 0;
    std::uint64_t maps_refused = 0;
    std::uint64_t requests = 0;
    std::uint64_t replies_ok = 0;       ///< non-empty paths sent
    std::uint64_t replies_empty = 0;    ///< failures answered with an empty path
    std::uint64_t replies_dropped = 0;  ///< client gone, or never matched within reply_wait_ms
    std::uint64_t plans_published = 0;
  };
  Counters counters() const;

 private:
  struct Impl;
  explicit Ros2Face(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hppm::server::ros2face
