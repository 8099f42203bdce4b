// Direct strategy: one HPPM curve A -> B on the whole map (paper sections III-IV).
#include <chrono>

#include "numerics/repulsion.hpp"
#include "planner/prepared_map_data.hpp"
#include "strategies/strategies.hpp"

namespace hppm::common::detail {

TrackResult traceLeg(const PreparedMap& map, Vec2 a, Vec2 b, std::span<const Circle> norm_circles,
                     const Bounds* confine_norm, const PlannerOptions& options,
                     const StopCondition& stop) {
  const PreparedMapData& d = map.data();
  const Bounds confine = confine_norm != nullptr ? *confine_norm : d.norm_bounds;
  const Vec2 an = d.toNormalised(a);
  const Vec2 bn = d.toNormalised(b);
  const RepulsionOverrides overrides{options.obstacle_repulsion, options.wall_repulsion};
  // The whole map's circles: share the prepared map's grid for the chord test.
  const bool whole_map =
      norm_circles.data() == d.norm_circles.data() && norm_circles.size() == d.norm_circles.size();
  const ObstacleField field =
      makeLegField(norm_circles, &confine, an, bn, overrides, whole_map ? d.norm_grid : nullptr);
  TrackOptions topt;
  topt.max_steps = options.max_steps;
  topt.initial_step = options.initial_step;
  // Rounding of the normalisation may put an endpoint on the bounds a hair outside.
  Bounds keep = confine;
  keep.min = {std::min(keep.min.x, std::min(an.x, bn.x)),
              std::min(keep.min.y, std::min(an.y, bn.y))};
  keep.max = {std::max(keep.max.x, std::max(an.x, bn.x)),
              std::max(keep.max.y, std::max(an.y, bn.y))};
  topt.keep_inside = keep;
  TrackResult tr = trackCurve(field, an, bn, topt, stop);
  for (Vec2& p : tr.points) p = d.toMap(p);
  if (!tr.points.empty()) tr.points.front() = a;
  if (tr.status == StatusCode::Ok) tr.points.back() = b;  // exact landing on the goal
  tr.length = polylineLength(tr.points);
  return tr;
}

PlanResult planDirect(const PreparedMap& map, const PlanRequest& request, const StopCondition& stop,
                      TaskExecutor& /*executor*/) {
  PlanResult res;
  res.strategy = Strategy::Direct;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Circle>& circles = map.data().norm_circles;
  TrackResult tr =
      traceLeg(map, request.start, request.goal, circles, nullptr, request.options, stop);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  SubmapStats sub;
  sub.id = 0;
  sub.start = request.start;
  sub.goal = request.goal;
  sub.obstacles = static_cast<std::uint32_t>(circles.size());
  sub.steps = tr.steps;
  sub.time_ms = ms;
  sub.status = tr.status;
  sub.length = tr.status == StatusCode::Ok ? tr.length : 0.0;
  res.submaps.push_back(sub);
  res.steps = tr.steps;
  res.status = tr.status;
  if (tr.status == StatusCode::Ok) {
    res.path = std::move(tr.points);
    res.length = polylineLength(res.path);
  } else {
    res.message = "direct HPPM curve: " + tr.reason;
    res.failed_tracks.push_back({std::move(tr.points), tr.status, tr.reason});
  }
  return res;
}

}  // namespace hppm::common::detail
