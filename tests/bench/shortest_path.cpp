// Exact shortest paths among circles on the tangent visibility graph (see shortest_path.hpp).
//
// Symbols: circle i has centre c_i and radius r_i; u(a) = (cos a, sin a). A tangent ray of
// circle i leaves the point c_i + r_i u(a) in the direction sigma u(a + pi/2), sigma = +1
// (counter-clockwise) or -1 (clockwise). Angles are radians.

#include "shortest_path.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <utility>

namespace hppm::bench {

using common::Bounds;
using common::Circle;
using common::Vec2;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Blocked-direction intervals are shrunk by this much (radians) before the coverage test, so
// a direction is only counted as blocked when it crosses a circle's interior (a ray that just
// grazes a circle at an interval's end is not blocked).
constexpr double kAngleMargin = 1e-9;
// A segment is blocked by a circle when it passes strictly inside: distance^2 < r^2 (1 - tol).
// The tolerance keeps a bitangent that grazes a third circle (a tie) from being dropped by
// rounding.
constexpr double kGrazeTolerance = 1e-12;
// Ellipse factors tried in turn (path length <= kappa |s - g|); 0 = the whole map.
constexpr double kKappas[] = {1.02, 1.06, 1.2, 1.5, 3.0, 0.0};

double wrap(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

Vec2 unit(double a) {
  return {std::cos(a), std::sin(a)};
}

double segmentDistSq(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 d = b - a;
  const double l2 = common::dot(d, d);
  double t = l2 > 0.0 ? common::dot(c - a, d) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 e = c - (a + t * d);
  return common::dot(e, e);
}

/// A closed angular interval [lo, hi] with hi - lo < 2 pi, not yet normalised.
struct Arc {
  double lo;
  double hi;
};

/// True when the open intervals (lo + margin, hi - margin) cover the whole circle.
bool coversCircle(const std::vector<Arc>& arcs) {
  std::vector<std::pair<double, double>> parts;
  parts.reserve(2 * arcs.size() + 2);
  for (const Arc& a : arcs) {
    double lo = a.lo + kAngleMargin;
    double hi = a.hi - kAngleMargin;
    if (hi - lo >= kTwoPi) return true;
    if (hi <= lo) continue;
    const double shift = lo - wrap(lo);
    lo -= shift;
    hi -= shift;
    if (hi > kTwoPi) {
      // Split at 0 with a tiny overlap, so that 0 itself is not a gap.
      parts.emplace_back(lo, kTwoPi + 1.0);
      parts.emplace_back(-1.0, hi - kTwoPi);
    } else {
      parts.emplace_back(lo, hi);
    }
  }
  std::sort(parts.begin(), parts.end());
  double reach = 0.0;
  bool started = false;
  for (const auto& [lo, hi] : parts) {
    if (!started) {
      if (lo >= 0.0) return false;  // 0 itself is uncovered
      started = true;
    } else if (lo >= reach) {
      return false;
    }
    reach = std::max(reach, hi);
    if (reach >= kTwoPi) return true;
  }
  return false;
}

/// Sides of the bounds as half-planes n . x <= b, with psi = the angle of the outward normal.
struct Side {
  Vec2 n;
  double b;
  double psi;
};

std::array<Side, 4> sidesOf(const Bounds& bd) {
  return {Side{{-1.0, 0.0}, -bd.min.x, std::numbers::pi}, Side{{1.0, 0.0}, bd.max.x, 0.0},
          Side{{0.0, -1.0}, -bd.min.y, -0.5 * std::numbers::pi},
          Side{{0.0, 1.0}, bd.max.y, 0.5 * std::numbers::pi}};
}

}  // namespace

ShortestPathSolver::ShortestPathSolver(Bounds bounds, std::vector<Circle> circles, bool prune)
    : bounds_(bounds), circles_(std::move(circles)), prune_(prune) {
  const double w = std::max(bounds_.width(), 1e-12);
  const double h = std::max(bounds_.height(), 1e-12);
  double mean_r = 0.0;
  for (const Circle& c : circles_) {
    mean_r += c.r;
    r_max_ = std::max(r_max_, c.r);
  }
  if (!circles_.empty()) mean_r /= static_cast<double>(circles_.size());
  const double by_density =
      std::sqrt(w * h / static_cast<double>(std::max<std::size_t>(1, circles_.size())));
  cell_ = std::max({by_density, 2.0 * mean_r, std::max(w, h) / 2048.0});
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);

