// Independent path validation (map-v1.md "valid path"), see path_validator.hpp for what it
// shares with the planner (only plain value types). In the map frame, on the circles grown
// by the robot radius, through its own index (validation/disk_index.hpp).
#include "hppm/common/path_validator.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "hppm/common/prepared_map.hpp"
#include "planner/prepared_map_data.hpp"
#include "validation/disk_index.hpp"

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
    if (!(p.x >= bounds.min.x && p.x <= bounds.max.x && p.y >= bounds.min.y &&
          p.y <= bounds.max.y)) {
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

Status validatePath(const PreparedMap& map, const Polyline& path, Vec2 start, Vec2 goal) {
  const detail::DiskIndex& disks = detail::PreparedMapAccess::data(map).validation;
  return check(
      disks.bounds(), path, start, goal,
      [&](Vec2 a, Vec2 b) { return disks.firstDiskMeeting(a, b); },
      [&](Vec2 p) { return disks.firstDiskContaining(p); });
}

Status validatePath(const ConfigSpace& space, const Polyline& path, Vec2 start, Vec2 goal) {
  const auto& circles = space.circles;
  return check(
      space.bounds, path, start, goal,
      [&](Vec2 a, Vec2 b) -> std::ptrdiff_t {
        for (std::size_t i = 0; i < circles.size(); ++i) {
          const Circle& c = circles[i];
          if (detail::segmentMeetsDisk(a, b, {c.x, c.y}, c.r)) {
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
