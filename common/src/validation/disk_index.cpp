// The final path check's own index (see disk_index.hpp).
#include "validation/disk_index.hpp"

#include <algorithm>
#include <cmath>

namespace hppm::common::detail {
namespace {

constexpr int kMaxCellsPerAxis = 1024;
// Every registration and lookup box is grown by this fraction of the map's extent: far above
// the rounding of the coordinates (~1e-16 of it), far below a cell, so no disk is missed
// through rounding at a cell edge.
constexpr double kMarginFraction = 1e-9;

}  // namespace

bool segmentMeetsDisk(Vec2 a, Vec2 b, Vec2 c, double r) noexcept {
  const double r2 = r * r;
  const double ax = c.x - a.x, ay = c.y - a.y;
  if (ax * ax + ay * ay <= r2) return true;  // a inside
  const double bx = c.x - b.x, by = c.y - b.y;
  if (bx * bx + by * by <= r2) return true;  // b inside
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  const double along = dx * ax + dy * ay;            // |AB| x (projection of c on the line from a)
  if (!(along > 0.0 && along < len2)) return false;  // the closest point is an end point
  const double across = dx * ay - dy * ax;           // |AB| x (distance of c from the line)
  return across * across <= r2 * len2;
}

DiskIndex::DiskIndex(const Map& map) : map_(map) {
  const double rr = map.robot_radius;
  bounds_ = {{map.bounds.min.x + rr, map.bounds.min.y + rr},
             {map.bounds.max.x - rr, map.bounds.max.y - rr}};
  const std::size_t n = map.circles.size();
  // The grid covers the bounds and every grown disk.
  double lo_x = map.bounds.min.x, lo_y = map.bounds.min.y;
  double hi_x = map.bounds.max.x, hi_y = map.bounds.max.y;
  double sum_r = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Circle& c = map.circles[i];
    const double r = grownRadius(i);
    lo_x = std::min(lo_x, c.x - r);
    lo_y = std::min(lo_y, c.y - r);
    hi_x = std::max(hi_x, c.x + r);
    hi_y = std::max(hi_y, c.y + r);
    sum_r += r;
  }
  const double w = hi_x - lo_x, h = hi_y - lo_y;
  margin_ = kMarginFraction * std::max(w, h);
  // About one disk per cell, cells no smaller than a mean diameter.
  cell_ = std::max(w, h);
  if (n > 0) {
    cell_ =
        std::max({std::sqrt(w * h / static_cast<double>(n)), 2.0 * sum_r / static_cast<double>(n),
                  w / kMaxCellsPerAxis, h / kMaxCellsPerAxis});
  }
  inv_cell_ = 1.0 / cell_;
  x0_ = lo_x;
  y0_ = lo_y;
  nx_ = std::clamp(static_cast<int>(std::ceil(w / cell_)), 1, kMaxCellsPerAxis);
  ny_ = std::clamp(static_cast<int>(std::ceil(h / cell_)), 1, kMaxCellsPerAxis);
  // Counting pass, then filling pass (compressed rows).
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_) * ny_, 0);
  auto cellsOf = [&](std::size_t i, auto&& visit) {
    const Circle& c = map.circles[i];
    const double r = grownRadius(i) + margin_;
    for (int j = row(c.y - r); j <= row(c.y + r); ++j) {
      for (int k = column(c.x - r); k <= column(c.x + r); ++k) {
        visit(static_cast<std::size_t>(j) * nx_ + k);
      }
    }
  };
  for (std::size_t i = 0; i < n; ++i) cellsOf(i, [&](std::size_t c) { ++count[c]; });
  start_.assign(count.size() + 1, 0);
  for (std::size_t c = 0; c < count.size(); ++c) start_[c + 1] = start_[c] + count[c];
  entries_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    cellsOf(i, [&](std::size_t c) { entries_[fill[c]++] = static_cast<std::uint32_t>(i); });
  }
}

template <typename F>
void DiskIndex::forEachNear(Vec2 lo, Vec2 hi, F&& f) const {
  for (int j = row(lo.y - margin_); j <= row(hi.y + margin_); ++j) {
    for (int k = column(lo.x - margin_); k <= column(hi.x + margin_); ++k) {
      const std::size_t c = static_cast<std::size_t>(j) * nx_ + k;
      for (std::uint32_t e = start_[c]; e < start_[c + 1]; ++e) f(entries_[e]);
    }
  }
}

std::ptrdiff_t DiskIndex::firstDiskContaining(Vec2 p) const noexcept {
  std::ptrdiff_t first = -1;
  forEachNear(p, p, [&](std::uint32_t i) {
    if (first >= 0 && i >= first) return;
    const Circle& c = map_.circles[i];
    const double dx = p.x - c.x, dy = p.y - c.y;
    const double r = grownRadius(i);
    if (dx * dx + dy * dy <= r * r) first = i;
  });
  return first;
}

std::ptrdiff_t DiskIndex::firstDiskMeeting(Vec2 a, Vec2 b) const noexcept {
  // The segment in pieces no longer than a cell, so that each piece's box covers a few cells
  // (one box around a long diagonal would cover most of the grid). Consecutive pieces share
  // their computed end points, so the pieces follow the segment to rounding, within margin_.
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  double wanted = std::ceil(len / cell_);
  if (!(wanted >= 1.0)) wanted = 1.0;  // also NaN
  const auto pieces = static_cast<std::size_t>(std::min(wanted, 4.0 * kMaxCellsPerAxis));
  std::ptrdiff_t first = -1;
  Vec2 p = a;
  for (std::size_t k = 1; k <= pieces; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(pieces);
    const Vec2 q = k == pieces ? b : Vec2{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    forEachNear({std::min(p.x, q.x), std::min(p.y, q.y)}, {std::max(p.x, q.x), std::max(p.y, q.y)},
                [&](std::uint32_t i) {
                  if (first >= 0 && i >= first) return;
                  const Circle& c = map_.circles[i];
                  if (segmentMeetsDisk(a, b, {c.x, c.y}, grownRadius(i))) first = i;
                });
    p = q;
  }
  return first;
}

}  // namespace hppm::common::detail
