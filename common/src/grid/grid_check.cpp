// The exact grid-side path check. Everything runs in cell units (u = (p - origin) / res), in
// which cell (i, j) is the square [i, i + 1] x [j, j + 1]. The distance between a segment and
// a closed square (two convex sets) is 0 when they intersect, and otherwise the smallest of
// the distances from the segment's ends to the square and from the square's corners to the
// segment. Only cells whose rows and columns lie within the radius of the segment are
// examined; the scan ranges are widened by a cell so rounding cannot skip one.
#include "hppm/common/grid_check.hpp"

#include <algorithm>
#include <cmath>

#include "core/number_text.hpp"

namespace hppm::common {

namespace {

double pointSquareDist2(Vec2 p, double i, double j) {
  const double dx = std::max({i - p.x, 0.0, p.x - (i + 1.0)});
  const double dy = std::max({j - p.y, 0.0, p.y - (j + 1.0)});
  return dx * dx + dy * dy;
}

double pointSegmentDist2(Vec2 c, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0.0 ? dot(c - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 q{a.x + t * ab.x, a.y + t * ab.y};
  const Vec2 d = c - q;
  return dot(d, d);
}

/// Liang-Barsky: does the closed segment meet the closed square?
bool segmentMeetsSquare(Vec2 a, Vec2 b, double i, double j) {
  double t0 = 0.0, t1 = 1.0;
  const double d[2] = {b.x - a.x, b.y - a.y};
  const double p0[2] = {a.x, a.y};
  const double lo[2] = {i, j};
  for (int k = 0; k < 2; ++k) {
    const double hi = lo[k] + 1.0;
    if (d[k] == 0.0) {
      if (p0[k] < lo[k] || p0[k] > hi) return false;
      continue;
    }
    double ta = (lo[k] - p0[k]) / d[k];
    double tb = (hi - p0[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

double segmentSquareDist2(Vec2 a, Vec2 b, double i, double j) {
  if (segmentMeetsSquare(a, b, i, j)) return 0.0;
  double best = std::min(pointSquareDist2(a, i, j), pointSquareDist2(b, i, j));
  const Vec2 corners[4] = {{i, j}, {i + 1.0, j}, {i, j + 1.0}, {i + 1.0, j + 1.0}};
  for (const Vec2& c : corners) best = std::min(best, pointSegmentDist2(c, a, b));
  return best;
}

}  // namespace

GridChecker::GridChecker(const OccupancyGrid& grid, UnknownPolicy policy)
    : width_(grid.width), height_(grid.height), res_(grid.resolution), origin_(grid.origin) {
  blocked_.resize(grid.cells.size());
  for (std::size_t k = 0; k < grid.cells.size(); ++k) {
    const CellState s = grid.cells[k];
    blocked_[k] =
        s == CellState::Occupied || (s == CellState::Unknown && policy == UnknownPolicy::Obstacle);
  }
}

bool GridChecker::findViolation(Vec2 a_world, Vec2 b_world, double robot_radius,
                                GridViolation& out) const noexcept {
  const Vec2 a{(a_world.x - origin_.x) / res_, (a_world.y - origin_.y) / res_};
  const Vec2 b{(b_world.x - origin_.x) / res_, (b_world.y - origin_.y) / res_};
  const double rc = robot_radius / res_;
  const double rc2 = rc * rc;
  const double W = width_, H = height_;
  for (const Vec2& p : {a, b}) {
    if (!(p.x >= rc && p.x <= W - rc && p.y >= rc && p.y <= H - rc)) {
      out.outside = true;
      out.distance = 0.0;
      return true;
    }
  }
  const double ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
  const long long j0 = std::max(0LL, static_cast<long long>(std::floor(ylo - rc)) - 1);
  const long long j1 = std::min(static_cast<long long>(height_) - 1,
                                static_cast<long long>(std::floor(yhi + rc)) + 1);
  for (long long j = j0; j <= j1; ++j) {
    // The part of the segment within the rows' band [j - rc, j + 1 + rc], widened by a cell
    // on each side so that rounding can only add cells to the exact test, never drop one.
    const double band_lo = static_cast<double>(j) - rc - 1.0;
    const double band_hi = static_cast<double>(j) + 2.0 + rc;
    double x0, x1;
    if (a.y == b.y) {
      if (a.y < band_lo || a.y > band_hi) continue;
      x0 = std::min(a.x, b.x);
      x1 = std::max(a.x, b.x);
    } else {
      double ta = (band_lo - a.y) / (b.y - a.y), tb = (band_hi - a.y) / (b.y - a.y);
      if (ta > tb) std::swap(ta, tb);
      ta = std::max(ta, 0.0);
      tb = std::min(tb, 1.0);
      if (ta > tb) continue;
      const double xa = a.x + ta * (b.x - a.x), xb = a.x + tb * (b.x - a.x);
      x0 = std::min(xa, xb);
      x1 = std::max(xa, xb);
    }
    const long long i0 = std::max(0LL, static_cast<long long>(std::floor(x0 - rc)) - 1);
    const long long i1 = std::min(static_cast<long long>(width_) - 1,
                                  static_cast<long long>(std::floor(x1 + rc)) + 1);
    const std::uint8_t* row = blocked_.data() + static_cast<std::size_t>(j) * width_;
    for (long long i = i0; i <= i1; ++i) {
      if (row[i] == 0) continue;
      const double d2 = segmentSquareDist2(a, b, static_cast<double>(i), static_cast<double>(j));
      if (d2 < rc2 || d2 == 0.0) {
        out.outside = false;
        out.col = static_cast<std::uint32_t>(i);
        out.row = static_cast<std::uint32_t>(j);
        out.distance = std::sqrt(d2) * res_;
        return true;
      }
    }
  }
  return false;
}

bool GridChecker::segmentFree(Vec2 a, Vec2 b, double robot_radius) const noexcept {
  GridViolation v;
  return !findViolation(a, b, robot_radius, v);
}

Status GridChecker::checkPath(const Polyline& path, double robot_radius) const {
  using detail::numberText;
  if (path.size() < 2) {
    return {StatusCode::InvalidPath,
            "grid check: a path needs >= 2 vertices (got " + std::to_string(path.size()) + ")"};
  }
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (!std::isfinite(path[k].x) || !std::isfinite(path[k].y)) {
      return {StatusCode::InvalidPath,
              "grid check: vertex " + std::to_string(k) + " is not finite"};
    }
  }
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    GridViolation v;
    if (!findViolation(path[k], path[k + 1], robot_radius, v)) continue;
    const std::string seg = "grid check: segment " + std::to_string(k) + " (vertex " +
                            std::to_string(k) + " -> " + std::to_string(k + 1) + ")";
    if (v.outside) {
      return {StatusCode::InvalidPath,
              seg + " has a vertex outside the grid shrunk by the robot radius " +
                  numberText(robot_radius)};
    }
    return {StatusCode::InvalidPath, seg + " passes " + numberText(v.distance) +
                                         " from blocked cell (" + std::to_string(v.col) + ", " +
                                         std::to_string(v.row) +
                                         ") (col, row; needs >= " + numberText(robot_radius) + ")"};
  }
  return Status::ok();
}

double GridChecker::clearance(Vec2 p_world, double max_distance) const noexcept {
  const Vec2 p{(p_world.x - origin_.x) / res_, (p_world.y - origin_.y) / res_};
  const double W = width_, H = height_;
  if (!(p.x >= 0.0 && p.x <= W && p.y >= 0.0 && p.y <= H)) return 0.0;
  double best = std::min({p.x, W - p.x, p.y, H - p.y, max_distance / res_});
  const long long i0 = std::max(0LL, static_cast<long long>(std::floor(p.x - best)) - 1);
  const long long i1 = std::min(static_cast<long long>(width_) - 1,
                                static_cast<long long>(std::floor(p.x + best)) + 1);
  const long long j0 = std::max(0LL, static_cast<long long>(std::floor(p.y - best)) - 1);
  const long long j1 = std::min(static_cast<long long>(height_) - 1,
                                static_cast<long long>(std::floor(p.y + best)) + 1);
  double best2 = best * best;
  for (long long j = j0; j <= j1; ++j) {
    const std::uint8_t* row = blocked_.data() + static_cast<std::size_t>(j) * width_;
    for (long long i = i0; i <= i1; ++i) {
      if (row[i] == 0) continue;
      best2 = std::min(best2, pointSquareDist2(p, static_cast<double>(i), static_cast<double>(j)));
    }
  }
  return std::sqrt(best2) * res_;
}

}  // namespace hppm::common
