#pragma once
/// @file exact_checker.hpp
/// The benchmark's own, independent collision test (it shares no code with the planner's
/// validator): exact point-in-disk and segment-disk-distance tests against the grown circles
/// of a configuration space, accelerated by a uniform grid. Used to re-validate every path the
/// planners return and as OMPL's state validity checker and motion validator.
///
/// Free (map-v1.md): inside the closed bounds and, for every circle, |p - c| > r.
/// A segment is free when every point of it is free: both end points inside the bounds (the
/// bounds are convex) and its distance to every centre greater than that circle's radius.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"

namespace hppm::bench {

/// Uniform-grid index over circles for exact free-space queries. Immutable after
/// construction; thread-safe to share between threads.
class ExactChecker {
 public:
  /// Builds the grid over `bounds` (the configuration-space bounds) for `circles` (already
  /// grown by the robot radius). Cell size follows the circle density.
  ExactChecker(common::Bounds bounds, std::vector<common::Circle> circles);

  /// True when p is inside the bounds and strictly outside every circle.
  bool pointFree(common::Vec2 p) const;

  /// True when the whole closed segment a-b is free (exact segment-disk distance).
  bool segmentFree(common::Vec2 a, common::Vec2 b) const;

  /// Largest parameter t in [0, 1] such that a + s (b - a) is free for every s in [0, t),
  /// computed from the exact entry point into the first circle hit (or the bounds). Returns 1
  /// when the segment is free; 0 when a itself is not free.
  double firstContact(common::Vec2 a, common::Vec2 b) const;

  /// Checks a polyline as map-v1.md defines a valid path: at least two vertices, all finite,
  /// first == start and last == goal exactly, every vertex and segment free.
  /// @return empty when valid, else the reason (first violation, with its index).
  std::string validatePath(const common::Polyline& path, common::Vec2 start,
                           common::Vec2 goal) const;

  const common::Bounds& bounds() const { return bounds_; }
  std::size_t circleCount() const { return circles_.size(); }

 private:
  template <typename Visit>
  bool forEachCellOnSegment(common::Vec2 a, common::Vec2 b, Visit&& visit) const;
  int cellX(double x) const;
  int cellY(double y) const;
  const std::uint32_t* cellBegin(int ix, int iy) const;
  const std::uint32_t* cellEnd(int ix, int iy) const;

  common::Bounds bounds_;
  std::vector<common::Circle> circles_;
  double cell_ = 1.0;
  int nx_ = 1;
  int ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // CSR layout: nx*ny+1 offsets into cell_items_
  std::vector<std::uint32_t> cell_items_;  // circle indices
};

/// Euclidean length of a polyline (the benchmark's own, not the library's).
double pathLength(const common::Polyline& path);

}  // namespace hppm::bench
