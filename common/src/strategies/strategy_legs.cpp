#include "strategies/strategy_legs.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>

#include "numerics/repulsion.hpp"
#include "planner/prepared_map_data.hpp"
#include "strategies/strategy_aux.hpp"

namespace hppm::common::detail {

namespace {

LegOutcome runOne(const PreparedMap& map, const CircleIndex& index, const LegTask& task,
                  const PlannerOptions& options, const StopCondition& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  LegOutcome out;
  const PreparedMapData& d = map.data();
  // Local confined map: exactly the circles meeting the region, in the normalised frame.
  const std::vector<std::uint32_t> ids = circlesInRegion(index, task.roi);
  std::vector<Circle> local;
  local.reserve(ids.size());
  for (const std::uint32_t k : ids) local.push_back(d.norm_circles[k]);
  out.obstacles = static_cast<std::uint32_t>(local.size());

  const Vec2 an = d.toNormalised(task.a), bn = d.toNormalised(task.b);
  Bounds roi_n{d.toNormalised(task.roi.min), d.toNormalised(task.roi.max)};
  const RepulsionOverrides overrides{options.obstacle_repulsion, options.wall_repulsion};
  // The leg field of makeLegField (clusters touching the region's edge take the sign of the
  // wall they touch; walls split where the line AB crosses them), with the variant's factor
  // on the obstacle repulsions.
  std::vector<double> p = obstacleRepulsions(local, an, bn, overrides, &roi_n);
  for (double& v : p) v *= task.repulsion_scale;
  const std::vector<SuperellipseWall> walls = legWalls(roi_n, an, bn, overrides);
  const ObstacleField field(local, p, walls);

  TrackOptions topt;
  topt.max_steps = task.max_steps != 0 ? task.max_steps : options.max_steps;
  topt.initial_step = options.initial_step;
  // Rounding of the normalisation may put an end point a hair outside the region.
  Bounds keep = roi_n;
  keep.min = {std::min({keep.min.x, an.x, bn.x}), std::min({keep.min.y, an.y, bn.y})};
  keep.max = {std::max({keep.max.x, an.x, bn.x}), std::max({keep.max.y, an.y, bn.y})};
  topt.keep_inside = keep;
  out.track = trackCurve(field, an, bn, topt, stop);
  for (Vec2& q : out.track.points) q = d.toMap(q);
  if (!out.track.points.empty()) out.track.points.front() = task.a;
  if (out.track.status == StatusCode::Ok) {
    out.track.points.back() = task.b;
    // Independent exact check against the WHOLE map (not only the local circles).
    out.exact = true;
    for (std::size_t k = 1; k < out.track.points.size() && out.exact; ++k) {
      out.exact = index.segmentFree(out.track.points[k - 1], out.track.points[k]);
    }
    if (!out.exact) out.track.reason = "traced curve failed the exact segment check";
  }
  out.track.length = polylineLength(out.track.points);
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

std::vector<LegOutcome> runLegs(const PreparedMap& map, const CircleIndex& index,
                                const std::vector<LegTask>& tasks, const PlannerOptions& options,
                                const StopCondition& stop, TaskExecutor& executor) {
  std::vector<LegOutcome> out(tasks.size());
  std::vector<std::function<void()>> jobs;
  jobs.reserve(tasks.size());
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    jobs.emplace_back([&, k]() noexcept {
      try {
        out[k] = runOne(map, index, tasks[k], options, stop);
      } catch (const std::exception& e) {
        out[k] = LegOutcome{};
        out[k].track.status = StatusCode::Internal;
        out[k].track.reason = std::string("leg task threw: ") + e.what();
      } catch (...) {
        out[k] = LegOutcome{};
        out[k].track.status = StatusCode::Internal;
        out[k].track.reason = "leg task threw an unknown exception";
      }
    });
  }
  executor.runAll(jobs);
  return out;
}

SubmapStats legStats(std::uint32_t id, const LegTask& task, const LegOutcome& outcome) {
  SubmapStats s;
  s.id = id;
  s.start = task.a;
  s.goal = task.b;
  s.obstacles = outcome.obstacles;
  s.steps = outcome.track.steps;
  s.time_ms = outcome.time_ms;
  s.status = outcome.track.status == StatusCode::Ok && !outcome.exact ? StatusCode::InvalidPath
                                                                      : outcome.track.status;
  s.length = outcome.usable() ? outcome.track.length : 0.0;
  return s;
}

}  // namespace hppm::common::detail
