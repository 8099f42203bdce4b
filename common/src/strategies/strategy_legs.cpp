#include "strategies/strategy_legs.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>

#include "planner/prepared_map_data.hpp"
#include "strategies/leg_tracer.hpp"
#include "strategies/strategy_aux.hpp"
#include "strategies/strategy_shorten.hpp"

namespace hppm::common::detail {

namespace {

// The leg traced by HPPM on its local confined map, then checked exactly (and shortened when
// the task asks).
void traceOnLocalMap(const PreparedMapData& map, const CircleIndex& index, const LegTask& task,
                     const PlannerOptions& options, const StopCondition& stop, LegOutcome& out) {
  // Local confined map: exactly the circles meeting the region, in the normalised frame.
  const std::vector<std::uint32_t> ids = circlesInRegion(index, task.roi);
  std::vector<Circle> local;
  local.reserve(ids.size());
  for (const std::uint32_t k : ids) local.push_back(map.norm_circles[k]);
  out.obstacles = static_cast<std::uint32_t>(local.size());

  const Bounds roi_n{map.toNormalised(task.roi.min), map.toNormalised(task.roi.max)};
  out.track =
      traceLeg(map, {task.a, task.b, local, roi_n, task.repulsion_scale, task.max_steps, nullptr},
               options, stop);
  if (out.track.status == StatusCode::Ok) {
    // Exact check against the WHOLE map (not only the local circles): the strategies'
    // circle index with their clearance.
    out.exact = true;
    for (std::size_t k = 1; k < out.track.points.size() && out.exact; ++k) {
      out.exact = index.segmentFree(out.track.points[k - 1], out.track.points[k]);
    }
    if (!out.exact) out.track.reason = "traced curve failed the exact segment check";
    if (out.exact && task.shorten) {
      // shortenPath keeps an exactly free polyline exactly free (every change is checked).
      out.track.points = shortenPath(out.track.points, index, stop);
      out.track.length = polylineLength(out.track.points);
    }
  }
}

LegOutcome runOne(const PreparedMapData& map, const CircleIndex& index, const LegTask& task,
                  const PlannerOptions& options, const StopCondition& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  LegOutcome out;
  if (task.straight_when_free && index.segmentFree(task.a, task.b)) {
    out.track.status = StatusCode::Ok;
    out.track.points = {task.a, task.b};
    out.track.lambdas = {0.0, 1.0};
    out.track.length = distance(task.a, task.b);
    out.exact = true;
  } else {
    traceOnLocalMap(map, index, task, options, stop, out);
  }
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

std::vector<LegOutcome> runLegs(const PreparedMapData& map, const CircleIndex& index,
                                const std::vector<LegTask>& tasks, const PlannerOptions& options,
                                const StopCondition& stop, TaskExecutor& executor) {
  std::vector<LegOutcome> out(tasks.size());
  // Longest legs first (their region, and so their local map and curve, is the largest): the
  // threads claim jobs in order, and a long leg claimed last would keep one thread busy while
  // the others wait. Each job writes only its own slot, so the order changes no outcome.
  std::vector<std::size_t> order(tasks.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return distance(tasks[i].a, tasks[i].b) > distance(tasks[j].a, tasks[j].b);
  });
  std::vector<std::function<void()>> jobs;
  jobs.reserve(tasks.size());
  for (const std::size_t k : order) {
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
