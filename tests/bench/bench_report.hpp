#pragma once
/// @file bench_report.hpp
/// Per-query outcomes of one benchmark row (family x planner), their summary statistics and
/// the Markdown table printed at the end of bench_scenarios.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace hppm::bench {

/// What one planner did on one query.
struct QueryOutcome {
  std::size_t query = 0;
  bool solvable = true;        ///< the optimum file has a length for this query
  bool ok = false;             ///< the planner returned a path (OMPL: an exact solution)
  bool valid = false;          ///< the path passed the benchmark's own exact validation
  std::string invalid_reason;  ///< when ok && !valid
  bool no_path = false;        ///< the planner answered "no_path" (proved disconnected)
  double time_ms = 0.0;        ///< median over rounds of the wall time for this query
  double worst_ms = 0.0;       ///< worst round
  double length = 0.0;         ///< path length (benchmark's own sum), when ok
  double ratio = 0.0;          ///< length / optimum, when ok and solvable
  std::uint64_t steps = 0;     ///< spherical-algorithm steps (hppm only)
  std::string status;          ///< planner status name (e.g. "ok", "step_limit", "timeout")
  std::string message;         ///< planner message when not ok
  bool deterministic = true;   ///< every round gave the bit-identical path (hppm)
  std::string producer;        ///< hppm: the strategy that produced the path
  std::string note;            ///< an anomaly worth listing even on success
};

/// One benchmark row: a planner configuration on one family.
struct RowResult {
  std::string family;
  std::string planner;     ///< e.g. "hppm robust (2 thr)", "RRT* 1 s"
  bool has_steps = false;  ///< show the steps column
  bool can_prove_no_path = false;
  std::vector<QueryOutcome> outcomes;
};

/// Summary statistics of a row. Times are over all queries of the row; length ratios over the
/// solvable queries that the planner solved.
struct RowSummary {
  std::size_t queries = 0;
  std::size_t solvable = 0;
  std::size_t solved = 0;    ///< ok on solvable queries
  std::size_t ok_total = 0;  ///< ok on any query
  std::size_t valid = 0;     ///< ok and re-validated
  std::size_t unsolvable = 0;
  std::size_t no_path_correct = 0;  ///< no_path on unsolvable queries
  std::size_t no_path_wrong = 0;    ///< no_path on solvable queries (a wrong proof)
  std::size_t nondeterministic = 0;
  double no_path_worst_ms = 0.0;  ///< worst time to answer an unsolvable query
  double median_ms = 0.0;
  double p95_ms = 0.0;
  double worst_ms = 0.0;
  double median_solvable_ms = 0.0;  ///< median time over the solvable queries only
  std::optional<double> median_ratio;
  std::optional<double> worst_ratio;
  double median_steps = 0.0;
};

RowSummary summarize(const RowResult& row);

/// Median (mean of the two middle values for even sizes); 0 for an empty vector.
double median(std::vector<double> v);
/// Nearest-rank percentile, q in (0, 1]; 0 for an empty vector.
double percentile(std::vector<double> v, double q);

/// Collects the rows of a run (benchmarks run one after another; guarded anyway).
class ResultStore {
 public:
  /// Adds or replaces the row with the same family and planner.
  void put(RowResult row);
  std::optional<RowResult> find(const std::string& family, const std::string& planner) const;
  std::vector<RowResult> rows() const;

 private:
  mutable std::mutex mutex_;
  std::vector<RowResult> rows_;
};

/// The Markdown table (family x planner) plus, below it, the list of every failed or invalid
/// query and the comparison lines against OMPL.
std::string markdownReport(const std::vector<RowResult>& rows, const std::string& header);

}  // namespace hppm::bench
