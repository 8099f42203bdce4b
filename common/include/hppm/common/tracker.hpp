#pragma once
/// @file tracker.hpp
/// Newton homotopy (eqs. 2-6) and the spherical tracking algorithm (eqs. 10-14).
///
/// Symbols: A = (x0, y0) start, B = (a, b) goal, lambda the homotopy parameter.
///   f1 = L1 = -y + m1 (x - a) + b                                    (eqs. 3, 5)
///   f2 = L2 + W - Q,  L2 = -y + m2 (x - a) + b,  Q = W(a, b)          (eq. 4)
///   H_i(x, y, lambda) = f_i(x, y) - (1 - lambda) f_i(x0, y0)         (eqs. 2, 6)
///   (m1, m2) = (-4, -1) when dx*dy >= 0 (dx = a - x0, dy = b - y0), else (4, 1), so that
///   |f1(A)| = |dy| + 4|dx| > 0 for A != B.
/// H1 = 0 makes lambda affine in position: lambda = 1 - f1(x, y) / f1(A). Eliminating it, the
/// traced curve is the component through A of G(x, y) = f2 - k f1 = 0, k = f2(A) / f1(A);
/// G(A) = G(B) = 0, and without obstacles it is the segment AB.
///
/// The tracker works in (x, y, mu) with mu = lambda * |AB|, so that position and the
/// homotopy parameter are commensurate in the sphere of eq. 11 (moving along AB by d changes
/// mu by d when W = 0): a sphere of radius r then advances about r / sqrt(2) in the plane
/// whatever the leg length. The homotopy in that frame: numerics/homotopy.hpp (private).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hppm/common/field.hpp"
#include "hppm/common/geometry.hpp"
#include "hppm/common/status.hpp"
#include "hppm/common/stop_condition.hpp"

namespace hppm::common {

/// Limits of one traced curve. 0 means the automatic value from tuning.hpp.
struct TrackOptions {
  std::uint32_t max_steps = 0;  ///< spherical-algorithm steps
  double initial_step = 0.0;    ///< initial sphere radius (frame units)
  double max_step = 0.0;        ///< largest sphere radius (frame units)
  /// When set, every accepted point must lie in this closed box (e.g. the map's bounds);
  /// a step leaving it is retried smaller, like a step into a prohibited area.
  std::optional<Bounds> keep_inside;
  /// lambda must stay within [-lambda_span, 1 + lambda_span] (LambdaDiverged otherwise);
  /// 0 = automatic: the curve may not leave the field's extent grown by
  /// tuning::kEscapeMargin (lambda is affine in position, so that bounds lambda too).
  double lambda_span = 0.0;
  /// Eq. 14 tolerance (as a distance, see tuning::kNewtonTolerance); 0 = the paper's 1e-6.
  double newton_tolerance = 0.0;
};

/// The outcome of tracing one curve ([[nodiscard]], like Status).
struct [[nodiscard]] TrackResult {
  /// Ok (reached B; points.back() == goal bit-exactly) or one of PredictorBlocked,
  /// Reversion, CorrectorDiverged, SingularJacobian, Stagnation, StepLimit, LambdaDiverged,
  /// Timeout, Cancelled, InvalidRequest (bad input: A == B, A or B blocked, non-finite).
  StatusCode status = StatusCode::Failed;
  std::string reason;             ///< empty when Ok; otherwise what happened, where
  Polyline points;                ///< accepted curve points (x, y), starting with A
  std::vector<double> lambdas;    ///< lambda of each point (parallel to points)
  std::uint32_t steps = 0;        ///< accepted steps
  std::uint64_t evaluations = 0;  ///< field evaluations (the cost measure)
  double length = 0.0;            ///< polyline length of points
};

/// Traces the homotopy curve from `start` (lambda = 0) to `goal` (lambda = 1) with the
/// spherical algorithm: tangent predictor (eq. 12) with continuous orientation, Newton-
/// Raphson corrector on (H1, H2, S) (eqs. 10, 11, 13, 14), adaptive radius. Every chord
/// between consecutive points is checked free against the field's circles. Frame: the
/// field's; tolerances assume the normalised frame (unit-size map). `stop` is polled every
/// tuning::kStopPollInterval steps. Allocates only to append points. Thread-safe (const
/// field). Deterministic.
TrackResult trackCurve(const ObstacleField& field, Vec2 start, Vec2 goal,
                       const TrackOptions& options, const StopCondition& stop);

}  // namespace hppm::common
