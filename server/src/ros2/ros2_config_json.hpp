#pragma once
// Private: reads the "ros2" section of the daemon configuration (config.cpp calls it).

#include <nlohmann/json.hpp>

#include "hppm/common/status.hpp"
#include "hppm/server/ros2_config.hpp"

namespace hppm::server {

/// Reads the members of `j` (a JSON object) into `out`; keys absent keep their values.
/// Unknown keys are errors. Range checks are validateRos2Config()'s (parseConfig runs it).
/// @return Ok or InvalidRequest naming the JSON path ("ros2.max_cells: must be ...").
common::Status parseRos2Config(const nlohmann::json& j, Ros2Config& out);

}  // namespace hppm::server