  auto build = [&](bool by_box, std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& items) {
    start.assign(cells + 1, 0);
    auto range = [&](const Circle& c, int& x0, int& x1, int& y0, int& y1) {
      const double pad = by_box ? c.r + 1e-9 * cell_ : 0.0;
      x0 = cellX(c.x - pad);
      x1 = cellX(c.x + pad);
      y0 = cellY(c.y - pad);
      y1 = cellY(c.y + pad);
    };
    for (const Circle& c : circles_) {
      int x0, x1, y0, y1;
      range(c, x0, x1, y0, y1);
      for (int iy = y0; iy <= y1; ++iy)
        for (int ix = x0; ix <= x1; ++ix) ++start[static_cast<std::size_t>(iy) * nx_ + ix + 1];
    }
    for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    items.resize(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t k = 0; k < circles_.size(); ++k) {
      int x0, x1, y0, y1;
      range(circles_[k], x0, x1, y0, y1);
      for (int iy = y0; iy <= y1; ++iy)
        for (int ix = x0; ix <= x1; ++ix)
          items[fill[static_cast<std::size_t>(iy) * nx_ + ix]++] = k;
    }
  };
  build(false, centre_start_, centre_items_);
  build(true, box_start_, box_items_);

  covered_.resize(circles_.size());
  dead_.assign(circles_.size(), 0);
  range_.assign(circles_.size(), kInf);
  for (std::size_t i = 0; i < circles_.size(); ++i) computeCircle(i);
}

int ShortestPathSolver::cellX(double x) const {
  const double f = std::floor((x - bounds_.min.x) / cell_);
  return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(nx_ - 1)));
}

int ShortestPathSolver::cellY(double y) const {
  const double f = std::floor((y - bounds_.min.y) / cell_);
  return static_cast<int>(std::clamp(f, 0.0, static_cast<double>(ny_ - 1)));
}

template <typename Visit>
void ShortestPathSolver::forCentresNear(Vec2 p, double radius, Visit&& visit) const {
  const int x0 = cellX(p.x - radius);
  const int x1 = cellX(p.x + radius);
  const int y0 = cellY(p.y - radius);
  const int y1 = cellY(p.y + radius);
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t cell = static_cast<std::size_t>(iy) * nx_ + ix;
      for (std::uint32_t k = centre_start_[cell]; k < centre_start_[cell + 1]; ++k) {
        visit(centre_items_[k]);
      }
    }
  }
}

