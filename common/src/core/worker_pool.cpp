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
//
// Keep-warm scopes (TaskExecutor::keepWarm): 150 us is shorter than the caller's serial
// stretches inside one large-map query (1-5 ms of search between the roadmap batch and the
// legs batches), so the worker slept between them and the next wake-up missed its batch about
// every other run (bimodal 0.9-1.6x on scale-20000). While at least one scope is open, idle
// workers keep polling instead of sleeping; opening the first scope wakes the sleeping ones,
// so their wake-up overlaps the caller's own set-up. The polling pauses (the CPU's spin-wait
// hint) and calls sched_yield every 64 polls, so a thread waiting for the core runs first: with
// one core busy with another process the scheduler may put the poller on the caller's core,
// and pure pause polling then made 2 threads 2x slower than 1 (0.47-0.52x on scale-20000;
// with the yield 0.9-1.1x). The cost: while any scope is open, every idle worker keeps a core
// busy (CPU time about 2x wall with 2 threads) unless someone else wants it. Scopes are counted,
// not owned by a thread (the server's request jobs open them from pool threads, several at
// once); at count zero the workers fall back to the bounded spin and sleep. Stopping wins
// over a scope, so the destructor joins promptly even if a scope is still open, and a scope
// holds the count by shared ownership, so it may even be closed after the pool is gone.
#include "hppm/common/worker_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

namespace hppm::common {
namespace {

constexpr std::chrono::microseconds kSpinBeforeSleep{150};

/// The CPU's spin-wait hint: lets the sibling hyper-thread run and saves power while polling.
inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

/// Polls `ready` (with a pause between polls) for as long as `extend()` holds and then for
/// kSpinBeforeSleep more; while `extend()` holds it also yields the core every 64 polls.
/// @return whether `ready` became true before that.
template <typename Ready, typename Extend>
bool spinUntil(Ready&& ready, Extend&& extend) {
  auto until = std::chrono::steady_clock::now() + kSpinBeforeSleep;
  for (unsigned k = 0;; ++k) {
    if (ready()) return true;
    if ((k & 63u) == 63u) {
      const auto now = std::chrono::steady_clock::now();
      if (extend()) {
        until = now + kSpinBeforeSleep;
        std::this_thread::yield();
      } else if (now >= until) {
        return false;
      }
    }
    cpuRelax();
  }
}

/// Polls `ready` for at most kSpinBeforeSleep.
template <typename Ready>
bool spinUntil(Ready&& ready) {
  return spinUntil(std::forward<Ready>(ready), [] { return false; });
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
  // Open keep-warm scopes. Shared with the scopes, which may outlive the pool. Raised from 0
  // under mutex (a worker decides to sleep under it, so it cannot miss the wake-up); lowered
  // and polled without it.
  std::shared_ptr<std::atomic<std::size_t>> warm = std::make_shared<std::atomic<std::size_t>>(0);
  std::size_t sleeping = 0;  // workers waiting on `wake`; guarded by mutex
  std::vector<std::thread> threads;

  void workerLoop() {
    for (;;) {
      std::function<void()> job;
      spinUntil(
          [this] {
            return queued.load(std::memory_order_relaxed) != 0 ||
                   stopping_flag.load(std::memory_order_relaxed);
          },
          [this] { return warm->load(std::memory_order_relaxed) != 0; });
      {
        std::unique_lock lock(mutex);
        while (!stopping && queue.empty() && warm->load(std::memory_order_relaxed) == 0) {
          ++sleeping;
          wake.wait(lock);
          --sleeping;
        }
        if (queue.empty()) {
          if (stopping) return;  // stopping and drained
          continue;              // a keep-warm scope opened: poll again
        }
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

std::shared_ptr<void> WorkerPool::openWarmScope() {
  std::shared_ptr<std::atomic<std::size_t>> warm = impl_->warm;
  bool first = false;
  {
    std::lock_guard lock(impl_->mutex);
    first = warm->fetch_add(1, std::memory_order_relaxed) == 0;
  }
  if (first) impl_->wake.notify_all();
  // The deleter closes the scope (it owns the count, not the pool). Should the control
  // block's allocation throw, the shared_ptr constructor calls the deleter itself.
  return std::shared_ptr<void>(
      warm.get(), [warm](void*) noexcept { warm->fetch_sub(1, std::memory_order_relaxed); });
}

std::size_t WorkerPool::warmScopes() const {
  return impl_->warm->load(std::memory_order_relaxed);
}

std::size_t WorkerPool::sleepingWorkers() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->sleeping;
}

std::size_t WorkerPool::jobExceptions() const {
  return impl_->job_exceptions.load(std::memory_order_relaxed);
}

}  // namespace hppm::common
