#pragma once
/// @file plan_job.hpp
/// One accepted plan request as the workers see it: validated, its map resolved, its options
/// completed with the server defaults and its deadline fixed (admission.hpp makes it).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "hppm/common/grid_map.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/server/request_id.hpp"

namespace hppm::server {

struct PlanJob {
  using Clock = std::chrono::steady_clock;

  RequestId id;
  std::string map_id;
  std::uint32_t map_version = 0;  ///< the version planned on (0 for fault-injected jobs)
  /// The prepared map; null only for jobs a backend serves without a map (fault injection).
  std::shared_ptr<const common::PreparedMap> map;
  /// The occupancy grid the map was imported from (MapVersion::grid), or null: the job plans
  /// with common::planOnGrid and runJob checks every ok path on the grid.
  std::shared_ptr<const common::GridMap> grid;
  common::PlanRequest request;   ///< options completed: deadline_ms > 0, capped
  Clock::time_point received{};  ///< when the sample was taken (latency, deadline base)
  /// received + request.options.deadline_ms: the job's one deadline, fixed at admission;
  /// the worker's StopCondition carries it to plan().
  Clock::time_point deadline{};
  /// Where the checked result goes (on a worker thread, exactly once) instead of an hppm
  /// plan reply: set for requests of the ROS 2 face; empty for hppm requests.
  std::function<void(const PlanJob&, common::PlanResult&&)> reply_to;
};

}  // namespace hppm::server
