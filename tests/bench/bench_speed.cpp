/// @file bench_speed.cpp
/// Issue 9's side-by-side table: hppm's default strategy with 1 and 2 threads against OMPL
/// RRTConnect (first path, and + simplifyMax) on every scenario family, several generated
/// seeds each, wall and CPU time, in one run on one machine.
///
/// Families come from family_gen (the recipes of ../shared/maps/README.md for any seed, plus
/// scale-200000). Per seed the first HPPM_SPEED_SOLVABLE solvable queries are taken, with
/// every unsolvable query before them (enclosed's two no_path queries). Every query's exact
/// optimum comes from the benchmark's own tangent-graph solver (shortest_path.hpp), cached
/// on disk; where the solver gives up (work cap) the best valid length any planner reached
/// in the run stands in, and the table says so.
///
/// hppm: plan() on a PreparedMap built once per seed (build time, CPU and memory reported
/// per family); "threads" counts the threads that run a query: 1 = the calling thread alone
/// (InlineExecutor), t > 1 = the caller plus a WorkerPool of t - 1 (as `hppm plan --local
/// --threads t` does). Each query is planned up to HPPM_SPEED_ROUNDS times (while its calls
/// took < 200 ms in total), the thread counts' blocks of calls interleaved query by query (so
/// the thread counts see the same machine; every other query in reverse order); its time is the
/// median of its calls; wall time and the process' CPU time (all threads) per call. Paths must be
/// bit-identical across rounds and across thread counts. The hypervisor's steal time during
/// each thread count's calls is reported with them (on a virtual machine other guests may take
/// its CPUs; two threads need both at once, so a run with steal understates their speed-up).
///
/// OMPL: one OmplSession per seed (space, checker, motion validator, planner and simplifier
/// set up before any timing); per query HPPM_SPEED_OMPL_RUNS runs (each with its own random
/// stream), and the query's time and length are the medians over its runs. Timed: solve()
/// alone (first path), and solve() + simplifyMax (the path after simplification).
///
/// Every path is re-validated with the benchmark's own exact checker. Exit code 1 on any
/// invalid path, any hppm path differing between thread counts or rounds, or a wrong
/// no_path; 2 when the set-up fails.

#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_clock.hpp"
#include "bench_report.hpp"
#include "exact_checker.hpp"
#include "family_gen.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/common/worker_pool.hpp"
#include "shortest_path.hpp"
#ifdef HPPM_BENCH_WITH_OMPL
#include "ompl_runner.hpp"
#endif

#ifndef HPPM_BENCH_CACHE_DIR
#error "HPPM_BENCH_CACHE_DIR must be defined by the build"
#endif
#ifndef HPPM_BENCH_BUILD_TYPE
#define HPPM_BENCH_BUILD_TYPE "unknown"
#endif

