#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "hppm/common/worker_pool.hpp"
#include "hppm/server/job_scheduler.hpp"
#include "test_backends.hpp"

namespace hppm::server {
namespace {

using common::StatusCode;
using testing::GateBackend;
using Admission = JobScheduler::Admission;

/// Collects every reply the scheduler sends, by seq.
struct Replies {
  std::mutex mutex;
  std::map<std::uint64_t, std::vector<StatusCode>> by_seq;
  JobScheduler::ReplySink sink() {
    return [this](const PlanJob& job, common::PlanResult&& r) {
      std::lock_guard lock(mutex);
      by_seq[job.id.seq].push_back(r.status);
    };
  }
};

PlanJob job(std::uint64_t seq) {
  PlanJob j;
  j.id.seq = seq;
  j.map_id = "m";
  j.request.start = {0.1, 0.1};
  j.request.goal = {0.9, 0.9};
  j.received = PlanJob::Clock::now();
  j.deadline = j.received + std::chrono::hours(1);
  return j;
}

struct Fixture {
  explicit Fixture(unsigned workers, std::size_t capacity)
      : pool(workers),
        scheduler([this](std::function<void()> t) { pool.post(std::move(t)); }, pool, capacity,
                  gate, 1000, replies.sink(), nullptr) {}
  GateBackend gate;
  Replies replies;
  common::WorkerPool pool;
  JobScheduler scheduler;
};

TEST(JobScheduler, FullQueueAnswersBusyAndLosesNoAcceptedJob) {
  Fixture f(1, 2);
  ASSERT_EQ(f.scheduler.submit(job(1)), Admission::Accepted);
  f.gate.waitStarted(1);  // job 1 holds the only worker; the queue is empty
  EXPECT_EQ(f.scheduler.submit(job(2)), Admission::Accepted);
  EXPECT_EQ(f.scheduler.submit(job(3)), Admission::Accepted);
  EXPECT_EQ(f.scheduler.queued(), 2u);
  EXPECT_EQ(f.scheduler.submit(job(4)), Admission::Busy);
  EXPECT_EQ(f.scheduler.submit(job(5)), Admission::Busy);
  EXPECT_EQ(f.scheduler.outstanding(), 3u);
  f.gate.open();
  ASSERT_TRUE(f.scheduler.waitIdle(PlanJob::Clock::now() + std::chrono::seconds(30)));
  std::lock_guard lock(f.replies.mutex);
  ASSERT_EQ(f.replies.by_seq.size(), 3u);
  for (std::uint64_t s = 1; s <= 3; ++s) {
    ASSERT_EQ(f.replies.by_seq[s].size(), 1u) << "seq " << s;
    EXPECT_EQ(f.replies.by_seq[s][0], StatusCode::Ok);
  }
  EXPECT_EQ(f.replies.by_seq.count(4), 0u);  // refused jobs are the caller's to answer
}

TEST(JobScheduler, ShutdownRefusesNewJobsAndCancelsAcceptedOnesWithAReplyEach) {
  Fixture f(2, 8);
  for (std::uint64_t s = 1; s <= 6; ++s) ASSERT_EQ(f.scheduler.submit(job(s)), Admission::Accepted);
  f.gate.waitStarted(2);
  f.scheduler.stopAccepting();
  EXPECT_EQ(f.scheduler.submit(job(7)), Admission::ShuttingDown);
  EXPECT_FALSE(f.scheduler.waitIdle(PlanJob::Clock::now()));  // still blocked on the gate
  f.scheduler.cancelAll();
  ASSERT_TRUE(f.scheduler.waitIdle(PlanJob::Clock::now() + std::chrono::seconds(30)));
  std::lock_guard lock(f.replies.mutex);
  ASSERT_EQ(f.replies.by_seq.size(), 6u);
  for (auto& [seq, codes] : f.replies.by_seq) {
    ASSERT_EQ(codes.size(), 1u) << seq;
    EXPECT_EQ(codes[0], StatusCode::Cancelled) << seq;
  }
}

TEST(JobScheduler, DeadlineIsEnforcedThroughTheStopCondition) {
  Fixture f(1, 4);
  auto j = job(1);
  j.deadline = PlanJob::Clock::now();  // already over
  ASSERT_EQ(f.scheduler.submit(j), Admission::Accepted);
  ASSERT_TRUE(f.scheduler.waitIdle(PlanJob::Clock::now() + std::chrono::seconds(30)));
  std::lock_guard lock(f.replies.mutex);
  ASSERT_EQ(f.replies.by_seq[1].size(), 1u);
  EXPECT_EQ(f.replies.by_seq[1][0], StatusCode::Timeout);
}

TEST(JobScheduler, ManyJobsOnManyWorkersEachAnsweredOnce) {
  Fixture f(2, 1000);
  f.gate.open();
  constexpr std::uint64_t kJobs = 500;
  for (std::uint64_t s = 1; s <= kJobs; ++s)
    ASSERT_EQ(f.scheduler.submit(job(s)), Admission::Accepted);
  ASSERT_TRUE(f.scheduler.waitIdle(PlanJob::Clock::now() + std::chrono::seconds(60)));
  std::lock_guard lock(f.replies.mutex);
  ASSERT_EQ(f.replies.by_seq.size(), kJobs);
  for (auto& [seq, codes] : f.replies.by_seq) EXPECT_EQ(codes.size(), 1u) << seq;
}

}  // namespace
}  // namespace hppm::server
