#pragma once
/// @file plan_request.hpp
/// One planning request on a prepared map.

#include "hppm/common/geometry.hpp"
#include "hppm/common/planner_options.hpp"

namespace hppm::common {

/// Start and goal in the map frame, and the options (planner_options.hpp).
struct PlanRequest {
  Vec2 start;
  Vec2 goal;
  PlannerOptions options;
};

}  // namespace hppm::common