namespace hppm::bench {
namespace {

using common::PlanResult;
using common::Vec2;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kOmplSeed = 20261215;
constexpr double kRepeatBelowMs = 200.0;  // repeat a query only while its calls are cheap

// ---------------------------------------------------------------------------------------------
// Configuration (environment)

struct Config {
  std::vector<std::string> families;
  unsigned seeds = 5;
  unsigned solvable = 5;
  unsigned rounds = 5;
  std::vector<unsigned> threads = {1, 2};
  double deadline_ms = 5000.0;
  bool run_ompl = true;
  unsigned ompl_runs = 3;
  double rrtc_timeout_s = 10.0;
  std::string rrtc_range = "tune";  // "tune" | "default" | a number (map units)
  std::string cache_dir = HPPM_BENCH_CACHE_DIR;
  bool write_maps = false;
  std::string markdown_path;
};

Config g_config;

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

double envNumber(const char* name, double fallback) {
  const char* v = env(name);
  if (v == nullptr) return fallback;
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  if (end == v || *end != '\0' || !(d >= 0.0)) {
    throw std::runtime_error(std::string(name) + ": expected a number >= 0, got '" + v + "'");
  }
  return d;
}

std::vector<std::string> splitComma(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

Config readConfig() {
  Config c;
  c.families = generatedFamilyNames();
  if (const char* v = env("HPPM_SPEED_FAMILIES")) c.families = splitComma(v);
  for (const std::string& f : c.families) {
    const auto& known = generatedFamilyNames();
    if (std::find(known.begin(), known.end(), f) == known.end()) {
      throw std::runtime_error("HPPM_SPEED_FAMILIES: unknown family '" + f + "'");
    }
  }
  c.seeds = std::max(1u, static_cast<unsigned>(envNumber("HPPM_SPEED_SEEDS", c.seeds)));
  c.solvable = std::max(1u, static_cast<unsigned>(envNumber("HPPM_SPEED_SOLVABLE", c.solvable)));
  c.rounds = std::max(1u, static_cast<unsigned>(envNumber("HPPM_SPEED_ROUNDS", c.rounds)));
  if (const char* v = env("HPPM_SPEED_THREADS")) {
    c.threads.clear();
    for (const auto& t : splitComma(v)) c.threads.push_back(std::max(1, std::atoi(t.c_str())));
  }
  c.deadline_ms = envNumber("HPPM_SPEED_DEADLINE_MS", c.deadline_ms);
  if (const char* v = env("HPPM_BENCH_OMPL")) c.run_ompl = std::string(v) != "0";
  c.ompl_runs = std::max(1u, static_cast<unsigned>(envNumber("HPPM_SPEED_OMPL_RUNS", c.ompl_runs)));
  c.rrtc_timeout_s = envNumber("HPPM_SPEED_RRTC_TIMEOUT", c.rrtc_timeout_s);
  if (const char* v = env("HPPM_SPEED_RRTC_RANGE")) c.rrtc_range = v;
  if (c.rrtc_range != "default" && c.rrtc_range != "tune") {
    envNumber("HPPM_SPEED_RRTC_RANGE", 0.0);  // validates
  }
  if (const char* v = env("HPPM_BENCH_CACHE")) c.cache_dir = v;
  if (const char* v = env("HPPM_SPEED_WRITE_MAPS")) c.write_maps = std::string(v) == "1";
  if (const char* v = env("HPPM_SPEED_MARKDOWN")) c.markdown_path = v;
  return c;
}

// ---------------------------------------------------------------------------------------------
// Families, optima (cached) and prepared maps

struct Optimum {
  enum class Kind { Exact, NoPath, Unknown };
  Kind kind = Kind::Unknown;
  double length = 0.0;
};

struct Instance {
  GeneratedFamily gen;
  std::shared_ptr<const ExactChecker> checker;
  std::shared_ptr<const common::PreparedMap> prepared;
  double prepare_wall_ms = 0.0;
  double prepare_cpu_ms = 0.0;
  double prepare_mb = 0.0;   ///< heap in use after build minus before (mallinfo2)
  double retained_mb = 0.0;  ///< heap released when the PreparedMap is destroyed after the run
  double optimum_ms = 0.0;   ///< time spent computing optima not found in the cache
  std::size_t circles = 0;
};

struct Item {
  std::size_t instance = 0;
  std::size_t query = 0;  ///< index in the generated query list
  Vec2 start;
  Vec2 goal;
  Optimum optimum;
};

struct FamilyData {
  std::string name;
  bool loaded = false;
  std::vector<Instance> instances;
  std::vector<Item> items;
};

std::vector<FamilyData> g_families;
bool g_failed = false;  // invalid path, wrong no_path, non-determinism

double heapMb() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<double>(mi.uordblks + mi.hblkhd) / (1024.0 * 1024.0);
}

std::uint64_t mapHash(const common::Map& map) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int k = 0; k < 8; ++k) {
      h ^= (bits >> (8 * k)) & 0xFF;
      h *= 1099511628211ull;
    }
  };
  mix(map.bounds.min.x);
  mix(map.bounds.min.y);
  mix(map.bounds.max.x);
  mix(map.bounds.max.y);
  mix(map.robot_radius);
  for (const auto& c : map.circles) {
    mix(c.x);
    mix(c.y);
    mix(c.r);
  }
  return h;
}

/// NAME.optimal.json in the cache: per query {query, status ok|no_path|unknown, length},
/// valid while "generator" and "map_hash" match.
class OptimumCache {
 public:
  OptimumCache(const std::string& dir, const common::Map& map)
      : path_(dir + "/" + map.name + ".optimal.json"), hash_(mapHash(map)) {
    std::ifstream in(path_);
    if (!in) return;
    try {
      nlohmann::json doc;
      in >> doc;
      if (doc.at("generator").get<int>() != kFamilyGeneratorVersion ||
          doc.at("map_hash").get<std::string>() != std::to_string(hash_)) {
        return;
      }
      for (const auto& q : doc.at("queries")) {
        Optimum o;
        const std::string st = q.at("status").get<std::string>();
        if (st == "ok") {
          o.kind = Optimum::Kind::Exact;
          o.length = q.at("length").get<double>();
        } else if (st == "no_path") {
          o.kind = Optimum::Kind::NoPath;
        } else {
          continue;
        }
        known_[q.at("query").get<std::size_t>()] = o;
      }
    } catch (const std::exception&) {
      known_.clear();  // unreadable cache: recompute
    }
  }
  std::optional<Optimum> find(std::size_t q) const {
    auto it = known_.find(q);
    if (it == known_.end()) return std::nullopt;
    return it->second;
  }
  void put(std::size_t q, Optimum o) {
    known_[q] = o;
    dirty_ = true;
  }
  void save(const std::string& map_name) const {
    if (!dirty_) return;
    nlohmann::json doc;
    doc["format"] = "hppm-optimal/1";
    doc["map"] = map_name;
    doc["generator"] = kFamilyGeneratorVersion;
    doc["map_hash"] = std::to_string(hash_);
    doc["note"] =
        "exact shortest path length per query (tests/bench/shortest_path.cpp, tangent "
        "visibility graph); the infimum touches obstacles, so every valid path is longer";
    doc["queries"] = nlohmann::json::array();
    for (const auto& [q, o] : known_) {
      nlohmann::json e;
      e["query"] = q;
      e["status"] = o.kind == Optimum::Kind::Exact ? "ok" : "no_path";
      if (o.kind == Optimum::Kind::Exact) e["length"] = o.length;
      doc["queries"].push_back(e);
    }
    std::ofstream out(path_);
    out << doc.dump(1) << "\n";
  }

 private:
  std::string path_;
  std::uint64_t hash_;
  std::map<std::size_t, Optimum> known_;
  bool dirty_ = false;
};

