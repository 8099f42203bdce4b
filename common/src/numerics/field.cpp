// Obstacle field W (paper eqs. 8-9) with superellipse walls (eqs. 15-16).
//
// Symbols: C_i = (x - x_i)^2 + (y - y_i)^2 - rc_i^2 (eq. 9); outside circle i its term of W is
// p_i / (2 C_i) (eq. 8, |C| + C = 2C), with dW/dx = -p_i (x - x_i) / C_i^2. Walls: R_j of
// eq. 16, term p_j / (2 R_j) (eq. 15), dW/dx = -p_j (dR_j/dx) / (2 R_j^2).
#include "hppm/common/field.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "hppm/common/tuning.hpp"
#include "numerics/spatial_grid.hpp"

// The hot loop is compiled twice (AVX2 and baseline) and picked at load time, so the build
// stays portable (no -march=native). The clones compute bit-identical results: the loop
// has a fixed accumulation order, and FMA contraction is off in ISO C++ mode.
// Not under ThreadSanitizer: the clones' ifunc resolver runs during relocation, before the
// TSan runtime is initialised, and crashes every instrumented binary at start-up.
#if defined(__SANITIZE_THREAD__)
#define HPPM_FIELD_NO_CLONES_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define HPPM_FIELD_NO_CLONES_TSAN 1
#endif
#endif
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__) && \
    !defined(HPPM_NO_TARGET_CLONES) && !defined(HPPM_FIELD_NO_CLONES_TSAN)
#define HPPM_FIELD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HPPM_FIELD_CLONES
#endif

