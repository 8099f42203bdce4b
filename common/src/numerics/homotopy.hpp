#pragma once
// Newton homotopy of one leg (paper eqs. 2-6) in the tracker's frame (private to
// hppm::common). The tracker (tracker.cpp) and the tests use exactly these functions.
//
// Symbols: A = (x0, y0) start, B = (a, b) goal, lambda the homotopy parameter, L = |AB|.
//   f1 = L1 = -y + m1 (x - a) + b                                    (eqs. 3, 5)
//   f2 = L2 + W - Q,  L2 = -y + m2 (x - a) + b,  Q = W(a, b)          (eq. 4)
//   H_i(x, y, lambda) = f_i(x, y) - (1 - lambda) f_i(x0, y0)         (eqs. 2, 6)
//   (m1, m2) = (-4, -1) when dx*dy >= 0 (dx = a - x0, dy = b - y0), else (4, 1), so that
//   |f1(A)| = |dy| + 4|dx| > 0 for A != B.
// The tracker's coordinates are z = (x, y, mu) with mu = lambda L (tracker.hpp explains
// why). Eq. 6 there reads
//   H1(z) = L1(x, y) - f1(A) + (f1(A) / L) mu
//   H2(z) = L2(x, y) + W(x, y) - Q - f2(A) + (f2(A) / L) mu
//   grad H1 = (m1, -1, f1(A) / L),  grad H2 = (m2 + W_x, -1 + W_y, f2(A) / L)
// and the curve's tangent is grad H1 x grad H2.

#include <array>
#include <cmath>

#include "hppm/common/field.hpp"
#include "hppm/common/geometry.hpp"
#include "hppm/common/tuning.hpp"

namespace hppm::common::detail {

/// A point of the tracker's space (x, y, mu).
using V3 = std::array<double, 3>;

inline V3 cross3(const V3& a, const V3& b) noexcept {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot3(const V3& a, const V3& b) noexcept {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm3(const V3& a) noexcept {
  return std::sqrt(dot3(a, a));
}

/// The homotopy of one leg A -> B on one field.
struct Homotopy {
  Vec2 start;               ///< A
  Vec2 goal;                ///< B
  double m1 = -4.0;         ///< slope of L1
  double m2 = -1.0;         ///< slope of L2
  double q = 0.0;           ///< Q = W(B)
  double f1_start = 0.0;    ///< f1(A)
  double f2_start = 0.0;    ///< f2(A)
  double leg_length = 0.0;  ///< L = |AB|
  double dh1_dmu = 0.0;     ///< f1(A) / L
  double dh2_dmu = 0.0;     ///< f2(A) / L
  double grad_h1_xy = 1.0;  ///< |(m1, -1)|: turns H1's residual into a distance (eq. 14)

  /// Builds the homotopy: slopes from the quadrant of B - A, Q = W(B), f_i(A).
  /// Precondition: A != B and neither lies in a prohibited area of `field`.
  static Homotopy make(const ObstacleField& field, Vec2 start, Vec2 goal);

  double l1(double x, double y) const noexcept { return -y + m1 * (x - goal.x) + goal.y; }
  double l2(double x, double y) const noexcept { return -y + m2 * (x - goal.x) + goal.y; }
  /// f2 (eq. 4) from a field sample taken at (x, y).
  double f2(double x, double y, const FieldSample& s) const noexcept { return l2(x, y) + s.w - q; }

  /// H1 at z (eq. 6).
  double h1(const V3& z) const noexcept { return l1(z[0], z[1]) - f1_start + dh1_dmu * z[2]; }
  /// H2 at z (eq. 6) from a field sample taken at (z[0], z[1]).
  double h2(const V3& z, const FieldSample& s) const noexcept {
    return l2(z[0], z[1]) + s.w - q - f2_start + dh2_dmu * z[2];
  }
  V3 gradH1() const noexcept { return {m1, -1.0, dh1_dmu}; }
  V3 gradH2(const FieldSample& s) const noexcept { return {m2 + s.wx, -1.0 + s.wy, dh2_dmu}; }

  /// The unit tangent grad H1 x grad H2 / |...| at a point with field sample `s`, in `t`.
  /// @return false when the gradients are (nearly) parallel: |grad H1 x grad H2| <=
  /// tuning::kSingularJacobianRcond |grad H1| |grad H2| (a singular point of the curve).
  bool unitTangent(const FieldSample& s, V3& t) const noexcept {
    const V3 g1 = gradH1();
    const V3 g2 = gradH2(s);
    t = cross3(g1, g2);
    const double n = norm3(t);
    if (!(n > tuning::kSingularJacobianRcond * norm3(g1) * norm3(g2))) return false;
    t = {t[0] / n, t[1] / n, t[2] / n};
    return true;
  }
};

}  // namespace hppm::common::detail
