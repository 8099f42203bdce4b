#pragma once
/// @file strategy_shorten.hpp
/// Path shortening (private): greedy shortcutting (string pulling) and vertex relaxation
/// toward the obstacle tangents, every change checked exactly with CircleIndex. The input must
/// be an exactly free polyline; the output is one too, with the same end points, never longer,
/// and deterministic (no randomness, fixed visiting order).

#include <cstddef>
#include <span>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common::detail {

inline constexpr int kShortenMaxPasses = 60;
inline constexpr double kShortenRelTol = 1e-5;

/// Greedy shortcut: from each kept vertex jump to a farthest later vertex it sees (found by
/// galloping + bisection, so not always the farthest where visibility is not monotone).
/// `kept`, when given, receives the index in `path` of every vertex of the result.
Polyline shortcutPath(const Polyline& path, const CircleIndex& index,
                      std::vector<std::size_t>* kept = nullptr);

/// Shortcut, then repeated relaxation passes (each interior vertex slides toward the chord of
/// its neighbours as far as stays free, dropped when the chord itself is free) until a pass
/// gains less than `rel_tol` of the length or `max_passes` ran or `stop` fires.
Polyline shortenPath(const Polyline& path, const CircleIndex& index, const StopCondition& stop,
                     int max_passes = kShortenMaxPasses, double rel_tol = kShortenRelTol);

/// shortenPath for a path joined from pieces that were each shortened already with their ends
/// fixed: `joints` (increasing indices into `path`, its ends included) are where the pieces
/// meet. The relaxation starts only at the joints and at the ends of the first shortcut and
/// spreads from there as vertices move, instead of visiting every vertex again (each visit
/// costs exact checks, even for a vertex that cannot move). The joints are relaxed in
/// windows from the middle of one piece to the middle of the next, all windows as one batch on
/// `executor`, then the whole path from the window ends. Same guarantees as shortenPath, and
/// the same result for any executor.
Polyline shortenJoints(const Polyline& path, std::span<const std::size_t> joints,
                       const CircleIndex& index, const StopCondition& stop, TaskExecutor& executor);

}  // namespace hppm::common::detail
