#pragma once
/// @file leg_tracer.hpp
/// Tracing one HPPM leg, the step every strategy is built from (private to the strategies):
/// the direct strategy traces one leg on the whole map, the paper and robust strategies many
/// on local confined maps (strategy_legs.hpp).

#include <cstdint>
#include <memory>
#include <span>

#include "hppm/common/geometry.hpp"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/tracker.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common::detail {

struct PreparedMapData;

/// One leg a -> b and the (sub)map it is traced on.
struct Leg {
  Vec2 a;  ///< start, map frame, free
  Vec2 b;  ///< goal, map frame, free, != a
  /// The field's circles in the normalised frame: the map's norm_circles or a local subset.
  std::span<const Circle> circles;
  Bounds confine;                ///< normalised frame: the walls' rectangle and the keep box
  double repulsion_scale = 1.0;  ///< factor on the rule's |p_i| (1 = the rule)
  std::uint32_t max_steps = 0;   ///< 0 = options.max_steps (0 there too: the tracker's default)
  /// A grid over exactly `circles` to share (the map's norm_grid for the whole map), or null:
  /// the field builds its own.
  std::shared_ptr<const CircleGrid> circle_grid;
};

/// Traces `leg` with the spherical tracker: normalises a and b, builds the leg field
/// (makeLegField: the repulsion rule with the options' overrides, times repulsion_scale, and
/// the walls of legWalls around `confine`), keeps every point inside `confine` widened just
/// enough to hold both end points (the normalisation may round one a hair outside), maps
/// the points back to the map frame and pins the end points: front() == a always,
/// back() == b exactly when Ok. `length` is the map-frame polyline length.
TrackResult traceLeg(const PreparedMapData& map, const Leg& leg, const PlannerOptions& options,
                     const StopCondition& stop);

}  // namespace hppm::common::detail
