// Map validation (map-v1.md rules) and the configuration space.
#include "hppm/common/map.hpp"

#include <cmath>
#include <string>

#include "core/number_text.hpp"

namespace hppm::common {
namespace {

using detail::numberText;

Status invalid(std::string field, const std::string& what) {
  return {StatusCode::InvalidMap, std::move(field) + ": " + what};
}

Status checkFinite(const std::string& field, double v) {
  if (std::isfinite(v)) return Status::ok();
  return invalid(field, "must be finite (got " + numberText(v) + ")");
}

}  // namespace

Status validateMap(const Map& map) {
  const double min_v[2] = {map.bounds.min.x, map.bounds.min.y};
  const double max_v[2] = {map.bounds.max.x, map.bounds.max.y};
  for (int axis = 0; axis < 2; ++axis) {
    const std::string idx = axis == 0 ? "[0]" : "[1]";
    if (auto s = checkFinite("bounds.min" + idx, min_v[axis]); !s) return s;
    if (auto s = checkFinite("bounds.max" + idx, max_v[axis]); !s) return s;
  }
  for (int axis = 0; axis < 2; ++axis) {
    const std::string idx = axis == 0 ? "[0]" : "[1]";
    if (!(min_v[axis] < max_v[axis])) {
      return invalid("bounds.min" + idx, "must be < bounds.max" + idx + " (got " +
                                             numberText(min_v[axis]) +
                                             " >= " + numberText(max_v[axis]) + ")");
    }
    // Finite corners can still span more than the largest double.
    if (!std::isfinite(max_v[axis] - min_v[axis])) {
      return invalid("bounds", "extent along axis " + std::to_string(axis) +
                                   " overflows (max - min is not finite)");
    }
  }

  if (auto s = checkFinite("robot_radius", map.robot_radius); !s) return s;
  if (!(map.robot_radius >= 0.0)) {
    return invalid("robot_radius", "must be >= 0 (got " + numberText(map.robot_radius) + ")");
  }
  // The configuration space must keep a free area: shrunk bounds with positive extent.
  const double shrink = 2.0 * map.robot_radius;
  if (!(shrink < map.bounds.width()) || !(shrink < map.bounds.height())) {
    return invalid("robot_radius", "leaves no free space: 2 * " + numberText(map.robot_radius) +
                                       " >= the bounds' extent (" + numberText(map.bounds.width()) +
                                       " x " + numberText(map.bounds.height()) + ")");
  }

  for (std::size_t i = 0; i < map.circles.size(); ++i) {
    const Circle& c = map.circles[i];
    const std::string base = "circles[" + std::to_string(i) + "].";
    if (auto s = checkFinite(base + "x", c.x); !s) return s;
    if (auto s = checkFinite(base + "y", c.y); !s) return s;
    if (auto s = checkFinite(base + "r", c.r); !s) return s;
    if (!(c.r > 0.0)) return invalid(base + "r", "must be > 0 (got " + numberText(c.r) + ")");
    if (!std::isfinite(c.r + map.robot_radius)) {
      return invalid(base + "r",
                     "grown radius r + robot_radius overflows (got " + numberText(c.r) + ")");
    }
  }
  return Status::ok();
}

ConfigSpace toConfigSpace(const Map& map) {
  ConfigSpace space;
  const double rr = map.robot_radius;
  space.bounds.min = {map.bounds.min.x + rr, map.bounds.min.y + rr};
  space.bounds.max = {map.bounds.max.x - rr, map.bounds.max.y - rr};
  space.circles.reserve(map.circles.size());
  for (const Circle& c : map.circles) space.circles.push_back({c.x, c.y, c.r + rr});
  return space;
}

bool isFree(const ConfigSpace& space, Vec2 p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  if (!space.bounds.contains(p)) return false;
  for (const Circle& c : space.circles) {
    // |p - c| > r, compared as squares: no sqrt, and exact for representable inputs up to
    // the rounding of the two products.
    const double dx = p.x - c.x;
    const double dy = p.y - c.y;
    if (!(dx * dx + dy * dy > c.r * c.r)) return false;
  }
  return true;
}

}  // namespace hppm::common
