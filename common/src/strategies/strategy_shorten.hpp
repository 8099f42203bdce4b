#pragma once
/// @file strategy_shorten.hpp
/// Path shortening (private): greedy shortcutting (string pulling) and vertex relaxation
/// toward the obstacle tangents, every change checked exactly with CircleIndex. The input must
/// be an exactly free polyline; the output is one too, with the same end points, never longer,
/// and deterministic (no randomness, fixed visiting order).

#include "hppm/common/geometry.hpp"
#include "hppm/common/stop_condition.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common::detail {

/// Greedy shortcut: from each kept vertex jump to a farthest later vertex it sees (found by
/// galloping + bisection, so not always the farthest where visibility is not monotone).
Polyline shortcutPath(const Polyline& path, const CircleIndex& index);

/// Shortcut, then repeated relaxation passes (each interior vertex slides toward the chord of
/// its neighbours as far as stays free, dropped when the chord itself is free) until a pass
/// gains less than `rel_tol` of the length or `max_passes` ran or `stop` fires.
Polyline shortenPath(const Polyline& path, const CircleIndex& index, const StopCondition& stop,
                     int max_passes = 60, double rel_tol = 1e-5);

}  // namespace hppm::common::detail