void writeMapFiles(const std::string& dir, const GeneratedFamily& gen) {
  std::ofstream(dir + "/" + gen.map.name + ".map.json") << common::serializeMap(gen.map) << "\n";
  nlohmann::json q;
  q["format"] = "hppm-queries/1";
  q["map"] = gen.map.name;
  q["queries"] = nlohmann::json::array();
  for (const auto& query : gen.queries) {
    q["queries"].push_back(
        {{"start", {query.start.x, query.start.y}}, {"goal", {query.goal.x, query.goal.y}}});
  }
  std::ofstream(dir + "/" + gen.map.name + ".queries.json") << q.dump(1) << "\n";
}

void loadFamily(FamilyData& fam) {
  if (fam.loaded) return;
  std::filesystem::create_directories(g_config.cache_dir);
  for (unsigned seed = 1; seed <= g_config.seeds; ++seed) {
    Instance inst;
    inst.gen = generateFamily(fam.name, seed);
    if (g_config.write_maps) writeMapFiles(g_config.cache_dir, inst.gen);
    const common::Map& map = inst.gen.map;
    inst.checker = std::make_shared<const ExactChecker>(map.bounds, map.circles);
    inst.circles = map.circles.size();

    // Optima: from the cache, else computed (the solver is built only when needed).
    OptimumCache cache(g_config.cache_dir, map);
    std::unique_ptr<ShortestPathSolver> solver;
    unsigned solvable = 0;
    const std::size_t index = fam.instances.size();
    for (std::size_t q = 0; q < inst.gen.queries.size() && solvable < g_config.solvable; ++q) {
      std::optional<Optimum> o = cache.find(q);
      if (!o) {
        const auto t0 = Clock::now();
        if (!solver) solver = std::make_unique<ShortestPathSolver>(map.bounds, map.circles);
        const OptimumResult r = solver->solve(inst.gen.queries[q].start, inst.gen.queries[q].goal);
        o = Optimum{};
        if (r.kind == OptimumResult::Kind::Path) {
          o->kind = Optimum::Kind::Exact;
          o->length = r.length;
        } else if (r.kind == OptimumResult::Kind::NoPath) {
          o->kind = Optimum::Kind::NoPath;
        }
        if (o->kind != Optimum::Kind::Unknown) cache.put(q, *o);
        inst.optimum_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      }
      if (o->kind != Optimum::Kind::NoPath) ++solvable;
      fam.items.push_back({index, q, inst.gen.queries[q].start, inst.gen.queries[q].goal, *o});
    }
    cache.save(map.name);
    solver.reset();

    // PreparedMap: build time (wall and CPU) and the heap it holds.
    const double mb0 = heapMb();
    const double cpu0 = threadCpuSeconds();
    const auto t0 = Clock::now();
    auto prepared = common::PreparedMap::build(map);
    inst.prepare_wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    inst.prepare_cpu_ms = 1000.0 * (threadCpuSeconds() - cpu0);
    if (!prepared) {
      throw std::runtime_error(map.name + ": PreparedMap::build: " + prepared.status().toString());
    }
    inst.prepared = prepared.value();
    inst.prepare_mb = heapMb() - mb0;
    fam.instances.push_back(std::move(inst));
  }
  fam.loaded = true;
}

