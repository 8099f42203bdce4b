// bench_service: the planning service end to end (issue 3, section 8).
//
//  BM_InProcess/<map>     plan() in this process (InlineExecutor) on one query: the baseline.
//  BM_RoundTrip/<map>     per iteration the same query in-process and then through hppmd
//                         (child process, 1 worker, loopback profile) with
//                         hppm::client::Client::plan(): request, planning, reply,
//                         conversion; the paths must be identical. median_ms/worst_ms are
//                         the round trip's; overhead_ms = median of (round trip - in-process)
//                         per pair (target <= 0.5 ms), overhead_worst_ms its maximum.
//  BM_RoundTripIdleClients/<n>  the paper-200 round trip with n idle clients connected: the
//                         cost of reply routing by per-client content filter.
//  BM_Throughput/<w>      every paper-2000-s1 query (the file's queries repeated to a batch)
//                         sent at once to an hppmd with w workers (1 and 2), time until the
//                         last reply. Counter req_per_s; speedup_vs_1 on the 2-worker row
//                         (target >= 1.8x on the 2-core machine).
// Every benchmark times each call itself and reports median_ms and worst_ms (the slowest
// single call / batch), besides Google Benchmark's own columns; the machine info is
// Google Benchmark's context header plus the custom context lines.
//
// Environment: HPPM_BENCH_BATCH (requests per throughput batch, default 84),
// CYCLONEDDS_URI (defaults to the loopback profile when unset). Domain ids 196-198.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hppm/client/client.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/planner.hpp"
#include "server_process.hpp"

namespace {

using namespace hppm::common;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

const std::string kMapsDir = std::string(HPPM_TEST_DATA_DIR) + "/maps/";

double ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void report(benchmark::State& state, const std::vector<double>& times_ms) {
  state.counters["median_ms"] = median(times_ms);
  state.counters["worst_ms"] =
      times_ms.empty() ? 0.0 : *std::max_element(times_ms.begin(), times_ms.end());
}

std::size_t envSize(const char* name, std::size_t fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  const long n = std::strtol(v, nullptr, 10);
  return n > 0 ? static_cast<std::size_t>(n) : fallback;
}

PlannerOptions benchOptions() {
  PlannerOptions o;
  o.deadline_ms = 20000.0;
  return o;
}

struct Scenario {
  Map map;
  std::shared_ptr<const PreparedMap> prepared;
  std::vector<Query> queries;
};

const Scenario& scenario(const std::string& name) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Scenario s;
  auto map = loadMapFile(kMapsDir + name + ".map.json");
  auto queries = loadQueriesFile(kMapsDir + name + ".queries.json");
  if (!map || !queries) {
    std::fprintf(stderr, "bench_service: cannot load %s\n", name.c_str());
    std::exit(1);
  }
  s.map = map.value();
  auto prepared = PreparedMap::build(s.map);
  if (!prepared) std::exit(1);
  s.prepared = prepared.value();
  s.queries = queries.value().queries;
  return cache.emplace(name, std::move(s)).first->second;
}

// One hppmd per (domain, workers), started on first use and kept for the whole run.
struct Service {
  std::unique_ptr<hppm::test::ServerProcess> server;
  std::unique_ptr<hppm::client::Client> client;
};

Service& service(std::uint32_t domain, unsigned workers) {
  static std::map<std::uint32_t, Service> services;
  auto it = services.find(domain);
  if (it != services.end()) return it->second;
  hppm::test::ServerOptions o;
  o.domain = domain;
  const std::string profile = HPPM_LOOPBACK_PROFILE;
  o.config = profile.substr(0, profile.rfind('/')) + "/hppmd.json";
  o.args = {"--workers", std::to_string(workers), "--queue-capacity",
            "1024",      "--log-level",           "warn"};
  Service s;
  s.server = std::make_unique<hppm::test::ServerProcess>(o);
  if (!s.server->start()) {
    std::fprintf(stderr, "bench_service: %s\n", s.server->error().c_str());
    std::exit(1);
  }
  hppm::client::ClientOptions co;
  co.domain_id = domain;
  auto c = hppm::client::Client::create(co);
  if (!c || !c.value().connect(20s)) {
    std::fprintf(stderr, "bench_service: cannot connect to hppmd on domain %u\n", domain);
    std::exit(1);
  }
  s.client = std::make_unique<hppm::client::Client>(std::move(c).value());
  return services.emplace(domain, std::move(s)).first->second;
}

double g_throughput_1worker = 0.0;

// The in-process baseline runs with the same budget hppmd gives each request.
StopCondition budgetStop() {
  return {StopCondition::deadlineAfter(Clock::now(), benchOptions().deadline_ms), {}};
}

void BM_InProcess(benchmark::State& state, const std::string& name) {
  const Scenario& s = scenario(name);
  const Query& q = s.queries.front();
  InlineExecutor exec;
  std::vector<double> times;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    PlanResult r = plan(*s.prepared, {q.start, q.goal, benchOptions()}, budgetStop(), exec);
    times.push_back(ms(Clock::now() - t0));
    if (r.status != StatusCode::Ok) state.SkipWithError("in-process plan not ok");
    benchmark::DoNotOptimize(r);
  }
  report(state, times);
}

