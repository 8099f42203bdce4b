// Fixed-size thread pool with a caller-helping runAll().
//
// Why helping cannot deadlock: runAll() puts "helper" jobs on the queue that claim tasks of
// its batch through an atomic index, and the calling thread claims tasks the same way. When
// the caller finds no unclaimed task left, every remaining task is already being run by some
// thread, so waiting for them only waits on running code, never on queued code. A nested
// runAll() inside a task applies the same argument one level down, so any nesting depth
// works with any number of workers, including one. Helper jobs that start after their batch
// is exhausted find the index past the end and return at once.
//
// Short spins before sleeping (kSpinBeforeSleep): a planning query hands the pool batches of
// tens of microseconds to a few milliseconds, one after the other (roadmap levels, then legs).
// A worker that went to sleep on the condition variable after one batch wakes for the next
// one only when the scheduler gets to it, which on a loaded (or virtualised) 2-core machine
// took longer than the batch: the caller had claimed every task itself by then, and two
// threads ran serially at the pool's cost (issue 9: scale-20000 2 threads slower than 1). So
// an idle worker polls the queue for a bounded time before it sleeps, and runAll's caller
// polls its batch's completion for the same time before it sleeps. The spin is bounded, so an
// idle pool costs nothing once it has slept.
#include "hppm/common/worker_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

namespace hppm::common {
namespace {

constexpr std::chrono::microseconds kSpinBeforeSleep{150};

/// Polls `ready` (relaxed loads with a pause) for at most kSpinBeforeSleep.
/// @return whether it became true in time.
template <typename Ready>
bool spinUntil(Ready&& ready) {
  const auto until = std::chrono::steady_clock::now() + kSpinBeforeSleep;
  for (unsigned k = 0;; ++k) {
    if (ready()) return true;
    if ((k & 63u) == 63u && std::chrono::steady_clock::now() >= until) return false;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
}

/// One runAll() call: the tasks, a claim index and a completion count.
struct Batch {
  std::vector<std::function<void()>>* tasks = nullptr;
  std::size_t total = 0;
  std::atomic<std::size_t> next{0};

  std::mutex mutex;
  std::condition_variable all_done;
  std::atomic<std::size_t> finished{0};  // written under mutex; polled without it
  std::exception_ptr error;              // first exception thrown by a task; guarded by mutex

  /// Claims and runs one task. @return false when nothing was left to claim.
  bool runOne() {
    const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
    if (i >= total) return false;
    std::exception_ptr caught;
    try {
      (*tasks)[i]();
    } catch (...) {
      caught = std::current_exception();
    }
    std::lock_guard lock(mutex);
    if (caught && !error) error = caught;
    if (finished.fetch_add(1, std::memory_order_acq_rel) + 1 == total) all_done.notify_all();
    return true;
  }
};

}  // namespace

struct WorkerPool::Impl {
  mutable std::mutex mutex;
  std::condition_variable wake;
  std::deque<std::function<void()>> queue;  // guarded by mutex
  std::atomic<std::size_t> queued{0};       // queue.size(), written under mutex, polled without
  bool stopping = false;                    // guarded by mutex
  std::atomic<bool> stopping_flag{false};   // stopping, polled without the mutex
  std::atomic<std::size_t> job_exceptions{0};
  std::vector<std::thread> threads;

  void workerLoop() {
    for (;;) {
      std::function<void()> job;
      spinUntil([this] {
        return queued.load(std::memory_order_relaxed) != 0 ||
               stopping_flag.load(std::memory_order_relaxed);
      });
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [this] { return stopping || !queue.empty(); });
        if (queue.empty()) return;  // stopping and drained
        job = std::move(queue.front());
        queue.pop_front();
        queued.store(queue.size(), std::memory_order_relaxed);
      }
      // Firewall: a throwing job must not take the worker thread (and the process) down.
      try {
        job();
      } catch (...) {
        job_exceptions.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }

  void push(std::function<void()> job) {
    {
      std::lock_guard lock(mutex);
      queue.push_back(std::move(job));
      queued.store(queue.size(), std::memory_order_relaxed);
    }
    wake.notify_one();
  }
};

WorkerPool::WorkerPool(unsigned threads) : impl_(std::make_unique<Impl>()) {
  const unsigned n = std::max(1u, threads);
  impl_->threads.reserve(n);
  for (unsigned i = 0; i < n; ++i) impl_->threads.emplace_back([this] { impl_->workerLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
    impl_->stopping_flag.store(true, std::memory_order_relaxed);
  }
  impl_->wake.notify_all();
  for (auto& t : impl_->threads) t.join();
}

void WorkerPool::post(std::function<void()> job) {
  impl_->push(std::move(job));
}

void WorkerPool::runAll(std::vector<std::function<void()>>& tasks) {
  if (tasks.empty()) return;
  auto batch = std::make_shared<Batch>();
  batch->tasks = &tasks;
  batch->total = tasks.size();

  // The caller is one runner; at most one helper per worker beyond it is useful.
  const std::size_t helpers = std::min<std::size_t>(tasks.size() - 1, impl_->threads.size());
  for (std::size_t h = 0; h < helpers; ++h) {
    impl_->push([batch] {
      while (batch->runOne()) {
      }
    });
  }
  while (batch->runOne()) {
  }
  // The helpers' last tasks are running; they usually end within the spin.
  spinUntil([&] { return batch->finished.load(std::memory_order_acquire) == batch->total; });
  std::unique_lock lock(batch->mutex);
  batch->all_done.wait(lock, [&] { return batch->finished.load() == batch->total; });
  if (batch->error) std::rethrow_exception(batch->error);
}

unsigned WorkerPool::concurrency() const {
  return static_cast<unsigned>(impl_->threads.size());
}

std::size_t WorkerPool::pending() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->queue.size();
}

std::size_t WorkerPool::jobExceptions() const {
  return impl_->job_exceptions.load(std::memory_order_relaxed);
}

}  // namespace hppm::common
