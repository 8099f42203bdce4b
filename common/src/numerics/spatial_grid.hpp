#pragma once
// The planner's spatial index over circles (private to hppm::common): point and segment
// queries against closed disks (double precision, exact up to rounding), optionally grown by
// a clearance. PreparedMap builds one per map (map frame, grown circles) that
// validateRequest, PreparedMap::isFree and the strategies share; ObstacleField builds one
// over its own circle set for its chord test. The final path check does not use it: it has
// its own index (validation/disk_index.hpp).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"

namespace hppm::common::detail {

/// Immutable uniform grid (CSR layout); every circle is registered in each cell its bounding
/// box, grown by `pad`, overlaps, so any point within r + pad of a centre is found through
/// the cell that contains the point. Queries take a `clearance` in [0, pad] added to every
/// radius; they are exact (closed disks): "free" means farther than r + clearance from every
/// centre. Thread-safe to share (no mutable state).
class CircleGrid {
 public:
  /// `pad` >= 0 (same units as the circles): the largest clearance queries may use.
  explicit CircleGrid(std::span<const Circle> circles, double pad = 0.0);

  /// Index of the lowest-numbered circle whose closed disk (radius r + clearance) contains p,
  /// or -1.
  std::ptrdiff_t firstContaining(Vec2 p, double clearance = 0.0) const noexcept;
  /// Index of the lowest-numbered circle whose closed disk (radius r + clearance) meets the
  /// closed segment [a, b], or -1.
  std::ptrdiff_t firstHitBySegment(Vec2 a, Vec2 b, double clearance = 0.0) const noexcept;
  /// True when [a, b] meets no closed disk of radius r + clearance (stops at the first hit).
  bool segmentFree(Vec2 a, Vec2 b, double clearance = 0.0) const noexcept;
  bool pointFree(Vec2 p, double clearance = 0.0) const noexcept {
    return firstContaining(p, clearance) < 0;
  }
  /// Visits the index of every circle registered in a cell that `box` overlaps: a superset
  /// of the circles whose padded bounding box meets `box` (a circle may be visited more than
  /// once). `f(std::uint32_t)`.
  template <typename F>
  void forEachInBox(const Bounds& box, F&& f) const {
    if (x_.empty()) return;
    const double fx0 = (box.min.x - origin_x_) * inv_cell_,
                 fx1 = (box.max.x - origin_x_) * inv_cell_;
    const double fy0 = (box.min.y - origin_y_) * inv_cell_,
                 fy1 = (box.max.y - origin_y_) * inv_cell_;
    if (!(fx1 >= -kEdgeMargin && fy1 >= -kEdgeMargin && fx0 <= nx_ + kEdgeMargin &&
          fy0 <= ny_ + kEdgeMargin)) {
      return;
    }
    const int i0 = clampIndex(fx0 - kEdgeMargin, nx_), i1 = clampIndex(fx1 + kEdgeMargin, nx_);
    const int j0 = clampIndex(fy0 - kEdgeMargin, ny_), j1 = clampIndex(fy1 + kEdgeMargin, ny_);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) f(items_[k]);
      }
    }
  }

  std::size_t size() const noexcept { return x_.size(); }
  double pad() const noexcept { return pad_; }

 private:
  /// Widening (in cells) of every registration and lookup range: rounding at a cell edge
  /// never loses a circle (a superset of cells keeps the tests exact).
  static constexpr double kEdgeMargin = 1e-7;
  static int clampIndex(double v, int n) noexcept {
    if (!(v >= 0.0)) return 0;  // also NaN
    if (v >= static_cast<double>(n - 1)) return n - 1;
    return static_cast<int>(v);
  }
  template <typename Visit>
  void forEachCellOnSegment(Vec2 a, Vec2 b, Visit&& visit) const noexcept;
  bool hitsSegment(std::uint32_t i, Vec2 a, Vec2 b, double clearance) const noexcept;
  /// A conservative pre-test of hitsSegment for one segment: `misses(i)` true only when circle
  /// i's distance from the segment's LINE exceeds its radius by a margin far above the
  /// rounding of hitsSegment's own arithmetic, so hitsSegment would say false too (the same
  /// answer bit for bit, at a fraction of the cost; NaN never rejects).
  struct LineReject {
    double ax, ay, dx, dy, len, margin, clearance;
  };
  LineReject lineReject(Vec2 a, Vec2 b, double clearance) const noexcept;
  bool misses(const LineReject& l, std::uint32_t i) const noexcept {
    const double cr = l.dx * (y_[i] - l.ay) - l.dy * (x_[i] - l.ax);
    return std::abs(cr) > (std::abs(r_[i] + l.clearance) + l.margin) * l.len;
  }
  bool containsPoint(std::uint32_t i, Vec2 p, double clearance) const noexcept;

  std::vector<double> x_, y_, r_;
  double magnitude_ = 0.0;  // max |x| + |y| + |r| over the circles (LineReject's margin)
  double pad_ = 0.0;
  double origin_x_ = 0.0, origin_y_ = 0.0, inv_cell_ = 1.0, cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;  // CSR: nx*ny + 1 offsets into items_
  std::vector<std::uint32_t> items_;
};

/// Squared distance from c to the closed segment [a, b].
double segmentDistanceSquared(Vec2 a, Vec2 b, Vec2 c) noexcept;

/// The strategies' view of a map: a ConfigSpace (bounds + grown circles), the CircleGrid over
/// its circles, and the clearance every test adds to the radii (tuning::kStrategyClearance L
/// for the strategies, so that their paths also pass the validator, which compares with
/// clearance 0; tests may use 0). Cheap to copy; thread-safe to share. The space (and a
/// shared grid) must outlive the view.
class CircleIndex {
 public:
  /// A view with its own grid over space.circles (pad = clearance): one-off use and tests.
  CircleIndex(const ConfigSpace& space, double clearance);
  /// A view over a grid already built over space.circles with pad >= clearance (the map's
  /// grid in PreparedMapData).
  CircleIndex(const ConfigSpace& space, const CircleGrid& grid, double clearance) noexcept
      : space_(&space), grid_(&grid), clearance_(clearance) {}

  const ConfigSpace& space() const noexcept { return *space_; }
  const CircleGrid& grid() const noexcept { return *grid_; }
  double clearance() const noexcept { return clearance_; }

  /// Finite, inside the bounds and farther than r + clearance from every circle centre.
  bool pointFree(Vec2 p) const noexcept;
  /// Finite end points inside the bounds and the whole segment farther than r + clearance
  /// from every circle centre (exact segment-to-point distance, up to rounding).
  bool segmentFree(Vec2 a, Vec2 b) const noexcept;
  /// First circle (lowest index) containing p in its closed disk of radius r + clearance,
  /// or -1.
  std::int32_t circleContaining(Vec2 p) const noexcept {
    return static_cast<std::int32_t>(grid_->firstContaining(p, clearance_));
  }
  /// See CircleGrid::forEachInBox.
  template <typename F>
  void forEachInBox(const Bounds& box, F&& f) const {
    grid_->forEachInBox(box, std::forward<F>(f));
  }

 private:
  const ConfigSpace* space_;
  std::shared_ptr<const CircleGrid> owned_;  // only for the standalone constructor
  const CircleGrid* grid_;
  double clearance_;
};

}  // namespace hppm::common::detail
