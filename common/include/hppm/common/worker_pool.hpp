#pragma once
/// @file worker_pool.hpp
/// A fixed-size thread pool that is also a TaskExecutor. Used by the server (request jobs
/// and their submap tasks share one pool) and by `hppm plan --local`.
///
/// runAll() called from inside a pool task does not deadlock: the caller runs queued tasks
/// of its own batch while it waits ("helping"), so nested parallelism is safe with any
/// number of workers, including 1.
///
/// Idle workers poll the queue briefly before sleeping, and keep polling while a keep-warm
/// scope is open (TaskExecutor::keepWarm(): planRobust opens one per large-map query), so the
/// query's successive batches find them awake; that costs a core per idle worker meanwhile.

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "hppm/common/task_executor.hpp"

namespace hppm::common {

class WorkerPool final : public TaskExecutor {
 public:
  /// Starts `threads` workers (>= 1).
  explicit WorkerPool(unsigned threads);
  /// Finishes queued work, then joins the workers.
  ~WorkerPool() override;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Enqueues a fire-and-forget job (must not throw). Thread-safe. A job that throws anyway
  /// does not kill its worker: the exception is swallowed and counted (jobExceptions()).
  void post(std::function<void()> job);

  /// TaskExecutor: runs the batch on the pool (the caller helps); returns when all are done.
  /// If tasks throw, every task still runs, and then the first exception is rethrown here,
  /// on the calling thread (the workers are unaffected).
  void runAll(std::vector<std::function<void()>>& tasks) override;
  unsigned concurrency() const override;

  /// Jobs queued but not yet started (approximate, for status reports).
  std::size_t pending() const;

  /// Number of post()ed jobs that threw (swallowed by the worker's firewall). Thread-safe.
  std::size_t jobExceptions() const;

  /// Keep-warm scopes open now (TaskExecutor::keepWarm()). While it is non-zero, idle
  /// workers poll the queue (spinning on a core each) instead of sleeping. Thread-safe.
  std::size_t warmScopes() const;
  /// Workers asleep on the pool's condition variable now (for tests and status). Thread-safe.
  std::size_t sleepingWorkers() const;

 private:
  /// Counts the scope in; the returned token counts it out when released. Wakes sleeping
  /// workers when it is the first open scope.
  std::shared_ptr<void> openWarmScope() override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hppm::common
