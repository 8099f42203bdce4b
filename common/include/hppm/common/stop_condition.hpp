#pragma once
/// @file stop_condition.hpp
/// Deadline and cancellation, polled by long computations (OMPL's termination condition,
/// Nav2's cancel checker). Thread-safe: one thread cancels, any thread polls.

#include <atomic>
#include <chrono>
#include <memory>

#include "hppm/common/status.hpp"

namespace hppm::common {

/// A shared cancellation flag. Copies share the flag.
class CancelToken {
 public:
  CancelToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void cancel() const noexcept { flag_->store(true, std::memory_order_relaxed); }
  bool cancelled() const noexcept { return flag_->load(std::memory_order_relaxed); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// Deadline + cancel token. Cheap to copy; poll check() every few steps.
class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// No deadline, never cancelled (unless `token` is).
  StopCondition() : deadline_(Clock::time_point::max()) {}
  StopCondition(Clock::time_point deadline, CancelToken token)
      : deadline_(deadline), token_(std::move(token)) {}

  /// Deadline `timeout` from now.
  static StopCondition after(std::chrono::nanoseconds timeout, CancelToken token = {}) {
    return {Clock::now() + timeout, std::move(token)};
  }

  /// A request's budget turned into its deadline: the instant `budget_ms` milliseconds after
  /// `from` (PlannerOptions::deadline_ms; the entry point that accepts a request calls this
  /// once: hppmd at receipt, `hppm plan` at the query's start). A budget that is not > 0
  /// (0 = none, NaN) or too large to represent gives time_point::max(): no deadline.
  static Clock::time_point deadlineAfter(Clock::time_point from, double budget_ms) noexcept {
    using Ms = std::chrono::duration<double, std::milli>;
    if (!(budget_ms > 0.0)) return Clock::time_point::max();
    // Within half the representable room the conversion to ticks cannot overflow; beyond it
    // (centuries) the deadline is as good as none.
    const double room_ms = std::chrono::duration_cast<Ms>(Clock::time_point::max() - from).count();
    if (!(budget_ms < 0.5 * room_ms)) return Clock::time_point::max();
    return from + std::chrono::duration_cast<Clock::duration>(Ms(budget_ms));
  }

  Clock::time_point deadline() const noexcept { return deadline_; }
  const CancelToken& token() const noexcept { return token_; }

  /// Ok while work may go on; else Cancelled or Timeout (cancellation wins).
  StatusCode check() const noexcept {
    if (token_.cancelled()) return StatusCode::Cancelled;
    if (deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) {
      return StatusCode::Timeout;
    }
    return StatusCode::Ok;
  }

 private:
  Clock::time_point deadline_;
  CancelToken token_;
};

}  // namespace hppm::common
