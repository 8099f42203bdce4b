#pragma once
/// @file strategy_legs.hpp
/// HPPM legs on local confined maps, run in parallel (private to the strategies).
///
/// One task per (leg, variant): the local map holds exactly the circles meeting the leg's
/// region of interest, traced by the leg tracer (leg_tracer.hpp) confined to that region:
/// the superellipse walls of eqs. 15-16 just outside it (legWalls: a side the line AB
/// crosses is split and signed by side), the repulsion rule's p_i (repulsion.hpp,
/// wall-touching clusters signed like their wall) scaled by the variant's factor, every
/// point kept inside the region. Each task writes only its own slot, so the outcome does
/// not depend on the executor's concurrency.

#include <cstdint>
#include <vector>

#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/common/tracker.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common::detail {

struct PreparedMapData;

struct LegTask {
  Vec2 a;                        ///< leg start (map frame, free)
  Vec2 b;                        ///< leg goal (map frame, free, != a)
  Bounds roi;                    ///< region of interest (map frame, inside the bounds)
  double repulsion_scale = 1.0;  ///< factor on the rule's |p_i| (1 = the rule)
  std::uint32_t max_steps = 0;   ///< 0 = options.max_steps or the tracker's default
  /// Shorten a usable curve inside the task (shortenPath, exact checks, same end points), so
  /// that this part of the path's shortening runs in parallel with the other legs.
  bool shorten = false;
  /// When the segment a-b is exactly free it is the leg (steps 0, no local map, no curve):
  /// the shortest connection there is, which every curve traced there would be shortened
  /// toward. HPPM traces the legs obstacles stand in the way of.
  bool straight_when_free = false;
};

struct LegOutcome {
  TrackResult track;            ///< points in the map frame
  std::uint32_t obstacles = 0;  ///< circles of the local map
  double time_ms = 0.0;
  /// Ok track whose every chord CircleIndex verified exactly free.
  bool usable() const { return track.status == StatusCode::Ok && exact; }
  bool exact = false;
};

/// Runs every task on `executor` (one std::function per task) and returns the outcomes in
/// task order.
std::vector<LegOutcome> runLegs(const PreparedMapData& map, const CircleIndex& index,
                                const std::vector<LegTask>& tasks, const PlannerOptions& options,
                                const StopCondition& stop, TaskExecutor& executor);

/// The statistics record of one task.
SubmapStats legStats(std::uint32_t id, const LegTask& task, const LegOutcome& outcome);

}  // namespace hppm::common::detail
