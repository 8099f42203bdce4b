// bench_core: one HPPM path at a time on the paper's maps (issue 2, section 5).
//
// For paper-200-s1 and paper-2000-s1, for (0,0)->(1,1) and every query of their query files,
// two families: the Direct strategy (one HPPM curve, paper sections III-IV) and the default
// strategy (PlannerOptions{}). Each benchmark plans one path per iteration on one core
// (InlineExecutor), timed manually around plan() only. Reported per benchmark:
//   time      median (and mean/stddev) over repetitions, plus the custom "max" statistic
//   worst_ms  the slowest single path seen in a repetition (its "max" row: the worst case)
//   worst_cpu_ms  the same in thread CPU time (unaffected by other processes on the machine)
//   steps     spherical-algorithm steps of the path
//   ratio     length / exact optimum (tests/data/maps/*.optimal.json); 0 when not ok
//   ok        1 when the result is ok (its mean over repetitions is the success rate)
// After the run a summary table per family prints the success count and the median/worst
// time and ratio over all queries: the figures the README quotes.
//
// Environment: HPPM_BENCH_REPETITIONS (default 5), HPPM_BENCH_DEADLINE_MS (default 2000),
// HPPM_BENCH_MIN_TIME (seconds per repetition, default 0.02).
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hppm/common/map_io.hpp"
#include "hppm/common/planner.hpp"

namespace {

using namespace hppm::common;
using Clock = std::chrono::steady_clock;

const std::string kMapsDir = std::string(HPPM_TEST_DATA_DIR) + "/maps/";

double envDouble(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  return (end && *end == '\0' && d > 0) ? d : fallback;
}

struct BenchQuery {
  std::string label;
  Vec2 start, goal;
  double optimum = 0.0;  // 0: unknown / no path
};

struct Scenario {
  std::string map_name;
  std::shared_ptr<const PreparedMap> prepared;
  std::vector<BenchQuery> queries;
};

/// What one benchmark observed, for the closing summary.
struct Observation {
  std::vector<double> times_ms;
  std::vector<double> cpu_ms;
  bool ok = false;
  double ratio = 0.0;
  std::uint64_t steps = 0;
};
std::mutex g_mutex;
std::map<std::string, std::map<std::string, Observation>> g_observed;  // family -> query

/// CPU time of the calling thread, ms. plan() runs on this thread (InlineExecutor), so this
/// is the path's CPU cost whatever else loads the machine.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario loadScenario(const std::string& name) {
  Scenario sc;
  sc.map_name = name;
  Result<Map> map = loadMapFile(kMapsDir + name + ".map.json");
  if (!map) throw std::runtime_error(map.status().toString());
  auto prepared = PreparedMap::build(map.value());
  if (!prepared) throw std::runtime_error(prepared.status().toString());
  sc.prepared = prepared.value();
  Result<QuerySet> qs = loadQueriesFile(kMapsDir + name + ".queries.json");
  if (!qs) throw std::runtime_error(qs.status().toString());
  const auto optimal = nlohmann::json::parse(readFile(kMapsDir + name + ".optimal.json"));
  std::map<std::size_t, double> optimum;
  for (const auto& q : optimal.at("queries")) {
    if (q.at("length").is_number()) optimum[q.at("query").get<std::size_t>()] = q.at("length");
  }
  const auto& list = qs.value().queries;
  const bool corner_first =
      !list.empty() && list[0].start == Vec2{0, 0} && list[0].goal == Vec2{1, 1};
  if (!corner_first) sc.queries.push_back({"corner", {0, 0}, {1, 1}, 0.0});
  for (std::size_t i = 0; i < list.size(); ++i) {
    char label[32];
    std::snprintf(label, sizeof label, "q%02zu%s", i, (i == 0 && corner_first) ? "_corner" : "");
    sc.queries.push_back({label, list[i].start, list[i].goal, optimum.count(i) ? optimum[i] : 0.0});
  }
  return sc;
}

