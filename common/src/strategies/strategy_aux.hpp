#pragma once
/// @file strategy_aux.hpp
/// Auxiliary points (paper eqs. 17-18) and local confined maps (paper section V, Figs. 5-6),
/// private to the strategies.
///
/// Symbols (map frame, grown circles):
///   C_i(x, y) = (x - x_i)^2 + (y - y_i)^2 - rc_i^2                  (eq. 9)
///   FS(x, y)  = sum_i |C_i| - C_i  = sum_{C_i < 0} -2 C_i  (>= 0; 0 exactly in free space) (eq.
///   17) DT(x, y)  = -y + ((b - y0) / (a - x0)) (x - x0) + y0                      (eq. 18)
/// DT is used multiplied by (a - x0): (b - y0)(x - x0) - (a - x0)(y - y0), the same line
/// without the division (a vertical direct path is allowed).

#include <cstdint>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common::detail {

/// Result of one Newton-Raphson run on (FS, DT) = 0.
struct AuxPoint {
  Vec2 p;              ///< the free point found (on DT up to rounding)
  double t = 0.0;      ///< its position along A->B: dot(p - A, B - A) / |B - A|^2
  Vec2 seed;           ///< the initial point on the direct path
  int iterations = 0;  ///< Newton iterations (0: the seed was already free)
};

/// Newton-Raphson on (FS, DT) from `count` seeds spread evenly along the open segment A->B
/// (t = k / (count + 1)). A seed already in free space is a solution as it is (FS = 0 on
/// DT). A seed inside circles is moved by Newton steps on the smooth branch of FS (the
/// circles that contain the iterate; FS is C^1 there, quadratic, concave along DT), so each
/// step overshoots the kink on the circle boundary into free space; where the Jacobian is
/// singular (the iterate at the foot of a centre's perpendicular on DT) it is pushed along
/// DT toward the goal by the circle's radius. Points that leave the segment, stay blocked
/// after the iteration limit, or fall within `min_gap` (fraction of |AB|) of an end point or
/// of a previous point are dropped. Sorted by t; deterministic.
/// FS is evaluated on the circles grown by (1 + grow), so the point keeps a clearance of
/// grow * r from the circle it left (an HPPM leg cannot start on a rim, where W is
/// unbounded); when that fails for a seed, it is retried with grow = 0.
std::vector<AuxPoint> auxPointsNewton(const CircleIndex& index, Vec2 a, Vec2 b, int count,
                                      double min_gap = 0.02, double grow = 0.5);

/// A leg's region of interest: the bounding box of [a, b] grown by `margin` on each side,
/// clipped to `clip`.
Bounds legRegion(Vec2 a, Vec2 b, double margin, const Bounds& clip);

/// Indices (ascending, unique) of the circles whose closed disk meets the closed box `roi`:
/// exactly the obstacles of the local confined map.
std::vector<std::uint32_t> circlesInRegion(const CircleIndex& index, const Bounds& roi);

}  // namespace hppm::common::detail
