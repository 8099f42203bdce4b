/// @file bench_scenarios.cpp
/// Side-by-side scenario benchmark (issue 4, section 4): every scenario family of
/// tests/data/maps, every query, through hppm (strategies direct, paper, robust; worker pools
/// of 2 and 1 threads) and through OMPL (RRTConnect, RRT*, BIT*, PRM*) with exact collision
/// checking. Every returned path is re-validated with the benchmark's own exact test; path
/// quality is length / the exact optimum of NAME.optimal.json.
///
/// Output: one Google Benchmark row per (family, planner) whose time column is the mean wall
/// time per query and whose counters carry the real statistics (success, valid, median_ms,
/// p95_ms, worst_ms, len_ratio, steps), then a Markdown table of all rows. Exit code 1 when any
/// returned path fails re-validation, 2 when the data cannot be loaded. Knobs: see README.md.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_clock.hpp"
#include "bench_report.hpp"
#include "exact_checker.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/common/worker_pool.hpp"
#include "scenario_set.hpp"
#ifdef HPPM_BENCH_WITH_OMPL
#include "ompl_runner.hpp"
#endif

#ifndef HPPM_BENCH_MAPS_DIR
#error "HPPM_BENCH_MAPS_DIR must be defined by the build"
#endif
#ifndef HPPM_BENCH_BUILD_TYPE
#define HPPM_BENCH_BUILD_TYPE "unknown"
#endif