void runPath(benchmark::State& state, const Scenario* sc, const BenchQuery* q,
             PlannerOptions options, const std::string& family) {
  InlineExecutor executor;
  const double deadline_ms = envDouble("HPPM_BENCH_DEADLINE_MS", 2000.0);
  options.deadline_ms = deadline_ms;
  const PlanRequest request{q->start, q->goal, options};
  PlanResult last;
  double worst_ms = 0.0;
  double worst_cpu_ms = 0.0;
  std::vector<double> times, cpu;
  for (auto _ : state) {
    const StopCondition stop =
        StopCondition::after(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double, std::milli>(deadline_ms)));
    const double c0 = threadCpuMs();
    const auto t0 = Clock::now();
    last = plan(*sc->prepared, request, stop, executor);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu_ms = threadCpuMs() - c0;
    worst_cpu_ms = std::max(worst_cpu_ms, cpu_ms);
    cpu.push_back(cpu_ms);
    state.SetIterationTime(seconds);
    worst_ms = std::max(worst_ms, seconds * 1e3);
    times.push_back(seconds * 1e3);
    benchmark::DoNotOptimize(last.path.data());
  }
  const bool ok = last.status == StatusCode::Ok;
  const double ratio = (ok && q->optimum > 0) ? last.length / q->optimum : 0.0;
  state.counters["worst_ms"] = worst_ms;
  state.counters["worst_cpu_ms"] = worst_cpu_ms;
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["ratio"] = ratio;
  state.counters["ok"] = ok ? 1.0 : 0.0;
  if (!ok) state.SetLabel(std::string(statusName(last.status)));

  std::lock_guard lock(g_mutex);
  Observation& o = g_observed[family][q->label];
  o.times_ms.insert(o.times_ms.end(), times.begin(), times.end());
  o.cpu_ms.insert(o.cpu_ms.end(), cpu.begin(), cpu.end());
  o.ok = ok;
  o.ratio = ratio;
  o.steps = last.steps;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double p90(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, (v.size() * 9) / 10)];
}

double maxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

void printSummary() {
  std::printf(
      "\nSummary (one core; ms per path over every timed iteration; wall and thread CPU):\n");
  std::printf("%-28s %7s %9s %9s %9s %9s %9s %9s %8s %8s\n", "family", "ok", "med_ms", "p90_ms",
              "worst_ms", "med_cpu", "p90_cpu", "worst_cpu", "med_len", "worst_len");
  for (const auto& [family, queries] : g_observed) {
    std::vector<double> wall_all, cpu_all, wall_medians, cpu_medians, ratios;
    std::size_t ok = 0;
    for (const auto& [label, o] : queries) {
      wall_all.insert(wall_all.end(), o.times_ms.begin(), o.times_ms.end());
      cpu_all.insert(cpu_all.end(), o.cpu_ms.begin(), o.cpu_ms.end());
      wall_medians.push_back(median(o.times_ms));
      cpu_medians.push_back(median(o.cpu_ms));
      if (o.ok) {
        ++ok;
        if (o.ratio > 0) ratios.push_back(o.ratio);
      }
    }
    char okcol[32];
    std::snprintf(okcol, sizeof okcol, "%zu/%zu", ok, queries.size());
    std::printf("%-28s %7s %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %8.4f %8.4f\n", family.c_str(),
                okcol, median(wall_medians), p90(wall_medians), maxOf(wall_all),
                median(cpu_medians), p90(cpu_medians), maxOf(cpu_all), median(ratios),
                maxOf(ratios));
  }
  std::printf(
      "(med: median over queries of each query's median time; p90: 90th percentile of those;\n"
      " worst: slowest single path; len: length / exact optimum over ok paths)\n");
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("cpu_model", cpuModel());
#if defined(__clang__)
  benchmark::AddCustomContext("compiler", "clang " __clang_version__);
#elif defined(__GNUC__)
  benchmark::AddCustomContext("compiler", "gcc " __VERSION__);
#endif
  benchmark::AddCustomContext("hppm_build_type", HPPM_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("executor", "InlineExecutor (one core)");

  std::vector<std::unique_ptr<Scenario>> scenarios;
  try {
    for (const char* name : {"paper-200-s1", "paper-2000-s1"}) {
      scenarios.push_back(std::make_unique<Scenario>(loadScenario(name)));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_core: cannot load scenarios: %s\n", e.what());
    return 1;
  }

  const int repetitions = static_cast<int>(envDouble("HPPM_BENCH_REPETITIONS", 5));
  const double min_time = envDouble("HPPM_BENCH_MIN_TIME", 0.02);
  PlannerOptions direct;
  direct.strategy = Strategy::Direct;
  const PlannerOptions default_options;  // the default strategy, automatic parameters
  const std::string default_name = "default_" + std::string(strategyName(default_options.strategy));
  for (const auto& sc : scenarios) {
    for (const auto& [strategy_name, options] :
         {std::pair{std::string("direct"), direct}, std::pair{default_name, default_options}}) {
      const std::string family = strategy_name + "/" + sc->map_name;
      for (const BenchQuery& q : sc->queries) {
        benchmark::RegisterBenchmark(
            (family + "/" + q.label).c_str(),
            [sc = sc.get(), q = &q, options = options, family](benchmark::State& state) {
              runPath(state, sc, q, options, family);
            })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->MinTime(min_time)
            ->Repetitions(repetitions)
            ->ReportAggregatesOnly(true)
            ->ComputeStatistics("max", [](const std::vector<double>& v) {
              return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
            });
      }
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  printSummary();
  benchmark::Shutdown();
  return 0;
}