/// Frees a family after its last row; records the heap its PreparedMaps held by then
/// (including caches filled lazily while planning).
void releaseFamily(FamilyData& fam) {
  for (Instance& inst : fam.instances) {
    const double before = heapMb();
    inst.prepared.reset();
    inst.retained_mb = before - heapMb();
    inst.gen.map.circles.clear();
    inst.gen.map.circles.shrink_to_fit();
    inst.checker.reset();
  }
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string ms(double v) {
  if (v < 1.0) return fmt("%.3f", v);
  if (v < 10.0) return fmt("%.2f", v);
  if (v < 1000.0) return fmt("%.1f", v);
  return fmt("%.0f", v);
}

// ---------------------------------------------------------------------------------------------
// Rows

/// One planner on one item.
struct Outcome {
  bool ok = false;       ///< a path (OMPL: an exact solution in every run)
  bool valid = false;    ///< every returned path passed re-validation
  bool no_path = false;  ///< hppm answered no_path
  std::string status;
  std::string message;
  std::string invalid_reason;
  double wall_ms = 0.0;  ///< median over calls / runs
  double cpu_ms = 0.0;   ///< median over calls / runs
  double worst_wall_ms = 0.0;
  double first_wall_ms = 0.0;  ///< hppm: the first call of the query's block (workers idle)
  double length = 0.0;         ///< median over runs (hppm: the path's length)
  bool deterministic = true;
  std::string producer;
  common::Polyline path;       ///< hppm: first call's path (compared across thread counts)
  unsigned legs_traced = 0;    ///< hppm: submaps with HPPM steps (curves traced)
  unsigned legs_straight = 0;  ///< hppm: usable submaps of 0 steps (an exactly free segment)
};

struct Row {
  std::string family;
  std::string planner;
  bool hppm = false;
  unsigned threads = 0;
  std::vector<Outcome> out;    ///< per item of the family
  double block_wall_s = 0.0;   ///< hppm: wall time of the row's blocks of calls
  double block_steal_s = 0.0;  ///< hppm: steal time (stealSeconds) during them
};

std::vector<Row> g_rows;

std::string hppmLabel(unsigned threads) {
  const common::PlannerOptions defaults;
  return "hppm default (" + std::string(common::strategyName(defaults.strategy)) + "), " +
         std::to_string(threads) + " thr";
}

void validate(const Instance& inst, const Item& item, const common::Polyline& path,
              const std::string& who, Outcome& o) {
  const std::string why = inst.checker->validatePath(path, item.start, item.goal);
  if (!why.empty()) {
    o.valid = false;
    o.invalid_reason = why;
    g_failed = true;
    std::cerr << "INVALID PATH: " << inst.gen.map.name << " q" << item.query << " / " << who << ": "
              << why << "\n";
  }
}

/// The thread counts interleaved per query: each query's calls with one thread count (a block
/// of up to HPPM_SPEED_ROUNDS calls), then with the next, the order reversed from one query to
/// the next, so that whatever else the machine does falls on all of them alike (the rows of
/// 1 and 2 threads ran in two passes before, and a drift between the passes showed as a
/// thread-count difference on the serial small maps: paper-200 0.110 vs 0.135 ms,
/// 2026-12-20). Calls of one thread count follow each other within a block, as in a busy
/// service; the first call of a block finds the pool's workers asleep since the previous
/// block and is reported on its own (first_wall_ms). One Row per thread count.
void benchHppm(benchmark::State& state, std::size_t fi) {
  FamilyData& fam = g_families[fi];
  loadFamily(fam);
  const std::vector<unsigned>& counts = g_config.threads;
  std::vector<std::unique_ptr<common::TaskExecutor>> executors;
  std::vector<Row> rows(counts.size());
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const unsigned threads = counts[k];
    if (threads <= 1) {
      executors.push_back(std::make_unique<common::InlineExecutor>());
    } else {
      executors.push_back(std::make_unique<common::WorkerPool>(threads - 1));
    }
    rows[k].family = fam.name;
    rows[k].planner = hppmLabel(threads);
    rows[k].hppm = true;
    rows[k].threads = threads;
  }
  common::PlannerOptions options;
  options.deadline_ms = g_config.deadline_ms;
  const auto deadline = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double, std::milli>(g_config.deadline_ms));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t item_k = i++;
    const Item& item = fam.items[item_k % fam.items.size()];
    const Instance& inst = fam.instances[item.instance];
    const common::PlanRequest request{item.start, item.goal, options};
    std::vector<std::vector<double>> walls(counts.size()), cpus(counts.size());
    std::vector<Outcome> outs(counts.size());
    std::vector<PlanResult> first(counts.size());
    for (std::size_t n = 0; n < counts.size(); ++n) {
      const std::size_t k = item_k % 2 == 0 ? n : counts.size() - 1 - n;
      const double steal0 = stealSeconds();
      const auto block0 = Clock::now();
      double spent = 0.0;
      for (unsigned round = 0; round < g_config.rounds && (round == 0 || spent < kRepeatBelowMs);
           ++round) {
        const auto stop = common::StopCondition::after(deadline);
        const double cpu0 = processCpuSeconds();
        const auto t0 = Clock::now();
        PlanResult r = common::plan(*inst.prepared, request, stop, *executors[k]);
        const double wall = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        const double cpu = 1000.0 * (processCpuSeconds() - cpu0);
        walls[k].push_back(wall);
        cpus[k].push_back(cpu);
        spent += wall;
        if (round == 0) {
          first[k] = std::move(r);
        } else if (r.status != first[k].status || !(r.path == first[k].path)) {
          outs[k].deterministic = false;
        }
      }
      rows[k].block_wall_s += std::chrono::duration<double>(Clock::now() - block0).count();
      rows[k].block_steal_s += stealSeconds() - steal0;
    }
    state.SetIterationTime(median(walls.front()) / 1000.0);
    if (rows.front().out.size() >= fam.items.size()) continue;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      Outcome& o = outs[k];
      const PlanResult& r = first[k];
      o.wall_ms = median(walls[k]);
      o.cpu_ms = median(cpus[k]);
      o.worst_wall_ms = *std::max_element(walls[k].begin(), walls[k].end());
      o.first_wall_ms = walls[k].front();
      o.status = std::string(common::statusName(r.status));
      o.message = r.message;
      o.ok = r.status == common::StatusCode::Ok;
      o.no_path = r.status == common::StatusCode::NoPath;
      o.valid = o.ok;
      if (o.ok) {
        validate(inst, item, r.path, rows[k].planner, o);
        o.length = pathLength(r.path);
        o.producer = std::string(common::strategyName(r.strategy));
        for (const common::SubmapStats& sm : r.submaps) {
          if (sm.steps > 0) ++o.legs_traced;
          if (sm.steps == 0 && sm.status == common::StatusCode::Ok) ++o.legs_straight;
        }
        o.path = r.path;
      }
      if (!o.deterministic) g_failed = true;
      rows[k].out.push_back(std::move(o));
    }
  }
  for (std::size_t k = 0; k < counts.size(); ++k) {
    std::vector<double> w;
    for (const Outcome& o : rows[k].out) w.push_back(o.wall_ms);
    const std::string tag = "_" + std::to_string(counts[k]) + "thr";
    state.counters["median_ms" + tag] = median(w);
    state.counters["worst_ms" + tag] = percentile(w, 1.0);
    g_rows.push_back(std::move(rows[k]));
  }
}

#ifdef HPPM_BENCH_WITH_OMPL
/// The RRTConnect range, tuned per family as a skilled user would. Candidates are OMPL's
/// default (0.2 x the space's extent) and its halvings down to 1/256. The search starts at
/// the candidate nearest the mean free path of a random straight line (area / sum of circle
/// diameters: the length at which a motion typically hits a circle) and walks to larger and
/// smaller ranges while the median CPU time of solve() + simplifyMax on the first seed's
/// solvable queries (one run each, capped at 2 s; a failure counts as the cap) improves.
struct RangeChoice {
  double range = 0.0;
  std::string trace;  ///< "range: median CPU ms" per candidate, for the report
};

