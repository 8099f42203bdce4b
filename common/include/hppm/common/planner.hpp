#pragma once
/// @file planner.hpp
/// The planning façade used by the CLI (--local), the server's workers and the benchmarks.
///
///   auto prepared = PreparedMap::build(map);          // once per map version
///   PlanResult r = plan(*prepared.value(), {start, goal, options}, stop, executor);
///
/// PreparedMap (prepared_map.hpp) is immutable and thread-safe to share between concurrent
/// plan() calls.

#include "hppm/common/map.hpp"
#include "hppm/common/plan_request.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/prepared_map.hpp"
#include "hppm/common/status.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"

namespace hppm::common {

/// Checks a request against a map before any computation: finite coordinates, options in
/// range, start and goal free. @return Ok, InvalidRequest, InvalidOption, StartNotFree or
/// GoalNotFree, the message naming the offending field and value.
Status validateRequest(const PreparedMap& map, const PlanRequest& request);

/// Plans a path. Never throws; never returns an invalid path: an Ok result's path starts
/// exactly at request.start, ends exactly at request.goal and passes validatePath().
/// Submap tasks run on `executor`; `stop` is polled between tracker steps, grid searches and
/// tasks (Timeout / Cancelled). The deadline is `stop`'s alone: options.deadline_ms is not
/// read here (the caller turns it into `stop`, see PlannerOptions). A path already complete and
/// valid when a poll would have fired is returned Ok rather than discarded, so a result may
/// arrive up to one polling interval (well under a millisecond of work) past the deadline.
/// Deterministic: the same map, request and options give a bit-identical path whatever the
/// executor's concurrency.
PlanResult plan(const PreparedMap& map, const PlanRequest& request, const StopCondition& stop,
                TaskExecutor& executor);

}  // namespace hppm::common
