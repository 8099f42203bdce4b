#pragma once
/// @file strategy_circle_index.hpp
/// Exact point / segment free-space tests for the strategies (private).
///
/// A uniform bucket grid over the configuration-space bounds; each grown circle is listed in
/// every bucket its bounding box overlaps (CSR layout: one offsets array, one index array, no
/// per-bucket allocation). A segment is tested by walking exactly the buckets it crosses
/// (supercover DDA): any circle that meets the segment meets it inside one of those buckets,
/// so the test is exact, not sampled. Immutable after construction: thread-safe to share.

#include <cstdint>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"

namespace hppm::common::detail {

class CircleIndex {
public:
  /// `clearance` is added to every radius in the tests (a tiny safety margin so that a path
  /// accepted here also passes a validator that compares with rounding).
  CircleIndex(const ConfigSpace& space, double clearance);

  const ConfigSpace& space() const noexcept { return *space_; }
  double clearance() const noexcept { return clearance_; }

  /// Inside the bounds and farther than r + clearance from every circle centre.
  bool pointFree(Vec2 p) const;
  /// Both end points free and the whole segment farther than r + clearance from every circle
  /// centre (segment-to-point distance, exact up to rounding).
  bool segmentFree(Vec2 a, Vec2 b) const;
  /// First circle (lowest index) containing p in its closed grown disk, or -1.
  std::int32_t circleContaining(Vec2 p) const;
  /// Visits the index of every circle whose bounding box overlaps `box` (a circle may be
  /// visited more than once). `f(std::uint32_t)`.
  template <typename F>
  void forEachInBox(const Bounds& box, F&& f) const {
    int i0, i1, j0, j1;
    bucketRange(box, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const std::size_t b = static_cast<std::size_t>(j) * nx_ + static_cast<std::size_t>(i);
        for (std::uint32_t k = offsets_[b]; k < offsets_[b + 1]; ++k) f(items_[k]);
      }
    }
  }

private:
  void bucketRange(const Bounds& box, int& i0, int& i1, int& j0, int& j1) const;
  bool segmentHitsBucket(std::size_t bucket, Vec2 a, Vec2 b) const;

  const ConfigSpace* space_;
  double clearance_;
  Vec2 origin_;
  double cell_w_ = 1.0, cell_h_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> offsets_;  // size nx*ny + 1
  std::vector<std::uint32_t> items_;
};

/// Distance² from p to the segment [a, b].
double segmentPointDistance2(Vec2 a, Vec2 b, Vec2 p);

}  // namespace hppm::common::detail
