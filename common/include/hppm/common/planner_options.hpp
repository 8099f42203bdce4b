#pragma once
/// @file planner_options.hpp
/// Per-request planner options. Every field has a documented range; 0 / empty means "use the
/// automatic choice". validateOptions() checks them (InvalidOption names the field).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hppm/common/status.hpp"

namespace hppm::common {

/// Which planning strategy runs.
enum class Strategy : std::uint8_t {
  Direct = 0,  ///< one HPPM curve A -> B on the whole map (paper sections III-IV)
  Paper = 1,   ///< auxiliary points + local confined maps + shortest combination (section V)
  Robust = 2,  ///< no_path proof + roadmap, HPPM legs on local confined maps, path shortening
};

/// "direct" | "paper" | "robust".
std::string_view strategyName(Strategy s) noexcept;
/// Parses a strategy name; nullopt when unknown.
std::optional<Strategy> parseStrategy(std::string_view name) noexcept;

/// The largest PlannerOptions::max_steps accepted (validateOptions; the server config's
/// planner.max_steps has the same ceiling).
inline constexpr std::uint32_t kMaxStepsLimit = 10'000'000;

/// Options of one planning request.
struct PlannerOptions {
  Strategy strategy = Strategy::Robust;
  /// Wall-clock budget for the whole request, milliseconds; 0 = the server's / CLI default.
  /// plan() does not read it: the entry point that accepts the request turns it into the
  /// deadline of the StopCondition it passes to plan(), once (StopCondition::deadlineAfter:
  /// hppmd from the request's receipt, `hppm plan` from the query's start).
  double deadline_ms = 0.0;
  /// Maximum spherical-algorithm steps per traced curve; 0 = automatic (tuning.hpp).
  std::uint32_t max_steps = 0;
  /// |p_i| for circular obstacles (eq. 8), normalised-map units; 0 = automatic rule.
  double obstacle_repulsion = 0.0;
  /// |p_i| for the four superellipse walls (eq. 15); 0 = automatic rule.
  double wall_repulsion = 0.0;
  /// Initial sphere radius (eq. 11) in normalised units; 0 = automatic.
  double initial_step = 0.0;
};

/// Checks ranges and finiteness: deadline_ms >= 0, repulsions >= 0 and finite, initial_step
/// in [0, 0.5], max_steps <= kMaxStepsLimit. @return Ok or InvalidOption naming the field.
Status validateOptions(const PlannerOptions& options);

}  // namespace hppm::common
