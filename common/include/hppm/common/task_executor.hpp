#pragma once
/// @file task_executor.hpp
/// How a planning strategy runs independent submap tasks in parallel without knowing who
/// owns the threads: the server passes its worker pool, `hppm plan --local` a local
/// WorkerPool, tests an InlineExecutor.

#include <functional>
#include <vector>

namespace hppm::common {

/// Runs a batch of independent tasks and returns when all have finished.
/// Implementations must let the calling thread help run the batch, so a task running on a
/// pool worker may itself call runAll() without deadlocking the pool. Tasks must not throw
/// (wrap them); runAll is thread-safe.
class TaskExecutor {
 public:
  virtual ~TaskExecutor() = default;
  virtual void runAll(std::vector<std::function<void()>>& tasks) = 0;
  /// Number of threads that may run tasks at once (>= 1).
  virtual unsigned concurrency() const = 0;
};

/// Runs tasks one after another on the calling thread.
class InlineExecutor final : public TaskExecutor {
 public:
  void runAll(std::vector<std::function<void()>>& tasks) override {
    for (auto& t : tasks) t();
  }
  unsigned concurrency() const override { return 1; }
};

}  // namespace hppm::common
