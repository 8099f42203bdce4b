// The one spatial index over circles (see spatial_grid.hpp).
#include "numerics/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hppm::common::detail {
namespace {

constexpr int kMaxCellsPerAxis = 1024;

}  // namespace

double segmentDistanceSquared(Vec2 a, Vec2 b, Vec2 c) noexcept {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = 0.0;
  if (len2 > 0.0) {
    t = ((c.x - a.x) * dx + (c.y - a.y) * dy) / len2;
    t = std::clamp(t, 0.0, 1.0);
  }
  const double px = a.x + t * dx - c.x;
  const double py = a.y + t * dy - c.y;
  // The endpoints themselves are exact candidates: never report a larger distance than theirs.
  const double da = (a.x - c.x) * (a.x - c.x) + (a.y - c.y) * (a.y - c.y);
  const double db = (b.x - c.x) * (b.x - c.x) + (b.y - c.y) * (b.y - c.y);
  return std::min({px * px + py * py, da, db});
}

CircleGrid::CircleGrid(std::span<const Circle> circles, double pad) : pad_(std::max(pad, 0.0)) {
  const std::size_t n = circles.size();
  x_.resize(n);
  y_.resize(n);
  r_.resize(n);
  if (n == 0) return;
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  double sum_r = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Circle& c = circles[i];
    x_[i] = c.x;
    y_[i] = c.y;
    r_[i] = c.r;
    magnitude_ = std::max(magnitude_, std::abs(c.x) + std::abs(c.y) + std::abs(c.r));
    const double rp = c.r + pad_;
    min_x = std::min(min_x, c.x - rp);
    min_y = std::min(min_y, c.y - rp);
    max_x = std::max(max_x, c.x + rp);
    max_y = std::max(max_y, c.y + rp);
    sum_r += c.r;
  }
  const double w = std::max(max_x - min_x, 1e-300);
  const double h = std::max(max_y - min_y, 1e-300);
  // About one circle per cell, but cells no smaller than a typical diameter (so a circle
  // lands in a handful of cells) and no more than kMaxCellsPerAxis per axis.
  double cell = std::sqrt(w * h / static_cast<double>(n));
  cell = std::max(cell, 2.0 * sum_r / static_cast<double>(n));
  cell = std::max({cell, w / kMaxCellsPerAxis, h / kMaxCellsPerAxis});
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  origin_x_ = min_x;
  origin_y_ = min_y;
  nx_ = std::clamp(static_cast<int>(std::ceil(w * inv_cell_)), 1, kMaxCellsPerAxis);
  ny_ = std::clamp(static_cast<int>(std::ceil(h * inv_cell_)), 1, kMaxCellsPerAxis);

  // Two passes (count, fill) into CSR arrays.
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  auto range = [&](const Circle& c, int& i0, int& i1, int& j0, int& j1) {
    const double rp = c.r + pad_;
    i0 = clampIndex((c.x - rp - origin_x_) * inv_cell_ - kEdgeMargin, nx_);
    i1 = clampIndex((c.x + rp - origin_x_) * inv_cell_ + kEdgeMargin, nx_);
    j0 = clampIndex((c.y - rp - origin_y_) * inv_cell_ - kEdgeMargin, ny_);
    j1 = clampIndex((c.y + rp - origin_y_) * inv_cell_ + kEdgeMargin, ny_);
  };
  for (std::size_t k = 0; k < n; ++k) {
    int i0, i1, j0, j1;
    range(circles[k], i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++count[static_cast<std::size_t>(j) * nx_ + i];
  }
  cell_start_.assign(count.size(), 0);
  std::uint32_t acc = 0;
  for (std::size_t c = 0; c + 1 < count.size(); ++c) {
    cell_start_[c] = acc;
    acc += count[c];
  }
  cell_start_.back() = acc;
  items_.resize(acc);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) {
    int i0, i1, j0, j1;
    range(circles[k], i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        items_[fill[static_cast<std::size_t>(j) * nx_ + i]++] = static_cast<std::uint32_t>(k);
  }
}

bool CircleGrid::containsPoint(std::uint32_t i, Vec2 p, double clearance) const noexcept {
  const double dx = p.x - x_[i];
  const double dy = p.y - y_[i];
  const double r = r_[i] + clearance;
  return dx * dx + dy * dy <= r * r;
}

std::ptrdiff_t CircleGrid::firstContaining(Vec2 p, double clearance) const noexcept {
  if (x_.empty()) return -1;
  const double fx = (p.x - origin_x_) * inv_cell_;
  const double fy = (p.y - origin_y_) * inv_cell_;
  if (!(fx >= -1.0 && fy >= -1.0 && fx <= nx_ + 1.0 && fy <= ny_ + 1.0)) return -1;
  const int i = clampIndex(fx, nx_);
  const int j = clampIndex(fy, ny_);
  const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
  std::ptrdiff_t best = -1;
  for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const std::uint32_t idx = items_[k];
    if ((best < 0 || idx < best) && containsPoint(idx, p, clearance)) best = idx;
  }
  return best;
}

