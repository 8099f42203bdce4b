#pragma once
/// @file job_runner.hpp
/// Runs one job inside the firewall: a catch-all that maps any escaped exception to
/// `internal` (the request id goes to the log), then checks the result before it is sent.

#include <cstdint>

#include "hppm/common/plan_result.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/server/plan_job.hpp"
#include "hppm/server/planner_backend.hpp"

namespace hppm::server {

class RateLimitedLog;

/// Checks a result before it is sent. For an Ok result: at least two points, every
/// coordinate finite, exactly request.start first and request.goal last, at most
/// `max_path_points` points, length finite and equal to the polyline's length (1e-9
/// relative). For any result: a known status code. Collision-freedom is not re-checked here:
/// the backend answers for it (the core backend's plan() runs common::validatePath on the
/// job's map before it returns Ok; the fault backend serves its ids without a map).
/// @return Ok, InvalidPath (broken path), RequestTooLarge (too many points) or Internal
/// (unknown status code), the message saying what failed.
[[nodiscard]] common::Status checkOutput(const common::PlanResult& result,
                                         const common::PlanRequest& request,
                                         std::uint32_t max_path_points);

/// Runs `backend.plan()` for `job`, never throws. An escaped exception becomes Internal;
/// a failed output check replaces the result by the check's status (path cleared); on a map
/// imported from an occupancy grid (job.grid) an Ok path must also pass the exact grid check
/// (GridChecker::checkPath at the grid map's robot radius), else Internal; a non-Ok
/// result always has an empty path. `errors` (may be null) receives
/// one rate-limited line per failure, carrying the request id.
common::PlanResult runJob(PlannerBackend& backend, const PlanJob& job,
                          const common::StopCondition& stop, common::TaskExecutor& executor,
                          std::uint32_t max_path_points, RateLimitedLog* errors) noexcept;

}  // namespace hppm::server
