// `hppm plan --local`: the planning core in this process, on a local worker pool.
#include <chrono>
#include <exception>
#include <functional>
#include <memory>

#include "hppm/common/grid_map.hpp"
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

// A request plan() refuses (start/goal not free, non-finite...) comes back as this query's
// result; the batch goes on.
PlanResult planOne(const PreparedMap* map, const GridMap* grid, const Query& query,
                   const PlannerOptions& options, TaskExecutor& executor,
                   const CancelToken& cancel) {
  if (cancel.cancelled()) {  // interrupted before this query started: not planned
    return failedResult({StatusCode::Cancelled, "not planned: hppm was interrupted"},
                        options.strategy);
  }
  const auto t0 = Clock::now();
  // The query's one deadline: its budget from its start.
  const StopCondition stop(StopCondition::deadlineAfter(t0, options.deadline_ms), cancel);
  PlanResult result;
  try {
    const PlanRequest request{query.start, query.goal, options};
    return grid != nullptr ? planOnGrid(*grid, request, stop, executor)
                           : plan(*map, request, stop, executor);
  } catch (const std::exception& e) {  // plan() promises not to throw; a firewall anyway
    result = failedResult({StatusCode::Internal, std::string("planner threw: ") + e.what()},
                          options.strategy);
  } catch (...) {
    result = failedResult({StatusCode::Internal, "planner threw a non-standard exception"},
                          options.strategy);
  }
  result.time_ms = msSince(t0);
  return result;
}

}  // namespace

namespace {

std::vector<PlanResult> planAll(const PreparedMap* map, const GridMap* grid,
                                const std::vector<Query>& queries, const PlanArgs& args,
                                ResultPrinter* printer, const CancelToken& cancel) {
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
    tasks.push_back([&, i] {
      results[i] = planOne(map, grid, queries[i], args.options, *executor, cancel);
      if (results[i].status == StatusCode::Cancelled && results[i].message.empty()) {
        results[i].message = "cancelled before it completed (hppm was interrupted)";
      }
      if (printer != nullptr) printer->add(i, results[i]);
    });
  }
  executor->runAll(tasks);
  return results;
}

}  // namespace

std::vector<PlanResult> planLocally(const PreparedMap& map, const std::vector<Query>& queries,
                                    const PlanArgs& args, ResultPrinter* printer,
                                    const CancelToken& cancel) {
  return planAll(&map, nullptr, queries, args, printer, cancel);
}

std::vector<PlanResult> planLocally(const GridMap& map, const std::vector<Query>& queries,
                                    const PlanArgs& args, ResultPrinter* printer,
                                    const CancelToken& cancel) {
  return planAll(nullptr, &map, queries, args, printer, cancel);
}

}  // namespace hppm::cli
