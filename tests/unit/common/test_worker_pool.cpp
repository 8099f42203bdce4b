#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "eventually.hpp"
#include "hppm/common/worker_pool.hpp"

namespace hppm::common {
namespace {

using hppm::test::eventually;

std::vector<std::function<void()>> counting(std::vector<std::atomic<int>>& hits) {
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < hits.size(); ++i) tasks.push_back([&hits, i] { hits[i]++; });
  return tasks;
}

TEST(WorkerPool, RunsEveryTaskExactlyOnce) {
  for (unsigned threads : {1u, 2u, 4u}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.concurrency(), threads);
    std::vector<std::atomic<int>> hits(257);
    auto tasks = counting(hits);
    pool.runAll(tasks);
    for (auto& h : hits) EXPECT_EQ(h.load(), 1);
    std::vector<std::function<void()>> none;
    pool.runAll(none);  // empty batch returns at once
  }
}

TEST(WorkerPool, ZeroThreadsMeansOne) {
  WorkerPool pool(0);
  EXPECT_EQ(pool.concurrency(), 1u);
}

TEST(WorkerPool, NestedRunAllWithOneWorkerDoesNotDeadlock) {
  WorkerPool pool(1);
  std::atomic<int> leaves{0};
  // A pool job that itself fans out twice more: depth 3, all on one worker plus callers.
  std::promise<void> done;
  pool.post([&] {
    std::vector<std::function<void()>> outer;
    for (int i = 0; i < 4; ++i) {
      outer.push_back([&] {
        std::vector<std::function<void()>> inner;
        for (int k = 0; k < 5; ++k) {
          inner.push_back([&] {
            std::vector<std::function<void()>> leaf(3, [&] { leaves++; });
            pool.runAll(leaf);
          });
        }
        pool.runAll(inner);
      });
    }
    pool.runAll(outer);
    done.set_value();
  });
  done.get_future().get();
  EXPECT_EQ(leaves.load(), 4 * 5 * 3);
}

TEST(WorkerPool, NestedFromManyCallersWithTwoWorkers) {
  WorkerPool pool(2);
  std::atomic<int> leaves{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c) {
    callers.emplace_back([&] {
      std::vector<std::function<void()>> outer;
      for (int i = 0; i < 8; ++i) {
        outer.push_back([&] {
          std::vector<std::function<void()>> inner(6, [&] { leaves++; });
          pool.runAll(inner);
        });
      }
      pool.runAll(outer);
    });
  }
  for (auto& t : callers) t.join();
  EXPECT_EQ(leaves.load(), 4 * 8 * 6);
}

TEST(WorkerPool, UsesSeveralThreadsConcurrently) {
  // Two tasks that each wait for the other: finishes only if they run at the same time.
  WorkerPool pool(2);
  std::atomic<int> arrived{0};
  std::set<std::thread::id> ids;
  std::mutex m;
  std::vector<std::function<void()>> tasks(2, [&] {
    arrived++;
    while (arrived.load() < 2) std::this_thread::yield();
    std::lock_guard lock(m);
    ids.insert(std::this_thread::get_id());
  });
  pool.runAll(tasks);
  EXPECT_EQ(ids.size(), 2u);
}