RangeChoice tuneRange(const FamilyData& fam) {
  const Instance& inst = fam.instances.front();
  const double base = omplDefaultRange(inst.checker->bounds());
  constexpr int kCandidates = 9;
  double diameters = 0.0;
  for (const auto& c : inst.gen.map.circles) diameters += 2.0 * c.r;
  const common::Bounds& b = inst.checker->bounds();
  const double free_path = diameters > 0.0 ? b.width() * b.height() / diameters : base;
  int start = 0;
  for (int k = 1; k < kCandidates; ++k) {
    if (std::abs(std::log(base / (1 << k) / free_path)) <
        std::abs(std::log(base / (1 << start) / free_path))) {
      start = k;
    }
  }
  const double cap_s = std::min(2.0, g_config.rrtc_timeout_s);
  std::map<int, double> cost;  // candidate -> median CPU ms
  auto evaluate = [&](int k) {
    if (cost.count(k)) return cost[k];
    OmplSession session(inst.checker, OmplPlanner::RRTConnect, base / (1 << k));
    std::vector<double> cpu;
    for (const Item& item : fam.items) {
      if (item.instance != 0 || item.optimum.kind == Optimum::Kind::NoPath) continue;
      const OmplOutcome r = session.solve(item.start, item.goal, cap_s, true, false);
      cpu.push_back(r.exact ? r.solve_cpu_ms + r.simplify_cpu_ms : 1000.0 * cap_s);
    }
    return cost[k] = median(cpu);
  };
  int best = start;
  evaluate(start);
  for (const int dir : {-1, +1}) {
    for (int k = best + dir; k >= 0 && k < kCandidates; k += dir) {
      if (evaluate(k) >= cost[best]) break;
      best = k;
    }
  }
  RangeChoice choice;
  choice.range = base / (1 << best);
  std::ostringstream trace;
  trace << "free path " << fmt("%.3g", free_path) << "; ";
  bool first_entry = true;
  for (const auto& [k, c] : cost) {
    trace << (first_entry ? "" : ", ") << fmt("%.4g", base / (1 << k)) << ": " << ms(c) << " ms";
    first_entry = false;
  }
  choice.trace = trace.str();
  return choice;
}

std::map<std::string, RangeChoice> g_ranges;

void benchOmpl(benchmark::State& state, std::size_t fi) {
  FamilyData& fam = g_families[fi];
  loadFamily(fam);
  Row first;
  first.family = fam.name;
  first.planner = "RRTConnect (first path)";
  Row simple = first;
  simple.planner = "RRTConnect + simplifyMax";
  std::unique_ptr<OmplSession> session;
  std::size_t session_instance = static_cast<std::size_t>(-1);
  double range_used = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    const Item& item = fam.items[i++ % fam.items.size()];
    const Instance& inst = fam.instances[item.instance];
    if (session_instance != item.instance) {
      state.PauseTiming();
      double range = 0.0;  // "default": OMPL's own
      if (g_config.rrtc_range == "tune") {
        if (!g_ranges.count(fam.name)) g_ranges[fam.name] = tuneRange(fam);
        range = g_ranges[fam.name].range;
      } else if (g_config.rrtc_range != "default") {
        range = std::stod(g_config.rrtc_range);
      }
      session = std::make_unique<OmplSession>(inst.checker, OmplPlanner::RRTConnect, range);
      range_used = session->range();
      session_instance = item.instance;
      state.ResumeTiming();
    }
    std::vector<double> w1, c1, l1, w2, c2, l2;
    Outcome a;
    Outcome b;
    a.valid = b.valid = true;
    a.ok = b.ok = true;
    // OMPL cannot prove that no path exists: it would only run to its cap on the queries the
    // exact solver proved unsolvable, so those are not run.
    const unsigned runs = item.optimum.kind == Optimum::Kind::NoPath ? 0 : g_config.ompl_runs;
    if (runs == 0) {
      a.ok = b.ok = false;
      a.status = b.status = "not run (no_path; OMPL cannot prove it)";
      w1 = c1 = w2 = c2 = {0.0};
    }
    for (unsigned run = 0; run < runs; ++run) {
      const OmplOutcome r =
          session->solve(item.start, item.goal, g_config.rrtc_timeout_s, true, false);
      w1.push_back(r.solve_ms);
      c1.push_back(r.solve_cpu_ms);
      w2.push_back(r.solve_ms + r.simplify_ms);
      c2.push_back(r.solve_cpu_ms + r.simplify_cpu_ms);
      if (!r.exact) {
        a.ok = b.ok = false;
        a.status = b.status = r.status;
        continue;
      }
      validate(inst, item, r.path, first.planner, a);
      validate(inst, item, r.simplified, simple.planner, b);
      l1.push_back(pathLength(r.path));
      l2.push_back(pathLength(r.simplified));
    }
    state.SetIterationTime(median(w2) / 1000.0);
    if (first.out.size() < fam.items.size()) {
      a.wall_ms = median(w1);
      a.cpu_ms = median(c1);
      a.worst_wall_ms = percentile(w1, 1.0);
      a.length = median(l1);
      b.wall_ms = median(w2);
      b.cpu_ms = median(c2);
      b.worst_wall_ms = percentile(w2, 1.0);
      b.length = median(l2);
      if (a.ok) a.status = b.status = "ok";
      a.valid = a.valid && a.ok;
      b.valid = b.valid && b.ok;
      first.out.push_back(std::move(a));
      simple.out.push_back(std::move(b));
    }
  }
  state.counters["range"] = range_used;
  first.planner += ", range " + fmt("%.4g", range_used);
  simple.planner += ", range " + fmt("%.4g", range_used);
  g_rows.push_back(std::move(first));
  g_rows.push_back(std::move(simple));
}
#endif

