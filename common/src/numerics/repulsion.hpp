#pragma once
// Repulsion rule: the sign of each p_i (which side the curve passes) and its magnitude.
// Private to hppm::common; the strategies build their leg fields with makeLegField().

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "hppm/common/field.hpp"
#include "hppm/common/geometry.hpp"

namespace hppm::common::detail {

/// Per-request overrides (PlannerOptions::obstacle_repulsion / wall_repulsion); 0 = rule.
struct RepulsionOverrides {
  double obstacle = 0.0;  ///< |p_i| for every circle
  double wall = 0.0;      ///< |p_j| for every wall
};

/// The linear part of G = f2 - k f1 without obstacles, l0 = L2 - k0 L1 with
/// k0 = L2(A) / L1(A): it vanishes on the line AB. Returns l0(c) divided by |grad l0|,
/// i.e. the signed distance of c from the line AB with the sign convention of l0.
double signedSide(Vec2 a, Vec2 b, Vec2 c) noexcept;
/// |grad l0| = |m2 - m1| |AB| / |f1(A)|: converts distances to G units (scale-free).
double linearScale(Vec2 a, Vec2 b) noexcept;

/// Cluster id of each circle (the lowest index in its cluster): circles that overlap or
/// nearly touch (gap < kClusterGapFraction of the radii sum), transitively.
std::vector<std::uint32_t> clusterCircles(std::span<const Circle> circles);

/// p_i for each circle of a leg A -> B (see repulsion.cpp for the rule and why). With
/// `confine`, clusters reaching outside it take the sign of the wall they touch.
std::vector<double> obstacleRepulsions(std::span<const Circle> circles, Vec2 a, Vec2 b,
                                       const RepulsionOverrides& overrides,
                                       const Bounds* confine = nullptr);
/// The superellipse walls (eqs. 15-16) of one leg confining `rect`. One per side: its inner
/// face lies tuning::kWallGap x size outside the side (size = the rectangle's longer side),
/// half-thickness kWallHalfThickness x size, running kWallCornerOverlap x size past both
/// corners so that neighbouring walls overlap there and no point of the closed rectangle is
/// prohibited. A side that the (infinite) line AB crosses is split at the crossing into two
/// pieces (overlapping by kWallSplitOverlap x size), so every piece is signed by the side of
/// AB it lies on and repels the curve toward AB everywhere; the + / - junctions sit where AB
/// leaves the rectangle, beyond A and beyond B, where the curve does not go. |p_j| follows
/// the rule (kWallRepulsionGain, endpoint cap) unless overridden. Order: bottom, right, top,
/// left (pieces of a split side in increasing coordinate). 4 to 8 walls.
std::vector<SuperellipseWall> legWalls(const Bounds& rect, Vec2 a, Vec2 b,
                                       const RepulsionOverrides& overrides);

/// The field of one leg (the strategies' leg tracer builds every field with it): the given
/// circles with the rule's repulsions times `repulsion_scale`, confined by the walls of
/// legWalls() around `confine` when it is given (no walls otherwise).
/// `circle_grid`: a grid over exactly `circles` to share (the prepared map's), or nullptr.
ObstacleField makeLegField(std::span<const Circle> circles, const Bounds* confine, Vec2 a, Vec2 b,
                           const RepulsionOverrides& overrides, double repulsion_scale = 1.0,
                           std::shared_ptr<const CircleGrid> circle_grid = nullptr);

}  // namespace hppm::common::detail
