#pragma once
/// @file strategy_tuning.hpp
/// Tuning constants of the paper and robust strategies (private), each with its reason.
/// Lengths are relative to the longer side L of the configuration-space bounds (scale-free).

#include <cstdint>

namespace hppm::common::detail::strategy_tuning {

/// Safety margin added to every radius in the strategies' own exact checks, x L. Shortened
/// paths touch obstacles up to this margin, so a validator comparing with different rounding
/// still sees them strictly outside; 1e-9 L costs nothing measurable in length.
inline constexpr double kClearance = 1e-9;

// --- Robust: roadmap ------------------------------------------------------------------
/// The first roadmap resolution has about L / (kCellsPerRadius-scaled median radius) cells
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
/// Weight on the A* heuristic of the lattice search. 1 is optimal on the lattice; 1.03
/// expands 2-3x fewer cells on the random maps while the shortened length changes < 0.1 %.
inline constexpr double kLatticeHeuristicWeight = 1.03;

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
inline constexpr PaperVariant kPaperVariants[] = {
    {1.0, 0.35}, {1.0, 1.0}, {0.35, 0.6}, {2.8, 0.6}};
inline constexpr double kPaperMarginAbs = 0.02;
/// A segment failing in every variant is split at a new auxiliary point (eqs. 17-18 on that
/// segment) at most this many times.
inline constexpr int kPaperMaxSubdivision = 2;
/// Step limit of one paper leg variant.
inline constexpr std::uint32_t kPaperLegMaxSteps = 20000;

}  // namespace hppm::common::detail::strategy_tuning
