#include "hppm/server/planner_backend.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "hppm/common/grid_map.hpp"
#include "hppm/common/limits.hpp"
#include "hppm/common/planner.hpp"

namespace hppm::server {

using common::PlanResult;
using common::StatusCode;

bool PlannerBackend::servesWithoutMap(std::string_view) const noexcept {
  return false;
}

PlanResult CorePlannerBackend::plan(const PlanJob& job, const common::StopCondition& stop,
                                    common::TaskExecutor& executor) {
  if (!job.map) {
    return common::failedResult({StatusCode::Internal, "job has no prepared map"},
                                job.request.options.strategy);
  }
  if (job.grid) return common::planOnGrid(*job.grid, job.request, stop, executor);
  return common::plan(*job.map, job.request, stop, executor);
}

bool parseStatusCode(std::string_view text, common::StatusCode& out) noexcept {
  unsigned value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  const bool numeric = !text.empty() && ec == std::errc() && ptr == end;
  for (auto code : common::kAllStatusCodes) {
    if ((numeric && static_cast<unsigned>(code) == value) ||
        (!numeric && common::statusName(code) == text)) {
      out = code;
      return true;
    }
  }
  return false;
}

FaultInjectingBackend::FaultInjectingBackend(std::unique_ptr<PlannerBackend> real)
    : real_(std::move(real)) {}

bool FaultInjectingBackend::servesWithoutMap(std::string_view map_id) const noexcept {
  return map_id.substr(0, kPrefix.size()) == kPrefix;
}

namespace {

PlanResult straightOk(const PlanJob& job, std::string message) {
  PlanResult r;
  r.status = StatusCode::Ok;
  r.path = {job.request.start, job.request.goal};
  r.length = common::distance(job.request.start, job.request.goal);
  r.strategy = job.request.options.strategy;
  r.message = std::move(message);
  common::SubmapStats s;
  s.start = job.request.start;
  s.goal = job.request.goal;
  s.length = r.length;
  r.submaps.push_back(s);
  return r;
}

PlanResult unknownFault(const PlanJob& job) {
  return common::failedResult({StatusCode::InvalidRequest, "unknown fault \"" + job.map_id + "\""},
                              job.request.options.strategy);
}

}  // namespace

PlanResult FaultInjectingBackend::plan(const PlanJob& job, const common::StopCondition& stop,
                                       common::TaskExecutor& executor) {
  if (!servesWithoutMap(job.map_id)) {
    if (!real_) throw std::logic_error("fault backend without a real backend");
    return real_->plan(job, stop, executor);
  }
  const std::string_view fault = std::string_view(job.map_id).substr(kPrefix.size());
  const auto started = std::chrono::steady_clock::now();
  PlanResult r;
  if (fault == "throw") throw std::runtime_error("injected exception");
  if (fault == "throw-other") throw 42;
  if (fault == "bad-path") {
    r = straightOk(job, "");
    r.path.insert(r.path.begin() + 1, common::Vec2{std::numeric_limits<double>::quiet_NaN(), 0});
    return r;
  }
  if (fault == "huge-path") {
    r = straightOk(job, "");
    constexpr std::size_t kPoints = common::kMaxWirePathPoints + 1;  // over the wire bound
    common::Polyline path(kPoints);
    for (std::size_t i = 0; i < kPoints; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(kPoints - 1);
      path[i] = job.request.start + t * (job.request.goal - job.request.start);
    }
    path.front() = job.request.start;
    path.back() = job.request.goal;
    r.path = std::move(path);
    r.length = common::polylineLength(r.path);
    return r;
  }
  constexpr std::string_view kSleep = "sleep-";
  if (fault.substr(0, kSleep.size()) == kSleep) {
    unsigned ms = 0;
    const auto digits = fault.substr(kSleep.size());
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), ms);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size()) {
      return unknownFault(job);
    }
    const auto until = started + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < until) {
      if (const auto c = stop.check(); c != StatusCode::Ok) {
        return common::failedResult(
            {c, std::string("injected sleep stopped: ") + std::string(common::statusName(c))},
            job.request.options.strategy);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    r = straightOk(job, "");
    r.time_ms = static_cast<double>(ms);
    return r;
  }
  StatusCode code{};
  if (!parseStatusCode(fault, code)) return unknownFault(job);
  if (code == StatusCode::Ok) return straightOk(job, "");
  return common::failedResult({code, "injected fault: " + std::string(common::statusName(code))},
                              job.request.options.strategy);
}

}  // namespace hppm::server
