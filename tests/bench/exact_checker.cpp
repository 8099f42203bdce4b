#include "exact_checker.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hppm::bench {

using common::Circle;
using common::Vec2;

namespace {

/// Squared distance from c to the closed segment a-b.
double segmentDistanceSq(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 d = b - a;
  const double len_sq = common::dot(d, d);
  double t = 0.0;
  if (len_sq > 0.0) t = std::clamp(common::dot(c - a, d) / len_sq, 0.0, 1.0);
  const Vec2 q = a + t * d;
  const Vec2 e = c - q;
  return common::dot(e, e);
}

bool insideDiskClosed(Vec2 p, const Circle& c) {
  const double dx = p.x - c.x;
  const double dy = p.y - c.y;
  return dx * dx + dy * dy <= c.r * c.r;
}

/// Smallest t in [0, 1] where a + t (b - a) is on or inside the circle; 2 when never.
double entryParameter(Vec2 a, Vec2 b, const Circle& c) {
  const Vec2 d = b - a;
  const Vec2 f = a - Vec2{c.x, c.y};
  const double qa = common::dot(d, d);
  const double qc = common::dot(f, f) - c.r * c.r;
  if (qc <= 0.0) return 0.0;
  if (qa == 0.0) return 2.0;
  const double qb = 2.0 * common::dot(f, d);
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0) return 2.0;
  const double t0 = (-qb - std::sqrt(disc)) / (2.0 * qa);
  return (t0 >= 0.0 && t0 <= 1.0) ? t0 : 2.0;
}

}  // namespace

ExactChecker::ExactChecker(common::Bounds bounds, std::vector<Circle> circles)
    : bounds_(bounds), circles_(std::move(circles)) {
  const double w = std::max(bounds_.width(), 1e-12);
  const double h = std::max(bounds_.height(), 1e-12);
  double mean_r = 0.0;
  for (const Circle& c : circles_) mean_r += c.r;
  if (!circles_.empty()) mean_r /= static_cast<double>(circles_.size());
  const double by_density =
      std::sqrt(w * h / static_cast<double>(std::max<std::size_t>(1, circles_.size())));
  cell_ = std::max({by_density, 2.0 * mean_r, std::max(w, h) / 1024.0});
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));

  // Two passes (count, fill) into a compressed row layout. A circle is listed in every cell
  // its bounding box overlaps, so every point inside it finds it in the point's own cell.
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  auto box = [&](const Circle& c, int& x0, int& x1, int& y0, int& y1) {
    const double pad = c.r + 1e-9 * cell_;  // guards against rounding at cell borders
    x0 = cellX(c.x - pad);
    x1 = cellX(c.x + pad);
    y0 = cellY(c.y - pad);
    y1 = cellY(c.y + pad);
  };
  for (const Circle& c : circles_) {
    int x0, x1, y0, y1;
    box(c, x0, x1, y0, y1);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) ++counts[static_cast<std::size_t>(iy) * nx_ + ix + 1];
  }
  for (std::size_t i = 1; i < counts.size(); ++i) counts[i] += counts[i - 1];
  cell_start_ = counts;
  cell_items_.resize(counts.back());
  for (std::uint32_t k = 0; k < circles_.size(); ++k) {
    int x0, x1, y0, y1;
    box(circles_[k], x0, x1, y0, y1);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix)
        cell_items_[counts[static_cast<std::size_t>(iy) * nx_ + ix]++] = k;
  }
}

int ExactChecker::cellX(double x) const {
  const double f = std::floor((x - bounds_.min.x) / cell_);
  return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(nx_ - 1)));
}

int ExactChecker::cellY(double y) const {
  const double f = std::floor((y - bounds_.min.y) / cell_);
  return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(ny_ - 1)));
}

const std::uint32_t* ExactChecker::cellBegin(int ix, int iy) const {
  return cell_items_.data() + cell_start_[static_cast<std::size_t>(iy) * nx_ + ix];
}

const std::uint32_t* ExactChecker::cellEnd(int ix, int iy) const {
  return cell_items_.data() + cell_start_[static_cast<std::size_t>(iy) * nx_ + ix + 1];
}

bool ExactChecker::pointFree(Vec2 p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !bounds_.contains(p)) return false;
  const int ix = cellX(p.x);
  const int iy = cellY(p.y);
  for (const std::uint32_t* it = cellBegin(ix, iy); it != cellEnd(ix, iy); ++it) {
    if (insideDiskClosed(p, circles_[*it])) return false;
  }
  return true;
}

