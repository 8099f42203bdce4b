// Independent path validation (map-v1.md "valid path"). Shares no code with the tracker:
// it works in the map frame on the grown circles, with exact segment-disk distances.
#include "hppm/common/path_validator.hpp"

#include <cmath>
#include <string>

#include "hppm/common/prepared_map.hpp"
#include "numerics/spatial_grid.hpp"
#include "planner/prepared_map_data.hpp"

namespace hppm::common {
namespace {

Status invalid(std::string msg) {
  return {StatusCode::InvalidPath, std::move(msg)};
}

std::string pointText(Vec2 p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g)", p.x, p.y);
  return buf;
}

// Checks shared by both overloads; `segment_hit(a, b)` / `point_hit(p)` return the index of
// the first circle met, or -1.
template <typename SegmentHit, typename PointHit>
Status check(const Bounds& bounds, const Polyline& path, Vec2 start, Vec2 goal,
             SegmentHit&& segment_hit, PointHit&& point_hit) {
  if (path.size() < 2) {
    return invalid("path has " + std::to_string(path.size()) + " vertices (needs >= 2)");
  }
  if (!(path.front() == start)) {
    return invalid("vertex 0 " + pointText(path.front()) + " is not the start " + pointText(start));
  }
  if (!(path.back() == goal)) {
    return invalid("last vertex " + pointText(path.back()) + " is not the goal " + pointText(goal));
  }
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec2 p = path[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      return invalid("vertex " + std::to_string(i) + " is not finite");
    }
    if (!bounds.contains(p)) {
      return invalid("vertex " + std::to_string(i) + " " + pointText(p) +
                     " lies outside the (shrunk) bounds");
    }
    if (const std::ptrdiff_t c = point_hit(p); c >= 0) {
      return invalid("vertex " + std::to_string(i) + " " + pointText(p) + " lies inside circle " +
                     std::to_string(c));
    }
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (const std::ptrdiff_t c = segment_hit(path[i], path[i + 1]); c >= 0) {
      return invalid("segment " + std::to_string(i) + " (vertex " + std::to_string(i) + " -> " +
                     std::to_string(i + 1) + ") intersects circle " + std::to_string(c));
    }
  }
  return Status::ok();
}

}  // namespace

double segmentPointDistanceSquared(Vec2 a, Vec2 b, Vec2 c) noexcept {
  return detail::segmentDistanceSquared(a, b, c);
}

Status validatePath(const PreparedMap& map, const Polyline& path, Vec2 start, Vec2 goal) {
  const detail::CircleGrid& grid = detail::PreparedMapAccess::data(map).grid;
  return check(
      map.space().bounds, path, start, goal,
      [&](Vec2 a, Vec2 b) { return grid.firstHitBySegment(a, b); },
      [&](Vec2 p) { return grid.firstContaining(p); });
}

Status validatePath(const ConfigSpace& space, const Polyline& path, Vec2 start, Vec2 goal) {
  const auto& circles = space.circles;
  return check(
      space.bounds, path, start, goal,
      [&](Vec2 a, Vec2 b) -> std::ptrdiff_t {
        for (std::size_t i = 0; i < circles.size(); ++i) {
          const Circle& c = circles[i];
          if (detail::segmentDistanceSquared(a, b, {c.x, c.y}) <= c.r * c.r) {
            return static_cast<std::ptrdiff_t>(i);
          }
        }
        return -1;
      },
      [&](Vec2 p) -> std::ptrdiff_t {
        for (std::size_t i = 0; i < circles.size(); ++i) {
          const Circle& c = circles[i];
          const double dx = p.x - c.x, dy = p.y - c.y;
          if (dx * dx + dy * dy <= c.r * c.r) return static_cast<std::ptrdiff_t>(i);
        }
        return -1;
      });
}

}  // namespace hppm::common
