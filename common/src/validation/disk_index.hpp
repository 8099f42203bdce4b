#pragma once
// The final path check's own index over the map's obstacles (private to hppm::common). It
// shares no code with the tracker or the strategies (numerics/spatial_grid.hpp): it grows
// the circles by the robot radius itself, buckets them in its own uniform grid and tests
// segments with its own disk test, so that one bug cannot hide in both the planner and
// the check of its paths. Built once per map (PreparedMapData::validation).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"

namespace hppm::common::detail {

class DiskIndex {
 public:
  /// Indexes the circles of `map` grown by map.robot_radius. `map` must outlive the index
  /// (the prepared map's own copy).
  explicit DiskIndex(const Map& map);

  /// map.bounds shrunk by the robot radius: the closed box every vertex must lie in.
  const Bounds& bounds() const noexcept { return bounds_; }
  /// Lowest index i such that the closed disk of circle i grown by the robot radius contains
  /// p, or -1.
  std::ptrdiff_t firstDiskContaining(Vec2 p) const noexcept;
  /// Lowest index i such that that grown closed disk meets the closed segment [a, b], or -1.
  std::ptrdiff_t firstDiskMeeting(Vec2 a, Vec2 b) const noexcept;

 private:
  double grownRadius(std::size_t i) const noexcept { return map_.circles[i].r + map_.robot_radius; }
  // Calls f(index) for every disk registered in a cell that the box [lo, hi] (grown by
  // margin_) overlaps.
  template <typename F>
  void forEachNear(Vec2 lo, Vec2 hi, F&& f) const;
  // The cell column / row of a coordinate, clamped into the grid (for u >= 0 truncation
  // is floor).
  int column(double x) const noexcept {
    const double u = (x - x0_) * inv_cell_;
    if (!(u >= 0.0)) return 0;  // also NaN
    return u >= nx_ - 1 ? nx_ - 1 : static_cast<int>(u);
  }
  int row(double y) const noexcept {
    const double v = (y - y0_) * inv_cell_;
    if (!(v >= 0.0)) return 0;
    return v >= ny_ - 1 ? ny_ - 1 : static_cast<int>(v);
  }

  const Map& map_;
  Bounds bounds_;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0, inv_cell_ = 1.0, margin_ = 0.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_;  // cell c holds disks entries_[start_[c] .. start_[c + 1])
  std::vector<std::uint32_t> entries_;
};

/// Whether the closed disk (c, r) meets the closed segment [a, b] (a == b: the point).
/// Exact up to the rounding of a few products: an end point inside, or the foot of the
/// perpendicular from c inside the segment and the line's distance from c at most r.
bool segmentMeetsDisk(Vec2 a, Vec2 b, Vec2 c, double r) noexcept;

}  // namespace hppm::common::detail