namespace hppm::bench {
namespace {

using common::PlanRequest;
using common::PlanResult;
using common::Strategy;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kOmplSeed = 20261213;

BenchConfig g_config;
std::vector<Family> g_families;
std::vector<std::shared_ptr<const common::PreparedMap>> g_prepared;
std::vector<double> g_prepare_ms;
ResultStore g_store;
std::atomic<bool> g_invalid_found{false};

double elapsedMs(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string hppmLabel(Strategy s, unsigned threads) {
  return "hppm " + std::string(common::strategyName(s)) + " (" + std::to_string(threads) + " thr)";
}

/// Re-validates an ok path with the benchmark's own checker; reports violations loudly.
void checkPath(const Family& f, const std::string& planner, QueryOutcome& q,
               const common::Polyline& path, common::Vec2 start, common::Vec2 goal) {
  q.invalid_reason = f.checker->validatePath(path, start, goal);
  q.valid = q.invalid_reason.empty();
  q.length = pathLength(path);
  if (q.solvable && f.optimal[q.query]) q.ratio = q.length / *f.optimal[q.query];
  if (!q.valid) {
    g_invalid_found = true;
    std::cerr << "INVALID PATH: " << f.name << " / " << planner << " / query " << q.query << ": "
              << q.invalid_reason << "\n";
  }
}

void setRowCounters(benchmark::State& state, const RowResult& row) {
  const RowSummary s = summarize(row);
  auto frac = [](std::size_t a, std::size_t b) {
    return b == 0 ? 1.0 : static_cast<double>(a) / static_cast<double>(b);
  };
  state.counters["queries"] = static_cast<double>(s.queries);
  state.counters["success"] = frac(s.solved, s.solvable);
  state.counters["valid"] = frac(s.valid, s.ok_total);
  if (s.unsolvable > 0) state.counters["no_path_ok"] = frac(s.no_path_correct, s.unsolvable);
  state.counters["median_ms"] = s.median_ms;
  state.counters["p95_ms"] = s.p95_ms;
  state.counters["worst_ms"] = s.worst_ms;
  if (s.median_ratio) state.counters["len_ratio"] = *s.median_ratio;
  if (row.has_steps) state.counters["steps"] = s.median_steps;
  state.SetLabel(row.planner);
}

// ---------------------------------------------------------------------------------------------
// hppm

/// Plans every query of the family `rounds` times (one benchmark iteration per plan() call).
void benchHppm(benchmark::State& state, std::size_t fi, Strategy strategy, unsigned threads) {
  const Family& f = g_families[fi];
  if (!g_prepared[fi]) {
    state.SkipWithError("PreparedMap::build failed");
    for (auto _ : state) {
    }
    return;
  }
  const common::PreparedMap& prepared = *g_prepared[fi];
  // `threads` runners per query: the calling thread plus threads - 1 pool workers (as
  // `hppm plan --local --threads N` does); WorkerPool(threads) plus the helping caller would
  // run threads + 1.
  std::unique_ptr<common::TaskExecutor> executor;
  if (threads <= 1) {
    executor = std::make_unique<common::InlineExecutor>();
  } else {
    executor = std::make_unique<common::WorkerPool>(threads - 1);
  }
  common::TaskExecutor& pool = *executor;
  const std::size_t n = f.queries.size();
  common::PlannerOptions options;
  options.strategy = strategy;
  options.deadline_ms = g_config.hppm_deadline_ms;
  const auto deadline = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double, std::milli>(g_config.hppm_deadline_ms));

  std::vector<std::vector<double>> times(n);
  std::vector<PlanResult> first(n);
  std::vector<bool> deterministic(n, true);
  std::size_t i = 0;
  // One benchmark iteration per query. Its time is the median of up to `rounds` calls; a query
  // is repeated only while its calls so far took less than kRepeatBelowMs in total, so slow or
  // failing queries do not multiply the run time.
  constexpr double kRepeatBelowMs = 200.0;
  for (auto _ : state) {
    const std::size_t q = i++ % n;
    const PlanRequest request{f.queries[q].start, f.queries[q].goal, options};
    double spent_ms = 0.0;
    for (unsigned round = 0; round < g_config.rounds && (round == 0 || spent_ms < kRepeatBelowMs);
         ++round) {
      const auto stop = common::StopCondition::after(deadline);
      const double cpu0 = processCpuSeconds();
      const auto t0 = Clock::now();
      PlanResult r = common::plan(prepared, request, stop, pool);
      const double wall_ms = elapsedMs(t0, Clock::now());
      const double t_ms = g_config.cpu_clock ? 1000.0 * (processCpuSeconds() - cpu0) : wall_ms;
      spent_ms += t_ms;
      times[q].push_back(t_ms);
      if (round == 0) {
        first[q] = std::move(r);
      } else if (r.status != first[q].status || !(r.path == first[q].path)) {
        deterministic[q] = false;
      }
    }
    state.SetIterationTime(median(times[q]) / 1000.0);
  }

  RowResult row;
  row.family = f.name;
  row.planner = hppmLabel(strategy, threads);
  row.has_steps = true;
  row.can_prove_no_path = true;
  for (std::size_t q = 0; q < n && !times[q].empty(); ++q) {
    const PlanResult& r = first[q];
    QueryOutcome o;
    o.query = q;
    o.solvable = f.optimal[q].has_value();
    o.ok = r.status == common::StatusCode::Ok;
    o.no_path = r.status == common::StatusCode::NoPath;
    o.time_ms = median(times[q]);
    o.worst_ms = *std::max_element(times[q].begin(), times[q].end());
    o.steps = r.steps;
    o.status = std::string(common::statusName(r.status));
    o.message = r.message;
    o.deterministic = deterministic[q];
    if (o.ok) {
      checkPath(f, row.planner, o, r.path, f.queries[q].start, f.queries[q].goal);
      o.producer = std::string(common::strategyName(r.strategy));
      if (std::abs(r.length - o.length) > 1e-9 * std::max(1.0, o.length)) {
        std::ostringstream note;
        note.precision(12);
        note << "reported length " << r.length << " differs from the path's length " << o.length;
        o.note = note.str();
      }
    }
    row.outcomes.push_back(std::move(o));
  }
  setRowCounters(state, row);
  state.counters["prepare_ms"] = g_prepare_ms[fi];
  g_store.put(std::move(row));
}

/// hppm robust (2 threads) median time on the solvable queries of a family: taken from its
/// row when that ran, else measured here once per query.
double measureHppmReferenceMs(std::size_t fi) {
  const Family& f = g_families[fi];
  if (auto row = g_store.find(f.name, hppmLabel(Strategy::Robust, 2))) {
    const RowSummary s = summarize(*row);
    return s.solvable > 0 ? s.median_solvable_ms : s.median_ms;
  }
  if (!g_prepared[fi]) return 0.0;
  common::WorkerPool pool(1);  // two runners: the caller and one worker
  common::PlannerOptions options;
  options.deadline_ms = g_config.hppm_deadline_ms;
  std::vector<double> solvable;
  std::vector<double> all;
  for (std::size_t q = 0; q < f.queries.size(); ++q) {
    const double cpu0 = processCpuSeconds();
    const auto t0 = Clock::now();
    // Timing only (the OMPL planners' budget): the hppm rows plan and check these queries.
    (void)common::plan(*g_prepared[fi], {f.queries[q].start, f.queries[q].goal, options},
                       common::StopCondition::after(
                           std::chrono::milliseconds(static_cast<long>(g_config.hppm_deadline_ms))),
                       pool);
    const double t =
        g_config.cpu_clock ? 1000.0 * (processCpuSeconds() - cpu0) : elapsedMs(t0, Clock::now());
    all.push_back(t);
    if (f.optimal[q]) solvable.push_back(t);
  }
  return solvable.empty() ? median(all) : median(solvable);
}

/// Cached per family so that RRT*, BIT* and PRM* get the same budget.
double hppmReferenceMs(std::size_t fi) {
  static std::vector<std::optional<double>> cache;
  cache.resize(g_families.size());
  if (!cache[fi]) cache[fi] = measureHppmReferenceMs(fi);
  return *cache[fi];
}

// ---------------------------------------------------------------------------------------------
// OMPL
#ifdef HPPM_BENCH_WITH_OMPL

QueryOutcome omplOutcome(const Family& f, const std::string& planner, std::size_t q,
                         const OmplOutcome& r, bool simplified, double time_ms) {
  QueryOutcome o;
  o.query = q;
  o.solvable = f.optimal[q].has_value();
  o.ok = r.exact;
  o.time_ms = time_ms;
  o.worst_ms = time_ms;
  o.status = r.exact ? "ok" : r.status;
  if (o.ok) {
    checkPath(f, planner, o, simplified ? r.simplified : r.path, f.queries[q].start,
              f.queries[q].goal);
  }
  return o;
}

/// RRTConnect to its first solution (capped), then simplifyMax on that path. Two rows.
void benchRrtConnect(benchmark::State& state, std::size_t fi) {
  const Family& f = g_families[fi];
  const std::size_t n = f.queries.size();
  RowResult first;
  first.family = f.name;
  first.planner = "RRTConnect (first path)";
  RowResult simple = first;
  simple.planner = "RRTConnect + simplifyMax";
  OmplSession session(f.checker, OmplPlanner::RRTConnect);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t q = i++ % n;
    const OmplOutcome r = session.solve(f.queries[q].start, f.queries[q].goal,
                                        g_config.rrtconnect_timeout_s, true, g_config.cpu_clock);
    const double t_ms = g_config.cpu_clock ? r.solve_cpu_ms : r.solve_ms;
    state.SetIterationTime(t_ms / 1000.0);
    if (first.outcomes.size() < n) {
      first.outcomes.push_back(omplOutcome(f, first.planner, q, r, false, t_ms));
      simple.outcomes.push_back(
          omplOutcome(f, simple.planner, q, r, true,
                      t_ms + (g_config.cpu_clock ? r.simplify_cpu_ms : r.simplify_ms)));
    }
  }
  setRowCounters(state, first);
  const RowSummary s = summarize(simple);
  if (s.median_ratio) state.counters["simplified_len_ratio"] = *s.median_ratio;
  g_store.put(std::move(first));
  g_store.put(std::move(simple));
}

/// RRT*, BIT* or PRM* for a fixed budget per query (budget_s < 0: ten times hppm's median
/// time on the family). Budgeted solves run `ompl_threads` at a time, PRM* alone (it grows its
/// roadmap on a second thread of its own).
void benchOmplBudget(benchmark::State& state, std::size_t fi, OmplPlanner planner,
                     double budget_s) {
  const Family& f = g_families[fi];
  const std::size_t n = f.queries.size();
  RowResult row;
  row.family = f.name;
  double budget = budget_s;
  if (budget_s < 0.0) {
    const double ref_ms = hppmReferenceMs(fi);
    budget = std::clamp(g_config.ten_x_factor * ref_ms / 1000.0, 1e-4, g_config.ten_x_cap_s);
    std::ostringstream label;
    label.precision(3);
    label << omplPlannerName(planner) << " 10x hppm (" << budget * 1000.0 << " ms)";
    row.planner = label.str();
  } else {
    std::ostringstream label;
    label << omplPlannerName(planner) << " " << budget << " s";
    row.planner = label.str();
  }
  std::vector<OmplOutcome> results(n);
  const unsigned workers =
      planner == OmplPlanner::PRMstar ? 1u : std::max(1u, g_config.ompl_threads);
  for (auto _ : state) {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      OmplSession session(f.checker, planner);  // one per thread, built before its solves
      for (std::size_t q; (q = next.fetch_add(1)) < n;) {
        results[q] =
            session.solve(f.queries[q].start, f.queries[q].goal, budget, false, g_config.cpu_clock);
      }
    };
    std::vector<std::thread> pool;
    for (unsigned w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    double total_ms = 0.0;
    for (const auto& r : results) total_ms += g_config.cpu_clock ? r.solve_cpu_ms : r.solve_ms;
    state.SetIterationTime(total_ms / 1000.0 / static_cast<double>(std::max<std::size_t>(1, n)));
  }
  row.outcomes.clear();
  for (std::size_t q = 0; q < n; ++q) {
    const double t_ms = g_config.cpu_clock ? results[q].solve_cpu_ms : results[q].solve_ms;
    row.outcomes.push_back(omplOutcome(f, row.planner, q, results[q], false, t_ms));
  }
  setRowCounters(state, row);
  state.counters["budget_ms"] = budget * 1000.0;
  g_store.put(std::move(row));
}
#endif  // HPPM_BENCH_WITH_OMPL

// ---------------------------------------------------------------------------------------------
// Registration, context and the Markdown report

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

/// The 1-minute load average (other processes compete for the cores; times depend on it).
std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "unknown" : one;
}

