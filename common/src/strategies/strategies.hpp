#pragma once
// Strategy entry points behind plan() (private). plan() validates the request, then calls
// exactly one of these, then validates the returned path (validatePath) before returning Ok,
// and sets time_ms. A strategy fills status, message, path (map frame, exact endpoints),
// steps, submaps and failed_tracks. planDirect: strategy_direct.cpp; planPaper:
// strategy_paper.cpp; planRobust: strategy_robust.cpp.

#include <span>

#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/tracker.hpp"

namespace hppm::common::detail {

PlanResult planDirect(const PreparedMap& map, const PlanRequest& request, const StopCondition& stop,
                      TaskExecutor& executor);
PlanResult planPaper(const PreparedMap& map, const PlanRequest& request, const StopCondition& stop,
                     TaskExecutor& executor);
PlanResult planRobust(const PreparedMap& map, const PlanRequest& request, const StopCondition& stop,
                      TaskExecutor& executor);

/// Traces one HPPM leg a -> b given in the MAP frame, on `norm_circles` (normalised frame:
/// all of map.data().norm_circles, or a local subset) with the repulsion rule and the
/// options' overrides, confined by four walls around `confine_norm` (normalised; nullptr =
/// the map's normalised bounds). The tracker also keeps every point inside confine_norm.
/// The returned points are in the map frame; when Ok, front() == a and back() == b exactly.
/// a and b must be free and distinct.
TrackResult traceLeg(const PreparedMap& map, Vec2 a, Vec2 b, std::span<const Circle> norm_circles,
                     const Bounds* confine_norm, const PlannerOptions& options,
                     const StopCondition& stop);

}  // namespace hppm::common::detail
