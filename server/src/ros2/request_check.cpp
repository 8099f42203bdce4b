#include "request_check.hpp"

#include <cmath>
#include <cstdio>

#include "goal_tolerance.hpp"
#include "ros_path.hpp"
#include "text.hpp"

namespace hppm::server::ros2face {

namespace {

using common::Status;
using common::StatusCode;

Status finite(double v, const std::string& field) {
  if (std::isfinite(v)) return {};
  return {StatusCode::InvalidRequest, field + ": must be finite (got " + numberText(v) + ")"};
}

Status checkPose(const ros2::PoseStamped& p, const std::string& name,
                 const std::string& map_frame) {
  if (!isMapFrame(p.header.frame_id, map_frame)) {
    return {StatusCode::InvalidRequest, name + ".header.frame_id is \"" + p.header.frame_id +
                                            "\"; hppmd plans in the \"" + map_frame +
                                            "\" frame only (no tf)"};
  }
  const auto& pos = p.pose.position;
  const auto& q = p.pose.orientation;
  const std::string f = name + ".pose.";
  for (auto [v, field] : {std::pair{pos.x, "position.x"}, std::pair{pos.y, "position.y"},
                          std::pair{pos.z, "position.z"}, std::pair{q.x, "orientation.x"},
                          std::pair{q.y, "orientation.y"}, std::pair{q.z, "orientation.z"},
                          std::pair{q.w, "orientation.w"}}) {
    if (Status s = finite(v, f + field); !s) return s;
  }
  return {};
}

std::string rect(const common::Bounds& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "[%.9g, %.9g] x [%.9g, %.9g]", b.min.x, b.max.x, b.min.y, b.max.y);
  return buf;
}

}  // namespace

bool isMapFrame(const std::string& frame_id, const std::string& map_frame) {
  if (frame_id.empty()) return true;
  const std::string_view f =
      frame_id.front() == '/' ? std::string_view(frame_id).substr(1) : std::string_view(frame_id);
  return f == map_frame;
}

common::Result<RosPlanQuery> checkPlanRequest(const ros2::PoseStamped& start,
                                              const ros2::PoseStamped& goal, double tolerance,
                                              const common::PreparedMap& map,
                                              const std::string& map_frame, double goal_clearance) {
  if (Status s = checkPose(start, "start", map_frame); !s) return s;
  if (Status s = checkPose(goal, "goal", map_frame); !s) return s;
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    return Status{StatusCode::InvalidRequest,
                  "tolerance: must be a finite number >= 0 (got " + numberText(tolerance) + ")"};
  }
  auto q = unitOrientation(goal.pose.orientation, "goal.pose.orientation");
  if (!q) return q.status();

  RosPlanQuery out;
  out.start = {start.pose.position.x, start.pose.position.y};
  out.requested_goal = {goal.pose.position.x, goal.pose.position.y};
  out.goal = out.requested_goal;
  out.goal_orientation = q.value();
  const common::Bounds& area = map.map().bounds;
  if (!area.contains(out.start)) {
    return Status{StatusCode::StartNotFree,
                  "start " + pointText(out.start) + " is outside the map " + rect(area)};
  }
  if (!area.contains(out.goal)) {
    return Status{StatusCode::GoalNotFree,
                  "goal " + pointText(out.goal) + " is outside the map " + rect(area)};
  }
  if (!map.isFree(out.goal)) {
    const auto moved = nearestFreeWithin(map, out.goal, tolerance, goal_clearance);
    if (!moved) {
      return Status{StatusCode::GoalNotFree,
                    "goal " + pointText(out.goal) +
                        " is not free (an obstacle, grown by the robot radius, or the map "
                        "edge) and no free point lies within the tolerance of " +
                        numberText(tolerance) + " m"};
    }
    out.goal = *moved;
    out.goal_moved = true;
  }
  return out;
}

}  // namespace hppm::server::ros2face
