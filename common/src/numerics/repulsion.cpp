// Repulsion rule for the obstacle field (paper eqs. 8 and 15).
//
// Sign. The traced curve is the zero set of G = l + W - Q with l linear (tracker.hpp). Near
// an obstacle with p_i > 0, W -> +inf, so {G > 0} contains a "bubble" around it. When the
// bubble lies on the side where l > 0 it merges with that half-plane and the curve passes
// the obstacle on the side toward the line AB (the short detour); on the other side it
// would be an isolated closed curve (the paper's EHC) and the curve would wander. Hence
// sign(p_i) = sign(l0(centre_i)), l0 the obstacle-free linear part (zero on AB). An obstacle
// whose centre lies on AB (|distance| <= kOnLineTieFraction * r_i) gets +, deterministically:
// either side is a valid detour.
//
// Clusters. Where a + and a - prohibited area touch, G takes every value at the contact
// point: the zero set runs into that point and ends there (a cusp the tracker crawls into
// with ever smaller steps). So circles that overlap or nearly touch (gap below
// kClusterGapFraction of the radii sum) form a cluster that gets ONE sign: that of the
// midpoint of the cluster's extent across the line AB (for a single circle: its centre),
// i.e. the curve goes round the cluster on its shorter side. A cluster that reaches outside
// the confining rectangle touches a wall, and takes that wall's sign for the same reason.
//
// Magnitude. |p_i| = kObstacleRepulsionGain * s * r_i^3 with s = |grad l0|. For a curve
// meeting an obstacle head-on the level set p / (2C) = s d keeps a clearance proportional
// to r_i, independent of the leg's direction and length; the far-field influence of many
// small obstacles (r^3 / d^2) stays small, so the curve hugs the line AB except where it
// must go round. Walls: |p_j| = kWallRepulsionGain * s: strong only within a few hundredths
// of the wall face (eq. 15 term ~ p beta / (4 eta delta)), negligible in the interior.
//
// Endpoint cap. Eliminating lambda, G = l0 + (W - Q) + (Q - W(A)) (1 - lambda): a mismatch
// between W(A) and Q = W(B) is spread linearly along the leg and tilts the whole curve off
// AB by about |Q - W(A)| / s. A start or goal very close to an obstacle or to a wall makes
// that term's value there huge (it grows like 1/C) and sends the curve across the map.
// So each term's magnitude is capped such that its own contribution to the mismatch,
// |p| |1/(2 C(A)) - 1/(2 C(B))|, is at most kEndpointImbalance * s * |AB|. Terms that see
// A and B alike (a wall along which both lie) are not affected. Overrides are used as given.
#include "numerics/repulsion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "hppm/common/tuning.hpp"

