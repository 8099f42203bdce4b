#pragma once
/// @file tuning.hpp
/// Every tuning constant of the numerical core, each with the reason for its value (in the
/// spirit of OMPL's MagicConstants.h). All lengths are in the *normalised frame*: the map's
/// bounds scaled uniformly so that their longer side is 1 (see PreparedMap). Because the
/// planner always works in that frame, these constants are scale-free.

#include <cstddef>
#include <cstdint>

namespace hppm::common::tuning {

// ---------------------------------------------------------------------------------------
// Obstacle field (eqs. 8-9, 15-16)

/// SIMD width the SoA obstacle arrays are padded to. 8 doubles covers AVX-512 and two AVX2
/// registers (the hot loop keeps 8 independent accumulators, which hides divide latency).
inline constexpr std::size_t kFieldLanes = 8;

/// Distance between a confining wall's prohibited area and the rectangle it confines.
/// Must be > 0 so every point of the closed rectangle (starts/goals may lie on its edge)
/// has finite W; small so that a curve cannot squeeze between wall and rectangle.
inline constexpr double kWallGap = 1e-5;
/// Half-thickness (beta of eq. 16 across the wall) of each wall superellipse. Only the inner
/// face matters; a thick wall keeps R well conditioned along the face.
inline constexpr double kWallHalfThickness = 0.5;
/// Superellipse exponent eta of eq. 16 (R uses power 2*eta). 8 gives nearly rectangular
/// walls whose term decays fast into the interior (so walls barely bend the curve far away)
/// and whose face stays flat along the whole side: with kWallCornerOverlap = 0.5 the face
/// recedes from the side by only ~beta * 0.5^16 / 16 ~ 5e-7 at the rectangle's corners
/// (eta = 4 with a short overlap left a 2.6e-3 slit there that curves slipped into).
inline constexpr int kWallEta = 8;
/// Walls extend past the rectangle's corners by this much (relative to the longer side) on
/// each end, so that the four prohibited areas overlap and the corners are closed.
inline constexpr double kWallCornerOverlap = 0.5;
/// A side crossed by the line AB is split there into two oppositely signed pieces that
/// overlap by this much (relative to the longer side) on each side of the crossing, so
/// their rounded ends leave no slit to the outside.
inline constexpr double kWallSplitOverlap = 0.05;

// ---------------------------------------------------------------------------------------
// Repulsion rule (repulsion.cpp). |p_i| = kObstacleRepulsionGain * s * r_i^3, where s is the
// gradient norm of the linear part of G (see tracker.hpp). Reason: for a curve meeting an
// obstacle head-on, the level set p/(2C) = s*d keeps a clearance proportional to r_i when
// p ~ s r^3 (d^3 scaling), independent of the leg's direction and length, and the far field
// sum over many small obstacles stays small (it scales with r^3 / d^2).

/// Gain of the obstacle rule: the head-on "bubble" radius is about beta*r with
/// p = 2 s r^3 beta (beta^2 - 1); beta = 1.5 gives 3.75.
inline constexpr double kObstacleRepulsionGain = 3.75;
/// |p| of each wall: kWallRepulsionGain * s. The wall term near its face is about
/// p * beta / (4 eta delta) at distance delta; with this gain the curve is deflected a few
/// hundredths before the wall while the interior stays almost untouched.
inline constexpr double kWallRepulsionGain = 2e-3;
/// Obstacles whose centre lies within this signed distance of the line A->B (relative to
/// their radius) are "on the line": ties are broken deterministically (see repulsion.cpp).
inline constexpr double kOnLineTieFraction = 1e-9;
/// Endpoint cap of the repulsion rule: each term's share of the mismatch W(A) - W(B) is at
/// most this fraction of s |AB|, so the curve is tilted off AB by at most ~2% of the leg per
/// term even when the start or goal lies right next to an obstacle or a wall.
inline constexpr double kEndpointImbalance = 0.02;
/// Circles closer than this fraction of their radii sum (gap < f (r_i + r_j)) are one
/// cluster with one sign: a + and a - area touching make a cusp the curve runs into, and a
/// hairline gap between them forces tiny steps.
inline constexpr double kClusterGapFraction = 0.1;

// ---------------------------------------------------------------------------------------
// Spherical algorithm (eqs. 10-14)

/// Eq. 14: corrector tolerance. Applied to the residuals expressed as first-order distances
/// (|H_i| / |grad_xy H_i| and |S| / (2 r)), in normalised units.
inline constexpr double kNewtonTolerance = 1e-6;
/// Paper: j_max = 20 Newton-Raphson iterations (eq. 13).
inline constexpr int kNewtonMaxIterations = 20;
/// |det J| / (product of row norms) below this is a singular Jacobian (eq. 13).
inline constexpr double kSingularJacobianRcond = 1e-14;

/// Initial sphere radius when the caller gives none (normalised units).
inline constexpr double kInitialStep = 2e-3;
/// Largest sphere radius. Bounds the chord error where the field is almost flat.
inline constexpr double kMaxStep = 0.04;
/// Smallest sphere radius before the step is declared impossible.
inline constexpr double kMinStep = 1e-10;
/// Step control: after each accepted step the radius is scaled by kTargetTurn / (turn of the
/// tangent over that step), clamped to [kStepShrink, kStepGrowth]. A tangent turn of about
/// 0.1 rad per step keeps the chord within ~1% of r of the curve and Newton at 1-2
/// iterations; the clamp avoids oscillation (Bertini doubles at most, HOMPACK caps growth).
inline constexpr double kTargetTurn = 0.1;
inline constexpr double kStepGrowth = 2.0;
/// Radius shrink on a failed step (predictor blocked, divergence, reversion, chord hit).
inline constexpr double kStepShrink = 0.5;
/// Steps that needed more Newton iterations than this do not grow the radius.
inline constexpr int kNewtonEasyIterations = 2;
/// A predictor in a prohibited area is first retried rotated by +-kPredictorRotationAngle in
/// the x-y plane (public code by the paper's group rotates +-45 degrees at most twice),
/// then shrunk.
inline constexpr int kPredictorRotations = 2;
inline constexpr double kPredictorRotationAngle = 0.7853981633974483;  // 45 degrees
/// Consecutive failed attempts of one step before the tracker gives up on it.
inline constexpr int kMaxStepRetries = 48;
/// Minimum cosine between the tangent and the accepted chord direction. Larger angles mean
/// the step jumped (to another branch or across a turn): reject and shrink.
inline constexpr double kMinChordCos = 0.8;
/// Minimum cosine between consecutive unit tangents. Sharper turns are retried smaller.
inline constexpr double kMinTangentCos = 0.7;

/// Steps per traced curve when the caller gives no limit.
inline constexpr std::uint32_t kDefaultMaxSteps = 200'000;
/// The StopCondition (deadline / cancel) is polled every this many steps (and at step 0).
inline constexpr std::uint32_t kStopPollInterval = 16;
/// Stagnation: the curve is given up when its arc length since the best distance to B last
/// improved exceeds kStagnationArcFactor * |AB| + kStagnationArcSlack. The paper's paths are
/// at most ~2x the direct distance; a curve that wanders 8x without approaching is cycling.
inline constexpr double kStagnationArcFactor = 8.0;
inline constexpr double kStagnationArcSlack = 2.0;
/// The curve may not leave the box spanned by the field and A, B, grown by this margin
/// (lambda is affine in position, so this is the "lambda range" check).
inline constexpr double kEscapeMargin = 1.0;
/// Stagnation also when this many steps pass without getting closer to B (tiny steps
/// crawling into a cusp where a + and a - prohibited area touch).
inline constexpr std::uint32_t kStagnationSteps = 20'000;
/// A crossing of lambda = 1 is B when Newton on (f1, f2) = 0 from the crossing lands within
/// this distance of B; otherwise it is another root of f2 on L1 and tracking continues.
inline constexpr double kGoalCaptureDistance = 1e-5;

// ---------------------------------------------------------------------------------------
// Strategies (paper section V and the robust planner). Lengths are relative to the longer
// side L of the configuration-space bounds (scale-free); the strategies work in the map
// frame and multiply by L.

/// Safety margin added to every radius in the strategies' own exact checks, x L. Shortened
/// paths touch obstacles up to this margin, so a validator comparing with different rounding
/// still sees them strictly outside; 1e-9 L costs nothing measurable in length.
inline constexpr double kStrategyClearance = 1e-9;

// --- Robust: roadmap ------------------------------------------------------------------
/// The first roadmap resolution has about L / (kCellsPerMedianRadius x median radius) cells
/// per side, rounded to a power of two: cells about one median radius wide resolve the
/// typical gap between obstacles (the lattice's exact edges thread narrower ones).
inline constexpr double kCellsPerMedianRadius = 1.0;
/// ... but never finer than kSpacingFraction of the mean spacing between circle centres
/// (sqrt(area / n)): on a sparse map of tiny circles the gaps are wide and a coarse lattice
/// (whose edges are checked exactly) finds them.
inline constexpr double kSpacingFraction = 0.25;
inline constexpr int kMinRoadmapCells = 64;
/// Finest resolution (cells per side). 2048^2 cells need ~55 MB of per-query arrays.
inline constexpr int kMaxRoadmapCells = 2048;
/// Up to this resolution the no_path flood fill runs before the roadmap search (it costs
/// ~0.2 ms there): at the base resolution and, when still this coarse, at twice it. On
/// finer grids the flood fill runs only after the search failed.
inline constexpr int kProofFirstCells = 128;
/// Alternatives: the base resolution's neighbours (half and double) are searched in parallel
/// with it when they lie in [kMinAlternativeCells, kMaxAlternativeCells] (finer grids cost
/// more than the homotopy choice they buy).
inline constexpr int kMinAlternativeCells = 32;
inline constexpr int kMaxAlternativeCells = 128;
/// The finer alternative (2x base) is searched only when the shortened corridors of base/2 and
/// base lie in different homotopy classes (sameWinding) and differ by more than this fraction
/// (or one found none). 0.5 %: on the generated
/// paper-200 / enclosed / narrow seeds (bench_speed) it skips the fine search on most
/// queries while the median length / optimum moves < 0.1 % (p95 1.011 -> 1.024 on paper-200,
/// 1.023 -> 1.043 on enclosed).
inline constexpr double kFineLevelAgreement = 0.005;
/// Vertex-relaxation passes when a roadmap is shortened into the corridor that stands for its
/// homotopy class (the corridors of the resolutions are compared; the winner's legs are
/// shortened fully later). 0 = shortcuts only (two greedy visibility passes, exact checks):
/// on the generated paper-200 / paper-2000 / enclosed / narrow seeds the same classes win as
/// with full shortening up to 0.15 % in median length / optimum (p95 paper-200 1.024 -> 1.007)
/// for 10-25 % fewer instructions per query.
inline constexpr int kCorridorShortenPasses = 0;
/// Weight on the A* heuristic of the lattice search. 1 is optimal on the lattice; 1.03
/// expands 2-3x fewer cells on the random maps while the shortened length changes < 0.1 %.
inline constexpr double kLatticeHeuristicWeight = 1.03;
/// Weight of the fine (2x base) alternative's search, which runs only when the two coarse
/// corridors differ in class and so is a third opinion on the class, not the corridor
/// itself: a greedy search (2) finds the gaps nearest the straight line that the finer
/// lattice opens, at a fraction of the expansions. Bench_speed (issue 9, callgrind, 1 round):
/// paper-200 60.1 M -> 48.5 M instructions, enclosed 55.9 M -> 50.6 M; len/opt median /
/// p95 paper-200 1.0041 / 1.0235 -> 1.0052 / 1.0336, enclosed 1.0040 / 1.0226 -> 1.0037 /
/// 1.0309, narrow 1.0082 -> 1.0091 median (1.3: the same quality for fewer savings).
/// 8 (issue 9, session 2; nearly best-first): narrow 49.3 M -> 32.3 M instructions, len/opt
/// median / p95 1.0091 / 1.0138 -> 1.0138 / 1.0146; paper-200 39.9 M -> 39.1 M, unchanged
/// quality; enclosed median 1.0037 -> 1.0049, p95 unchanged (3 and 4: narrow 40.5 M / 35.7 M
/// at the same median).
inline constexpr double kFineLatticeHeuristicWeight = 8.0;

/// The robust strategy hands its tasks (roadmap resolutions, legs) to the executor only on
/// maps with at least this many circles; smaller maps run serially on the calling thread
/// (their tasks are too short to pay for the hand-off; see strategy_robust.cpp).
inline constexpr std::size_t kParallelMinCircles = 5000;

// --- Robust: HPPM legs along the corridor -------------------------------------------------
/// Auxiliary points are roadmap vertices about one leg length apart along the roadmap. The
/// leg length is chosen so that a local map holds about kLegTargetObstacles circles (at the
/// map's mean density), within [kRobustMinLegLength, kRobustMaxLegLength] L: the field costs
/// O(obstacles) per evaluation, so many small local maps are cheaper than a few big ones,
/// and short legs rarely need subdivision.
inline constexpr double kLegTargetObstacles = 60.0;
inline constexpr double kRobustMinLegLength = 0.01;
inline constexpr double kRobustMaxLegLength = 0.1;
/// Region-of-interest margin of a leg: kLegMarginFactor |leg| + kLegMarginAbs L.
inline constexpr double kLegMarginFactor = 0.3;
inline constexpr double kLegMarginAbs = 0.003;
/// Step limit of one leg: a leg of 0.1 L needs a few dozen steps; a curve that needs far
/// more is wandering, and the leg is subdivided instead.
inline constexpr std::uint32_t kRobustLegMaxSteps = 600;
/// A failed leg is split at its middle roadmap vertex at most this many times; then the
/// roadmap sub-polyline (exactly free) is used for it.
inline constexpr int kRobustMaxSubdivision = 2;

// --- Paper (section V) ------------------------------------------------------------------
/// Auxiliary points: one seed per kPaperSeedSpacing L of the direct path, clamped to
/// [kPaperMinAux, kPaperMaxAux] (the paper used 4-5 points for (0,0)->(1,1)).
inline constexpr double kPaperSeedSpacing = 0.25;
inline constexpr int kPaperMinAux = 2;
inline constexpr int kPaperMaxAux = 8;
/// Variants per segment (the paper traces several auxiliary paths per segment with
/// different repulsions): a factor on the rule's |p_i| and the region-of-interest margin
/// (margin_factor |leg| + kPaperMarginAbs L on each side). A tight region makes a small,
/// fast local map; a wider one lets the curve round a larger cluster; a stronger repulsion
/// keeps more clearance, a weaker one hugs the direct line.
struct PaperVariant {
  double repulsion_scale;
  double margin_factor;
};
inline constexpr PaperVariant kPaperVariants[] = {{1.0, 0.35}, {1.0, 1.0}, {0.35, 0.6}, {2.8, 0.6}};
inline constexpr double kPaperMarginAbs = 0.02;
/// A segment failing in every variant is split at a new auxiliary point (eqs. 17-18 on that
/// segment) at most this many times.
inline constexpr int kPaperMaxSubdivision = 2;
/// Step limit of one paper leg variant.
inline constexpr std::uint32_t kPaperLegMaxSteps = 20000;

// ---------------------------------------------------------------------------------------
// Occupancy grid -> circles (grid_cover.cpp). Unlike the constants above, these are in
// grid cells (the converter works before any normalisation).

/// Coverage margin: every blocked sub-square corner lies at least this far inside a disk, so
/// the cover stays conservative after the conversion to map coordinates (rounding there is
/// ~1e-16 relative) and the grid-side check of circle-free paths never fails by a hair.
inline constexpr double kCoverMarginCells = 1e-6;

}  // namespace hppm::common::tuning
