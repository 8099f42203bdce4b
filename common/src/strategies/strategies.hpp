#pragma once
// Strategy entry points behind plan() (private). plan() validates the request, unwraps the
// PreparedMap, then calls exactly one of these, then validates the returned path
// (validatePath) before returning Ok, and sets time_ms. A strategy fills status, message,
// path (map frame, exact endpoints), steps, submaps and failed_tracks. planDirect:
// strategy_direct.cpp; planPaper: strategy_paper.cpp; planRobust: strategy_robust.cpp.

#include "hppm/common/plan_request.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"

namespace hppm::common::detail {

struct PreparedMapData;

PlanResult planDirect(const PreparedMapData& map, const PlanRequest& request,
                      const StopCondition& stop, TaskExecutor& executor);
PlanResult planPaper(const PreparedMapData& map, const PlanRequest& request,
                     const StopCondition& stop, TaskExecutor& executor);
PlanResult planRobust(const PreparedMapData& map, const PlanRequest& request,
                      const StopCondition& stop, TaskExecutor& executor);

}  // namespace hppm::common::detail