namespace hppm::common::detail {
namespace {

struct Slopes {
  double m1, m2;
};

Slopes slopes(Vec2 a, Vec2 b) noexcept {
  const double dx = b.x - a.x, dy = b.y - a.y;
  return dx * dy >= 0.0 ? Slopes{-4.0, -1.0} : Slopes{4.0, 1.0};
}

std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// Caps |p| so that |p| |1/(2 ca) - 1/(2 cb)| <= kEndpointImbalance * scale (ca, cb > 0: the
// term's C or R at A and B).
double capForEndpoints(double mag, double ca, double cb, double scale) noexcept {
  if (!(ca > 0.0) || !(cb > 0.0)) return mag;
  const double diff = std::abs(0.5 / ca - 0.5 / cb);
  const double limit = tuning::kEndpointImbalance * scale;
  return diff * mag > limit ? limit / diff : mag;
}

// R of eq. 16 for wall w at q, as ObstacleField::evaluate reports it (min_c) for a field of
// that wall alone with p = 1: the same arithmetic in the same order (field.cpp), so the same
// value bit for bit, without building a field (and its allocations) for two evaluations.
double wallMinC(const SuperellipseWall& w, Vec2 q) noexcept {
  const double inv_alpha = 1.0 / w.alpha, inv_beta = 1.0 / w.beta;
  const int eta = std::max(1, w.eta);
  auto evenPower = [eta](double u, double& value, double& derivative) {
    const double u2 = u * u;
    double pw = 1.0;  // u2^(eta - 1)
    for (int k = 1; k < eta; ++k) pw *= u2;
    value = pw * u2;
    derivative = 2.0 * eta * pw * u;
  };
  double pu, du, pv, dv;
  evenPower((q.x - w.centre.x) * inv_alpha, pu, du);
  evenPower((q.y - w.centre.y) * inv_beta, pv, dv);
  const double r = pu + pv - 1.0;  // eq. 16
  const double inv = 1.0 / r;
  const double t = 0.5 * inv;  // eq. 15 with p = 1
  const double fw = 0.0 + t;
  const double fx = 0.0 - t * inv * du * inv_alpha;
  const double fy = 0.0 - t * inv * dv * inv_beta;
  constexpr double kNone = std::numeric_limits<double>::max();  // no circle: min C untouched
  double min_c = (r < kNone || r != r) ? r : kNone;
  if (!std::isfinite(fw) || !std::isfinite(fx) || !std::isfinite(fy)) min_c = std::min(min_c, 0.0);
  return min_c;
}

}  // namespace

std::vector<std::uint32_t> clusterCircles(std::span<const Circle> circles) {
  const std::size_t n = circles.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  if (n == 0) return parent;
  // Each component's root is its lowest index (a union keeps the lower root), so the labels
  // depend only on which pairs touch, not on the order they are found in: a leg's few circles
  // are simply paired all with all (no hash grid to allocate); larger sets use the grid.
  constexpr std::size_t kAllPairsMax = 64;
  if (n <= kAllPairsMax) {
    for (std::size_t k = 0; k < n; ++k) {
      const Circle& a = circles[k];
      for (std::size_t m = k + 1; m < n; ++m) {
        const Circle& b = circles[m];
        const double reach_ab = (a.r + b.r) * (1.0 + tuning::kClusterGapFraction);
        const double dx = a.x - b.x, dy = a.y - b.y;
        if (dx * dx + dy * dy < reach_ab * reach_ab) {
          const std::uint32_t ra = findRoot(parent, static_cast<std::uint32_t>(k));
          const std::uint32_t rb = findRoot(parent, static_cast<std::uint32_t>(m));
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
      }
    }
    for (std::size_t k = 0; k < n; ++k) parent[k] = findRoot(parent, static_cast<std::uint32_t>(k));
    return parent;
  }
  double max_r = 0.0;
  for (const Circle& c : circles) max_r = std::max(max_r, c.r);
  const double reach = 2.0 * max_r * (1.0 + tuning::kClusterGapFraction);
  const double inv = 1.0 / reach;
  // Hash grid with cells of size `reach`: touching circles are in neighbouring cells.
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  cells.reserve(n);
  auto key = [](std::int64_t i, std::int64_t j) { return i * 4'000'037 + j; };
  std::vector<std::int64_t> ci(n), cj(n);
  for (std::size_t k = 0; k < n; ++k) {
    ci[k] = static_cast<std::int64_t>(std::floor(circles[k].x * inv));
    cj[k] = static_cast<std::int64_t>(std::floor(circles[k].y * inv));
    cells[key(ci[k], cj[k])].push_back(static_cast<std::uint32_t>(k));
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Circle& a = circles[k];
    for (std::int64_t di = -1; di <= 1; ++di) {
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        const auto it = cells.find(key(ci[k] + di, cj[k] + dj));
        if (it == cells.end()) continue;
        for (const std::uint32_t m : it->second) {
          if (m <= k) continue;
          const Circle& b = circles[m];
          const double reach_ab = (a.r + b.r) * (1.0 + tuning::kClusterGapFraction);
          const double dx = a.x - b.x, dy = a.y - b.y;
          if (dx * dx + dy * dy < reach_ab * reach_ab) {
            const std::uint32_t ra = findRoot(parent, static_cast<std::uint32_t>(k));
            const std::uint32_t rb = findRoot(parent, m);
            if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);  // deterministic
          }
        }
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) parent[k] = findRoot(parent, static_cast<std::uint32_t>(k));
  return parent;
}

double linearScale(Vec2 a, Vec2 b) noexcept {
  const Slopes m = slopes(a, b);
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double f1a = dy - m.m1 * dx;  // L1(A)
  return std::abs(m.m2 - m.m1) * std::hypot(dx, dy) / std::abs(f1a);
}

double signedSide(Vec2 a, Vec2 b, Vec2 c) noexcept {
  const Slopes m = slopes(a, b);
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double f1a = dy - m.m1 * dx;
  // grad l0 = (m2 - m1) / f1(A) * (dy, -dx)  (derived from l0 = L2 - k0 L1).
  const double sign = ((m.m2 - m.m1) / f1a) > 0.0 ? 1.0 : -1.0;
  const double len = std::hypot(dx, dy);
  return sign * ((c.x - a.x) * dy - (c.y - a.y) * dx) / len;
}

std::vector<double> obstacleRepulsions(std::span<const Circle> circles, Vec2 a, Vec2 b,
                                       const RepulsionOverrides& overrides, const Bounds* confine) {
  const double s = linearScale(a, b);
  const double len = distance(a, b);
  const std::size_t n = circles.size();
  const std::vector<std::uint32_t> cluster = clusterCircles(circles);
  // Per cluster: extent across AB (signed distances), and the wall sign if it touches one.
  std::vector<double> lo(n, std::numeric_limits<double>::infinity());
  std::vector<double> hi(n, -std::numeric_limits<double>::infinity());
  std::vector<double> wall_sign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Circle& c = circles[i];
    const double side = signedSide(a, b, {c.x, c.y});
    const std::uint32_t k = cluster[i];
    lo[k] = std::min(lo[k], side - c.r);
    hi[k] = std::max(hi[k], side + c.r);
    if (confine != nullptr && wall_sign[k] == 0.0) {
      // A circle reaching outside the rectangle touches the wall piece there (legWalls()),
      // whose sign is the side of the line AB at that point of the boundary.
      const Vec2 touch[4] = {{c.x, confine->min.y},
                             {confine->max.x, c.y},
                             {c.x, confine->max.y},
                             {confine->min.x, c.y}};
      const bool touches[4] = {c.y - c.r <= confine->min.y, c.x + c.r >= confine->max.x,
                               c.y + c.r >= confine->max.y, c.x - c.r <= confine->min.x};
      for (int j = 0; j < 4; ++j) {
        if (touches[j]) {
          wall_sign[k] = signedSide(a, b, touch[j]) < 0.0 ? -1.0 : 1.0;
          break;
        }
      }
    }
  }
  std::vector<double> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Circle& c = circles[i];
    const std::uint32_t k = cluster[i];
    double sign;
    if (wall_sign[k] != 0.0) {
      sign = wall_sign[k];
    } else {
      const double mid = 0.5 * (lo[k] + hi[k]);
      sign = mid < -tuning::kOnLineTieFraction * c.r ? -1.0 : 1.0;
    }
    double mag = overrides.obstacle;
    if (!(mag > 0.0)) {
      mag = tuning::kObstacleRepulsionGain * s * c.r * c.r * c.r;
      const double r2 = c.r * c.r;
      const double ca = (a.x - c.x) * (a.x - c.x) + (a.y - c.y) * (a.y - c.y) - r2;
      const double cb = (b.x - c.x) * (b.x - c.x) + (b.y - c.y) * (b.y - c.y) - r2;
      mag = capForEndpoints(mag, ca, cb, s * len);
    }
    p[i] = sign * mag;
  }
  return p;
}

