#pragma once
/// @file plan_support.hpp
/// Pieces of `hppm plan` shared by its local mode (here) and its remote mode (through
/// hppmd, added with the client library): the parsed arguments, local planning, and the
/// printing of results (human-readable or map-v1 JSON lines) plus the SVG picture.

#include <iosfwd>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "grid_support.hpp"
#include "hppm/common/grid_map.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/stop_condition.hpp"

namespace hppm::cli {

/// Per-query deadline when --deadline-ms is not given, milliseconds.
inline constexpr double kDefaultDeadlineMs = 10000.0;

/// `hppm plan` arguments after parsing (syntax checked; files not yet read).
struct PlanArgs {
  bool local = false;                 ///< --local: plan in-process, no server
  std::string map;                    ///< --map: a map file (local) or a map id (remote)
  std::optional<common::Vec2> start;  ///< --start X,Y
  std::optional<common::Vec2> goal;   ///< --goal X,Y
  std::string queries_file;           ///< --queries FILE
  bool json = false;                  ///< --json: one map-v1 path result per line
  std::string svg_file;               ///< --svg FILE (empty: no picture)
  /// Strategy, steps, repulsions, and deadline_ms (--deadline-ms: the per-query wall-clock
  /// budget in ms, 0 = unlimited), which the query's deadline is computed from once.
  common::PlannerOptions options{.deadline_ms = kDefaultDeadlineMs};
  unsigned threads = 1;  ///< --threads: local planning threads (>= 1)
  /// --timeout S (remote only), seconds: bounds the wait for a server; see remote_support.hpp.
  std::optional<double> timeout_s;
  /// --robot-radius, --unknown, --tolerance, --name: for an occupancy-grid --map (.yaml/.map).
  GridFlags grid;
};

class ResultPrinter;

/// Plans every query on the prepared map with `threads` local threads: queries run in
/// parallel, each on its own deadline, and submap tasks share the same pool. Results are in
/// query order and do not depend on the thread count; each is also given to `printer` (when
/// set) as soon as it is known. `cancel` stops the queries still running (Cancelled). Never
/// throws.
std::vector<common::PlanResult> planLocally(const common::PreparedMap& map,
                                            const std::vector<common::Query>& queries,
                                            const PlanArgs& args, ResultPrinter* printer = nullptr,
                                            const common::CancelToken& cancel = {});

/// The same on an occupancy grid (common::planOnGrid: every ok path passes the exact grid
/// check).
std::vector<common::PlanResult> planLocally(const common::GridMap& map,
                                            const std::vector<common::Query>& queries,
                                            const PlanArgs& args, ResultPrinter* printer = nullptr,
                                            const common::CancelToken& cancel = {});

/// Prints the results (JSON lines or human-readable) to `out`, writes the SVG if asked (with
/// `grid` drawn underneath when given), and maps the outcome to an exit code (kExitOk,
/// kExitQueryFailed or kExitOutputError).
int reportResults(const common::Map& map, const std::vector<common::Query>& queries,
                  const std::vector<common::PlanResult>& results, const PlanArgs& args,
                  std::ostream& out, std::ostream& err, const common::GridMap* grid = nullptr);

/// Prints `hppm plan` results as they complete, in query order: result i is printed as soon
/// as results 0..i are all known (JSON lines or human-readable lines; the human header first,
/// the summary at finish()). Thread-safe: add() may be called from any thread.
class ResultPrinter {
 public:
  ResultPrinter(const common::Map& map, const std::vector<common::Query>& queries,
                const PlanArgs& args, std::ostream& out);
  /// Records the result of query i (once) and prints every result now due.
  void add(std::size_t i, common::PlanResult result);
  /// Whether query i has a result.
  bool has(std::size_t i) const;
  /// How many results are printed (all of 0..printed()-1).
  std::size_t printed() const;
  /// Gives every query still without a result `status` with `message`, prints the rest, the
  /// summary (human output) and the SVG if asked. @return kExitOk, kExitQueryFailed or
  /// kExitOutputError, as reportResults.
  int finish(common::StatusCode status, const std::string& message, std::ostream& err,
             const common::GridMap* grid = nullptr);

 private:
  void printDue();  // caller holds mutex_

  const common::Map& map_;
  const std::vector<common::Query>& queries_;
  const PlanArgs& args_;
  std::ostream& out_;
  mutable std::mutex mutex_;
  std::vector<std::optional<common::PlanResult>> results_;
  std::size_t printed_ = 0;
  std::size_t ok_ = 0;
  double total_ms_ = 0.0;
};

/// `hppm plan` without --local: through hppmd. Provided by the client work; until then it
/// reports that this build has no service client.
int runRemotePlan(const GlobalOptions& global, const PlanArgs& args);

}  // namespace hppm::cli