namespace hppm::common {
namespace {

constexpr std::size_t kLanes = tuning::kFieldLanes;
// Inert padding entry: far away (C ~ 2e200, still finite), zero repulsion.
constexpr double kFarAway = 1e100;

struct Sums {
  double w, wx, wy, min_c;
};

// Sum over circles, branch-free, with kLanes independent accumulators (fixed order, so the
// result does not depend on the vector width). Returns sum p/C (W is half of it), the
// gradient sums and min C. n is a multiple of kLanes.
#if defined(__GNUC__)
// GCC/Clang vector extensions: guaranteed SIMD (auto-vectorisation of the reductions is not:
// GCC 12 emitted scalar divsd here). 4 doubles per vector = one AVX2 register, two SSE2
// registers in the baseline clone; two vectors = kLanes = 8 accumulators per quantity.
typedef double V4 __attribute__((vector_size(32)));
static_assert(kLanes == 8, "the SIMD loop keeps two 4-wide accumulators");

// V4 never crosses a translation unit, so GCC's note that passing it changes with -mavx is
// irrelevant here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
inline V4 load4(const double* p) noexcept {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

HPPM_FIELD_CLONES
Sums sumCircles(const double* __restrict cx, const double* __restrict cy,
                const double* __restrict r2, const double* __restrict p, std::size_t n, double x,
                double y) noexcept {
  const V4 vx = {x, x, x, x};
  const V4 vy = {y, y, y, y};
  const V4 one = {1.0, 1.0, 1.0, 1.0};
  constexpr double kBig = std::numeric_limits<double>::max();
  V4 w0 = {}, w1 = {}, gx0 = {}, gx1 = {}, gy0 = {}, gy1 = {};
  V4 m0 = {kBig, kBig, kBig, kBig}, m1 = m0;
  for (std::size_t i = 0; i < n; i += kLanes) {
    const V4 dx0 = vx - load4(cx + i), dx1 = vx - load4(cx + i + 4);
    const V4 dy0 = vy - load4(cy + i), dy1 = vy - load4(cy + i + 4);
    const V4 c0 = dx0 * dx0 + dy0 * dy0 - load4(r2 + i);  // eq. 9
    const V4 c1 = dx1 * dx1 + dy1 * dy1 - load4(r2 + i + 4);
    const V4 inv0 = one / c0, inv1 = one / c1;
    const V4 t0 = load4(p + i) * inv0, t1 = load4(p + i + 4) * inv1;  // p / C = 2 * eq. 8 term
    const V4 g0 = t0 * inv0, g1 = t1 * inv1;                          // p / C^2
    w0 += t0;
    w1 += t1;
    gx0 -= g0 * dx0;
    gx1 -= g1 * dx1;
    gy0 -= g0 * dy0;
    gy1 -= g1 * dy1;
    m0 = c0 < m0 ? c0 : m0;
    m1 = c1 < m1 ? c1 : m1;
  }
  Sums s{0.0, 0.0, 0.0, kBig};
  for (int l = 0; l < 4; ++l) {
    s.w += w0[l];
    s.wx += gx0[l];
    s.wy += gy0[l];
    s.min_c = (m0[l] < s.min_c || m0[l] != m0[l]) ? m0[l] : s.min_c;
  }
  for (int l = 0; l < 4; ++l) {
    s.w += w1[l];
    s.wx += gx1[l];
    s.wy += gy1[l];
    // NaN-propagating min: a NaN C (never from finite inputs) makes the point blocked.
    s.min_c = (m1[l] < s.min_c || m1[l] != m1[l]) ? m1[l] : s.min_c;
  }
  return s;
}
// The wall terms of eq. 15-16 for walls [0, n) (n a multiple of 4), four at a time, all with
// exponent eta: per wall the very operations of the scalar loop in evaluate() (the same
// order, so the same doubles in every lane). Out: R (eq. 16), p / (2R) and its x / y
// derivative terms, per wall.
HPPM_FIELD_CLONES
void wallTerms(const double* __restrict wcx, const double* __restrict wcy,
               const double* __restrict wia, const double* __restrict wib,
               const double* __restrict whp, std::size_t n, int eta, double x, double y,
               double* __restrict r_out, double* __restrict t_out, double* __restrict gx_out,
               double* __restrict gy_out) noexcept {
  const V4 vx = {x, x, x, x};
  const V4 vy = {y, y, y, y};
  const V4 one = {1.0, 1.0, 1.0, 1.0};
  const double d = 2.0 * eta;
  const V4 vd = {d, d, d, d};
  for (std::size_t i = 0; i < n; i += 4) {
    const V4 ia = load4(wia + i), ib = load4(wib + i);
    const V4 u = (vx - load4(wcx + i)) * ia;
    const V4 v = (vy - load4(wcy + i)) * ib;
    const V4 u2 = u * u, v2 = v * v;
    V4 pwu = one, pwv = one;  // u2^(eta - 1), v2^(eta - 1)
    for (int k = 1; k < eta; ++k) {
      pwu *= u2;
      pwv *= v2;
    }
    const V4 pu = pwu * u2, pv = pwv * v2;
    const V4 du = vd * pwu * u, dv = vd * pwv * v;  // 2 eta u^(2 eta - 1)
    const V4 r = pu + pv - one;                     // eq. 16
    const V4 inv = one / r;
    const V4 t = load4(whp + i) * inv;  // eq. 15 outside the wall: p / (2R)
    const V4 gx = t * inv * du * ia;
    const V4 gy = t * inv * dv * ib;
    std::memcpy(r_out + i, &r, sizeof r);
    std::memcpy(t_out + i, &t, sizeof t);
    std::memcpy(gx_out + i, &gx, sizeof gx);
    std::memcpy(gy_out + i, &gy, sizeof gy);
  }
}
#pragma GCC diagnostic pop
#define HPPM_FIELD_WALL_SIMD 1
#else
Sums sumCircles(const double* __restrict cx, const double* __restrict cy,
                const double* __restrict r2, const double* __restrict p, std::size_t n, double x,
                double y) noexcept {
  double w[kLanes], gx[kLanes], gy[kLanes], mc[kLanes];
  for (std::size_t l = 0; l < kLanes; ++l) {
    w[l] = 0.0;
    gx[l] = 0.0;
    gy[l] = 0.0;
    mc[l] = std::numeric_limits<double>::max();
  }
  for (std::size_t i = 0; i < n; i += kLanes) {
    for (std::size_t l = 0; l < kLanes; ++l) {
      const double dx = x - cx[i + l];
      const double dy = y - cy[i + l];
      const double c = dx * dx + dy * dy - r2[i + l];  // eq. 9
      const double inv = 1.0 / c;
      const double t = p[i + l] * inv;  // p / C = 2 * (eq. 8 term)
      const double g = t * inv;         // p / C^2
      w[l] += t;
      gx[l] -= g * dx;
      gy[l] -= g * dy;
      mc[l] = c < mc[l] ? c : mc[l];
    }
  }
  Sums s{0.0, 0.0, 0.0, std::numeric_limits<double>::max()};
  for (std::size_t l = 0; l < kLanes; ++l) {
    s.w += w[l];
    s.wx += gx[l];
    s.wy += gy[l];
    s.min_c = (mc[l] < s.min_c || mc[l] != mc[l]) ? mc[l] : s.min_c;
  }
  return s;
}
#endif

// u^(2 eta) and d/du of it, for integer eta >= 1.
inline void evenPower(double u, int eta, double& value, double& derivative) noexcept {
  const double u2 = u * u;
  double pw = 1.0;  // u2^(eta - 1)
  for (int k = 1; k < eta; ++k) pw *= u2;
  value = pw * u2;
  derivative = 2.0 * eta * pw * u;  // 2 eta u^(2 eta - 1)
}

}  // namespace

ObstacleField::ObstacleField() {
  build();
}

ObstacleField::ObstacleField(std::span<const Circle> circles, std::span<const double> repulsion,
                             std::span<const SuperellipseWall> walls)
    : circles_(circles.begin(), circles.end()), walls_(walls.begin(), walls.end()) {
  p_.assign(repulsion.begin(), repulsion.end());
  p_.resize(circles_.size(), 0.0);
  build();
}

ObstacleField::ObstacleField(std::span<const Circle> circles, std::span<const double> repulsion,
                             std::span<const SuperellipseWall> walls,
                             std::shared_ptr<const detail::CircleGrid> circle_grid)
    : circles_(circles.begin(), circles.end()), walls_(walls.begin(), walls.end()) {
  p_.assign(repulsion.begin(), repulsion.end());
  p_.resize(circles_.size(), 0.0);
  build(std::move(circle_grid));
}

ObstacleField::~ObstacleField() = default;
ObstacleField::ObstacleField(const ObstacleField&) = default;
ObstacleField& ObstacleField::operator=(const ObstacleField&) = default;
ObstacleField::ObstacleField(ObstacleField&&) noexcept = default;
ObstacleField& ObstacleField::operator=(ObstacleField&&) noexcept = default;

void ObstacleField::build(std::shared_ptr<const detail::CircleGrid> circle_grid) {
  const std::size_t n = circles_.size();
  const std::size_t padded = (n + kLanes - 1) / kLanes * kLanes;
  cx_.assign(padded, kFarAway);
  cy_.assign(padded, kFarAway);
  r2_.assign(padded, 0.0);
  p_.resize(padded, 0.0);
  double min_x = std::numeric_limits<double>::infinity(), min_y = min_x;
  double max_x = -min_x, max_y = -min_x;
  for (std::size_t i = 0; i < n; ++i) {
    const Circle& c = circles_[i];
    cx_[i] = c.x;
    cy_[i] = c.y;
    r2_[i] = c.r * c.r;
    min_x = std::min(min_x, c.x - c.r);
    max_x = std::max(max_x, c.x + c.r);
    min_y = std::min(min_y, c.y - c.r);
    max_y = std::max(max_y, c.y + c.r);
  }
  wall_terms_.clear();
  wall_eta_ = walls_.empty() ? 0 : std::max(1, walls_.front().eta);
  wall_stride_ = (walls_.size() + 3) / 4 * 4;
  wall_soa_.assign(5 * wall_stride_, 0.0);
  for (const SuperellipseWall& w : walls_) {
    wall_terms_.push_back(
        {w.centre.x, w.centre.y, 1.0 / w.alpha, 1.0 / w.beta, 0.5 * w.p, std::max(1, w.eta)});
    const WallTerm& t = wall_terms_.back();
    if (t.eta != wall_eta_) wall_eta_ = 0;
    const std::size_t k = wall_terms_.size() - 1;
    wall_soa_[k] = t.cx;
    wall_soa_[wall_stride_ + k] = t.cy;
    wall_soa_[2 * wall_stride_ + k] = t.inv_alpha;
    wall_soa_[3 * wall_stride_ + k] = t.inv_beta;
    wall_soa_[4 * wall_stride_ + k] = t.half_p;
    min_x = std::min(min_x, w.centre.x - w.alpha);
    max_x = std::max(max_x, w.centre.x + w.alpha);
    min_y = std::min(min_y, w.centre.y - w.beta);
    max_y = std::max(max_y, w.centre.y + w.beta);
  }
  if (min_x > max_x) {
    extent_ = Bounds{};
  } else {
    extent_ = Bounds{{min_x, min_y}, {max_x, max_y}};
  }
  if (circle_grid != nullptr && circle_grid->size() == n) {
    grid_ = std::move(circle_grid);
  } else {
    grid_ = n > 0 ? std::make_shared<const detail::CircleGrid>(circles_) : nullptr;
  }
}

FieldSample ObstacleField::evaluate(double x, double y) const noexcept {
  const Sums s = sumCircles(cx_.data(), cy_.data(), r2_.data(), p_.data(), cx_.size(), x, y);
  FieldSample out;
  out.w = 0.5 * s.w;
  out.wx = s.wx;
  out.wy = s.wy;
  out.min_c = s.min_c;
#if defined(HPPM_FIELD_WALL_SIMD)
  constexpr std::size_t kMaxSimdWalls = 16;
  if (wall_eta_ > 0 && wall_stride_ <= kMaxSimdWalls) {
    double r[kMaxSimdWalls], t[kMaxSimdWalls], gx[kMaxSimdWalls], gy[kMaxSimdWalls];
    const double* soa = wall_soa_.data();
    const std::size_t st = wall_stride_;
    wallTerms(soa, soa + st, soa + 2 * st, soa + 3 * st, soa + 4 * st, st, wall_eta_, x, y, r, t,
              gx, gy);
    for (std::size_t k = 0; k < wall_terms_.size(); ++k) {
      out.w += t[k];
      out.wx -= gx[k];
      out.wy -= gy[k];
      out.min_c = (r[k] < out.min_c || r[k] != r[k]) ? r[k] : out.min_c;
    }
    if (!std::isfinite(out.w) || !std::isfinite(out.wx) || !std::isfinite(out.wy)) {
      out.min_c = std::min(out.min_c, 0.0);
    }
    return out;
  }
#endif
  for (const WallTerm& wall : wall_terms_) {
    double pu, du, pv, dv;
    evenPower((x - wall.cx) * wall.inv_alpha, wall.eta, pu, du);
    evenPower((y - wall.cy) * wall.inv_beta, wall.eta, pv, dv);
    const double r = pu + pv - 1.0;  // eq. 16
    const double inv = 1.0 / r;
    const double t = wall.half_p * inv;  // eq. 15 outside the wall: p / (2R)
    out.w += t;
    // d/dx [p / (2R)] = -p R_x / (2 R^2), R_x = du / alpha.
    out.wx -= t * inv * du * wall.inv_alpha;
    out.wy -= t * inv * dv * wall.inv_beta;
    out.min_c = (r < out.min_c || r != r) ? r : out.min_c;
  }
  if (!std::isfinite(out.w) || !std::isfinite(out.wx) || !std::isfinite(out.wy)) {
    // Overflow just outside a boundary (C ~ 1e-160): report as prohibited, never inf.
    out.min_c = std::min(out.min_c, 0.0);
  }
  return out;
}

bool ObstacleField::segmentFree(Vec2 a, Vec2 b) const noexcept {
  return grid_ == nullptr || grid_->segmentFree(a, b);
}

}  // namespace hppm::common
