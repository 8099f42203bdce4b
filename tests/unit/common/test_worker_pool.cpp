#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "hppm/common/worker_pool.hpp"

namespace hppm::common {
namespace {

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

}  // namespace
}  // namespace hppm::common
