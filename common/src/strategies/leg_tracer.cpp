// Tracing one HPPM leg (see leg_tracer.hpp).
#include "strategies/leg_tracer.hpp"

#include <algorithm>

#include "numerics/repulsion.hpp"
#include "planner/prepared_map_data.hpp"

namespace hppm::common::detail {

TrackResult traceLeg(const PreparedMapData& map, const Leg& leg, const PlannerOptions& options,
                     const StopCondition& stop) {
  const Vec2 an = map.toNormalised(leg.a);
  const Vec2 bn = map.toNormalised(leg.b);
  const RepulsionOverrides overrides{options.obstacle_repulsion, options.wall_repulsion};
  const ObstacleField field = makeLegField(leg.circles, &leg.confine, an, bn, overrides,
                                           leg.repulsion_scale, leg.circle_grid);
  TrackOptions topt;
  topt.max_steps = leg.max_steps != 0 ? leg.max_steps : options.max_steps;
  topt.initial_step = options.initial_step;
  // Rounding of the normalisation may put an end point a hair outside the confinement.
  Bounds keep = leg.confine;
  keep.min = {std::min({keep.min.x, an.x, bn.x}), std::min({keep.min.y, an.y, bn.y})};
  keep.max = {std::max({keep.max.x, an.x, bn.x}), std::max({keep.max.y, an.y, bn.y})};
  topt.keep_inside = keep;
  TrackResult tr = trackCurve(field, an, bn, topt, stop);
  for (Vec2& p : tr.points) p = map.toMap(p);
  if (!tr.points.empty()) tr.points.front() = leg.a;
  if (tr.status == StatusCode::Ok) tr.points.back() = leg.b;  // exact landing on the goal
  tr.length = polylineLength(tr.points);
  return tr;
}

}  // namespace hppm::common::detail