bool CircleGrid::hitsSegment(std::uint32_t i, Vec2 a, Vec2 b, double clearance) const noexcept {
  const double r = r_[i] + clearance;
  return segmentDistanceSquared(a, b, {x_[i], y_[i]}) <= r * r;
}

// The line test of misses(): |cross(b - a, c - a)| / |b - a| is the distance of c from the
// line through a and b, a lower bound of its distance from the segment. hitsSegment's
// arithmetic (segmentDistanceSquared) errs by a few ulps of the coordinates' magnitude; the
// margin, 1e-9 of the magnitudes involved, dwarfs that and the cross product's own rounding,
// so a circle rejected here is one hitsSegment finds clear of the segment too.
CircleGrid::LineReject CircleGrid::lineReject(Vec2 a, Vec2 b, double clearance) const noexcept {
  LineReject l;
  l.ax = a.x;
  l.ay = a.y;
  l.dx = b.x - a.x;
  l.dy = b.y - a.y;
  l.len = std::sqrt(l.dx * l.dx + l.dy * l.dy);
  l.clearance = clearance;
  l.margin = 1e-9 * (std::abs(a.x) + std::abs(a.y) + std::abs(b.x) + std::abs(b.y) + magnitude_ +
                     std::abs(clearance));
  return l;
}

// Visits every cell the segment passes through (column by column: the segment's y-range
// inside each column's x-slab, widened by a tiny margin against rounding).
template <typename Visit>
void CircleGrid::forEachCellOnSegment(Vec2 a, Vec2 b, Visit&& visit) const noexcept {
  double ax = (a.x - origin_x_) * inv_cell_, ay = (a.y - origin_y_) * inv_cell_;
  double bx = (b.x - origin_x_) * inv_cell_, by = (b.y - origin_y_) * inv_cell_;
  if (ax > bx) {
    std::swap(ax, bx);
    std::swap(ay, by);
  }
  if (bx < -1.0 || ax > nx_ + 1.0 || std::max(ay, by) < -1.0 || std::min(ay, by) > ny_ + 1.0)
    return;
  const int i0 = clampIndex(ax - kEdgeMargin, nx_);
  const int i1 = clampIndex(bx + kEdgeMargin, nx_);
  const double dxs = bx - ax;
  for (int i = i0; i <= i1; ++i) {
    double y_lo, y_hi;
    if (dxs <= 0.0) {
      y_lo = std::min(ay, by);
      y_hi = std::max(ay, by);
    } else {
      const double s0 = std::clamp((i - ax) / dxs, 0.0, 1.0);
      const double s1 = std::clamp((i + 1 - ax) / dxs, 0.0, 1.0);
      const double y0 = ay + s0 * (by - ay);
      const double y1 = ay + s1 * (by - ay);
      y_lo = std::min(y0, y1);
      y_hi = std::max(y0, y1);
    }
    const int j0 = clampIndex(y_lo - kEdgeMargin, ny_);
    const int j1 = clampIndex(y_hi + kEdgeMargin, ny_);
    for (int j = j0; j <= j1; ++j) {
      if (!visit(static_cast<std::size_t>(j) * nx_ + i)) return;
    }
  }
}

std::ptrdiff_t CircleGrid::firstHitBySegment(Vec2 a, Vec2 b, double clearance) const noexcept {
  std::ptrdiff_t best = -1;
  if (x_.empty()) return best;
  const LineReject line = lineReject(a, b, clearance);
  forEachCellOnSegment(a, b, [&](std::size_t c) {
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t idx = items_[k];
      if ((best < 0 || idx < best) && !misses(line, idx) && hitsSegment(idx, a, b, clearance))
        best = idx;
    }
    return true;
  });
  return best;
}

bool CircleGrid::segmentFree(Vec2 a, Vec2 b, double clearance) const noexcept {
  if (x_.empty()) return true;
  bool free = true;
  const LineReject line = lineReject(a, b, clearance);
  forEachCellOnSegment(a, b, [&](std::size_t c) {
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t idx = items_[k];
      if (!misses(line, idx) && hitsSegment(idx, a, b, clearance)) {
        free = false;
        return false;
      }
    }
    return true;
  });
  return free;
}

CircleIndex::CircleIndex(const ConfigSpace& space, double clearance)
    : space_(&space),
      owned_(std::make_shared<const CircleGrid>(space.circles, clearance)),
      grid_(owned_.get()),
      clearance_(clearance) {}

bool CircleIndex::pointFree(Vec2 p) const noexcept {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !space_->bounds.contains(p)) return false;
  return grid_->pointFree(p, clearance_);
}

bool CircleIndex::segmentFree(Vec2 a, Vec2 b) const noexcept {
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
    return false;
  // The bounds are convex: both end points inside means the whole segment is.
  if (!space_->bounds.contains(a) || !space_->bounds.contains(b)) return false;
  return grid_->segmentFree(a, b, clearance_);
}

}  // namespace hppm::common::detail
