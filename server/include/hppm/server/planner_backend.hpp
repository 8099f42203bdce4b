#pragma once
/// @file planner_backend.hpp
/// What the workers call to plan: the real HPPM planner, or a fault-injecting wrapper that
/// returns any status code on demand so system tests can drive every code end to end
/// (Nav2's error-code plugin idea). The fault backend is enabled only by an explicit
/// `--fault-injection` flag or `"fault_injection": true` in the config.

#include <memory>
#include <string_view>

#include "hppm/common/plan_result.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/server/plan_job.hpp"

namespace hppm::server {

/// A planner the workers call. plan() may throw: the job runner catches everything.
class PlannerBackend {
 public:
  virtual ~PlannerBackend() = default;
  /// Short name for logs ("hppm", "fault-injecting").
  virtual std::string_view name() const noexcept = 0;
  /// True when the backend serves `map_id` itself, without a registry map (fault ids).
  virtual bool servesWithoutMap(std::string_view map_id) const noexcept;
  /// Plans `job`. `stop` carries the job's deadline and the server's cancel token;
  /// submap tasks run on `executor` (the server's worker pool).
  virtual common::PlanResult plan(const PlanJob& job, const common::StopCondition& stop,
                                  common::TaskExecutor& executor) = 0;
};

/// The real planner: common::plan() on the job's prepared map, or common::planOnGrid() when
/// the map was imported from an occupancy grid.
class CorePlannerBackend final : public PlannerBackend {
 public:
  std::string_view name() const noexcept override { return "hppm"; }
  common::PlanResult plan(const PlanJob& job, const common::StopCondition& stop,
                          common::TaskExecutor& executor) override;
};

/// Wraps a real backend. Map ids starting with "fault-" select a fault; others go to the
/// wrapped backend unchanged:
///   fault-<code> | fault-<name>   that status (number like 203 or name like "timeout");
///                                 for ok: the straight segment start -> goal
///   fault-sleep-<ms>              waits <ms> (polling the stop condition: Timeout or
///                                 Cancelled when it trips), then ok as above
///   fault-throw                   throws std::runtime_error (runner maps it to internal)
///   fault-throw-other             throws a non-std exception (an int)
///   fault-bad-path                ok with a non-finite point (output check rejects it)
///   fault-huge-path               ok with more points than any limit allows
/// Any other "fault-..." id gives invalid_request naming the id.
class FaultInjectingBackend final : public PlannerBackend {
 public:
  explicit FaultInjectingBackend(std::unique_ptr<PlannerBackend> real);
  std::string_view name() const noexcept override { return "fault-injecting"; }
  bool servesWithoutMap(std::string_view map_id) const noexcept override;
  common::PlanResult plan(const PlanJob& job, const common::StopCondition& stop,
                          common::TaskExecutor& executor) override;

  /// The "fault-" prefix.
  static constexpr std::string_view kPrefix = "fault-";

 private:
  std::unique_ptr<PlannerBackend> real_;
};

/// Parses a status given as a number ("203") or a snake_case name ("timeout").
/// @return whether `text` names a StatusCode; the code in `out`.
[[nodiscard]] bool parseStatusCode(std::string_view text, common::StatusCode& out) noexcept;

}  // namespace hppm::server
