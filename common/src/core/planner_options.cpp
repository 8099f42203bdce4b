// Strategy names and option validation.
#include "hppm/common/planner_options.hpp"

#include <cmath>
#include <string>

#include "core/number_text.hpp"

namespace hppm::common {
namespace {

using detail::numberText;

Status bad(const char* field, const std::string& what) {
  return {StatusCode::InvalidOption, std::string(field) + ": " + what};
}

}  // namespace

std::string_view strategyName(Strategy s) noexcept {
  switch (s) {
    case Strategy::Direct:
      return "direct";
    case Strategy::Paper:
      return "paper";
    case Strategy::Robust:
      return "robust";
  }
  return "unknown";
}

std::optional<Strategy> parseStrategy(std::string_view name) noexcept {
  if (name == "direct") return Strategy::Direct;
  if (name == "paper") return Strategy::Paper;
  if (name == "robust") return Strategy::Robust;
  return std::nullopt;
}

Status validateOptions(const PlannerOptions& o) {
  switch (o.strategy) {
    case Strategy::Direct:
    case Strategy::Paper:
    case Strategy::Robust:
      break;
    default:
      return bad("strategy", "unknown value " + std::to_string(static_cast<int>(o.strategy)));
  }
  if (!std::isfinite(o.deadline_ms) || o.deadline_ms < 0.0) {
    return bad("deadline_ms", "must be finite and >= 0 (got " + numberText(o.deadline_ms) + ")");
  }
  if (o.max_steps > kMaxStepsLimit) {
    return bad("max_steps", "must be <= " + std::to_string(kMaxStepsLimit) + " (got " +
                                std::to_string(o.max_steps) + ")");
  }
  if (!std::isfinite(o.obstacle_repulsion) || o.obstacle_repulsion < 0.0) {
    return bad("obstacle_repulsion",
               "must be finite and >= 0 (got " + numberText(o.obstacle_repulsion) + ")");
  }
  if (!std::isfinite(o.wall_repulsion) || o.wall_repulsion < 0.0) {
    return bad("wall_repulsion",
               "must be finite and >= 0 (got " + numberText(o.wall_repulsion) + ")");
  }
  if (!std::isfinite(o.initial_step) || o.initial_step < 0.0 || o.initial_step > 0.5) {
    return bad("initial_step", "must be in [0, 0.5] (got " + numberText(o.initial_step) + ")");
  }
  return Status::ok();
}

}  // namespace hppm::common
