// Status names and the map-v1 status mapping (map-v1.md "Path result").
#include "hppm/common/status.hpp"

namespace hppm::common {

std::string_view statusName(StatusCode code) noexcept {
  switch (code) {
    case StatusCode::Ok:
      return "ok";
    case StatusCode::InvalidRequest:
      return "invalid_request";
    case StatusCode::InvalidMap:
      return "invalid_map";
    case StatusCode::UnknownMap:
      return "unknown_map";
    case StatusCode::StartNotFree:
      return "start_not_free";
    case StatusCode::GoalNotFree:
      return "goal_not_free";
    case StatusCode::RequestTooLarge:
      return "request_too_large";
    case StatusCode::InvalidOption:
      return "invalid_option";
    case StatusCode::MapVersionMismatch:
      return "map_version_mismatch";
    case StatusCode::NoPath:
      return "no_path";
    case StatusCode::Failed:
      return "failed";
    case StatusCode::StepLimit:
      return "step_limit";
    case StatusCode::Timeout:
      return "timeout";
    case StatusCode::Cancelled:
      return "cancelled";
    case StatusCode::CorrectorDiverged:
      return "corrector_diverged";
    case StatusCode::SingularJacobian:
      return "singular_jacobian";
    case StatusCode::PredictorBlocked:
      return "predictor_blocked";
    case StatusCode::Reversion:
      return "reversion";
    case StatusCode::Stagnation:
      return "stagnation";
    case StatusCode::LambdaDiverged:
      return "lambda_diverged";
    case StatusCode::InvalidPath:
      return "invalid_path";
    case StatusCode::Busy:
      return "busy";
    case StatusCode::ShuttingDown:
      return "shutting_down";
    case StatusCode::MapMemoryFull:
      return "map_memory_full";
    case StatusCode::Internal:
      return "internal";
  }
  // A value outside the enum (e.g. from a newer peer on the wire): never crash on it.
  return "unknown_status";
}

std::string_view mapV1StatusString(StatusCode code) noexcept {
  const auto value = static_cast<std::uint16_t>(code);
  if (code == StatusCode::Ok) return "ok";
  if (code == StatusCode::NoPath) return "no_path";
  // Every 1xx code means "the request or map is wrong", which map-v1 calls invalid_request.
  if (value >= 100 && value < 200) return "invalid_request";
  return "failed";
}

std::string Status::toString() const {
  if (isOk()) return "ok";
  std::string out(statusName(code_));
  if (!message_.empty()) {
    out += ": ";
    out += message_;
  }
  return out;
}

}  // namespace hppm::common
