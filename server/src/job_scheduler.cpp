#include "hppm/server/job_scheduler.hpp"

#include "hppm/server/job_runner.hpp"
#include "hppm/server/rate_limiter.hpp"

namespace hppm::server {

JobScheduler::JobScheduler(Post post, common::TaskExecutor& executor, std::size_t capacity,
                           PlannerBackend& backend, std::uint32_t max_path_points, ReplySink sink,
                           RateLimitedLog* errors)
    : post_(std::move(post)),
      executor_(executor),
      backend_(backend),
      max_path_points_(max_path_points),
      sink_(std::move(sink)),
      errors_(errors),
      queue_(capacity) {}

JobScheduler::~JobScheduler() {
  stopAccepting();
  cancelAll();
  waitIdle(Clock::time_point::max());
}

JobScheduler::Admission JobScheduler::submit(PlanJob job) {
  {
    std::lock_guard lock(mutex_);
    if (!accepting_) return Admission::ShuttingDown;
    // Counted before the push so a fast worker cannot finish it before it is counted.
    ++outstanding_;
  }
  if (!queue_.tryPush(job)) {
    std::lock_guard lock(mutex_);
    --outstanding_;
    idle_.notify_all();
    return Admission::Busy;
  }
  try {
    post_([this] { runOne(); });
  } catch (...) {
    // The pool could not take the task (allocation): run it here so the job is answered.
    runOne();
  }
  return Admission::Accepted;
}

void JobScheduler::runOne() noexcept {
  auto job = queue_.tryPop();
  if (!job) return;  // cannot happen: one task is posted per accepted job
  const common::StopCondition stop(job->deadline, cancel_);
  common::PlanResult result = runJob(backend_, *job, stop, executor_, max_path_points_, errors_);
  try {
    sink_(*job, std::move(result));
  } catch (const std::exception& e) {
    if (errors_) errors_->error("req " + job->id.toString() + ": reply failed: " + e.what());
  } catch (...) {
    if (errors_) errors_->error("req " + job->id.toString() + ": reply failed");
  }
  std::lock_guard lock(mutex_);
  --outstanding_;
  if (outstanding_ == 0) idle_.notify_all();
}

void JobScheduler::stopAccepting() {
  std::lock_guard lock(mutex_);
  accepting_ = false;
}

void JobScheduler::cancelAll() {
  cancel_.cancel();
}

bool JobScheduler::waitIdle(Clock::time_point until) {
  std::unique_lock lock(mutex_);
  if (until == Clock::time_point::max()) {
    idle_.wait(lock, [&] { return outstanding_ == 0; });
    return true;
  }
  return idle_.wait_until(lock, until, [&] { return outstanding_ == 0; });
}

std::size_t JobScheduler::outstanding() const {
  std::lock_guard lock(mutex_);
  return outstanding_;
}

}  // namespace hppm::server
