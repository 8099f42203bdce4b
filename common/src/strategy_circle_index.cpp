#include "strategy_circle_index.hpp"

#include <algorithm>
#include <cmath>

namespace hppm::common::detail {

double segmentPointDistance2(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  double t = len2 > 0.0 ? dot(p - a, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 q = a + t * d;
  const Vec2 e = p - q;
  return dot(e, e);
}

CircleIndex::CircleIndex(const ConfigSpace& space, double clearance)
    : space_(&space), clearance_(clearance), origin_(space.bounds.min) {
  const double w = std::max(space.bounds.width(), 1e-300);
  const double h = std::max(space.bounds.height(), 1e-300);
  // About one circle per bucket, square-ish buckets, at most 1024 per side.
  const double n = static_cast<double>(std::max<std::size_t>(space.circles.size(), 1));
  const double side = std::sqrt(w * h / n);
  nx_ = static_cast<int>(std::clamp(std::ceil(w / side), 1.0, 1024.0));
  ny_ = static_cast<int>(std::clamp(std::ceil(h / side), 1.0, 1024.0));
  cell_w_ = w / nx_;
  cell_h_ = h / ny_;

  const std::size_t buckets = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  offsets_.assign(buckets + 1, 0);
  // Two passes (count, fill): CSR without per-bucket vectors.
  auto boxOf = [&](const Circle& c) {
    const double r = c.r + clearance_;
    return Bounds{{c.x - r, c.y - r}, {c.x + r, c.y + r}};
  };
  for (const Circle& c : space.circles) {
    int i0, i1, j0, j1;
    bucketRange(boxOf(c), i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) ++offsets_[static_cast<std::size_t>(j) * nx_ + i + 1];
    }
  }
  for (std::size_t b = 0; b < buckets; ++b) offsets_[b + 1] += offsets_[b];
  items_.resize(offsets_[buckets]);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::uint32_t k = 0; k < space.circles.size(); ++k) {
    int i0, i1, j0, j1;
    bucketRange(boxOf(space.circles[k]), i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) items_[fill[static_cast<std::size_t>(j) * nx_ + i]++] = k;
    }
  }
}

void CircleIndex::bucketRange(const Bounds& box, int& i0, int& i1, int& j0, int& j1) const {
  // A small widening so that a point on a bucket edge finds circles of both neighbours.
  const double ex = 1e-9 * cell_w_, ey = 1e-9 * cell_h_;
  auto clampi = [](double v, int hi) {
    if (!(v > 0.0)) return 0;
    if (v >= hi - 1) return hi - 1;
    return static_cast<int>(v);
  };
  i0 = clampi(std::floor((box.min.x - ex - origin_.x) / cell_w_), nx_);
  i1 = clampi(std::floor((box.max.x + ex - origin_.x) / cell_w_), nx_);
  j0 = clampi(std::floor((box.min.y - ey - origin_.y) / cell_h_), ny_);
  j1 = clampi(std::floor((box.max.y + ey - origin_.y) / cell_h_), ny_);
}

bool CircleIndex::pointFree(Vec2 p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !space_->bounds.contains(p)) return false;
  return circleContaining(p) < 0;
}

std::int32_t CircleIndex::circleContaining(Vec2 p) const {
  std::int32_t found = -1;
  forEachInBox(Bounds{p, p}, [&](std::uint32_t k) {
    const Circle& c = space_->circles[k];
    const double r = c.r + clearance_;
    const double dx = p.x - c.x, dy = p.y - c.y;
    if (!(dx * dx + dy * dy > r * r)) {
      if (found < 0 || static_cast<std::int32_t>(k) < found) found = static_cast<std::int32_t>(k);
    }
  });
  return found;
}

bool CircleIndex::segmentHitsBucket(std::size_t bucket, Vec2 a, Vec2 b) const {
  for (std::uint32_t k = offsets_[bucket]; k < offsets_[bucket + 1]; ++k) {
    const Circle& c = space_->circles[items_[k]];
    const double r = c.r + clearance_;
    if (!(segmentPointDistance2(a, b, {c.x, c.y}) > r * r)) return true;
  }
  return false;
}

bool CircleIndex::segmentFree(Vec2 a, Vec2 b) const {
  const Bounds& bb = space_->bounds;
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
    return false;
  // The bounds are convex: both end points inside means the whole segment is.
  if (!bb.contains(a) || !bb.contains(b)) return false;
  // Visit the buckets row by row: in each row band the segment covers an x-interval.
  const double ya = (a.y - origin_.y) / cell_h_, yb = (b.y - origin_.y) / cell_h_;
  const int j0 = std::clamp(static_cast<int>(std::floor(std::min(ya, yb) - 1e-9)), 0, ny_ - 1);
  const int j1 = std::clamp(static_cast<int>(std::floor(std::max(ya, yb) + 1e-9)), 0, ny_ - 1);
  for (int j = j0; j <= j1; ++j) {
    double xlo, xhi;
    if (std::abs(b.y - a.y) < 1e-300) {
      xlo = std::min(a.x, b.x);
      xhi = std::max(a.x, b.x);
    } else {
      const double y_lo = origin_.y + j * cell_h_, y_hi = y_lo + cell_h_;
      double t0 = (y_lo - a.y) / (b.y - a.y), t1 = (y_hi - a.y) / (b.y - a.y);
      if (t0 > t1) std::swap(t0, t1);
      t0 = std::clamp(t0, 0.0, 1.0);
      t1 = std::clamp(t1, 0.0, 1.0);
      const double xa = a.x + t0 * (b.x - a.x), xb = a.x + t1 * (b.x - a.x);
      xlo = std::min(xa, xb);
      xhi = std::max(xa, xb);
    }
    const int i0 = std::clamp(static_cast<int>(std::floor((xlo - origin_.x) / cell_w_ - 1e-9)),
                              0, nx_ - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((xhi - origin_.x) / cell_w_ + 1e-9)),
                              0, nx_ - 1);
    for (int i = i0; i <= i1; ++i) {
      if (segmentHitsBucket(static_cast<std::size_t>(j) * nx_ + i, a, b)) return false;
    }
  }
  return true;
}

}  // namespace hppm::common::detail
