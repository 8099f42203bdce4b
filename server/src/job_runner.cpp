#include "hppm/server/job_runner.hpp"

#include <cmath>
#include <exception>
#include <sstream>

#include "hppm/common/grid_map.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/server/rate_limiter.hpp"

namespace hppm::server {

using common::PlanResult;
using common::Status;
using common::StatusCode;

namespace {

bool knownCode(StatusCode code) {
  for (auto c : common::kAllStatusCodes) {
    if (c == code) return true;
  }
  return false;
}

bool finite(common::Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

}  // namespace

common::Status checkOutput(const PlanResult& result, const common::PlanRequest& request,
                           std::uint32_t max_path_points) {
  if (!knownCode(result.status)) {
    return {StatusCode::Internal, "planner returned unknown status code " +
                                      std::to_string(static_cast<unsigned>(result.status))};
  }
  if (result.status != StatusCode::Ok) return Status::ok();
  const auto& path = result.path;
  if (path.size() < 2) {
    return {StatusCode::InvalidPath,
            "ok result with " + std::to_string(path.size()) + " path points (need >= 2)"};
  }
  if (path.size() > max_path_points) {
    return {StatusCode::RequestTooLarge, "path has " + std::to_string(path.size()) +
                                             " points; limits.max_path_points is " +
                                             std::to_string(max_path_points)};
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!finite(path[i])) {
      return {StatusCode::InvalidPath, "path[" + std::to_string(i) + "] is not finite"};
    }
  }
  if (!(path.front() == request.start) || !(path.back() == request.goal)) {
    return {StatusCode::InvalidPath, "path does not run exactly from start to goal"};
  }
  const double len = common::polylineLength(path);
  if (!std::isfinite(result.length) || std::abs(result.length - len) > 1e-9 * std::max(1.0, len)) {
    std::ostringstream s;
    s.precision(17);
    s << "length " << result.length << " differs from the path's length " << len;
    return {StatusCode::InvalidPath, s.str()};
  }
  return Status::ok();
}

common::PlanResult runJob(PlannerBackend& backend, const PlanJob& job,
                          const common::StopCondition& stop, common::TaskExecutor& executor,
                          std::uint32_t max_path_points, RateLimitedLog* errors) noexcept {
  PlanResult result;
  std::string failure;
  try {
    result = backend.plan(job, stop, executor);
  } catch (const std::exception& e) {
    failure = std::string("planner threw: ") + e.what();
  } catch (...) {
    failure = "planner threw a non-standard exception";
  }
  const common::Strategy strategy = job.request.options.strategy;
  try {
    if (failure.empty()) {
      const Status st = checkOutput(result, job.request, max_path_points);
      if (!st) {
        failure = "output check failed: " + st.message();
        result = common::failedResult(st, strategy);
      } else if (job.grid && result.status == StatusCode::Ok) {
        // A map converted from an occupancy grid: the path must also keep the robot radius
        // from every blocked cell, checked exactly on the grid (an independent judge of the
        // circle cover, whatever the backend). A failure is a bug: internal, no path.
        if (Status g = job.grid->checker().checkPath(result.path, job.grid->robotRadius()); !g) {
          failure = "ok path failed the exact check on the occupancy grid (a bug): " + g.message();
          result = common::failedResult({StatusCode::Internal, failure}, strategy);
        }
      }
    } else {
      result = common::failedResult({StatusCode::Internal, failure}, strategy);
    }
    if (result.status != StatusCode::Ok) {
      result.path.clear();
      result.length = 0.0;
    }
    if (!failure.empty() && errors) {
      errors->error("req " + job.id.toString() + " map " + job.map_id + ": " + failure);
    }
  } catch (...) {
    // Only allocation can fail here; answer with the smallest possible result.
    result = PlanResult{};
    result.status = StatusCode::Internal;
  }
  return result;
}

}  // namespace hppm::server