void benchRelease(benchmark::State& state, std::size_t fi) {
  for (auto _ : state) {
  }
  releaseFamily(g_families[fi]);
}

// ---------------------------------------------------------------------------------------------
// Report

/// The length each item is compared with: the exact optimum, else the best valid length any
/// planner reached on it in this run (an upper bound of the optimum).
struct Reference {
  std::optional<double> length;
  bool exact = false;
  bool solvable = true;  ///< false: proven no_path
};

std::vector<Reference> references(const FamilyData& fam) {
  std::vector<Reference> refs(fam.items.size());
  for (std::size_t k = 0; k < fam.items.size(); ++k) {
    const Optimum& o = fam.items[k].optimum;
    if (o.kind == Optimum::Kind::Exact) {
      refs[k] = {o.length, true, true};
    } else if (o.kind == Optimum::Kind::NoPath) {
      refs[k] = {std::nullopt, true, false};
    } else {
      for (const Row& r : g_rows) {
        if (r.family != fam.name || k >= r.out.size()) continue;
        const Outcome& out = r.out[k];
        if (out.ok && out.valid && (!refs[k].length || out.length < *refs[k].length)) {
          refs[k].length = out.length;
        }
      }
    }
  }
  return refs;
}

struct Summary {
  std::size_t items = 0, solvable = 0, solved = 0, returned = 0, valid = 0;
  std::size_t unsolvable = 0, no_path_ok = 0, no_path_wrong = 0, nondeterministic = 0;
  double no_path_worst_ms = 0.0;
  double wall_median = 0, wall_p95 = 0, wall_worst = 0;
  double cpu_median = 0, cpu_p95 = 0, cpu_worst = 0;
  std::optional<double> ratio_median, ratio_p95, ratio_worst;
};

Summary summarize(const Row& row, const std::vector<Reference>& refs) {
  Summary s;
  std::vector<double> walls, cpus, worsts, ratios;
  for (std::size_t k = 0; k < row.out.size(); ++k) {
    const Outcome& o = row.out[k];
    const Reference& ref = refs[k];
    ++s.items;
    if (ref.solvable) {
      walls.push_back(o.wall_ms);
      cpus.push_back(o.cpu_ms);
      worsts.push_back(o.worst_wall_ms);
    }
    if (!o.deterministic) ++s.nondeterministic;
    if (o.ok) {
      ++s.returned;
      if (o.valid) ++s.valid;
    }
    if (ref.solvable) {
      ++s.solvable;
      if (o.ok) ++s.solved;
      if (o.no_path) ++s.no_path_wrong;
      if (o.ok && o.valid && ref.length) {
        ratios.push_back(o.length / *ref.length);
        // A valid path shorter than the exact optimum would mean the optimum is wrong.
        if (ref.exact && o.length < *ref.length * (1.0 - 1e-9)) {
          std::cerr << row.family << " / " << row.planner << ": path shorter than the optimum ("
                    << o.length << " < " << *ref.length << ")\n";
          g_failed = true;
        }
      }
    } else {
      ++s.unsolvable;
      if (o.no_path) ++s.no_path_ok;
      s.no_path_worst_ms = std::max(s.no_path_worst_ms, o.worst_wall_ms);
    }
  }
  s.wall_median = median(walls);
  s.wall_p95 = percentile(walls, 0.95);
  s.wall_worst = percentile(worsts, 1.0);
  s.cpu_median = median(cpus);
  s.cpu_p95 = percentile(cpus, 0.95);
  s.cpu_worst = percentile(cpus, 1.0);
  if (!ratios.empty()) {
    s.ratio_median = median(ratios);
    s.ratio_p95 = percentile(ratios, 0.95);
    s.ratio_worst = percentile(ratios, 1.0);
  }
  return s;
}

std::string frac(std::size_t a, std::size_t b) {
  return std::to_string(a) + "/" + std::to_string(b);
}

