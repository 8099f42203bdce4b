#pragma once
// Uniform grid over circles: exact point and segment queries against disks.
// Private to hppm::common (used by ObstacleField, PreparedMap and the path validator).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hppm/common/geometry.hpp"

namespace hppm::common::detail {

/// Immutable uniform grid; every circle is registered in each cell its bounding box
/// overlaps, so any point of a disk is found through the cell that contains the point.
/// Tests are exact (closed disks): "free" means strictly outside every circle.
class CircleGrid {
 public:
  explicit CircleGrid(std::span<const Circle> circles);

  /// Index of the lowest-numbered circle whose closed disk contains p, or -1.
  std::ptrdiff_t firstContaining(Vec2 p) const noexcept;
  /// Index of the lowest-numbered circle whose closed disk meets the closed segment [a, b],
  /// or -1.
  std::ptrdiff_t firstHitBySegment(Vec2 a, Vec2 b) const noexcept;
  /// True when [a, b] meets no closed disk (stops at the first hit).
  bool segmentFree(Vec2 a, Vec2 b) const noexcept;
  bool pointFree(Vec2 p) const noexcept { return firstContaining(p) < 0; }

  std::size_t size() const noexcept { return x_.size(); }

 private:
  template <typename Visit>
  void forEachCellOnSegment(Vec2 a, Vec2 b, Visit&& visit) const noexcept;
  bool hitsSegment(std::uint32_t i, Vec2 a, Vec2 b) const noexcept;

  std::vector<double> x_, y_, r2_;
  double origin_x_ = 0.0, origin_y_ = 0.0, inv_cell_ = 1.0, cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;  // CSR: nx*ny + 1 offsets into items_
  std::vector<std::uint32_t> items_;
};

/// Squared distance from c to the closed segment [a, b].
double segmentDistanceSquared(Vec2 a, Vec2 b, Vec2 c) noexcept;

}  // namespace hppm::common::detail