// Covered arcs of circle i and its visibility range (shortest_path.hpp, pruning 2).
void ShortestPathSolver::computeCircle(std::size_t i) {
  const Circle& ci = circles_[i];
  const Vec2 c{ci.x, ci.y};
  const double ri = ci.r;
  std::vector<Arc> cover;  // boundary points of i that are not free
  bool dead = false;
  // Inside other circles: |c + r_i u(a) - c_k| <= r_k  <=>  cos(a - theta) >= cc.
  forCentresNear(c, ri + r_max_, [&](std::uint32_t k) {
    if (k == i || dead) return;
    const Circle& ck = circles_[k];
    const double d = std::hypot(ck.x - c.x, ck.y - c.y);
    if (d >= ri + ck.r) return;
    if (d + ri < ck.r || (d + ri == ck.r && k < i)) {
      dead = true;  // inside circle k entirely (of two equal circles the later one is dead)
      return;
    }
    if (d + ck.r <= ri) return;  // k inside i: touches no boundary point of i
    const double cc = (ri * ri + d * d - ck.r * ck.r) / (2.0 * ri * d);
    const double theta = std::atan2(ck.y - c.y, ck.x - c.x);
    const double half = std::acos(std::clamp(cc, -1.0, 1.0));
    cover.push_back({theta - half, theta + half});
  });
  // Outside the bounds: n . (c + r_i u(a)) > b  <=>  cos(a - psi) > (b - n . c) / r_i.
  for (const Side& s : sidesOf(bounds_)) {
    const double cb = (s.b - common::dot(s.n, c)) / ri;
    if (cb <= -1.0) dead = true;
    if (cb < 1.0) {
      const double half = std::acos(std::max(-1.0, cb));
      cover.push_back({s.psi - half, s.psi + half});
    }
  }
  if (dead || coversCircle(cover)) {
    dead_[i] = 1;
    return;
  }
  range_[i] = kInf;
  // Merge the covered arcs into sorted disjoint intervals in [0, 2 pi).
  std::vector<std::pair<double, double>> parts;
  for (const Arc& a : cover) {
    const double lo = wrap(a.lo);
    const double hi = lo + (a.hi - a.lo);
    if (hi > kTwoPi) {
      parts.emplace_back(lo, kTwoPi);
      parts.emplace_back(0.0, hi - kTwoPi);
    } else {
      parts.emplace_back(lo, hi);
    }
  }
  std::sort(parts.begin(), parts.end());
  for (const auto& [lo, hi] : parts) {
    if (!covered_[i].empty() && lo <= covered_[i].back().hi) {
      covered_[i].back().hi = std::max(covered_[i].back().hi, hi);
    } else {
      covered_[i].push_back({lo, hi});
    }
  }

  if (!prune_) return;
  // Visibility range: add the tangent directions that nearby circles block, ring by ring of
  // centre cells, until both orientations are covered (together with the covered arcs and
  // the directions that leave the bounds within the current range).
  // For circle k at distance d and angle theta, with phi = theta - a, the tangent ray of
  // orientation +1 crosses k's interior iff cos(phi) in ((r_i - r_k)/d, (r_i + r_k)/d) and
  // sin(phi) > 0 (in front); it enters k within distance d. So +1 is blocked for a in
  // (theta - phi2, theta - phi1) and -1 (mirror image) for a in (theta + phi1, theta + phi2).
  std::vector<Arc> plus = cover;
  std::vector<Arc> minus = cover;
  double reach = 0.0;  // the largest distance at which a processed circle blocks
  int next_check = 1;
  const int cx = cellX(c.x);
  const int cy = cellY(c.y);
  const int max_ring = std::max(nx_, ny_);
  for (int ring = 0; ring <= max_ring; ++ring) {
    for (int iy = cy - ring; iy <= cy + ring; ++iy) {
      if (iy < 0 || iy >= ny_) continue;
      const bool edge_row = iy == cy - ring || iy == cy + ring;
      for (int ix = cx - ring; ix <= cx + ring; ix += (edge_row ? 1 : 2 * std::max(ring, 1))) {
        if (ix < 0 || ix >= nx_) continue;
        const std::size_t cell = static_cast<std::size_t>(iy) * nx_ + ix;
        for (std::uint32_t it = centre_start_[cell]; it < centre_start_[cell + 1]; ++it) {
          const std::uint32_t k = centre_items_[it];
          if (k == i) continue;
          const Circle& ck = circles_[k];
          const double d = std::hypot(ck.x - c.x, ck.y - c.y);
          if (d + ck.r <= ri) continue;
          const double theta = std::atan2(ck.y - c.y, ck.x - c.x);
          const double phi1 = std::acos(std::min(1.0, (ri + ck.r) / d));
          const double phi2 = std::acos(std::max(-1.0, (ri - ck.r) / d));
          plus.push_back({theta - phi2, theta - phi1});
          minus.push_back({theta + phi1, theta + phi2});
          reach = std::max(reach, d);
        }
        if (ring == 0) break;
      }
    }
    if (ring < next_check || reach <= 0.0) continue;
    next_check = ring + std::max(1, ring / 3);  // checks cost a sort: test at growing steps
    // Directions leaving the bounds within `reach`: n . t >= h / reach with h = b - n . c +
    // r_i bounding the distance of any boundary point of i to that side.
    std::vector<Arc> plus_all = plus;
    std::vector<Arc> minus_all = minus;
    for (const Side& s : sidesOf(bounds_)) {
      const double h = std::max(0.0, s.b - common::dot(s.n, c) + ri);
      if (h >= reach) continue;
      const double a = std::acos(h / reach);
      const double half_pi = 0.5 * std::numbers::pi;
      plus_all.push_back({s.psi - half_pi - a, s.psi - half_pi + a});
      minus_all.push_back({s.psi + half_pi - a, s.psi + half_pi + a});
    }
    if (coversCircle(plus_all) && coversCircle(minus_all)) {
      range_[i] = reach;
      return;
    }
  }
  range_[i] = kInf;
}