// Visits every cell the segment passes through, column strip by column strip. Within a strip
// the segment's y-range is computed from the line equation; one extra cell on each side
// absorbs rounding, so no cell that contains a point of the segment is ever skipped.
// `visit(ix, iy)` returns false to stop early; the function then returns false.
template <typename Visit>
bool ExactChecker::forEachCellOnSegment(Vec2 a, Vec2 b, Visit&& visit) const {
  const double xlo = std::min(a.x, b.x);
  const double xhi = std::max(a.x, b.x);
  const int cx0 = cellX(xlo);
  const int cx1 = cellX(xhi);
  const double dx = b.x - a.x;
  for (int ix = cx0; ix <= cx1; ++ix) {
    double ylo;
    double yhi;
    if (cx0 == cx1 || dx == 0.0) {
      ylo = std::min(a.y, b.y);
      yhi = std::max(a.y, b.y);
    } else {
      const double sx0 = std::max(xlo, bounds_.min.x + ix * cell_);
      const double sx1 = std::min(xhi, bounds_.min.x + (ix + 1) * cell_);
      const double y0 = a.y + (b.y - a.y) * ((sx0 - a.x) / dx);
      const double y1 = a.y + (b.y - a.y) * ((sx1 - a.x) / dx);
      ylo = std::max(std::min(y0, y1), std::min(a.y, b.y));
      yhi = std::min(std::max(y0, y1), std::max(a.y, b.y));
    }
    const int iy0 = std::max(0, cellY(ylo) - 1);
    const int iy1 = std::min(ny_ - 1, cellY(yhi) + 1);
    for (int iy = iy0; iy <= iy1; ++iy) {
      if (!visit(ix, iy)) return false;
    }
  }
  return true;
}

bool ExactChecker::segmentFree(Vec2 a, Vec2 b) const {
  if (!pointFree(a) || !pointFree(b)) return false;  // bounds are convex: ends suffice
  return forEachCellOnSegment(a, b, [&](int ix, int iy) {
    for (const std::uint32_t* it = cellBegin(ix, iy); it != cellEnd(ix, iy); ++it) {
      const Circle& c = circles_[*it];
      if (segmentDistanceSq(a, b, {c.x, c.y}) <= c.r * c.r) return false;
    }
    return true;
  });
}

double ExactChecker::firstContact(Vec2 a, Vec2 b) const {
  if (!pointFree(a)) return 0.0;
  double t_min = 1.0;
  bool hit = false;
  // Leaving the bounds: the exact parameter where the segment crosses a side.
  auto clip = [&](double p0, double p1, double lo, double hi) {
    if (p1 > hi && p1 != p0) {
      t_min = std::min(t_min, (hi - p0) / (p1 - p0));
      hit = true;
    }
    if (p1 < lo && p1 != p0) {
      t_min = std::min(t_min, (lo - p0) / (p1 - p0));
      hit = true;
    }
  };
  clip(a.x, b.x, bounds_.min.x, bounds_.max.x);
  clip(a.y, b.y, bounds_.min.y, bounds_.max.y);
  forEachCellOnSegment(a, b, [&](int ix, int iy) {
    for (const std::uint32_t* it = cellBegin(ix, iy); it != cellEnd(ix, iy); ++it) {
      const double t = entryParameter(a, b, circles_[*it]);
      if (t <= 1.0) {
        t_min = std::min(t_min, t);
        hit = true;
      }
    }
    return true;
  });
  return hit ? t_min : 1.0;
}

std::string ExactChecker::validatePath(const common::Polyline& path, Vec2 start, Vec2 goal) const {
  std::ostringstream why;
  why.precision(17);
  if (path.size() < 2) {
    why << "path has " << path.size() << " vertices";
    return why.str();
  }
  if (!(path.front() == start)) {
    why << "path[0] = (" << path.front().x << ", " << path.front().y << ") is not the start";
    return why.str();
  }
  if (!(path.back() == goal)) {
    why << "path[last] = (" << path.back().x << ", " << path.back().y << ") is not the goal";
    return why.str();
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!pointFree(path[i])) {
      why << "vertex " << i << " (" << path[i].x << ", " << path[i].y << ") is not free";
      return why.str();
    }
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (!segmentFree(path[i], path[i + 1])) {
      why << "segment " << i << " -> " << i + 1 << " touches an obstacle";
      return why.str();
    }
  }
  return {};
}

double pathLength(const common::Polyline& path) {
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    total += std::hypot(path[i + 1].x - path[i].x, path[i + 1].y - path[i].y);
  }
  return total;
}

}  // namespace hppm::bench
