// Direct strategy: one HPPM curve A -> B on the whole map (paper sections III-IV).
#include <chrono>

#include "planner/prepared_map_data.hpp"
#include "strategies/leg_tracer.hpp"
#include "strategies/strategies.hpp"

namespace hppm::common::detail {

PlanResult planDirect(const PreparedMapData& map, const PlanRequest& request,
                      const StopCondition& stop, TaskExecutor& /*executor*/) {
  PlanResult res;
  res.strategy = Strategy::Direct;
  const auto t0 = std::chrono::steady_clock::now();
  // The whole map, confined by its bounds; the field shares the map's normalised grid.
  const Leg leg{request.start, request.goal, map.norm_circles, map.norm_bounds, 1.0, 0,
                map.norm_grid};
  TrackResult tr = traceLeg(map, leg, request.options, stop);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  SubmapStats sub;
  sub.id = 0;
  sub.start = request.start;
  sub.goal = request.goal;
  sub.obstacles = static_cast<std::uint32_t>(map.norm_circles.size());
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