// Visibility range of a free point: every ray from p is blocked within the result.
double ShortestPathSolver::pointRange(Vec2 p) const {
  std::vector<Arc> arcs;
  double reach = 0.0;
  int next_check = 1;
  const int cx = cellX(p.x);
  const int cy = cellY(p.y);
  const int max_ring = std::max(nx_, ny_);
  for (int ring = 0; ring <= max_ring; ++ring) {
    for (int iy = cy - ring; iy <= cy + ring; ++iy) {
      if (iy < 0 || iy >= ny_) continue;
      const bool edge_row = iy == cy - ring || iy == cy + ring;
      for (int ix = cx - ring; ix <= cx + ring; ix += (edge_row ? 1 : 2 * std::max(ring, 1))) {
        if (ix < 0 || ix >= nx_) continue;
        const std::size_t cell = static_cast<std::size_t>(iy) * nx_ + ix;
        for (std::uint32_t it = centre_start_[cell]; it < centre_start_[cell + 1]; ++it) {
          const Circle& ck = circles_[centre_items_[it]];
          const double d = std::hypot(ck.x - p.x, ck.y - p.y);
          if (d <= ck.r) return 0.0;  // not free: no ray at all
          const double theta = std::atan2(ck.y - p.y, ck.x - p.x);
          const double half = std::asin(ck.r / d);
          arcs.push_back({theta - half, theta + half});
          reach = std::max(reach, d);
        }
        if (ring == 0) break;
      }
    }
    if (ring < next_check || reach <= 0.0) continue;
    next_check = ring + std::max(1, ring / 3);
    std::vector<Arc> all = arcs;
    for (const Side& s : sidesOf(bounds_)) {
      const double h = std::max(0.0, s.b - common::dot(s.n, p));
      if (h >= reach) continue;
      const double a = std::acos(h / reach);
      all.push_back({s.psi - a, s.psi + a});
    }
    if (coversCircle(all)) return reach;
  }
  return kInf;
}

bool ShortestPathSolver::angleFree(std::size_t i, double alpha) const {
  const double a = wrap(alpha);
  for (const Interval& iv : covered_[i]) {
    if (a >= iv.lo && a <= iv.hi) return false;
  }
  return true;
}

// Column strips from a towards b, rows in the same direction, one padding row on each side:
// every cell holding a point of the segment is visited, nearest to a first (so a blocked
// segment is usually rejected after a cell or two).
bool ShortestPathSolver::segmentClear(Vec2 a, Vec2 b, std::int64_t skip_a,
                                      std::int64_t skip_b) const {
  const int cx0 = cellX(a.x);
  const int cx1 = cellX(b.x);
  const int step_x = cx1 >= cx0 ? 1 : -1;
  const double dx = b.x - a.x;
  const double ylo_all = std::min(a.y, b.y);
  const double yhi_all = std::max(a.y, b.y);
  for (int ix = cx0;; ix += step_x) {
    double ylo = ylo_all;
    double yhi = yhi_all;
    if (cx0 != cx1 && dx != 0.0) {
      const double sx0 = std::max(std::min(a.x, b.x), bounds_.min.x + ix * cell_);
      const double sx1 = std::min(std::max(a.x, b.x), bounds_.min.x + (ix + 1) * cell_);
      const double y0 = a.y + (b.y - a.y) * ((sx0 - a.x) / dx);
      const double y1 = a.y + (b.y - a.y) * ((sx1 - a.x) / dx);
      ylo = std::max(std::min(y0, y1), ylo_all);
      yhi = std::min(std::max(y0, y1), yhi_all);
    }
    const int iy0 = std::max(0, cellY(ylo) - 1);
    const int iy1 = std::min(ny_ - 1, cellY(yhi) + 1);
    const bool up = b.y >= a.y;
    for (int n = 0; n <= iy1 - iy0; ++n) {
      const int iy = up ? iy0 + n : iy1 - n;
      const std::size_t cell = static_cast<std::size_t>(iy) * nx_ + ix;
      for (std::uint32_t it = box_start_[cell]; it < box_start_[cell + 1]; ++it) {
        const std::uint32_t k = box_items_[it];
        if (k == skip_a || k == skip_b) continue;
        const Circle& ck = circles_[k];
        if (segmentDistSq(a, b, {ck.x, ck.y}) < ck.r * ck.r * (1.0 - kGrazeTolerance)) {
          return false;
        }
      }
    }
    if (ix == cx1) break;
  }
  return true;
}

