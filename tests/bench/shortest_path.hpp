#pragma once
/// @file shortest_path.hpp
/// The benchmark's exact optimum: the shortest path length between two free points among
/// closed circular obstacles (which may overlap) inside an axis-aligned rectangle, computed on
/// the tangent visibility graph. It shares no code with the planner.
///
/// Why the tangent graph is exact here: a shortest path in a rectangle minus closed disks
/// bends only at points of the free-space boundary where that boundary is
/// concave seen from free space, i.e. on circle arcs. Where a circle meets another circle or a
/// side of the rectangle the free region has a convex corner, which a shortest path never
/// touches. So the optimum is a chain of straight segments tangent to circles (or ending at
/// the start or goal) and free circle arcs between tangent points. The graph has every free
/// bitangent segment, every free start/goal tangent, the direct segment, and the free arcs
/// between neighbouring tangent points of a circle; Dijkstra finds the optimum. Touching is
/// allowed (the optimum is an infimum: every valid path is strictly longer).
///
/// Two prunings keep the graph small and do not change the answer:
///  1. Ellipse: a path of length <= L lies in the ellipse |p - s| + |p - g| <= L, so only
///     circles meeting it can be touched. The solver tries L = kappa |s - g| for growing
///     kappa; a path of length <= L found in that graph is the optimum.
///  2. Visibility range: for every circle the solver proves a distance D_i such that every
///     tangent ray leaving circle i is blocked (by a circle, or leaves the rectangle) within
///     D_i, from the angular intervals of tangent directions each nearby circle blocks. A
///     free bitangent from circle i to circle j is then at most D_i long, so only circles
///     with |c_i - c_j| - r_i - r_j <= min(D_i, D_j) are paired (likewise for the start and
///     goal with all rays). This makes dense 200,000-circle maps affordable.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "hppm/common/geometry.hpp"

namespace hppm::bench {

/// Result of one exact shortest-path computation.
struct OptimumResult {
  enum class Kind { Path, NoPath, Unknown };
  Kind kind = Kind::Unknown;
  double length = 0.0;          ///< when Path: the exact optimum (infimum) length
  double kappa = 0.0;           ///< the ellipse factor at which it was proven (0 = whole map)
  std::size_t circles = 0;      ///< circles in the final graph
  std::size_t nodes = 0;        ///< graph nodes (tangent points + start + goal)
  std::size_t edges = 0;        ///< graph edges (segments + arcs)
  std::size_t pair_checks = 0;  ///< circle pairs whose bitangents were tested
};

/// Per-map precomputation (grids, covered arcs, visibility ranges) and per-query solves.
/// Immutable after construction; solve() is const and thread-safe.
class ShortestPathSolver {
 public:
  /// `circles` are in configuration space (already grown), `bounds` the configuration-space
  /// rectangle. Cost: O(n * local neighbourhood) for the visibility ranges.
  /// `prune` = false disables both prunings (every circle pair, the whole map at once): slow,
  /// for tests that prove the prunings do not change the answer.
  ShortestPathSolver(common::Bounds bounds, std::vector<common::Circle> circles, bool prune = true);

  /// Exact shortest length from s to g (both must be free). Gives Unknown when the graph
  /// would need more than `max_pair_checks` circle pairs (a work cap for huge unsolvable
  /// queries, where the proof needs the whole map).
  OptimumResult solve(common::Vec2 s, common::Vec2 g,
                      std::size_t max_pair_checks = 400'000'000) const;

  /// The visibility range of circle i (infinity when not proven short), for tests.
  double visibilityRange(std::size_t i) const { return range_[i]; }
  std::size_t circleCount() const { return circles_.size(); }

  /// Exact strict test: no circle (other than skip_a, skip_b) has its interior crossed by the
  /// closed segment a-b (distance < r, with a relative tolerance of 1e-12 for grazing).
  bool segmentClear(common::Vec2 a, common::Vec2 b, std::int64_t skip_a = -1,
                    std::int64_t skip_b = -1) const;

 private:
  struct Interval {
    double lo;
    double hi;
  };

  template <typename Visit>
  void forCentresNear(common::Vec2 p, double radius, Visit&& visit) const;
  double pointRange(common::Vec2 p) const;
  void computeCircle(std::size_t i);
  bool angleFree(std::size_t i, double alpha) const;
  int cellX(double x) const;
  int cellY(double y) const;

  common::Bounds bounds_;
  std::vector<common::Circle> circles_;
  bool prune_ = true;
  double r_max_ = 0.0;
  double cell_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  // Two CSR grids over the same cells: circles by centre cell (each once), and circles by
  // every cell their bounding box overlaps (for segment tests).
  std::vector<std::uint32_t> centre_start_;
  std::vector<std::uint32_t> centre_items_;
  std::vector<std::uint32_t> box_start_;
  std::vector<std::uint32_t> box_items_;
  // Per circle: covered angular intervals of its boundary (inside another circle or outside
  // the bounds), merged and sorted in [0, 2 pi); fully covered circles are dead.
  std::vector<std::vector<Interval>> covered_;
  std::vector<char> dead_;
  std::vector<double> range_;
};

}  // namespace hppm::bench
