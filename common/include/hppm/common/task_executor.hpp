#pragma once
/// @file task_executor.hpp
/// How a planning strategy runs independent submap tasks in parallel without knowing who
/// owns the threads: the server passes its worker pool, `hppm plan --local` a local
/// WorkerPool, tests an InlineExecutor.

#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace hppm::common {

/// Runs a batch of independent tasks and returns when all have finished.
/// Implementations must let the calling thread help run the batch, so a task running on a
/// pool worker may itself call runAll() without deadlocking the pool. Tasks must not throw
/// (wrap them); runAll is thread-safe.
class TaskExecutor {
 public:
  class KeepWarm;

  virtual ~TaskExecutor() = default;
  virtual void runAll(std::vector<std::function<void()>>& tasks) = 0;
  /// Number of threads that may run tasks at once (>= 1).
  virtual unsigned concurrency() const = 0;

  /// Opens a keep-warm scope: until it is destroyed, the executor's idle threads stay ready
  /// for the next runAll() (a WorkerPool's idle workers poll instead of sleeping), because
  /// the caller is about to hand over several batches separated by short serial stretches.
  /// It changes only when tasks start, never what they compute. It costs CPU: open it only
  /// around work whose batches are worth it (planRobust: a query on a large map). Scopes
  /// nest and may be opened from any thread, including from inside a task; thread-safe.
  [[nodiscard]] KeepWarm keepWarm();

 protected:
  /// Called by keepWarm(). Returns what the scope holds while it is open; the scope closes
  /// when that is released (which may happen after the executor is gone).
  /// The default (no threads to keep warm) holds nothing.
  virtual std::shared_ptr<void> openWarmScope() { return nullptr; }
};

/// A keep-warm scope (TaskExecutor::keepWarm()); move-only, closes on destruction. It may
/// outlive its executor: closing it then does nothing.
class TaskExecutor::KeepWarm {
 public:
  KeepWarm() = default;
  KeepWarm(KeepWarm&&) noexcept = default;
  KeepWarm& operator=(KeepWarm&&) noexcept = default;
  KeepWarm(const KeepWarm&) = delete;
  KeepWarm& operator=(const KeepWarm&) = delete;
  ~KeepWarm() = default;
  /// Whether this scope keeps an executor's threads warm (false for InlineExecutor's).
  bool active() const { return token_ != nullptr; }

 private:
  friend class TaskExecutor;
  explicit KeepWarm(std::shared_ptr<void> token) : token_(std::move(token)) {}
  std::shared_ptr<void> token_;
};

inline TaskExecutor::KeepWarm TaskExecutor::keepWarm() {
  return KeepWarm(openWarmScope());
}

/// Runs tasks one after another on the calling thread.
class InlineExecutor final : public TaskExecutor {
 public:
  void runAll(std::vector<std::function<void()>>& tasks) override {
    for (auto& t : tasks) t();
  }
  unsigned concurrency() const override { return 1; }
};

}  // namespace hppm::common
