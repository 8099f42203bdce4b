// The DDS-free parts of hppmd's ROS 2 face (server/src/ros2): the "ros2" config section, the
// nav_msgs/Path built from a planned polyline, GetPlan's goal tolerance and the request
// checks. No DDS entity is created here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "hppm/server/config.hpp"
#include "ros2/goal_tolerance.hpp"
#include "ros2/request_check.hpp"
#include "ros2/ros_path.hpp"

using namespace hppm;
using namespace hppm::server::ros2face;
using common::StatusCode;
using common::Vec2;

namespace {

std::shared_ptr<const common::PreparedMap> prepared(common::Map m) {
  auto r = common::PreparedMap::build(std::move(m));
  EXPECT_TRUE(r) << r.status().toString();
  return r.value();
}

// 10 x 10 m, robot radius 0.5, three obstacles.
std::shared_ptr<const common::PreparedMap> roomMap() {
  common::Map m;
  m.name = "room";
  m.bounds = {{0.0, 0.0}, {10.0, 10.0}};
  m.robot_radius = 0.5;
  m.circles = {{5.0, 5.0, 1.0}, {6.4, 5.0, 0.6}, {2.0, 8.0, 0.3}};
  return prepared(m);
}

ros2::PoseStamped pose(double x, double y, std::string frame = "map") {
  ros2::PoseStamped p;
  p.header.frame_id = std::move(frame);
  p.pose.position = {x, y, 0.0};
  return p;
}

std::size_t propertyCases() {
  const char* env = std::getenv("HPPM_PROPERTY_CASES");
  return env ? std::strtoul(env, nullptr, 10) : 20;
}

}  // namespace

// ---- config -------------------------------------------------------------------------------

TEST(Ros2Config, DefaultsAreValidAndOff) {
  auto r = server::parseConfig("{}");
  ASSERT_TRUE(r) << r.status().toString();
  const auto& c = r.value().ros2;
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.map_topic, "/map");
  EXPECT_EQ(c.plan_service, "/hppm/get_plan");
  EXPECT_EQ(c.plan_topic, "/plan");
  EXPECT_EQ(c.frame_id, "map");
  EXPECT_EQ(c.map_id, "ros/map");
}

TEST(Ros2Config, RepositoryConfigHasTheSection) {
  auto r = server::loadConfigFile(std::string(HPPM_SOURCE_DIR) + "/config/hppmd.json");
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_FALSE(r.value().ros2.enabled);
  EXPECT_EQ(r.value().ros2.goal_topic, "");
}

TEST(Ros2Config, ReadsEveryField) {
  auto r = server::parseConfig(R"({"ros2": {
      "enabled": true, "map_topic": "/robot1/map", "map_id": "r1", "frame_id": "world",
      "robot_radius_m": 0.3, "occupied_threshold": 90, "free_threshold": 10,
      "unknown": "free", "cover_tolerance_m": 0.02, "max_cells": 1000000,
      "plan_service": "planner/get_plan", "strategy": "paper", "deadline_ms": 1500,
      "reply_wait_ms": 200, "plan_topic": "", "publish_all_plans": true,
      "path_spacing_m": 0, "goal_topic": "/goal_pose", "start_topic": "/amcl_pose",
      "goal_tolerance_m": 0.25, "_comment": "x"}})");
  ASSERT_TRUE(r) << r.status().toString();
  const auto& c = r.value().ros2;
  EXPECT_TRUE(c.enabled);
  EXPECT_EQ(c.map_topic, "/robot1/map");
  EXPECT_EQ(c.map_id, "r1");
  EXPECT_EQ(c.frame_id, "world");
  EXPECT_EQ(c.robot_radius_m, 0.3);
  EXPECT_EQ(c.occupied_threshold, 90u);
  EXPECT_EQ(c.free_threshold, 10u);
  EXPECT_EQ(c.unknown, "free");
  EXPECT_EQ(c.cover_tolerance_m, 0.02);
  EXPECT_EQ(c.max_cells, 1000000u);
  EXPECT_EQ(c.plan_service, "planner/get_plan");
  EXPECT_EQ(c.strategy, common::Strategy::Paper);
  EXPECT_EQ(c.deadline_ms, 1500.0);
  EXPECT_EQ(c.reply_wait_ms, 200u);
  EXPECT_EQ(c.plan_topic, "");
  EXPECT_TRUE(c.publish_all_plans);
  EXPECT_EQ(c.path_spacing_m, 0.0);
  EXPECT_EQ(c.goal_topic, "/goal_pose");
  EXPECT_EQ(c.start_topic, "/amcl_pose");
  EXPECT_EQ(c.goal_tolerance_m, 0.25);
}

