#pragma once
/// @file scenario_set.hpp
/// The scenario families of tests/data/maps (NAME.map.json, NAME.queries.json,
/// NAME.optimal.json) loaded for the scenario benchmark, plus the benchmark's knobs read from
/// the environment.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "exact_checker.hpp"
#include "hppm/common/map.hpp"

namespace hppm::bench {

/// One scenario family: its map, queries and the exact optimum of each query.
struct Family {
  std::string name;
  common::Map map;
  std::vector<common::Query> queries;           ///< possibly truncated by HPPM_BENCH_QUERIES
  std::vector<std::optional<double>> optimal;   ///< per query; nullopt = "no_path" (unsolvable)
  std::shared_ptr<const ExactChecker> checker;  ///< the benchmark's own configuration space
  std::size_t solvable() const;
};

/// Loads NAME.{map,queries,optimal}.json from `dir`. Throws std::runtime_error with the file
/// and the reason on any error (the benchmark cannot run without its data).
Family loadFamily(const std::string& dir, const std::string& name, std::size_t max_queries);

/// Benchmark knobs, all from the environment (see tests/bench/README.md).
struct BenchConfig {
  std::string maps_dir;               ///< HPPM_BENCH_MAPS_DIR (default: tests/data/maps)
  std::vector<std::string> families;  ///< HPPM_BENCH_FAMILIES (comma list; default: all five)
  std::size_t max_queries = 0;        ///< HPPM_BENCH_QUERIES (0 = all)
  std::vector<double> budgets_s;      ///< HPPM_BENCH_BUDGETS (default 0.05,1)
  unsigned rounds = 5;                ///< HPPM_BENCH_ROUNDS: max hppm calls per query
  double hppm_deadline_ms = 5000.0;   ///< HPPM_BENCH_DEADLINE_MS (hppmd's default)
  double rrtconnect_timeout_s = 2.0;  ///< HPPM_BENCH_RRTCONNECT_TIMEOUT: first-path cap
  unsigned ompl_threads = 2;          ///< HPPM_BENCH_OMPL_THREADS: budgeted solves at once
  bool run_ompl = true;               ///< HPPM_BENCH_OMPL=0 skips every OMPL row
  /// HPPM_BENCH_CLOCK=cpu: times and OMPL budgets in CPU time instead of wall time (for a
  /// loaded machine; hppm's time is then its process CPU time, summed over its threads).
  bool cpu_clock = false;
  double ten_x_factor = 10.0;  ///< the "10x hppm's time" comparison factor
  double ten_x_cap_s = 10.0;   ///< HPPM_BENCH_TENX_CAP: upper bound of that budget
  std::string markdown_path;   ///< HPPM_BENCH_MARKDOWN: also write the table here
};

/// Reads BenchConfig from the environment; `default_maps_dir` is the compiled-in data dir.
/// Throws std::runtime_error naming the variable on a malformed value.
BenchConfig readBenchConfig(const std::string& default_maps_dir);

}  // namespace hppm::bench