std::string compilerName() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

std::string configText() {
  std::ostringstream o;
  o << "queries/family="
    << (g_config.max_queries == 0 ? std::string("all") : std::to_string(g_config.max_queries))
    << ", hppm rounds=" << g_config.rounds << ", hppm deadline=" << g_config.hppm_deadline_ms
    << " ms, clock=" << (g_config.cpu_clock ? "cpu" : "wall");
#ifdef HPPM_BENCH_WITH_OMPL
  if (g_config.run_ompl) {
    o << ", OMPL budgets=";
    for (std::size_t i = 0; i < g_config.budgets_s.size(); ++i) {
      o << (i ? "," : "") << g_config.budgets_s[i];
    }
    o << " s + 10x hppm (cap " << g_config.ten_x_cap_s
      << " s), RRTConnect cap=" << g_config.rrtconnect_timeout_s
      << " s, OMPL threads=" << g_config.ompl_threads << " (PRM* 1), seed=" << kOmplSeed;
  }
#endif
  return o.str();
}

void addContext() {
  benchmark::AddCustomContext("cpu_model", cpuModel());
  benchmark::AddCustomContext("hw_threads", std::to_string(std::thread::hardware_concurrency()));
  benchmark::AddCustomContext("compiler", compilerName());
  benchmark::AddCustomContext("build_type", HPPM_BENCH_BUILD_TYPE);
#ifdef HPPM_BENCH_WITH_OMPL
  benchmark::AddCustomContext("ompl", omplVersion());
#else
  benchmark::AddCustomContext("ompl", "not built (HPPM_BUILD_OMPL_BENCH=OFF or not found)");
#endif
  benchmark::AddCustomContext("scenario_config", configText());
}

double maxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

void registerAll() {
  const Strategy strategies[] = {Strategy::Direct, Strategy::Paper, Strategy::Robust};
  for (std::size_t fi = 0; fi < g_families.size(); ++fi) {
    const Family& f = g_families[fi];
    const auto n = static_cast<benchmark::IterationCount>(f.queries.size());
    for (unsigned threads : {2u, 1u}) {
      for (Strategy s : strategies) {
        const std::string name = "scenario/" + f.name + "/hppm_" +
                                 std::string(common::strategyName(s)) +
                                 "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(name.c_str(), benchHppm, fi, s, threads)
            ->Iterations(n)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->ComputeStatistics("max", maxOf);
      }
    }
#ifdef HPPM_BENCH_WITH_OMPL
    if (!g_config.run_ompl) continue;
    benchmark::RegisterBenchmark(("scenario/" + f.name + "/ompl_rrtconnect").c_str(),
                                 benchRrtConnect, fi)
        ->Iterations(n)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->ComputeStatistics("max", maxOf);
    const OmplPlanner budgeted[] = {OmplPlanner::RRTstar, OmplPlanner::BITstar,
                                    OmplPlanner::PRMstar};
    std::vector<double> budgets = g_config.budgets_s;
    budgets.push_back(-1.0);  // 10x hppm
    for (double b : budgets) {
      for (OmplPlanner p : budgeted) {
        std::string pname = omplPlannerName(p);
        std::replace(pname.begin(), pname.end(), '*', 's');
        std::ostringstream name;
        name << "scenario/" << f.name << "/ompl_" << pname << "/budget:";
        if (b < 0.0) {
          name << "10x_hppm";
        } else {
          name << b << "s";
        }
        benchmark::RegisterBenchmark(name.str().c_str(), benchOmplBudget, fi, p, b)
            ->Iterations(1)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->ComputeStatistics("max", maxOf);
      }
    }
#endif
  }
}