TEST(Ros2Config, ErrorsNameTheJsonPath) {
  auto err = [](const std::string& section) {
    auto r = server::parseConfig("{\"ros2\": " + section + "}");
    EXPECT_FALSE(r) << section;
    return r ? std::string() : r.status().message();
  };
  EXPECT_EQ(err("[]").rfind("ros2: must be an object", 0), 0u);
  EXPECT_EQ(err(R"({"enabeld": true})").rfind("ros2.enabeld: unknown key", 0), 0u);
  EXPECT_EQ(err(R"({"enabled": 1})").rfind("ros2.enabled: must be true or false", 0), 0u);
  EXPECT_EQ(err(R"({"map_topic": "/map/"})").rfind("ros2.map_topic: ", 0), 0u);
  EXPECT_EQ(err(R"({"plan_service": "/get plan"})").rfind("ros2.plan_service: ", 0), 0u);
  EXPECT_EQ(err(R"({"goal_topic": "/goal_pose", "start_topic": ""})").rfind("ros2.start_topic", 0),
            0u);
  EXPECT_EQ(err(R"({"map_id": ""})").rfind("ros2.map_id: ", 0), 0u);
  EXPECT_EQ(err(R"({"map_id": "../etc"})").rfind("ros2.map_id: ", 0), 0u);
  EXPECT_EQ(err(R"({"map_id": "ros map"})").rfind("ros2.map_id: ", 0), 0u);
  EXPECT_EQ(err(R"({"frame_id": "/map"})").rfind("ros2.frame_id: ", 0), 0u);
  EXPECT_EQ(err(R"({"robot_radius_m": -1})").rfind("ros2.robot_radius_m: ", 0), 0u);
  EXPECT_EQ(
      err(R"({"occupied_threshold": 50, "free_threshold": 50})").rfind("ros2.free_threshold", 0),
      0u);
  EXPECT_EQ(err(R"({"occupied_threshold": 101})").rfind("ros2.occupied_threshold", 0), 0u);
  EXPECT_EQ(err(R"({"unknown": "maybe"})").rfind("ros2.unknown: ", 0), 0u);
  EXPECT_EQ(err(R"({"max_cells": 0})").rfind("ros2.max_cells: ", 0), 0u);
  EXPECT_EQ(err(R"({"strategy": "fast"})").rfind("ros2.strategy: ", 0), 0u);
  EXPECT_EQ(err(R"({"reply_wait_ms": -5})").rfind("ros2.reply_wait_ms: ", 0), 0u);
  EXPECT_EQ(err(R"({"path_spacing_m": "x"})").rfind("ros2.path_spacing_m: ", 0), 0u);
}

TEST(Ros2Config, FlagEnablesTheFace) {
  auto cli = server::parseCommandLine({"--ros2"});
  ASSERT_TRUE(cli) << cli.status().toString();
  server::ServerConfig c;
  ASSERT_TRUE(server::applyCommandLine(cli.value(), c));
  EXPECT_TRUE(c.ros2.enabled);
  EXPECT_NE(server::usageText().find("--ros2"), std::string::npos);
}

// ---- orientation and paths ----------------------------------------------------------------

TEST(Ros2Path, YawQuaternionRoundTrip) {
  for (double yaw : {0.0, 0.5, -1.0, 3.0, -3.1}) {
    EXPECT_NEAR(quaternionYaw(yawToQuaternion(yaw)), yaw, 1e-12);
  }
  const auto q = yawToQuaternion(M_PI / 2);
  EXPECT_NEAR(q.z, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-15);
}

TEST(Ros2Path, OrientationsAreCheckedAndNormalised) {
  auto q = unitOrientation({0.0, 0.0, 0.0, 2.0}, "goal.pose.orientation");
  ASSERT_TRUE(q);
  EXPECT_EQ(q.value().w, 1.0);
  auto zero = unitOrientation({0.0, 0.0, 0.0, 0.0}, "goal.pose.orientation");
  ASSERT_FALSE(zero);
  EXPECT_EQ(zero.status().code(), StatusCode::InvalidRequest);
  EXPECT_NE(zero.status().message().find("goal.pose.orientation"), std::string::npos);
  EXPECT_FALSE(unitOrientation({0.0, 0.0, NAN, 1.0}, "q"));
}

