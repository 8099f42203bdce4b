#pragma once
/// @file job_scheduler.hpp
/// Admission and execution of accepted plan jobs: a bounded queue in front of the worker
/// pool (full => `Busy` at once), one shared cancel token for shutdown, and a count of
/// accepted jobs not yet answered so shutdown can wait until every one has its reply.
///
/// Each accepted job posts exactly one "run the oldest queued job" task to the pool, so the
/// queue depth is the number of accepted jobs no worker has started; the pool's own queue
/// also carries the submap tasks that running jobs fan out (the pool is their executor).

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>

#include "hppm/common/plan_result.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/server/bounded_queue.hpp"
#include "hppm/server/plan_job.hpp"
#include "hppm/server/planner_backend.hpp"

namespace hppm::server {

class RateLimitedLog;

/// Thread-safe.
class JobScheduler {
 public:
  using Clock = std::chrono::steady_clock;
  /// Receives every accepted job's result exactly once, on a worker thread.
  using ReplySink = std::function<void(const PlanJob&, common::PlanResult&&)>;
  /// Posts a fire-and-forget task to the worker pool (common::WorkerPool::post).
  using Post = std::function<void(std::function<void()>)>;

  enum class Admission { Accepted, Busy, ShuttingDown };

  /// `executor` runs the submap tasks of a job (the same pool `post` feeds).
  JobScheduler(Post post, common::TaskExecutor& executor, std::size_t capacity,
               PlannerBackend& backend, std::uint32_t max_path_points, ReplySink sink,
               RateLimitedLog* errors);
  /// Cancels what is left and waits until every accepted job has replied.
  ~JobScheduler();
  JobScheduler(const JobScheduler&) = delete;
  JobScheduler& operator=(const JobScheduler&) = delete;

  /// Accepts the job unless the queue is full (Busy) or shutdown began (ShuttingDown).
  /// On refusal the job is not run and the sink is not called: the caller replies.
  Admission submit(PlanJob job);

  /// Refuses every later submit() with ShuttingDown. Accepted jobs still run.
  void stopAccepting();
  /// Cancels every accepted job (running ones see Cancelled at their next poll; queued ones
  /// start, see the token and reply Cancelled at once).
  void cancelAll();
  /// Waits until every accepted job has been answered or `until` passes.
  /// @return true when none is left.
  bool waitIdle(Clock::time_point until);

  std::size_t queued() const { return queue_.size(); }
  std::size_t capacity() const noexcept { return queue_.capacity(); }
  /// Accepted and not yet answered (queued + running).
  std::size_t outstanding() const;

 private:
  void runOne() noexcept;

  Post post_;
  common::TaskExecutor& executor_;
  PlannerBackend& backend_;
  const std::uint32_t max_path_points_;
  ReplySink sink_;
  RateLimitedLog* errors_;
  common::CancelToken cancel_;
  BoundedQueue<PlanJob> queue_;
  mutable std::mutex mutex_;
  std::condition_variable idle_;
  std::size_t outstanding_ = 0;
  bool accepting_ = true;
};

}  // namespace hppm::server
