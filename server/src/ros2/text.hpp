#pragma once
// Private: numbers and points as the ROS 2 face writes them into logs and refusal messages.

#include <cstdio>
#include <string>

#include "hppm/common/geometry.hpp"

namespace hppm::server::ros2face {

/// Up to `digits` significant digits ("0.05", "-10", "nan"); 6 suit float fields.
inline std::string numberText(double v, int digits = 9) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// "(x, y)" with up to 9 significant digits each.
inline std::string pointText(common::Vec2 p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g)", p.x, p.y);
  return buf;
}

}  // namespace hppm::server::ros2face
