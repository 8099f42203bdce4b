#include "ros_path.hpp"

#include <chrono>
#include <cmath>
#include <vector>

namespace hppm::server::ros2face {

ros2::Quaternion yawToQuaternion(double yaw) noexcept {
  return {0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)};
}

double quaternionYaw(const ros2::Quaternion& q) noexcept {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

common::Result<ros2::Quaternion> unitOrientation(const ros2::Quaternion& q,
                                                 const std::string& field) {
  for (double v : {q.x, q.y, q.z, q.w}) {
    if (!std::isfinite(v)) {
      return common::Status{common::StatusCode::InvalidRequest,
                            field + ": every component must be finite"};
    }
  }
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!(n > 1e-9)) {
    return common::Status{common::StatusCode::InvalidRequest,
                          field + ": the zero quaternion is not a rotation"};
  }
  return ros2::Quaternion{q.x / n, q.y / n, q.z / n, q.w / n};
}

ros2::Time rosNow() noexcept {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
}

namespace {

// Parts each segment is cut into so that no part is longer than spacing (1 when spacing 0).
std::vector<std::size_t> subdivisions(const common::Polyline& path, double spacing) {
  std::vector<std::size_t> parts(path.size() - 1, 1);
  if (!(spacing > 0.0)) return parts;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = common::distance(path[i], path[i + 1]);
    // Bounded: callers pass max_poses, and toRosPath widens spacing until the sum fits.
    const double n = std::ceil(len / spacing);
    parts[i] = n > 1.0 ? static_cast<std::size_t>(std::min(n, 1e9)) : 1;
  }
  return parts;
}

std::size_t poseCount(const std::vector<std::size_t>& parts) {
  std::size_t n = 1;
  for (auto p : parts) n += p;
  return n;
}

}  // namespace

ros2::Path toRosPath(const common::Polyline& path, const ros2::Quaternion& goal_orientation,
                     const std::string& frame_id, ros2::Time stamp, double spacing_m,
                     std::size_t max_poses) {
  ros2::Path out;
  out.header.stamp = stamp;
  out.header.frame_id = frame_id;
  if (path.size() < 2) return out;

  std::vector<std::size_t> parts = subdivisions(path, spacing_m);
  for (double spacing = spacing_m; poseCount(parts) > max_poses;) {
    spacing = spacing > 0.0 ? 2.0 * spacing : 0.0;
    parts = subdivisions(path, spacing);
    if (spacing == 0.0 || !std::isfinite(spacing)) {
      parts.assign(path.size() - 1, 1);
      break;
    }
  }

  // Direction of travel of each segment. A zero-length segment takes the direction of the
  // next real one, or of the previous one when none follows, or the goal's yaw when the path
  // has no length at all.
  const std::size_t segments = path.size() - 1;
  std::vector<double> yaw(segments, 0.0);
  std::vector<char> known(segments, 0);
  for (std::size_t k = 0; k < segments; ++k) {
    const common::Vec2 d = path[k + 1] - path[k];
    if (d.x != 0.0 || d.y != 0.0) {
      yaw[k] = std::atan2(d.y, d.x);
      known[k] = 1;
    }
  }
  std::vector<char> real = known;
  for (std::size_t k = segments, next = segments; k-- > 0;) {
    if (real[k]) {
      next = k;
    } else if (next < segments) {
      yaw[k] = yaw[next];
      known[k] = 1;
    }
  }
  double previous = quaternionYaw(goal_orientation);
  for (std::size_t k = 0; k < segments; ++k) {
    if (real[k]) previous = yaw[k];
    if (!known[k]) yaw[k] = previous;
  }

  out.poses.reserve(poseCount(parts));
  auto push = [&](common::Vec2 p, const ros2::Quaternion& q) {
    ros2::PoseStamped ps;
    ps.header.stamp = stamp;
    ps.header.frame_id = frame_id;
    ps.pose.position = {p.x, p.y, 0.0};
    ps.pose.orientation = q;
    out.poses.push_back(std::move(ps));
  };
  for (std::size_t k = 0; k < segments; ++k) {
    const common::Vec2 a = path[k];
    const common::Vec2 b = path[k + 1];
    const ros2::Quaternion q = yawToQuaternion(yaw[k]);
    push(a, q);
    const std::size_t n = parts[k];
    for (std::size_t j = 1; j < n; ++j) {
      const double t = static_cast<double>(j) / static_cast<double>(n);
      push({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}, q);
    }
  }
  push(path.back(), goal_orientation);
  return out;
}

common::Polyline positionsOf(const ros2::Path& path) {
  common::Polyline out;
  out.reserve(path.poses.size());
  for (const auto& p : path.poses) out.push_back({p.pose.position.x, p.pose.position.y});
  return out;
}

}  // namespace hppm::server::ros2face