TEST(Ros2Path, PosesFollowTheSegmentsAndTheGoalKeepsItsOrientation) {
  const common::Polyline path = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.25}};
  const ros2::Quaternion goal_q = yawToQuaternion(-2.0);
  const ros2::Time stamp{10, 20};
  const ros2::Path p = toRosPath(path, goal_q, "map", stamp, 0.3, 1000);
  // Segment 0 (length 1) in 4 parts, segment 1 (0.25) in 1, plus the goal: 6 poses.
  ASSERT_EQ(p.poses.size(), 6u);
  EXPECT_EQ(p.header.frame_id, "map");
  EXPECT_EQ(p.header.stamp.sec, 10);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(p.poses[i].pose.position.x, 0.25 * static_cast<double>(i));
    EXPECT_EQ(p.poses[i].pose.position.y, 0.0);
    EXPECT_NEAR(quaternionYaw(p.poses[i].pose.orientation), 0.0, 1e-15);
    EXPECT_EQ(p.poses[i].header.frame_id, "map");
    EXPECT_EQ(p.poses[i].header.stamp.nanosec, 20u);
  }
  EXPECT_EQ(p.poses[4].pose.position.x, 1.0);
  EXPECT_NEAR(quaternionYaw(p.poses[4].pose.orientation), M_PI / 2, 1e-15);
  EXPECT_EQ(p.poses[5].pose.position.y, 0.25);
  EXPECT_EQ(p.poses[5].pose.orientation.z, goal_q.z);
  EXPECT_EQ(p.poses[5].pose.orientation.w, goal_q.w);
  EXPECT_EQ(positionsOf(p).front(), path.front());
  EXPECT_EQ(positionsOf(p).back(), path.back());
}

TEST(Ros2Path, SpacingZeroGivesTheVerticesOnly) {
  const common::Polyline path = {{0.0, 0.0}, {3.0, 4.0}, {3.0, 9.0}};
  const auto p = toRosPath(path, {}, "map", {}, 0.0, 100);
  EXPECT_EQ(positionsOf(p), path);
}

TEST(Ros2Path, ZeroLengthSegmentsBorrowTheNextDirection) {
  const common::Polyline path = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 1.0}, {0.0, 1.0}};
  const auto p = toRosPath(path, yawToQuaternion(1.0), "map", {}, 0.0, 100);
  ASSERT_EQ(p.poses.size(), 4u);
  EXPECT_NEAR(quaternionYaw(p.poses[0].pose.orientation), M_PI / 2, 1e-15);
  EXPECT_NEAR(quaternionYaw(p.poses[1].pose.orientation), M_PI / 2, 1e-15);
  EXPECT_NEAR(quaternionYaw(p.poses[2].pose.orientation), M_PI / 2, 1e-15);  // last motion
  EXPECT_NEAR(quaternionYaw(p.poses[3].pose.orientation), 1.0, 1e-15);       // the goal's
}

TEST(Ros2Path, TooManyPosesWidensTheSpacing) {
  const common::Polyline path = {{0.0, 0.0}, {100.0, 0.0}};
  const auto p = toRosPath(path, {}, "map", {}, 0.01, 50);
  EXPECT_LE(p.poses.size(), 50u);
  EXPECT_GE(p.poses.size(), 2u);
  EXPECT_EQ(positionsOf(p).back(), path.back());
}

// ---- tolerance ----------------------------------------------------------------------------

TEST(Ros2Tolerance, FreeGoalIsKept) {
  auto map = roomMap();
  EXPECT_EQ(nearestFreeWithin(*map, {1.0, 1.0}, 0.0), (Vec2{1.0, 1.0}));
  EXPECT_EQ(nearestFreeWithin(*map, {1.0, 1.0}, 1.0), (Vec2{1.0, 1.0}));
}

