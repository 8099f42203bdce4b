// `hppm plan --local`: the planning core in this process, on a local worker pool.
#include <chrono>
#include <exception>
#include <functional>
#include <memory>

#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/common/worker_pool.hpp"
#include "plan_support.hpp"

namespace hppm::cli {
namespace {

using namespace hppm::common;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

PlanResult planOne(const PreparedMap& map, const Query& query, const PlanArgs& args,
                   TaskExecutor& executor) {
  const auto t0 = Clock::now();
  const PlanRequest request{query.start, query.goal, args.options};
  PlanResult result;
  result.strategy = args.options.strategy;
  // Rejected before any computation (start/goal not free, non-finite...): report it as this
  // query's result; the batch goes on.
  if (const Status s = validateRequest(map, request); !s) {
    result.status = s.code();
    result.message = s.message();
    result.time_ms = msSince(t0);
    return result;
  }
  const StopCondition stop =
      args.deadline_ms > 0
          ? StopCondition::after(std::chrono::duration_cast<std::chrono::nanoseconds>(
                std::chrono::duration<double, std::milli>(args.deadline_ms)))
          : StopCondition();
  try {
    return plan(map, request, stop, executor);
  } catch (const std::exception& e) {  // plan() promises not to throw; a firewall anyway
    result.status = StatusCode::Internal;
    result.message = std::string("planner threw: ") + e.what();
  } catch (...) {
    result.status = StatusCode::Internal;
    result.message = "planner threw a non-standard exception";
  }
  result.time_ms = msSince(t0);
  return result;
}

}  // namespace

std::vector<PlanResult> planLocally(const PreparedMap& map, const std::vector<Query>& queries,
                                    const PlanArgs& args) {
  // N threads = the calling thread + N-1 workers (WorkerPool::runAll lets the caller help).
  std::unique_ptr<TaskExecutor> executor;
  if (args.threads <= 1) {
    executor = std::make_unique<InlineExecutor>();
  } else {
    executor = std::make_unique<WorkerPool>(args.threads - 1);
  }
  std::vector<PlanResult> results(queries.size());
  std::vector<std::function<void()>> tasks;
  tasks.reserve(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    tasks.push_back([&, i] { results[i] = planOne(map, queries[i], args, *executor); });
  }
  executor->runAll(tasks);
  return results;
}

}  // namespace hppm::cli
