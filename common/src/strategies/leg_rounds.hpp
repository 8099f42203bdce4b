#pragma once
/// @file leg_rounds.hpp
/// The "subdivide failed legs" loop of the paper and robust strategies (private).
///
/// A path is a sequence of pieces, each a leg a -> b between waypoints. In rounds, until every
/// piece has a curve: the tasks of every open piece (the strategy's: one per repulsion
/// variant, or one) are traced in parallel (runLegs), their statistics are appended to the
/// result in task order, then every open piece, in path order, is settled by the strategy:
/// done with a curve, replaced by pieces traced in the next round (split at a new waypoint,
/// or retried differently), or the strategy fails. Task order and settlement order are the
/// path order, so the outcome does not depend on the executor's concurrency.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "hppm/common/plan_result.hpp"
#include "strategies/strategy_legs.hpp"

namespace hppm::common::detail {

/// What a strategy decides about one open piece once its tasks ran.
template <typename Piece>
struct Settlement {
  enum class Kind { Done, Replace, Fail };
  Kind kind = Kind::Fail;
  Polyline curve;             ///< Done: the piece's curve, map frame, from its a to its b
  std::vector<Piece> pieces;  ///< Replace: traced in the next round, in path order

  static Settlement done(Polyline curve) { return {Kind::Done, std::move(curve), {}}; }
  static Settlement replace(std::vector<Piece> pieces) {
    return {Kind::Replace, {}, std::move(pieces)};
  }
  /// The strategy gives up (it has filled the result's status and message).
  static Settlement fail() { return {Kind::Fail, {}, {}}; }
};

/// One open piece's tasks of the round and their outcomes, for the strategy to settle.
struct PieceRun {
  std::span<const LegTask> tasks;
  std::span<const LegOutcome> outcomes;  ///< parallel to tasks
  std::uint32_t first_task_id = 0;       ///< SubmapStats::id of tasks[0]
  bool stopped = false;                  ///< the stop condition had tripped by the round's end
};

/// Traces `pieces` (path order, the first starting at `start`) in rounds as described above.
/// `tasks_of(const Piece&, std::vector<LegTask>&)` appends a piece's tasks (at least one);
/// `settle(const Piece&, const PieceRun&)` returns its Settlement<Piece>. Every task's steps
/// and SubmapStats (ids from 0 in task order) are added to `res`.
/// @return the assembled path: `start`, then every piece's curve without its first point;
/// nullopt when a settlement failed. `joints`, when given, receives the index in the path of
/// every piece's first and last point (increasing; 0 and the last index included).
template <typename Piece, typename TasksOf, typename Settle>
std::optional<Polyline> traceInRounds(std::vector<Piece> pieces, Vec2 start, TasksOf&& tasks_of,
                                      Settle&& settle, const PreparedMapData& map,
                                      const CircleIndex& index, const PlannerOptions& options,
                                      const StopCondition& stop, TaskExecutor& executor,
                                      PlanResult& res, std::vector<std::size_t>* joints = nullptr) {
  struct Slot {
    Piece piece;
    bool done = false;
    Polyline curve;
  };
  std::vector<Slot> slots;
  slots.reserve(pieces.size());
  for (Piece& p : pieces) slots.push_back({std::move(p), false, {}});
  std::uint32_t task_id = 0;
  for (;;) {
    std::vector<LegTask> tasks;
    std::vector<std::size_t> first(slots.size(), 0), count(slots.size(), 0);
    bool open = false;
    for (std::size_t k = 0; k < slots.size(); ++k) {
      if (slots[k].done) continue;
      open = true;
      first[k] = tasks.size();
      tasks_of(slots[k].piece, tasks);
      count[k] = tasks.size() - first[k];
    }
    if (!open) break;
    const std::vector<LegOutcome> out = runLegs(map, index, tasks, options, stop, executor);
    const std::uint32_t round_first_id = task_id;
    for (std::size_t k = 0; k < out.size(); ++k) {
      res.steps += out[k].track.steps;
      res.submaps.push_back(legStats(task_id++, tasks[k], out[k]));
    }
    const bool stopped = stop.check() != StatusCode::Ok;
    std::vector<Slot> next;
    for (std::size_t k = 0; k < slots.size(); ++k) {
      Slot& slot = slots[k];
      if (slot.done) {
        next.push_back(std::move(slot));
        continue;
      }
      const PieceRun run{std::span<const LegTask>(tasks).subspan(first[k], count[k]),
                         std::span<const LegOutcome>(out).subspan(first[k], count[k]),
                         round_first_id + static_cast<std::uint32_t>(first[k]), stopped};
      Settlement<Piece> s = settle(std::as_const(slot.piece), run);
      switch (s.kind) {
        case Settlement<Piece>::Kind::Done:
          slot.done = true;
          slot.curve = std::move(s.curve);
          next.push_back(std::move(slot));
          break;
        case Settlement<Piece>::Kind::Replace:
          for (Piece& p : s.pieces) next.push_back({std::move(p), false, {}});
          break;
        case Settlement<Piece>::Kind::Fail:
          return std::nullopt;
      }
    }
    slots.swap(next);
  }
  Polyline path{start};
  if (joints != nullptr) joints->assign(1, 0);
  for (const Slot& slot : slots) {
    path.insert(path.end(), slot.curve.begin() + 1, slot.curve.end());
    if (joints != nullptr) joints->push_back(path.size() - 1);
  }
  return path;
}

}  // namespace hppm::common::detail