std::string ratioText(const std::optional<double>& r) {
  return r ? fmt("%.4f", *r) : "–";
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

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

std::string configText() {
  std::ostringstream o;
  o << "seeds=" << g_config.seeds << ", first " << g_config.solvable
    << " solvable queries per seed (+ the unsolvable ones before them), hppm rounds<="
    << g_config.rounds << ", hppm deadline " << g_config.deadline_ms << " ms";
#ifdef HPPM_BENCH_WITH_OMPL
  if (g_config.run_ompl) {
    o << "; OMPL " << omplVersion() << " RRTConnect: " << g_config.ompl_runs
      << " runs per query (median), cap " << g_config.rrtc_timeout_s << " s, range "
      << g_config.rrtc_range << ", seed " << kOmplSeed;
  }
#endif
  return o.str();
}

std::string report(const std::string& load_start) {
  std::ostringstream md;
  md << "## bench_speed (issue 9)\n\n"
     << "Machine: " << cpuModel() << ", " << std::thread::hardware_concurrency()
     << " hardware threads; " << HPPM_BENCH_BUILD_TYPE << " build. Load average (1/5/15 min) "
     << load_start << " at start, " << loadAverage() << " at end.\n"
     << "Config: " << configText() << ".\n\n";

  md << "### Families\n\n"
     << "| family | seeds | queries (solvable + no_path) | circles | optimum | PreparedMap build "
        "wall / CPU ms (median, max) | PreparedMap heap MB (after build / after the run) |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const FamilyData& fam : g_families) {
    if (!fam.loaded) continue;
    std::size_t exact = 0, no_path = 0, unknown = 0;
    for (const Item& it : fam.items) {
      if (it.optimum.kind == Optimum::Kind::Exact) ++exact;
      if (it.optimum.kind == Optimum::Kind::NoPath) ++no_path;
      if (it.optimum.kind == Optimum::Kind::Unknown) ++unknown;
    }
    std::vector<double> pw, pc, mb, rmb;
    std::size_t c_lo = static_cast<std::size_t>(-1);
    std::size_t c_hi = 0;
    for (const Instance& inst : fam.instances) {
      pw.push_back(inst.prepare_wall_ms);
      pc.push_back(inst.prepare_cpu_ms);
      mb.push_back(inst.prepare_mb);
      rmb.push_back(inst.retained_mb);
      c_lo = std::min(c_lo, inst.circles);
      c_hi = std::max(c_hi, inst.circles);
    }
    const FamilyData& f = fam;
    md << "| " << f.name << " | " << f.instances.size() << " | " << (exact + unknown) << " + "
       << no_path << " | "
       << (c_lo == c_hi ? std::to_string(c_lo) : std::to_string(c_lo) + "–" + std::to_string(c_hi))
       << " | ";
    if (unknown == 0) {
      md << "exact (tangent graph)";
    } else {
      md << "exact for " << exact << ", **best of all planners (a bound) for " << unknown << "**";
    }
    md << " | " << ms(median(pw)) << " / " << ms(median(pc)) << " (max " << ms(percentile(pw, 1.0))
       << ") | " << fmt("%.2f", median(mb)) << " / " << fmt("%.2f", median(rmb)) << " |\n";
  }

  md << "\n### Side by side\n\n"
     << "Times over the solvable queries of the family (per query: median of its calls or "
        "runs; the no_path column gives hppm's worst time on the unsolvable ones); CPU = "
        "process CPU time of the call summed over its threads (hppm), the solving thread's "
        "CPU time (OMPL). len/opt over the solvable queries solved with a valid path.\n\n"
     << "| family | planner | success | valid | no_path (worst ms) | wall median ms | wall p95 "
        "| wall worst | CPU median ms | CPU p95 | CPU worst | len/opt median | len/opt p95 | "
        "len/opt worst |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FamilyData& fam : g_families) {
    if (!fam.loaded) continue;
    const auto refs = references(fam);
    for (const Row& r : g_rows) {
      if (r.family != fam.name) continue;
      const Summary s = summarize(r, refs);
      md << "| " << r.family << " | " << r.planner << " | " << frac(s.solved, s.solvable) << " | "
         << frac(s.valid, s.returned) << " | ";
      if (s.unsolvable == 0) {
        md << "–";
      } else if (!r.hppm) {
        md << "cannot prove";
      } else {
        md << frac(s.no_path_ok, s.unsolvable) << " (" << ms(s.no_path_worst_ms) << ")";
      }
      if (s.no_path_wrong > 0) {
        md << " **" << s.no_path_wrong << " wrong**";
        g_failed = true;
      }
      md << " | " << ms(s.wall_median) << " | " << ms(s.wall_p95) << " | " << ms(s.wall_worst)
         << " | " << ms(s.cpu_median) << " | " << ms(s.cpu_p95) << " | " << ms(s.cpu_worst) << " | "
         << ratioText(s.ratio_median) << " | " << ratioText(s.ratio_p95) << " | "
         << ratioText(s.ratio_worst) << " |\n";
    }
  }

#ifdef HPPM_BENCH_WITH_OMPL
  if (!g_ranges.empty()) {
    md << "\nRRTConnect range tuned per family (median CPU ms of solve + simplifyMax on seed 1, "
          "one run per query, capped at 2 s):\n\n";
    for (const auto& [name, choice] : g_ranges) {
      md << "- " << name << ": **" << fmt("%.4g", choice.range) << "** (" << choice.trace << ")\n";
    }
  }