void BM_RoundTrip(benchmark::State& state, const std::string& name) {
  // Paired: every iteration plans the query in-process and then through hppmd, so both see
  // the same machine load; overhead_ms is the median of the per-pair differences.
  const Scenario& s = scenario(name);
  const Query& q = s.queries.front();
  Service& svc = service(196, 1);
  InlineExecutor exec;
  std::vector<double> remote, local, diff;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    PlanResult a = plan(*s.prepared, {q.start, q.goal, benchOptions()}, budgetStop(), exec);
    const auto t1 = Clock::now();
    PlanResult r = svc.client->plan({name, 0, q.start, q.goal, benchOptions()}, 60s);
    const auto t2 = Clock::now();
    local.push_back(ms(t1 - t0));
    remote.push_back(ms(t2 - t1));
    diff.push_back(remote.back() - local.back());
    if (r.status != StatusCode::Ok) state.SkipWithError(("remote plan: " + r.message).c_str());
    if (r.path != a.path) state.SkipWithError("remote path differs from the in-process path");
    benchmark::DoNotOptimize(r);
  }
  report(state, remote);
  state.counters["inproc_median_ms"] = median(local);
  state.counters["overhead_ms"] = median(diff);
  state.counters["overhead_worst_ms"] =
      diff.empty() ? 0.0 : *std::max_element(diff.begin(), diff.end());
}

// Reply routing cost: every client's reader sees every reply and drops the others' by its
// content filter. Same round trip as BM_RoundTrip (paper-200-s1), with N idle clients
// (own participants) connected to the same server.
void BM_RoundTripIdleClients(benchmark::State& state) {
  const Scenario& s = scenario("paper-200-s1");
  const Query& q = s.queries.front();
  Service& svc = service(196, 1);
  std::vector<hppm::client::Client> idle;
  for (std::int64_t i = 0; i < state.range(0); ++i) {
    hppm::client::ClientOptions co;
    co.domain_id = 196;
    auto c = hppm::client::Client::create(co);
    if (!c || !c.value().connect(20s)) {
      state.SkipWithError("idle client cannot connect");
      return;
    }
    idle.push_back(std::move(c).value());
  }
  std::vector<double> times;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    PlanResult r = svc.client->plan({"paper-200-s1", 0, q.start, q.goal, benchOptions()}, 60s);
    times.push_back(ms(Clock::now() - t0));
    if (r.status != StatusCode::Ok) state.SkipWithError("remote plan not ok");
  }
  report(state, times);
}

void BM_Throughput(benchmark::State& state) {
  const unsigned workers = static_cast<unsigned>(state.range(0));
  const Scenario& s = scenario("paper-2000-s1");
  Service& svc = service(workers == 1 ? 197 : 198, workers);
  const std::size_t batch = envSize("HPPM_BENCH_BATCH", 4 * s.queries.size());
  std::vector<double> times;
  std::size_t not_ok = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    std::vector<std::future<PlanResult>> futures;
    futures.reserve(batch);
    for (std::size_t i = 0; i < batch; ++i) {
      const Query& q = s.queries[i % s.queries.size()];
      futures.push_back(
          svc.client->planAsync({"paper-2000-s1", 0, q.start, q.goal, benchOptions()}, 300s));
    }
    for (auto& f : futures) {
      if (f.get().status != StatusCode::Ok) ++not_ok;
    }
    times.push_back(ms(Clock::now() - t0));
  }
  report(state, times);
  const double per_s = static_cast<double>(batch) / (median(times) / 1000.0);
  state.counters["req_per_s"] = per_s;
  state.counters["not_ok"] = static_cast<double>(not_ok);
  if (workers == 1) g_throughput_1worker = per_s;
  if (workers == 2 && g_throughput_1worker > 0) {
    state.counters["speedup_vs_1"] = per_s / g_throughput_1worker;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(batch * times.size()));
}

}  // namespace

int main(int argc, char** argv) {
  // Never leave loopback: default to the loopback profile.
  setenv("CYCLONEDDS_URI", "file://" HPPM_LOOPBACK_PROFILE, /*overwrite=*/0);
  benchmark::AddCustomContext("hppm_build_type", HPPM_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("hardware_threads",
                              std::to_string(std::thread::hardware_concurrency()));
  benchmark::AddCustomContext("cyclonedds_uri", std::getenv("CYCLONEDDS_URI"));
  for (const std::string name : {"paper-200-s1", "paper-2000-s1"}) {
    benchmark::RegisterBenchmark(("BM_InProcess/" + name).c_str(), [name](benchmark::State& st) {
      BM_InProcess(st, name);
    })->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_RoundTrip/" + name).c_str(), [name](benchmark::State& st) {
      BM_RoundTrip(st, name);
    })->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("BM_RoundTripIdleClients/paper-200-s1", BM_RoundTripIdleClients)
      ->Arg(0)
      ->Arg(7)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Throughput/workers", BM_Throughput)
      ->Arg(1)
      ->Arg(2)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->MinTime(0.5);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
