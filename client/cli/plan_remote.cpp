// `hppm plan` without --local: the same queries and options, planned by hppmd through
// hppm::client. Output and exit codes are those of --local (reportResults); the paths are
// identical to --local's for the same map and inputs (the core is deterministic).
#include <algorithm>
#include <future>
#include <iostream>
#include <thread>

#include "exit_codes.hpp"
#include "hppm/common/map_io.hpp"
#include "plan_support.hpp"
#include "remote_support.hpp"

namespace hppm::cli {

int runRemotePlan(const GlobalOptions& global, const PlanArgs& args) {
  using namespace hppm::common;
  std::vector<Query> queries;
  if (!args.queries_file.empty()) {
    Result<QuerySet> set = loadQueriesFile(args.queries_file);
    if (!set) {
      std::cerr << "hppm plan: error: " << set.status().message() << "\n";
      return kExitBadInput;
    }
    if (!set.value().map.empty() && set.value().map != args.map) {
      std::cerr << "hppm plan: warning: " << args.queries_file << " is for map '" << set.value().map
                << "', planning on '" << args.map << "'\n";
    }
    queries = std::move(set.value().queries);
  } else {
    queries.push_back({*args.start, *args.goal});
  }

  // --timeout S bounds the wait for a server; each query may in addition use its deadline.
  const auto connect_timeout = remoteTimeout(args.timeout_s);
  int code = kExitOk;
  auto client = connectToServer(global, connect_timeout, "hppm plan", std::cerr, code);
  if (!client) return code;

  // The map (for the summary line and the SVG) comes from the server's registry.
  Map map;
  map.name = args.map;
  if (!args.json || !args.svg_file.empty()) {
    auto held = client->getMap(args.map, connect_timeout);
    if (!held) {
      std::cerr << "hppm plan: error: " << held.status().message() << "\n";
      return held.status().code() == StatusCode::UnknownMap ? kExitBadInput : kExitUnavailable;
    }
    map = std::move(held).value();
  }

  // All queries in flight at once; the server's workers take them in parallel. A reply may
  // take the planning deadline plus queueing; the client gives up after that plus --timeout.
  const auto per_query =
      connect_timeout +
      std::chrono::milliseconds(static_cast<long long>(
          args.options.deadline_ms > 0 ? args.options.deadline_ms * queries.size() : 600000.0));
  // A window of requests in flight (at most half the server's queue, so a batch never
  // fills the queue by itself), answered in any order, collected in query order. A Busy
  // answer (the queue is full because of other clients) is retried after a short pause.
  std::size_t window = 16;
  if (auto st = client->serverStatus(connect_timeout); st && st.value().queue_capacity > 0) {
    window = std::clamp<std::size_t>(st.value().queue_capacity / 2, 1, 64);
  }
  auto submit = [&](const Query& q) {
    return client->planAsync({args.map, 0, q.start, q.goal, args.options}, per_query);
  };
  std::vector<std::future<PlanResult>> futures;
  futures.reserve(queries.size());
  for (std::size_t i = 0; i < queries.size() && i < window; ++i)
    futures.push_back(submit(queries[i]));
  std::vector<PlanResult> results;
  results.reserve(queries.size());
  bool server_gone = false;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    PlanResult r = futures[i].get();
    for (int retry = 0; r.status == StatusCode::Busy && retry < 50; ++retry) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20 + 10 * retry));
      r = submit(queries[i]).get();
    }
    if (r.status == StatusCode::ShuttingDown ||
        (r.status == StatusCode::Timeout && r.message.rfind("no ", 0) == 0)) {
      server_gone = true;  // the client's own verdicts: no reply / no server
    }
    results.push_back(std::move(r));
    if (i + window < queries.size()) futures.push_back(submit(queries[i + window]));
  }
  const int reported = reportResults(map, queries, results, args, std::cout, std::cerr);
  return server_gone ? kExitUnavailable : reported;
}

}  // namespace hppm::cli
