// Newton homotopy of one leg (eqs. 2-6), see homotopy.hpp.
#include "numerics/homotopy.hpp"

namespace hppm::common::detail {

Homotopy Homotopy::make(const ObstacleField& field, Vec2 start, Vec2 goal) {
  Homotopy h;
  h.start = start;
  h.goal = goal;
  const double dx = goal.x - start.x;
  const double dy = goal.y - start.y;
  // Quadrant rule: with (-4, -1) for dx*dy >= 0 and (4, 1) otherwise,
  // f1(A) = dy - m1 dx has |f1(A)| = |dy| + 4|dx| > 0 whenever A != B.
  if (dx * dy >= 0.0) {
    h.m1 = -4.0;
    h.m2 = -1.0;
  } else {
    h.m1 = 4.0;
    h.m2 = 1.0;
  }
  h.q = field.evaluate(goal).w;  // Q = W(a, b) (eq. 4)
  h.f1_start = h.l1(start.x, start.y);
  h.f2_start = h.f2(start.x, start.y, field.evaluate(start));
  h.leg_length = std::hypot(dx, dy);
  h.dh1_dmu = h.f1_start / h.leg_length;
  h.dh2_dmu = h.f2_start / h.leg_length;
  h.grad_h1_xy = std::hypot(h.m1, 1.0);
  return h;
}

}  // namespace hppm::common::detail
