#pragma once
/// @file plan_result.hpp
/// What planning returns: status, path and the statistics a user needs to judge it.

#include <cstdint>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// Statistics of one submap task (one traced HPPM curve on a local or the whole map).
struct SubmapStats {
  std::uint32_t id = 0;         ///< task index within the request
  Vec2 start;                   ///< leg start (map frame)
  Vec2 goal;                    ///< leg goal (map frame)
  std::uint32_t obstacles = 0;  ///< circles in the submap's field
  std::uint32_t steps = 0;      ///< spherical-algorithm steps taken
  double time_ms = 0.0;         ///< wall time of this task
  StatusCode status = StatusCode::Ok;
  double length = 0.0;  ///< traced length when ok
};

/// A traced curve that did not reach its goal, kept for diagnosis (drawn in the SVG).
struct FailedTrack {
  Polyline points;
  StatusCode status = StatusCode::Failed;
  std::string reason;
};

/// The outcome of one planning request. When status is Ok, `path` runs from exactly the
/// start to exactly the goal and has passed validatePath(); otherwise `path` is empty.
/// [[nodiscard]]: a call whose result is dropped warns, like Status.
struct [[nodiscard]] PlanResult {
  StatusCode status = StatusCode::Failed;
  std::string message;                   ///< empty on success; otherwise says why, precisely
  Polyline path;                         ///< map frame
  double length = 0.0;                   ///< polylineLength(path)
  std::uint64_t steps = 0;               ///< spherical-algorithm steps over all tasks
  double time_ms = 0.0;                  ///< wall time of the whole request
  Strategy strategy = Strategy::Direct;  ///< the strategy that produced the path (or ran last)
  std::vector<SubmapStats> submaps;
  std::vector<FailedTrack> failed_tracks;
};

/// A result without a path: status and message from `why` (not Ok), the strategy that was
/// asked for, nothing else. The one place a refusal becomes a PlanResult.
inline PlanResult failedResult(const Status& why, Strategy strategy) {
  PlanResult r;
  r.status = why.code();
  r.message = why.message();
  r.strategy = strategy;
  return r;
}

}  // namespace hppm::common