std::string ratioText(const std::optional<double>& r) {
  if (!r) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", *r);
  return buf;
}

/// The comparison the issue asks for, per family: hppm (robust, 2 threads) against
/// RRTConnect's first path and against the length RRT*, BIT* and PRM* reach in 10x its time.
std::string comparisonReport(const std::vector<RowResult>& rows) {
  std::ostringstream md;
  for (const Family& f : g_families) {
    const auto hppm = g_store.find(f.name, hppmLabel(Strategy::Robust, 2));
    if (!hppm || f.solvable() == 0) continue;
    const RowSummary hs = summarize(*hppm);
    for (const RowResult& r : rows) {
      if (r.family != f.name) continue;
      const bool vs_first = r.planner == "RRTConnect (first path)";
      const bool vs_10x = r.planner.find("10x hppm") != std::string::npos;
      if (!vs_first && !vs_10x) continue;
      const RowSummary os = summarize(r);
      // Per query, over the solvable queries both solved with a valid path.
      std::size_t both = 0;
      std::size_t hppm_better = 0;
      for (std::size_t q = 0; q < r.outcomes.size() && q < hppm->outcomes.size(); ++q) {
        const QueryOutcome& h = hppm->outcomes[q];
        const QueryOutcome& o = r.outcomes[q];
        if (!h.solvable || !(h.ok && h.valid) || !(o.ok && o.valid)) continue;
        ++both;
        if (vs_first ? h.time_ms < o.time_ms : h.length < o.length) ++hppm_better;
      }
      char buf[512];
      if (vs_first) {
        std::snprintf(
            buf, sizeof buf,
            "- %s: hppm robust median %.3f ms vs RRTConnect first path %.3f ms "
            "(%.1fx); hppm faster on %zu/%zu queries both solved; RRTConnect solved "
            "%zu/%zu\n",
            f.name.c_str(), hs.median_solvable_ms, os.median_solvable_ms,
            hs.median_solvable_ms > 0 ? os.median_solvable_ms / hs.median_solvable_ms : 0.0,
            hppm_better, both, os.solved, os.solvable);
      } else {
        std::snprintf(buf, sizeof buf,
                      "- %s: hppm robust median len/opt %s vs %s %s (solved %zu/%zu); hppm "
                      "shorter on %zu/%zu queries both solved\n",
                      f.name.c_str(), ratioText(hs.median_ratio).c_str(), r.planner.c_str(),
                      ratioText(os.median_ratio).c_str(), os.solved, os.solvable, hppm_better,
                      both);
      }
      md << buf;
    }
  }
  return md.str();
}

/// One line per family for the README front page: the default hppm against OMPL's best.
std::string headlineReport(const std::vector<RowResult>& rows) {
  auto find = [&](const std::string& family, const std::string& planner) -> const RowResult* {
    for (const RowResult& r : rows) {
      if (r.family == family && r.planner == planner) return &r;
    }
    return nullptr;
  };
  auto cell = [](const RowResult* r, bool with_time) -> std::string {
    if (r == nullptr) return "–";
    const RowSummary s = summarize(*r);
    std::ostringstream o;
    o << ratioText(s.median_ratio);
    if (s.solvable > 0 && s.solved != s.solvable) o << " (" << s.solved << "/" << s.solvable << ")";
    if (with_time) {
      char buf[48];
      std::snprintf(buf, sizeof buf, ", %.3g ms", s.median_solvable_ms);
      o << buf;
    }
    return o.str();
  };
  double big = 0.0;
  for (double b : g_config.budgets_s) big = std::max(big, b);
  std::ostringstream budget;
  budget << big;
  std::ostringstream md;
  md << "| family | hppm robust (2 thr): len/opt, median ms | RRTConnect first path | "
        "RRTConnect + simplifyMax | RRT* "
     << budget.str() << " s | BIT* " << budget.str() << " s | PRM* " << budget.str()
     << " s | RRT* / BIT* / PRM* at 10x hppm |\n|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const Family& f : g_families) {
    const RowResult* h = find(f.name, hppmLabel(Strategy::Robust, 2));
    if (h == nullptr || f.solvable() == 0) continue;
    any = true;
    std::string ten_x;
    for (const RowResult& r : rows) {
      if (r.family != f.name || r.planner.find("10x hppm") == std::string::npos) continue;
      if (!ten_x.empty()) ten_x += " / ";
      ten_x += cell(&r, false);
    }
    const std::string suffix = " " + budget.str() + " s";
    md << "| " << f.name << " | " << cell(h, true) << " | "
       << cell(find(f.name, "RRTConnect (first path)"), true) << " | "
       << cell(find(f.name, "RRTConnect + simplifyMax"), true) << " | "
       << cell(find(f.name, "RRT*" + suffix), false) << " | "
       << cell(find(f.name, "BIT*" + suffix), false) << " | "
       << cell(find(f.name, "PRM*" + suffix), false) << " | " << (ten_x.empty() ? "–" : ten_x)
       << " |\n";
  }
  return any ? md.str() : std::string();
}

