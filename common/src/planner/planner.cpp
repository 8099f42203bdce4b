// The planning façade: validate, dispatch by strategy, validate the path, fill statistics.
#include "hppm/common/planner.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <string>

#include "core/number_text.hpp"
#include "hppm/common/path_validator.hpp"
#include "planner/prepared_map_data.hpp"
#include "strategies/strategies.hpp"

namespace hppm::common {
namespace {

using detail::numberText;

Status checkPoint(const PreparedMap& map, Vec2 p, const char* name, StatusCode not_free) {
  const std::string n(name);
  if (!std::isfinite(p.x)) {
    return {StatusCode::InvalidRequest, n + ".x: must be finite (got " + numberText(p.x) + ")"};
  }
  if (!std::isfinite(p.y)) {
    return {StatusCode::InvalidRequest, n + ".y: must be finite (got " + numberText(p.y) + ")"};
  }
  const std::string where = n + " (" + numberText(p.x) + ", " + numberText(p.y) + ")";
  const Bounds& b = map.space().bounds;
  if (!b.contains(p)) {
    return {not_free, where + " lies outside the bounds [" + numberText(b.min.x) + ", " +
                          numberText(b.max.x) + "] x [" + numberText(b.min.y) + ", " +
                          numberText(b.max.y) + "] (shrunk by the robot radius)"};
  }
  if (const std::ptrdiff_t c = detail::PreparedMapAccess::data(map).grid.firstContaining(p);
      c >= 0) {
    return {not_free,
            where + " lies inside circles[" + std::to_string(c) + "] (grown by the robot radius)"};
  }
  return Status::ok();
}

PlanResult dispatch(const PreparedMap& prepared, const PlanRequest& request,
                    const StopCondition& stop, TaskExecutor& executor) {
  const detail::PreparedMapData& map = detail::PreparedMapAccess::data(prepared);
  switch (request.options.strategy) {
    case Strategy::Paper:
      return detail::planPaper(map, request, stop, executor);
    case Strategy::Robust:
      return detail::planRobust(map, request, stop, executor);
    case Strategy::Direct:
      break;
  }
  return detail::planDirect(map, request, stop, executor);
}

}  // namespace

Status validateRequest(const PreparedMap& map, const PlanRequest& request) {
  if (Status s = validateOptions(request.options); !s) return s;
  if (Status s = checkPoint(map, request.start, "start", StatusCode::StartNotFree); !s) return s;
  if (Status s = checkPoint(map, request.goal, "goal", StatusCode::GoalNotFree); !s) return s;
  return Status::ok();
}

PlanResult plan(const PreparedMap& map, const PlanRequest& request, const StopCondition& stop,
                TaskExecutor& executor) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult res;
  res.strategy = request.options.strategy;
  try {
    if (Status s = validateRequest(map, request); !s) {
      res = failedResult(s, request.options.strategy);
    } else if (request.start == request.goal) {
      res.status = StatusCode::Ok;
      res.path = {request.start, request.goal};
    } else {
      res = dispatch(map, request, stop, executor);
    }
    if (res.status == StatusCode::Ok) {
      // Never return an invalid path: the independent final check (path_validator.hpp) of
      // whatever the strategy made.
      if (Status v = validatePath(map, res.path, request.start, request.goal); !v) {
        res.failed_tracks.push_back({std::move(res.path), StatusCode::InvalidPath, v.message()});
        res.path.clear();
        res.status = StatusCode::InvalidPath;
        res.message = "path failed validation: " + v.message();
      }
    } else {
      res.path.clear();
    }
  } catch (const std::exception& e) {
    res = failedResult({StatusCode::Internal, std::string("internal error: ") + e.what()},
                       request.options.strategy);
  } catch (...) {
    res = failedResult({StatusCode::Internal, "internal error: unknown exception"},
                       request.options.strategy);
  }
  res.length = res.status == StatusCode::Ok ? polylineLength(res.path) : 0.0;
  res.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace hppm::common