#endif

  // Determinism across thread counts, strategy that produced the paths, failures.
  md << "\n### Determinism, producers, failures\n\n";
  for (const FamilyData& fam : g_families) {
    if (!fam.loaded) continue;
    std::vector<const Row*> hppm_rows;
    for (const Row& r : g_rows) {
      if (r.family == fam.name && r.hppm) hppm_rows.push_back(&r);
    }
    if (hppm_rows.size() >= 2) {
      std::size_t same = 0;
      const std::size_t n = hppm_rows[0]->out.size();
      for (std::size_t k = 0; k < n; ++k) {
        bool all = true;
        for (const Row* r : hppm_rows) {
          all = all && k < r->out.size() && r->out[k].status == hppm_rows[0]->out[k].status &&
                r->out[k].path == hppm_rows[0]->out[k].path;
        }
        same += all ? 1 : 0;
      }
      md << "- " << fam.name << ": hppm answers bit-identical across thread counts on "
         << frac(same, n) << " queries" << (same == n ? "" : " **(NOT DETERMINISTIC)**");
      if (same != n) g_failed = true;
      std::map<std::string, int> producers;
      for (const Outcome& o : hppm_rows[0]->out) {
        if (o.ok) ++producers[o.producer];
      }
      md << "; paths produced by:";
      for (const auto& [p, c] : producers) md << " " << p << " " << c;
      unsigned traced = 0, straight = 0;
      for (const Outcome& o : hppm_rows[0]->out) {
        traced += o.legs_traced;
        straight += o.legs_straight;
      }
      md << "; submaps: " << traced << " HPPM curves traced, " << straight
         << " exactly free straight segments (no curve needed)";
      // The first call of each query's block: after the previous block (the other thread
      // count's), so its caches are as cold as the other count's first call, and a pool's
      // workers have been asleep since (an idle service's first query). First calls against
      // first calls, so that only the thread count differs.
      const Row* one = nullptr;
      for (const Row* r : hppm_rows) {
        if (r->threads == 1) one = r;
      }
      for (const Row* r : hppm_rows) {
        if (r->threads <= 1 || one == nullptr || r->out.empty() || one->out.empty()) continue;
        std::vector<double> firsts, singles;
        for (const Outcome& o : r->out) firsts.push_back(o.first_wall_ms);
        for (const Outcome& o : one->out) singles.push_back(o.first_wall_ms);
        md << "; first call of each block (" << r->threads
           << " thr: workers asleep before it), wall median 1 thr " << ms(median(singles))
           << " ms, " << r->threads << " thr " << ms(median(firsts)) << " ms ("
           << fmt("%.2f", median(singles) / median(firsts)) << "x)";
      }
      // Steal: what the hypervisor took from this machine's CPUs while the row's calls ran, a
      // share of all its CPUs' time then (2 threads need both CPUs at once, so steal slows
      // them more than 1 thread; a run with much steal understates the speed-up).
      md << "; hypervisor steal during the calls:";
      const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
      const char* sep = " ";
      for (const Row* r : hppm_rows) {
        const double share =
            r->block_wall_s > 0.0 ? r->block_steal_s / (cpus * r->block_wall_s) : 0.0;
        md << sep << r->threads << " thr " << fmt("%.1f", 100.0 * share) << " %";
        sep = ", ";
      }
      md << "\n";
    }
    for (const Row& r : g_rows) {
      if (r.family != fam.name) continue;
      for (std::size_t k = 0; k < r.out.size(); ++k) {
        const Outcome& o = r.out[k];
        const Item& it = fam.items[k];
        const bool solvable = it.optimum.kind != Optimum::Kind::NoPath;
        std::string what;
        if (o.ok && !o.valid) what = "**INVALID**: " + o.invalid_reason;
        if (solvable && !o.ok) what = o.status + (o.message.empty() ? "" : ": " + o.message);
        if (!solvable && r.hppm && !o.no_path) {
          what = "unsolvable query answered " + o.status;
          g_failed = true;
        }
        if (!solvable && !r.hppm) continue;  // OMPL is not run on proven no_path queries
        if (!o.deterministic) what = "**path differs between rounds**";
        if (what.empty()) continue;
        if (what.size() > 200) what = what.substr(0, 197) + "...";
        md << "- " << fam.instances[it.instance].gen.map.name << " q" << it.query << " / "
           << r.planner << ": " << what << "\n";
      }
    }
  }
  return md.str();
}

void registerAll() {
  for (std::size_t fi = 0; fi < g_families.size(); ++fi) {
    // Iteration counts must be known at registration: load the family now (optima and
    // PreparedMaps; timed per instance, not part of any row).
    loadFamily(g_families[fi]);
    const auto n = static_cast<benchmark::IterationCount>(g_families[fi].items.size());
    const std::string base = "speed/" + g_families[fi].name;
    benchmark::RegisterBenchmark((base + "/hppm").c_str(), benchHppm, fi)
        ->Iterations(n)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
#ifdef HPPM_BENCH_WITH_OMPL
    if (g_config.run_ompl) {
      benchmark::RegisterBenchmark((base + "/ompl_rrtconnect").c_str(), benchOmpl, fi)
          ->Iterations(n)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
#endif
    benchmark::RegisterBenchmark((base + "/release").c_str(), benchRelease, fi)->Iterations(1);
  }
}

}  // namespace
}  // namespace hppm::bench

int main(int argc, char** argv) {
  using namespace hppm::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::string load_start = loadAverage();
  try {
    g_config = readConfig();
#ifdef HPPM_BENCH_WITH_OMPL
    initOmpl(kOmplSeed);
#endif
    for (const std::string& name : g_config.families) {
      FamilyData f;
      f.name = name;
      g_families.push_back(std::move(f));
    }
    registerAll();
  } catch (const std::exception& e) {
    std::cerr << "bench_speed: " << e.what() << "\n";
    return 2;
  }
  benchmark::AddCustomContext("scenario_config", configText());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const std::string md = report(load_start);
  std::cout << "\n" << md << std::flush;
  if (!g_config.markdown_path.empty()) std::ofstream(g_config.markdown_path) << md;
  if (g_failed) {
    std::cerr << "bench_speed: invalid path, wrong no_path or non-deterministic answer (see "
                 "above)\n";
    return 1;
  }
  return 0;
}