TEST(Ros2Tolerance, GoalInAnObstacleMovesRadiallyOut) {
  auto map = roomMap();
  // Grown circle at (2, 8) has radius 0.8: from (2, 7.5) the nearest free point is (2, 7.2).
  const auto p = nearestFreeWithin(*map, {2.0, 7.5}, 0.5);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 2.0, 1e-9);
  EXPECT_NEAR(p->y, 7.2, 1e-8);
  EXPECT_TRUE(map->isFree(*p));
  EXPECT_FALSE(nearestFreeWithin(*map, {2.0, 7.5}, 0.0));
  // The window corner (2.2, 7.3) is 0.73 from the centre: nothing free within 0.2.
  EXPECT_FALSE(nearestFreeWithin(*map, {2.0, 7.5}, 0.2));
}

TEST(Ros2Tolerance, WindowIsASquareInXAndY) {
  auto map = roomMap();
  // Inside the grown circle at (5, 5), r 1.5: straight out needs 1.5, but |dx|, |dy| <= 1.1
  // allows the diagonal (1.06, 1.06) from the centre.
  const auto p = nearestFreeWithin(*map, {5.0, 5.0}, 1.1);
  ASSERT_TRUE(p);
  EXPECT_LE(std::abs(p->x - 5.0), 1.1 + 1e-8);
  EXPECT_LE(std::abs(p->y - 5.0), 1.1 + 1e-8);
  EXPECT_TRUE(map->isFree(*p));
  EXPECT_NEAR(common::distance(*p, {5.0, 5.0}), 1.5, 1e-8);
}

TEST(Ros2Tolerance, GoalInTheEdgeBandMovesInside) {
  auto map = roomMap();  // shrunk bounds [0.5, 9.5]^2
  const auto p = nearestFreeWithin(*map, {0.2, 3.0}, 0.5);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->x, 0.5);
  EXPECT_EQ(p->y, 3.0);
}

// The result is free, keeps the clearance, is in the window, and no such point of a fine
// sample is nearer.
TEST(Ros2Tolerance, NearestAgainstSampling) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t cases = propertyCases();
  for (std::size_t k = 0; k < cases; ++k) {
    common::Map m;
    m.name = "t";
    m.bounds = {{0.0, 0.0}, {4.0, 4.0}};
    m.robot_radius = 0.1 * u(rng);
    for (int i = 0; i < 12; ++i) {
      m.circles.push_back({4.0 * u(rng), 4.0 * u(rng), 0.1 + 0.5 * u(rng)});
    }
    auto map = prepared(m);
    const Vec2 g{4.0 * u(rng), 4.0 * u(rng)};
    const double tol = 0.8 * u(rng);
    const double clearance = k % 2 == 0 ? 0.0 : 0.05 * u(rng);
    auto keeps = [&](Vec2 p) {
      const auto& b = map->space().bounds;
      if (!map->isFree(p) || p.x < b.min.x + clearance || p.x > b.max.x - clearance ||
          p.y < b.min.y + clearance || p.y > b.max.y - clearance) {
        return false;
      }
      for (const auto& c : map->space().circles) {
        if (common::distance(p, {c.x, c.y}) <= c.r + clearance) return false;
      }
      return true;
    };
    const auto p = nearestFreeWithin(*map, g, tol, clearance);
    constexpr int kSamples = 120;
    double sampled = INFINITY;
    for (int i = 0; i <= kSamples; ++i) {
      for (int j = 0; j <= kSamples; ++j) {
        const Vec2 s{g.x - tol + 2.0 * tol * i / kSamples, g.y - tol + 2.0 * tol * j / kSamples};
        if (keeps(s)) sampled = std::min(sampled, common::distance(s, g));
      }
    }
    if (map->isFree(g)) {
      EXPECT_EQ(p, g);
      continue;
    }
    if (!p) {
      EXPECT_EQ(sampled, INFINITY) << "case " << k << ": a free point exists at " << sampled;
      continue;
    }
    EXPECT_TRUE(map->isFree(*p)) << "case " << k;
    for (const auto& c : map->space().circles) {
      EXPECT_GT(common::distance(*p, {c.x, c.y}), c.r + clearance * (1.0 - 1e-6)) << "case " << k;
    }
    EXPECT_LE(std::abs(p->x - g.x), tol + 1e-8) << "case " << k;
    EXPECT_LE(std::abs(p->y - g.y), tol + 1e-8) << "case " << k;
    EXPECT_LE(common::distance(*p, g), sampled + 1e-8) << "case " << k;
  }
}

