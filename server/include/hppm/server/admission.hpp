#pragma once
/// @file admission.hpp
/// Admission of one plan request at intake, before it is queued: a pure function of the
/// request, the configuration and the maps held. No DDS, no clock reading, no logging, no
/// side effect, so every refusal is unit-tested without a server.
///
/// Steps, in order; the first that fails answers the request:
///  1. the map: looked up in `maps` (unknown_map, map_version_mismatch), except for ids the
///     backend serves without a map (fault injection);
///  2. the options: every field the request leaves 0 takes config.planner's value (the
///     strategy always comes from the request), then deadline_ms is capped to
///     config.limits.max_deadline_ms;
///  3. validateRequest on the map (invalid_request, invalid_option, start_not_free,
///     goal_not_free), skipped for jobs without a map; for a map imported from an occupancy
///     grid, validateGridRequest (start and goal free on the grid) instead;
///  4. the job's one deadline: `received` + deadline_ms (StopCondition::deadlineAfter).
/// Busy (queue full) and shutting_down are the scheduler's and the server's answers.

#include <chrono>
#include <cstdint>
#include <string>

#include "hppm/common/planner.hpp"
#include "hppm/common/status.hpp"
#include "hppm/server/config.hpp"
#include "hppm/server/map_registry.hpp"
#include "hppm/server/plan_job.hpp"
#include "hppm/server/planner_backend.hpp"
#include "hppm/server/request_id.hpp"

namespace hppm::server {

/// A plan request as intake took it off the wire (the fields of hppm::dds::PlanRequestMsg).
struct ReceivedRequest {
  RequestId id;
  std::string map_id;
  std::uint32_t map_version = 0;  ///< asked for; 0 = the newest held
  common::PlanRequest request;    ///< as sent: option fields left 0 mean "server default"
  std::chrono::steady_clock::time_point received{};  ///< when the sample was taken
};

/// The options the job runs with: `requested` with every field left 0 (deadline_ms <= 0)
/// taken from config.planner, then deadline_ms capped to config.limits.max_deadline_ms.
common::PlannerOptions completeOptions(common::PlannerOptions requested,
                                       const ServerConfig& config);

/// Admits `request` (see the steps above). Thread-safe (the registry is).
/// @return the job, ready to queue (map resolved, options completed, deadline fixed), or the
/// refusal: UnknownMap, MapVersionMismatch, InvalidRequest, InvalidOption, StartNotFree or
/// GoalNotFree, the message naming the field.
[[nodiscard]] common::Result<PlanJob> admit(ReceivedRequest request, const ServerConfig& config,
                                            const MapRegistry& maps, const PlannerBackend& backend);

}  // namespace hppm::server
