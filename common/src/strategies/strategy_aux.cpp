#include "strategies/strategy_aux.hpp"

#include <algorithm>
#include <cmath>

namespace hppm::common::detail {

namespace {

constexpr int kNewtonMaxIterations = 40;

/// FS (eq. 17) and its gradient on the smooth branch at p: the sum over the circles that
/// contain p. Outside every circle FS = 0 with zero gradient (the kink is on the boundary).
struct FsSample {
  double fs = 0.0, gx = 0.0, gy = 0.0;
  std::int32_t first = -1;  ///< lowest containing circle
};

/// FS of eq. 17 on the circles grown by the factor (1 + grow): its zero set keeps a
/// clearance of grow * r_i from every circle. `reach` bounds grow * max r (lookup box).
FsSample freeSpaceFunction(const CircleIndex& index, Vec2 p, double grow, double reach) {
  // A point on a bucket edge is looked up in both buckets: collect, then count each once.
  std::vector<std::uint32_t> ids;
  index.forEachInBox(Bounds{{p.x - reach, p.y - reach}, {p.x + reach, p.y + reach}},
                     [&](std::uint32_t k) { ids.push_back(k); });
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  FsSample s;
  const double cl = index.clearance();
  for (const std::uint32_t k : ids) {
    const Circle& c = index.space().circles[k];
    const double r = c.r * (1.0 + grow) + cl;
    const double dx = p.x - c.x, dy = p.y - c.y;
    const double ci = dx * dx + dy * dy - r * r;  // eq. 9 (grown radius)
    if (!(ci < 0.0)) continue;
    s.fs += -2.0 * ci;  // |C| - C = -2C inside (eq. 17)
    s.gx += -4.0 * dx;  // d/dx (-2C)
    s.gy += -4.0 * dy;
    if (s.first < 0) s.first = static_cast<std::int32_t>(k);
  }
  return s;
}

}  // namespace

std::vector<AuxPoint> auxPointsNewton(const CircleIndex& index, Vec2 a, Vec2 b, int count,
                                      double min_gap, double grow) {
  std::vector<AuxPoint> out;
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  if (!(len2 > 0.0) || count <= 0) return out;
  const double len = std::sqrt(len2);
  const Vec2 dir = (1.0 / len) * d;
  double max_r = 0.0;
  for (const Circle& c : index.space().circles) max_r = std::max(max_r, c.r);
  for (int k = 1; k <= count; ++k) {
    const double t0 = static_cast<double>(k) / (count + 1);
    AuxPoint ap;
    ap.seed = a + t0 * d;
    bool ok = false;
    Vec2 p = ap.seed;
    // First with the clearance margin (an HPPM leg must not start on an obstacle's rim,
    // where W of eq. 8 is unbounded); without it when the grown circles close the line.
    for (const double g : {grow, 0.0}) {
      const double reach = g * max_r;
      auto freeHere = [&](Vec2 q) {
        return index.pointFree(q) && freeSpaceFunction(index, q, g, reach).fs == 0.0;
      };
      p = ap.seed;
      ok = freeHere(p);
      for (int it = 0; !ok && it < kNewtonMaxIterations; ++it) {
        const FsSample s = freeSpaceFunction(index, p, g, reach);
        // F = (FS, DT); DT(p) = d.y (x - a.x) - d.x (y - a.y), grad DT = (d.y, -d.x).
        const double dt = d.y * (p.x - a.x) - d.x * (p.y - a.y);
        double step_x, step_y;
        const double det = s.gx * (-d.x) - s.gy * d.y;
        const double jscale = std::hypot(s.gx, s.gy) * len;
        if (s.fs > 0.0 && std::abs(det) > 1e-9 * jscale) {
          // Solve [gx gy; d.y -d.x] [sx sy]^T = -[FS; DT] (Newton-Raphson on eqs. 17-18).
          step_x = (-s.fs * (-d.x) - (-dt) * s.gy) / det;
          step_y = (s.gx * (-dt) - d.y * (-s.fs)) / det;
        } else {
          // Singular: grad FS is normal to DT (iterate at a centre's foot on the line), or
          // the iterate sits exactly on a rim (FS = 0 but not free). Push along DT toward
          // the goal by the containing circle's radius, back onto the line.
          const double push = s.first >= 0 ? index.space().circles[s.first].r : 1e-3 * len;
          const Vec2 onto = p - (dt / len2) * Vec2{d.y, -d.x};
          step_x = onto.x + push * dir.x - p.x;
          step_y = onto.y + push * dir.y - p.y;
        }
        p = {p.x + step_x, p.y + step_y};
        ap.iterations = it + 1;
        ok = freeHere(p);
        if (!ok && s.fs > 0.0) {
          // Newton lands on the kink (the rim) only by rounding: nudge 1e-9 |AB| further.
          const Vec2 q = p + (1e-9 * len / std::max(std::hypot(step_x, step_y), 1e-300)) *
                                 Vec2{step_x, step_y};
          if (freeHere(q)) {
            p = q;
            ok = true;
          }
        }
      }
      const double t = dot(p - a, d) / len2;
      if (ok && t > min_gap && t < 1.0 - min_gap) break;
      ok = false;
    }
    if (!ok) continue;
    ap.p = p;
    ap.t = dot(p - a, d) / len2;
    out.push_back(ap);
  }
  std::sort(out.begin(), out.end(), [](const AuxPoint& x, const AuxPoint& y) { return x.t < y.t; });
  std::vector<AuxPoint> kept;
  for (const AuxPoint& ap : out) {
    if (!kept.empty() && ap.t - kept.back().t < min_gap) continue;
    kept.push_back(ap);
  }
  return kept;
}

Bounds legRegion(Vec2 a, Vec2 b, double margin, const Bounds& clip) {
  Bounds r{{std::min(a.x, b.x) - margin, std::min(a.y, b.y) - margin},
           {std::max(a.x, b.x) + margin, std::max(a.y, b.y) + margin}};
  r.min.x = std::max(r.min.x, clip.min.x);
  r.min.y = std::max(r.min.y, clip.min.y);
  r.max.x = std::min(r.max.x, clip.max.x);
  r.max.y = std::min(r.max.y, clip.max.y);
  return r;
}

std::vector<std::uint32_t> circlesInRegion(const CircleIndex& index, const Bounds& roi) {
  std::vector<std::uint32_t> ids;
  index.forEachInBox(roi, [&](std::uint32_t k) {
    const Circle& c = index.space().circles[k];
    const double qx = std::clamp(c.x, roi.min.x, roi.max.x);
    const double qy = std::clamp(c.y, roi.min.y, roi.max.y);
    const double dx = c.x - qx, dy = c.y - qy;
    if (dx * dx + dy * dy <= c.r * c.r) ids.push_back(k);
  });
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace hppm::common::detail