TEST(Ros2Tolerance, ClearanceKeepsTheMovedGoalOffTheRim) {
  auto map = roomMap();
  const auto p = nearestFreeWithin(*map, {2.0, 7.5}, 0.5, 0.05);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->y, 7.15, 1e-8);  // rim at 7.2, 0.05 further out
  // The window corner (2.25, 7.25) is 0.79 from the centre, inside the widened 0.85.
  EXPECT_FALSE(nearestFreeWithin(*map, {2.0, 7.5}, 0.25, 0.05));
  EXPECT_FALSE(nearestFreeWithin(*map, {2.0, 7.5}, 0.5, -1.0));
}

// ---- request checks -----------------------------------------------------------------------

TEST(Ros2Request, GoodRequest) {
  auto map = roomMap();
  auto goal = pose(8.0, 8.0);
  goal.pose.orientation = {0.0, 0.0, 0.0, 3.0};
  auto r = checkPlanRequest(pose(1.0, 1.0), goal, 0.0, *map, "map");
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_EQ(r.value().start, (Vec2{1.0, 1.0}));
  EXPECT_EQ(r.value().goal, (Vec2{8.0, 8.0}));
  EXPECT_FALSE(r.value().goal_moved);
  EXPECT_EQ(r.value().goal_orientation.w, 1.0);
}

TEST(Ros2Request, Frames) {
  auto map = roomMap();
  EXPECT_TRUE(checkPlanRequest(pose(1, 1, "/map"), pose(8, 8, ""), 0.0, *map, "map"));
  auto r = checkPlanRequest(pose(1, 1), pose(8, 8, "odom"), 0.0, *map, "map");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::InvalidRequest);
  EXPECT_EQ(r.status().message(),
            "goal.header.frame_id is \"odom\"; hppmd plans in the \"map\" frame only (no tf)");
  EXPECT_FALSE(checkPlanRequest(pose(1, 1, "base_link"), pose(8, 8), 0.0, *map, "map"));
  EXPECT_TRUE(isMapFrame("world", "world"));
  EXPECT_FALSE(isMapFrame("//map", "map"));
}

TEST(Ros2Request, NonFiniteNumbers) {
  auto map = roomMap();
  auto r = checkPlanRequest(pose(NAN, 1), pose(8, 8), 0.0, *map, "map");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::InvalidRequest);
  EXPECT_NE(r.status().message().find("start.pose.position.x: must be finite"), std::string::npos);
  auto g = pose(8, 8);
  g.pose.orientation.w = INFINITY;
  EXPECT_FALSE(checkPlanRequest(pose(1, 1), g, 0.0, *map, "map"));
  auto t = checkPlanRequest(pose(1, 1), pose(8, 8), NAN, *map, "map");
  ASSERT_FALSE(t);
  EXPECT_NE(t.status().message().find("tolerance"), std::string::npos);
  EXPECT_FALSE(checkPlanRequest(pose(1, 1), pose(8, 8), -0.1, *map, "map"));
}

TEST(Ros2Request, OutsideTheMap) {
  auto map = roomMap();
  auto s = checkPlanRequest(pose(-1, 1), pose(8, 8), 0.0, *map, "map");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.status().code(), StatusCode::StartNotFree);
  EXPECT_NE(s.status().message().find("outside the map [0, 10] x [0, 10]"), std::string::npos);
  auto g = checkPlanRequest(pose(1, 1), pose(8, 12), 5.0, *map, "map");
  ASSERT_FALSE(g);
  EXPECT_EQ(g.status().code(), StatusCode::GoalNotFree);
}

TEST(Ros2Request, BlockedGoalUsesTheTolerance) {
  auto map = roomMap();
  auto r = checkPlanRequest(pose(1, 1), pose(2.0, 7.5), 0.5, *map, "map");
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_TRUE(r.value().goal_moved);
  EXPECT_EQ(r.value().requested_goal, (Vec2{2.0, 7.5}));
  EXPECT_TRUE(map->isFree(r.value().goal));
  auto none = checkPlanRequest(pose(1, 1), pose(2.0, 7.5), 0.1, *map, "map");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.status().code(), StatusCode::GoalNotFree);
  EXPECT_NE(none.status().message().find("within the tolerance of 0.1 m"), std::string::npos);
  // A start in an obstacle is admission's to refuse (StartNotFree there).
  EXPECT_TRUE(checkPlanRequest(pose(5, 5), pose(8, 8), 0.0, *map, "map"));
}