TEST(WorkerPool, TaskExceptionIsRethrownAfterAllTasksRan) {
  WorkerPool pool(2);
  std::atomic<int> ran{0};
  std::vector<std::function<void()>> tasks;
  for (int i = 0; i < 10; ++i) {
    tasks.push_back([&, i] {
      ran++;
      if (i == 3) throw std::runtime_error("task 3");
    });
  }
  EXPECT_THROW(pool.runAll(tasks), std::runtime_error);
  EXPECT_EQ(ran.load(), 10);
  // The pool still works afterwards.
  std::vector<std::atomic<int>> hits(20);
  auto more = counting(hits);
  pool.runAll(more);
  for (auto& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(WorkerPool, ThrowingPostedJobDoesNotKillTheWorker) {
  WorkerPool pool(1);
  pool.post([] { throw std::logic_error("boom"); });
  std::promise<void> after;
  pool.post([&] { after.set_value(); });
  after.get_future().get();
  EXPECT_EQ(pool.jobExceptions(), 1u);
}

TEST(WorkerPool, DestructorFinishesQueuedJobs) {
  std::atomic<int> count{0};
  {
    WorkerPool pool(1);
    std::promise<void> gate;
    auto gate_future = gate.get_future().share();
    pool.post([gate_future] { gate_future.wait(); });
    for (int i = 0; i < 50; ++i) pool.post([&] { count++; });
    EXPECT_GE(pool.pending(), 1u);
    gate.set_value();
  }
  EXPECT_EQ(count.load(), 50);
}

// Keep-warm scopes (TaskExecutor::keepWarm): while one is open no idle worker sleeps; opening
// the first wakes the sleeping ones; when the last closes they sleep again.
TEST(WorkerPool, KeepWarmScopeKeepsIdleWorkersAwakeUntilItCloses) {
  WorkerPool pool(2);
  ASSERT_TRUE(eventually([&] { return pool.sleepingWorkers() == 2; }));
  {
    const TaskExecutor::KeepWarm warm = pool.keepWarm();
    EXPECT_TRUE(warm.active());
    EXPECT_EQ(pool.warmScopes(), 1u);
    // Woken by the opening, not by work: nothing was queued.
    ASSERT_TRUE(eventually([&] { return pool.sleepingWorkers() == 0; }));
    std::vector<std::atomic<int>> hits(16);
    for (int round = 0; round < 3; ++round) {
      auto tasks = counting(hits);
      pool.runAll(tasks);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // > the bounded spin
      EXPECT_EQ(pool.sleepingWorkers(), 0u) << "round " << round;
    }
    for (auto& h : hits) EXPECT_EQ(h.load(), 3);
  }
  EXPECT_EQ(pool.warmScopes(), 0u);
  EXPECT_TRUE(eventually([&] { return pool.sleepingWorkers() == 2; }));
}

// Scopes are counted, not owned: they nest, overlap across threads and open inside pool
// tasks (the server's request jobs plan on the pool they run on); the count returns to zero.
TEST(WorkerPool, KeepWarmScopesNestAndOpenFromInsidePoolTasks) {
  WorkerPool pool(2);
  InlineExecutor inline_exec;
  EXPECT_FALSE(inline_exec.keepWarm().active());

  std::promise<void> opened, release;
  auto release_future = release.get_future().share();
  std::promise<void> finished;
  std::atomic<int> leaves{0};
  pool.post([&] {
    const TaskExecutor::KeepWarm outer = pool.keepWarm();
    {
      const TaskExecutor::KeepWarm inner = pool.keepWarm();
      std::vector<std::function<void()>> tasks(8, [&] {
        const TaskExecutor::KeepWarm in_task = pool.keepWarm();
        leaves++;
      });
      pool.runAll(tasks);
    }
    opened.set_value();
    release_future.wait();
    finished.set_value();
  });
  opened.get_future().get();
  EXPECT_EQ(leaves.load(), 8);
  EXPECT_EQ(pool.warmScopes(), 1u);  // the job's outer scope
  {
    TaskExecutor::KeepWarm mine = pool.keepWarm();
    EXPECT_EQ(pool.warmScopes(), 2u);
    TaskExecutor::KeepWarm moved = std::move(mine);
    EXPECT_FALSE(mine.active());  // NOLINT(bugprone-use-after-move): moved-from is inactive
    EXPECT_EQ(pool.warmScopes(), 2u);
    release.set_value();
    finished.get_future().get();
    EXPECT_TRUE(eventually([&] { return pool.warmScopes() == 1; }));
  }
  EXPECT_EQ(pool.warmScopes(), 0u);
  EXPECT_TRUE(eventually([&] { return pool.sleepingWorkers() == 2; }));
}

// Stopping wins over an open scope: the destructor joins the polling workers promptly (this
// test hangs otherwise), and a scope that outlives its pool closes without touching it.
TEST(WorkerPool, DestructionWithAnOpenScopeJoinsAndTheScopeStaysSafe) {
  TaskExecutor::KeepWarm survivor;
  std::atomic<int> ran{0};
  {
    WorkerPool pool(2);
    survivor = pool.keepWarm();
    ASSERT_TRUE(eventually([&] { return pool.sleepingWorkers() == 0; }));
    // A job still running (and holding its own scope) when the destructor starts.
    std::promise<void> started;
    pool.post([&] {
      const TaskExecutor::KeepWarm in_job = pool.keepWarm();
      started.set_value();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ran++;
    });
    started.get_future().get();
  }
  EXPECT_EQ(ran.load(), 1);
  EXPECT_TRUE(survivor.active());
  survivor = TaskExecutor::KeepWarm();  // closes after the pool is gone
  EXPECT_FALSE(survivor.active());
}

}  // namespace
}  // namespace hppm::common
