#pragma once
// Test doubles for the planner backend interface.
#include <condition_variable>
#include <functional>
#include <mutex>

#include "hppm/server/planner_backend.hpp"

namespace hppm::server::testing {

/// Calls a function.
class ScriptedBackend final : public PlannerBackend {
 public:
  using Fn = std::function<common::PlanResult(const PlanJob&, const common::StopCondition&)>;
  explicit ScriptedBackend(Fn fn) : fn_(std::move(fn)) {}
  std::string_view name() const noexcept override { return "scripted"; }
  common::PlanResult plan(const PlanJob& job, const common::StopCondition& stop,
                          common::TaskExecutor&) override {
    return fn_(job, stop);
  }

 private:
  Fn fn_;
};

/// Blocks every plan() until open() or until the stop condition trips; then answers Ok with
/// the straight segment (or the stop code).
class GateBackend final : public PlannerBackend {
 public:
  std::string_view name() const noexcept override { return "gate"; }
  common::PlanResult plan(const PlanJob& job, const common::StopCondition& stop,
                          common::TaskExecutor&) override {
    std::unique_lock lock(mutex_);
    ++started_;
    cv_.notify_all();
    common::PlanResult r;
    while (!open_) {
      if (const auto c = stop.check(); c != common::StatusCode::Ok) {
        r.status = c;
        return r;
      }
      cv_.wait_for(lock, std::chrono::milliseconds(1));
    }
    r.status = common::StatusCode::Ok;
    r.path = {job.request.start, job.request.goal};
    r.length = common::polylineLength(r.path);
    return r;
  }
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    cv_.notify_all();
  }
  void waitStarted(int n) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return started_ >= n; });
  }
  int started() {
    std::lock_guard lock(mutex_);
    return started_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = false;
  int started_ = 0;
};

}  // namespace hppm::server::testing