std::vector<SuperellipseWall> legWalls(const Bounds& rect, Vec2 a, Vec2 b,
                                       const RepulsionOverrides& overrides) {
  const double s = linearScale(a, b);
  const double len = distance(a, b);
  const double size = std::max(rect.width(), rect.height());
  const double gap = tuning::kWallGap * size;
  const double t = tuning::kWallHalfThickness * size;
  const double over = tuning::kWallCornerOverlap * size;
  const double e = tuning::kWallSplitOverlap * size;
  const double dx = b.x - a.x, dy = b.y - a.y;
  std::vector<SuperellipseWall> walls;
  walls.reserve(6);
  // One side: the face runs along `axis` (0: x, 1: y) at `level`, from lo to hi; `outward`
  // is +1 / -1 for the side of the rectangle the wall lies on.
  auto side = [&](int axis, double level, double lo, double hi, double outward) {
    // Where the infinite line AB crosses this side's supporting line, if it does.
    double cut = std::numeric_limits<double>::quiet_NaN();
    const double da = axis == 0 ? dy : dx;  // motion across the side
    if (da != 0.0) {
      const double u = (level - (axis == 0 ? a.y : a.x)) / da;
      cut = axis == 0 ? a.x + u * dx : a.y + u * dy;
    }
    std::vector<std::pair<double, double>> pieces;
    if (cut > lo + e && cut < hi - e) {
      pieces = {{lo, cut + e}, {cut - e, hi}};
    } else {
      pieces = {{lo, hi}};
    }
    for (auto [p0, p1] : pieces) {
      const double mid = 0.5 * (p0 + p1);
      const double half = 0.5 * (p1 - p0);
      // The face midpoint of a piece lies on one side of AB (pieces end at the crossing).
      const double face_mid = 0.5 * (std::max(p0, axis == 0 ? rect.min.x : rect.min.y) +
                                     std::min(p1, axis == 0 ? rect.max.x : rect.max.y));
      const Vec2 probe = axis == 0 ? Vec2{face_mid, level} : Vec2{level, face_mid};
      SuperellipseWall w;
      w.eta = tuning::kWallEta;
      if (axis == 0) {
        w.centre = {mid, level + outward * (gap + t)};
        w.alpha = half;
        w.beta = t;
      } else {
        w.centre = {level + outward * (gap + t), mid};
        w.alpha = t;
        w.beta = half;
      }
      double mag = overrides.wall;
      if (!(mag > 0.0)) {
        mag = capForEndpoints(tuning::kWallRepulsionGain * s, wallMinC(w, a), wallMinC(w, b),
                              s * len);
      }
      w.p = (signedSide(a, b, probe) < 0.0 ? -1.0 : 1.0) * mag;
      walls.push_back(w);
    }
  };
  side(0, rect.min.y, rect.min.x - over, rect.max.x + over, -1.0);  // bottom
  side(1, rect.max.x, rect.min.y - over, rect.max.y + over, +1.0);  // right
  side(0, rect.max.y, rect.min.x - over, rect.max.x + over, +1.0);  // top
  side(1, rect.min.x, rect.min.y - over, rect.max.y + over, -1.0);  // left
  return walls;
}

ObstacleField makeLegField(std::span<const Circle> circles, const Bounds* confine, Vec2 a, Vec2 b,
                           const RepulsionOverrides& overrides, double repulsion_scale,
                           std::shared_ptr<const CircleGrid> circle_grid) {
  std::vector<double> p = obstacleRepulsions(circles, a, b, overrides, confine);
  if (repulsion_scale != 1.0) {
    for (double& v : p) v *= repulsion_scale;
  }
  if (confine == nullptr) return ObstacleField(circles, p, {}, std::move(circle_grid));
  const std::vector<SuperellipseWall> walls = legWalls(*confine, a, b, overrides);
  return ObstacleField(circles, p, walls, std::move(circle_grid));
}

}  // namespace hppm::common::detail