/// Which strategy produced the paths of the default (robust, 2 threads) rows.
std::string producerReport(const std::vector<RowResult>& rows) {
  std::ostringstream md;
  for (const RowResult& r : rows) {
    if (r.planner != hppmLabel(Strategy::Robust, 2)) continue;
    std::vector<std::pair<std::string, int>> counts;
    for (const QueryOutcome& q : r.outcomes) {
      if (!q.ok) continue;
      auto it = std::find_if(counts.begin(), counts.end(),
                             [&](const auto& c) { return c.first == q.producer; });
      if (it == counts.end()) {
        counts.emplace_back(q.producer, 1);
      } else {
        ++it->second;
      }
    }
    if (counts.empty()) continue;
    md << "- " << r.family << " / " << r.planner << ":";
    for (const auto& [name, n] : counts) md << " " << name << " " << n;
    md << "\n";
  }
  return md.str();
}

/// The targets (#4 section 4) checked against hppm robust (2 threads), the default.
std::string targetsReport(const std::vector<RowResult>& rows) {
  std::ostringstream md;
  auto line = [&](bool met, const std::string& what) {
    md << "- " << (met ? "met" : "**MISSED**") << ": " << what << "\n";
  };
  char buf[512];
  for (const Family& f : g_families) {
    const auto hppm = g_store.find(f.name, hppmLabel(Strategy::Robust, 2));
    if (!hppm) continue;
    const RowSummary s = summarize(*hppm);
    std::snprintf(buf, sizeof buf, "%s: %zu/%zu paths valid", f.name.c_str(), s.valid, s.ok_total);
    line(s.valid == s.ok_total, buf);
    if (s.solvable > 0) {
      const double rate = static_cast<double>(s.solved) / static_cast<double>(s.solvable);
      std::snprintf(buf, sizeof buf, "%s: success %.1f %% >= 99 %% (%zu/%zu)", f.name.c_str(),
                    100.0 * rate, s.solved, s.solvable);
      line(rate >= 0.99, buf);
      std::snprintf(buf, sizeof buf, "%s: median len/opt %s <= 1.05", f.name.c_str(),
                    ratioText(s.median_ratio).c_str());
      line(s.median_ratio && *s.median_ratio <= 1.05, buf);
    }
    if (s.unsolvable > 0 || s.no_path_wrong > 0) {
      std::snprintf(buf, sizeof buf,
                    "%s: %zu/%zu unsolvable answered no_path, worst %.3f ms <= 10 ms; %zu "
                    "solvable answered no_path",
                    f.name.c_str(), s.no_path_correct, s.unsolvable, s.no_path_worst_ms,
                    s.no_path_wrong);
      line(s.no_path_correct == s.unsolvable && s.no_path_worst_ms <= 10.0 && s.no_path_wrong == 0,
           buf);
    }
    const double limit_ms = f.name.rfind("paper-2000", 0) == 0    ? 5.0
                            : f.name.rfind("scale-20000", 0) == 0 ? 50.0
                                                                  : 0.0;
    if (limit_ms > 0.0) {
      std::snprintf(buf, sizeof buf, "%s: median time %.3f ms <= %.0f ms", f.name.c_str(),
                    s.median_ms, limit_ms);
      line(s.median_ms <= limit_ms, buf);
    }
    for (const RowResult& r : rows) {
      if (r.family != f.name || s.solvable == 0) continue;
      const RowSummary os = summarize(r);
      if (r.planner == "RRTConnect (first path)") {
        std::snprintf(buf, sizeof buf,
                      "%s: faster than RRTConnect to a first path (median %.3f "
                      "vs %.3f ms over the solvable queries)",
                      f.name.c_str(), s.median_solvable_ms, os.median_solvable_ms);
        line(s.median_solvable_ms < os.median_solvable_ms, buf);
      } else if (r.planner.find("10x hppm") != std::string::npos) {
        // A planner that solved nothing reached no length: hppm is shorter if it solved any.
        const bool shorter =
            s.median_ratio && (!os.median_ratio || *s.median_ratio < *os.median_ratio);
        std::snprintf(buf, sizeof buf,
                      "%s: shorter than %s (median len/opt %s vs %s, it "
                      "solved %zu/%zu)",
                      f.name.c_str(), r.planner.c_str(), ratioText(s.median_ratio).c_str(),
                      ratioText(os.median_ratio).c_str(), os.solved, os.solvable);
        line(shorter, buf);
      }
    }
  }
  return md.str();
}

}  // namespace
}  // namespace hppm::bench

