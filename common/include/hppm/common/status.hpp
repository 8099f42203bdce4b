#pragma once
/// @file status.hpp
/// Outcomes as values: StatusCode, Status and Result<T>. The numeric codes are part of the
/// wire contract (mirrored in idl/hppm.idl; a test checks both lists are equal).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace hppm::common {

/// Status codes, grouped in ranges: 0 ok; 1xx bad request; 2xx planning outcome;
/// 3xx service state; 9xx internal. Never renumber: clients and logs depend on the values.
enum class StatusCode : std::uint16_t {
  Ok = 0,

  // 1xx: the request (or map) is wrong; retrying the same request cannot succeed.
  InvalidRequest = 100,      ///< generic malformed request (non-finite numbers, bad options)
  InvalidMap = 101,          ///< map fails map-v1 validation
  UnknownMap = 102,          ///< no map with this id (or this version) is held
  StartNotFree = 103,        ///< start outside the (shrunk) bounds or inside a grown circle
  GoalNotFree = 104,         ///< goal outside the (shrunk) bounds or inside a grown circle
  RequestTooLarge = 105,     ///< exceeds a configured size limit (obstacles, points, strings)
  InvalidOption = 106,       ///< a planner option is out of its documented range
  MapVersionMismatch = 107,  ///< the map id exists but not in the requested version

  // 2xx: the request was valid; this is what planning found.
  NoPath = 200,             ///< start and goal proven to lie in different free components
  Failed = 201,             ///< no path found within the limits, nothing proven (generic)
  StepLimit = 202,          ///< the spherical algorithm hit its step limit
  Timeout = 203,            ///< the request's deadline passed
  Cancelled = 204,          ///< cancelled by the caller or by shutdown
  CorrectorDiverged = 205,  ///< Newton–Raphson corrector did not reach eq. 14's tolerance
  SingularJacobian = 206,   ///< the augmented Jacobian (eq. 13) became singular
  PredictorBlocked = 207,   ///< every predictor retry landed in a prohibited area (eq. 8)
  Reversion = 208,          ///< the corrector kept converging back onto the traced curve
  Stagnation = 209,         ///< no progress / cycling detected on the homotopy curve
  LambdaDiverged = 210,     ///< lambda left its sane range (curve escapes to infinity)
  InvalidPath = 211,  ///< a traced path failed independent validation and could not be repaired

  // 3xx: the service cannot take the request now; retrying later may succeed.
  Busy = 300,          ///< request queue full
  ShuttingDown = 301,  ///< server is stopping
  /// The maps held use the server's map memory budget (max_map_bytes): an upload that would
  /// fit alone does not fit beside them; it may fit once versions are replaced or the server
  /// restarts with fewer maps. (A map over the whole budget is RequestTooLarge.)
  MapMemoryFull = 302,

  // 9xx: a bug or an environment failure.
  Internal = 900,
};

/// Every StatusCode value, in numeric order (used by the IDL-consistency test and the CLI).
inline constexpr StatusCode kAllStatusCodes[] = {
    StatusCode::Ok,
    StatusCode::InvalidRequest,
    StatusCode::InvalidMap,
    StatusCode::UnknownMap,
    StatusCode::StartNotFree,
    StatusCode::GoalNotFree,
    StatusCode::RequestTooLarge,
    StatusCode::InvalidOption,
    StatusCode::MapVersionMismatch,
    StatusCode::NoPath,
    StatusCode::Failed,
    StatusCode::StepLimit,
    StatusCode::Timeout,
    StatusCode::Cancelled,
    StatusCode::CorrectorDiverged,
    StatusCode::SingularJacobian,
    StatusCode::PredictorBlocked,
    StatusCode::Reversion,
    StatusCode::Stagnation,
    StatusCode::LambdaDiverged,
    StatusCode::InvalidPath,
    StatusCode::Busy,
    StatusCode::ShuttingDown,
    StatusCode::MapMemoryFull,
    StatusCode::Internal,
};

/// Stable snake_case name of a code, e.g. "start_not_free". Thread-safe.
std::string_view statusName(StatusCode code) noexcept;

/// The map-v1 path-result status string for a code: "ok", "no_path", "invalid_request"
/// (all 1xx) or "failed" (every other code; the message then names the precise code).
std::string_view mapV1StatusString(StatusCode code) noexcept;

/// A code with a human-readable message. Cheap to copy for Ok (empty message).
/// [[nodiscard]]: a call whose Status is dropped warns (-Wunused-result, an error in this
/// build); a call whose outcome is deliberately ignored says so with a (void) cast and a
/// comment.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok() { return {}; }

  bool isOk() const noexcept { return code_ == StatusCode::Ok; }
  explicit operator bool() const noexcept { return isOk(); }
  StatusCode code() const noexcept { return code_; }
  const std::string& message() const noexcept { return message_; }

  /// "code_name: message" (or "ok").
  std::string toString() const;

 private:
  StatusCode code_ = StatusCode::Ok;
  std::string message_;
};

/// Either a value or a non-ok Status. Accessing value() of an error is a programming error
/// (asserted in debug builds). [[nodiscard]] like Status.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}         // NOLINT(implicit)
  Result(Status status) : data_(std::move(status)) {}  // NOLINT(implicit)

  bool isOk() const noexcept { return std::holds_alternative<T>(data_); }
  explicit operator bool() const noexcept { return isOk(); }

  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }

  /// Ok status when a value is held, else the error.
  Status status() const { return isOk() ? Status::ok() : std::get<Status>(data_); }

 private:
  std::variant<T, Status> data_;
};

}  // namespace hppm::common