OptimumResult ShortestPathSolver::solve(Vec2 s, Vec2 g, std::size_t max_pair_checks) const {
  OptimumResult out;
  const double direct = common::distance(s, g);
  if (direct == 0.0 || segmentClear(s, g)) {
    out.kind = OptimumResult::Kind::Path;
    out.length = direct;
    out.kappa = 1.0;
    out.nodes = 2;
    out.edges = 1;
    return out;
  }
  const double range_s = prune_ ? pointRange(s) : kInf;
  const double range_g = prune_ ? pointRange(g) : kInf;
  const std::size_t n = circles_.size();

  for (const double kappa : kKappas) {
    if (!prune_ && kappa > 0.0) continue;
    const double limit = kappa > 0.0 ? kappa * direct : kInf;
    auto inEllipse = [&](Vec2 p) {
      return kappa <= 0.0 || common::distance(p, s) + common::distance(p, g) <= limit;
    };
    std::vector<char> member(n, 0);
    std::size_t members = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (dead_[i]) continue;
      const Circle& c = circles_[i];
      const Vec2 cc{c.x, c.y};
      if (kappa > 0.0 && common::distance(cc, s) + common::distance(cc, g) - 2.0 * c.r > limit) {
        continue;
      }
      member[i] = 1;
      ++members;
    }

    // Nodes: 0 = s, 1 = g, then tangent points; per circle its points (angle, node).
    std::vector<std::vector<std::pair<double, std::uint32_t>>> points(n);
    std::vector<std::uint32_t> eu;
    std::vector<std::uint32_t> ev;
    std::vector<double> ew;
    std::uint32_t next_node = 2;
    auto addPoint = [&](std::size_t circle, double alpha) {
      points[circle].emplace_back(wrap(alpha), next_node);
      return next_node++;
    };
    auto addEdge = [&](std::uint32_t a, std::uint32_t b, double w) {
      eu.push_back(a);
      ev.push_back(b);
      ew.push_back(w);
    };

    // Tangents from the start and the goal.
    auto pointTangents = [&](Vec2 p, double range, std::uint32_t node) {
      auto visit = [&](std::uint32_t j) {
        if (!member[j]) return;
        const Circle& c = circles_[j];
        const Vec2 cc{c.x, c.y};
        const double d = common::distance(cc, p);
        if (d <= c.r || d - c.r > range) return;
        const double base = std::atan2(p.y - c.y, p.x - c.x);
        const double half = std::acos(c.r / d);
        for (const double a : {base - half, base + half}) {
          const Vec2 t = cc + c.r * unit(a);
          if (!inEllipse(t) || !angleFree(j, a) || !segmentClear(p, t, j)) continue;
          addEdge(node, addPoint(j, a), common::distance(p, t));
        }
      };
      if (std::isfinite(range)) {
        forCentresNear(p, range + r_max_, visit);
      } else {
        for (std::uint32_t j = 0; j < n; ++j) visit(j);
      }
    };
    pointTangents(s, range_s, 0);
    pointTangents(g, range_g, 1);

    // Bitangents between circle pairs within each other's visibility range.
    bool capped = false;
    for (std::size_t i = 0; i < n && !capped; ++i) {
      if (!member[i]) continue;
      const Circle& a = circles_[i];
      const Vec2 ca{a.x, a.y};
      auto visit = [&](std::uint32_t j) {
        if (j <= i || !member[j]) return;
        const Circle& b = circles_[j];
        const Vec2 cb{b.x, b.y};
        const double d = common::distance(ca, cb);
        if (d - a.r - b.r > std::min(range_[i], range_[j])) return;
        if (++out.pair_checks > max_pair_checks) {
          capped = true;
          return;
        }
        const double theta = std::atan2(b.y - a.y, b.x - a.x);
        auto tryTangent = [&](double alpha_a, double alpha_b) {
          const Vec2 ta = ca + a.r * unit(alpha_a);
          const Vec2 tb = cb + b.r * unit(alpha_b);
          if (!inEllipse(ta) || !inEllipse(tb)) return;
          if (!angleFree(i, alpha_a) || !angleFree(j, alpha_b)) return;
          if (!segmentClear(ta, tb, static_cast<std::int64_t>(i), j)) return;
          const std::uint32_t na = addPoint(i, alpha_a);
          const std::uint32_t nb = addPoint(j, alpha_b);
          addEdge(na, nb, common::distance(ta, tb));
        };
        // Outer tangents: normals u(alpha) on both circles, d cos(alpha - theta) = r_a - r_b.
        if (d > std::abs(a.r - b.r)) {
          const double h = std::acos(std::clamp((a.r - b.r) / d, -1.0, 1.0));
          tryTangent(theta + h, theta + h);
          tryTangent(theta - h, theta - h);
        }
        // Inner tangents: opposite normals, d cos(alpha - theta) = r_a + r_b.
        if (d > a.r + b.r) {
          const double h = std::acos(std::clamp((a.r + b.r) / d, -1.0, 1.0));
          tryTangent(theta + h, theta + h + std::numbers::pi);
          tryTangent(theta - h, theta - h + std::numbers::pi);
        }
      };
      if (std::isfinite(range_[i])) {
        forCentresNear(ca, range_[i] + a.r + r_max_, visit);
      } else {
        for (std::uint32_t j = 0; j < n && !capped; ++j) visit(j);
      }
    }
    if (capped) {
      out.kind = OptimumResult::Kind::Unknown;
      return out;
    }

    // Free arcs between neighbouring tangent points of each circle.
    for (std::size_t i = 0; i < n; ++i) {
      auto& pts = points[i];
      if (pts.size() < 2) continue;
      std::sort(pts.begin(), pts.end());
      const auto& cov = covered_[i];
      // The arc between two points is free iff no covered interval starts between them
      // (points never lie inside one): compare the number of intervals starting at or
      // before each point.
      auto startsBefore = [&](double alpha) {
        std::size_t k = 0;
        while (k < cov.size() && cov[k].lo <= alpha) ++k;
        return k;
      };
      const double r = circles_[i].r;
      for (std::size_t k = 1; k < pts.size(); ++k) {
        if (startsBefore(pts[k - 1].first) == startsBefore(pts[k].first)) {
          addEdge(pts[k - 1].second, pts[k].second, r * (pts[k].first - pts[k - 1].first));
        }
      }
      // The arc from the last point through angle 0 to the first.
      if (startsBefore(pts.back().first) == cov.size() && startsBefore(pts.front().first) == 0) {
        addEdge(pts.back().second, pts.front().second,
                r * (pts.front().first + kTwoPi - pts.back().first));
      }
    }

    // Dijkstra from s (node 0) to g (node 1) on the undirected graph.
    const std::size_t nodes = next_node;
    std::vector<std::uint32_t> start(nodes + 1, 0);
    for (std::size_t e = 0; e < eu.size(); ++e) {
      ++start[eu[e] + 1];
      ++start[ev[e] + 1];
    }
    for (std::size_t k = 1; k <= nodes; ++k) start[k] += start[k - 1];
    std::vector<std::pair<std::uint32_t, double>> adj(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t e = 0; e < eu.size(); ++e) {
      adj[fill[eu[e]]++] = {ev[e], ew[e]};
      adj[fill[ev[e]]++] = {eu[e], ew[e]};
    }
    std::vector<double> dist(nodes, kInf);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[0] = 0.0;
    open.push({0.0, 0});
    while (!open.empty()) {
      const auto [du, u] = open.top();
      open.pop();
      if (du > dist[u]) continue;
      if (u == 1) break;
      for (std::uint32_t k = start[u]; k < start[u + 1]; ++k) {
        const auto [v, w] = adj[k];
        if (du + w < dist[v]) {
          dist[v] = du + w;
          open.push({dist[v], v});
        }
      }
    }
    out.circles = members;
    out.nodes = nodes;
    out.edges = eu.size();
    if (std::isfinite(dist[1]) && dist[1] <= limit) {
      out.kind = OptimumResult::Kind::Path;
      out.length = dist[1];
      out.kappa = kappa;
      return out;
    }
    if (kappa <= 0.0) {
      out.kind = OptimumResult::Kind::NoPath;
      return out;
    }
  }
  return out;
}

}  // namespace hppm::bench