int main(int argc, char** argv) {
  using namespace hppm::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    g_config = readBenchConfig(HPPM_BENCH_MAPS_DIR);
    for (const std::string& name : g_config.families) {
      g_families.push_back(loadFamily(g_config.maps_dir, name, g_config.max_queries));
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_scenarios: " << e.what() << "\n";
    return 2;
  }
  for (const Family& f : g_families) {
    const auto t0 = Clock::now();
    auto prepared = hppm::common::PreparedMap::build(f.map);
    g_prepare_ms.push_back(elapsedMs(t0, Clock::now()));
    if (prepared) {
      g_prepared.push_back(prepared.value());
    } else {
      std::cerr << "bench_scenarios: " << f.name << ": " << prepared.status().toString() << "\n";
      g_prepared.push_back(nullptr);
    }
  }
#ifdef HPPM_BENCH_WITH_OMPL
  initOmpl(kOmplSeed);
#endif
  addContext();
  const std::string load_before = loadAverage();
  registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  const auto rows = g_store.rows();
  std::ostringstream header;
  header << "\n## Scenario benchmark\n\n"
         << "Machine: " << cpuModel() << ", " << std::thread::hardware_concurrency()
         << " hardware threads; " << compilerName() << ", " << HPPM_BENCH_BUILD_TYPE
         << " build. Load average (1 min) " << load_before << " at start, " << loadAverage()
         << " at end.\n"
         << "Config: " << configText() << ".\n"
         << "success = solved / solvable queries; valid = paths passing the benchmark's own "
            "exact re-validation / paths returned; times over all queries of the family "
         << (g_config.cpu_clock ? "in CPU time (hppm: process CPU summed over its threads; "
                                  "OMPL: the solving thread's CPU; budgets in CPU time)"
                                : "in wall time (OMPL budgeted rows: wall time of solve(), "
                                  "i.e. about the budget)")
         << "; len/opt over the solved solvable queries.\n\n";
  std::string report = markdownReport(rows, header.str());
  const std::string headline = headlineReport(rows);
  if (!headline.empty()) {
    report +=
        "\nSummary, median length / optimum over the solvable queries each planner solved "
        "(solved count when not all; times: median over the solvable queries):\n\n" +
        headline;
  }
  const std::string cmp = comparisonReport(rows);
  if (!cmp.empty()) report += "\nhppm against OMPL:\n\n" + cmp;
  const std::string producers = producerReport(rows);
  if (!producers.empty()) {
    report += "\nStrategy that produced each hppm path (PlanResult::strategy):\n\n" + producers;
  }
  const std::string targets = targetsReport(rows);
  if (!targets.empty()) {
    report +=
        "\nIssue #4 targets, hppm robust (2 thr) (times depend on machine load):\n\n" + targets;
  }
  std::cout << report << std::flush;
  if (!g_config.markdown_path.empty()) {
    std::ofstream out(g_config.markdown_path);
    out << report;
  }
  if (g_invalid_found) {
    std::cerr << "bench_scenarios: at least one returned path failed re-validation\n";
    return 1;
  }
  return 0;
}
