#pragma once
// Fault injection into the spherical tracker, for tests only (private to hppm::common). The
// production trackCurve() is the same code instantiated without the hook, so the hook costs
// it nothing; TrackOptions carries no test fields.

#include <cstdint>

#include "hppm/common/tracker.hpp"

namespace hppm::common::detail {

/// How every attempt of a step fails once the fault is active.
enum class InjectedFault : std::uint8_t {
  PredictorBlocked,   ///< the predictor lands in a prohibited area
  CorrectorDiverged,  ///< Newton does not converge
  SingularJacobian,   ///< the augmented Jacobian is singular
  Reversion,          ///< the corrector converges behind the sphere's centre
};

/// trackCurve() with a fault: from step `from_step` on, every attempt of a step fails in the
/// way `fault` names, right after its corrector (the acceptance tests are skipped), which
/// drives the retry machinery (rotations, shrinking) to the matching status.
TrackResult trackCurveWithFault(const ObstacleField& field, Vec2 start, Vec2 goal,
                                const TrackOptions& options, const StopCondition& stop,
                                InjectedFault fault, std::uint32_t from_step);

}  // namespace hppm::common::detail
