// hppmd's ROS 2 face end to end: the real hppmd (--ros2) and a stand-in ROS 2 node in plain
// Cyclone C (ros2_node.hpp) on one loopback domain. The node publishes a real map (TurtleBot3
// World, tests/data/maps/real) as nav_msgs/OccupancyGrid, waits until hppmd holds it, calls
// nav_msgs/srv/GetPlan with good and bad requests, reads /plan, and checks every path
// exactly on the grid (common::GridChecker, on the grid the node loaded itself).
//
// DDS domain ids: tests/system/test_ros2_system.cpp uses 210-219 (one per test).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "eventually.hpp"
#include "hppm/common/grid_check.hpp"
#include "hppm/common/grid_import.hpp"
#include "hppm/dds/entities.hpp"
#include "raw_client.hpp"
#include "ros2_node.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using namespace std::chrono_literals;
using ros2node::Node;
using ros2node::PathOut;
using ros2node::Pose2;

constexpr double kRobotRadius = 0.1;

const common::OccupancyGrid& turtlebotGrid() {
  static const common::OccupancyGrid grid = [] {
    auto g = common::loadMapServerMap(std::string(HPPM_TEST_DATA_DIR) +
                                      "/maps/real/robotis-turtlebot3_world/map.yaml");
    EXPECT_TRUE(g) << g.status().toString();
    if (!g) return common::OccupancyGrid{};
    // nav_msgs/MapMetaData carries the resolution as float32 (rosGrid below), so the grid
    // hppmd holds has float(0.05) cells; the paths are checked on that grid, not on one whose
    // cells drift by up to ~1.5e-7 m from it across the map.
    common::OccupancyGrid out = g.value();
    out.resolution = static_cast<double>(static_cast<float>(out.resolution));
    return out;
  }();
  return grid;
}

// The map as map_server publishes it: trinary 0 / 100 / -1 in ROS order.
ros2node::Grid rosGrid(const common::OccupancyGrid& g) {
  ros2node::Grid out;
  out.width = g.width;
  out.height = g.height;
  out.resolution = static_cast<float>(g.resolution);
  out.origin_x = g.origin.x;
  out.origin_y = g.origin.y;
  out.data = common::occupancyValues(g);
  return out;
}

std::string writeConfig(std::uint32_t domain, const std::string& ros2_section) {
  return writeLogDirFile("ros2-" + std::to_string(domain) + ".json",
                         std::string(R"({"status_period_ms": 50, "workers": 2, "ros2": )") +
                             R"({"enabled": true, "robot_radius_m": 0.1)" +
                             (ros2_section.empty() ? "" : ", ") + ros2_section + "}}");
}

ServerOptions serverOptions(std::uint32_t domain, const std::string& ros2_section = "") {
  ServerOptions o;
  o.domain = domain;
  o.config = writeConfig(domain, ros2_section);
  o.maps = "";
  return o;
}

// hppm's own registry topic: the version of `id` hppmd holds (waits for >= `version`).
bool awaitHeld(std::uint32_t domain, const std::string& id, std::uint32_t version,
               std::chrono::milliseconds timeout = 30s) {
  auto p = dds::Participant::create(domain);
  if (!p) return false;
  auto r = dds::Reader<dds::MapEntryMsg>::create(p.value());
  if (!r) return false;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    for (auto& in : r.value().take()) {
      if (in.status && in.msg.map.name == id && in.msg.version >= version) return true;
    }
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

// hppm's status topic: waits until last_failure contains `needle`.
std::string awaitFailure(std::uint32_t domain, const std::string& needle,
                         std::chrono::milliseconds timeout = 10s) {
  auto p = dds::Participant::create(domain);
  if (!p) return "(no participant)";
  auto r = dds::Reader<dds::ServerStatusMsg>::create(p.value());
  if (!r) return "(no reader)";
  std::string last;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    for (auto& in : r.value().take()) {
      if (in.status) last = in.msg.last_failure;
    }
    if (last.find(needle) != std::string::npos) return last;
    std::this_thread::sleep_for(5ms);
  }
  return "(not found; last: \"" + last + "\")";
}

double yaw(double qz, double qw) {
  return 2.0 * std::atan2(qz, qw);
}

// Everything a GetPlan caller may rely on, and the path exactly valid on the grid.
void expectValidPlan(const PathOut& p, const Pose2& start, const Pose2& goal, bool goal_exact,
                     const common::GridChecker& checker) {
  ASSERT_GE(p.poses.size(), 2u);
  EXPECT_EQ(p.frame, "map");
  EXPECT_GT(p.stamp_sec, 1600000000);  // the ROS (system) clock, not 0
  EXPECT_EQ(p.poses.front().x, start.x);
  EXPECT_EQ(p.poses.front().y, start.y);
  if (goal_exact) {
    EXPECT_EQ(p.poses.back().x, goal.x);
    EXPECT_EQ(p.poses.back().y, goal.y);
  }
  common::Polyline line;
  for (std::size_t i = 0; i < p.poses.size(); ++i) {
    const auto& q = p.poses[i];
    EXPECT_EQ(q.frame, "map");
    EXPECT_NEAR(q.qx * q.qx + q.qy * q.qy + q.qz * q.qz + q.qw * q.qw, 1.0, 1e-12);
    EXPECT_EQ(q.qx, 0.0);
    EXPECT_EQ(q.qy, 0.0);
    line.push_back({q.x, q.y});
    if (i + 1 < p.poses.size()) {
      const double dx = p.poses[i + 1].x - q.x, dy = p.poses[i + 1].y - q.y;
      if (dx != 0.0 || dy != 0.0) {
        const double d = std::remainder(yaw(q.qz, q.qw) - std::atan2(dy, dx), 2.0 * M_PI);
        EXPECT_NEAR(d, 0.0, 1e-9) << "pose " << i << " is not oriented along the travel";
      }
      EXPECT_LE(std::hypot(dx, dy), 0.05 + 1e-9) << "pose spacing (ros2.path_spacing_m)";
    }
  }
  const double n = std::hypot(goal.qz, goal.qw);
  EXPECT_NEAR(p.poses.back().qz, goal.qz / n, 1e-12) << "the goal keeps its orientation";
  EXPECT_NEAR(p.poses.back().qw, goal.qw / n, 1e-12);
  const auto st = checker.checkPath(line, kRobotRadius);
  EXPECT_TRUE(st) << st.toString();
}

Pose2 at(double x, double y, double yaw_rad = 0.0, std::string frame = "map") {
  return {x, y, std::sin(0.5 * yaw_rad), std::cos(0.5 * yaw_rad), std::move(frame)};
}

}  // namespace

TEST(Ros2System, MapInGetPlanGoodAndBadRequestsPathsOut) {
  constexpr std::uint32_t kDomain = 210;
  ServerProcess server(serverOptions(kDomain));
  ASSERT_TRUE(server.start()) << server.error();
  Node node({kDomain});
  ASSERT_TRUE(node.ok());
  const common::GridChecker checker(turtlebotGrid(), common::UnknownPolicy::Obstacle);

  // The service pairs its endpoints as rmw_cyclonedds does: one serviceid on both.
  ASSERT_TRUE(node.waitForService(30s)) << server.log();
  const auto readers = node.matchedServiceIds(true);
  const auto writers = node.matchedServiceIds(false);
  ASSERT_EQ(readers.size(), 1u);
  ASSERT_EQ(writers.size(), 1u);
  EXPECT_FALSE(readers[0].empty());
  EXPECT_EQ(readers[0], writers[0]);

  // Before any map: an empty path, the reason in the log.
  auto early = node.call(at(-2.0, -0.5), at(2.0, 0.5), 0.0F);
  ASSERT_TRUE(early) << server.log();
  EXPECT_TRUE(early->poses.empty());

  ASSERT_TRUE(node.publishMap(rosGrid(turtlebotGrid())));
  ASSERT_TRUE(awaitHeld(kDomain, "ros/map", 1)) << server.log();
  ASSERT_TRUE(eventually([&] { return node.planPublishers() > 0; }));

  // Good requests across the arena, between the pillars.
  const std::vector<std::pair<Pose2, Pose2>> good = {
      {at(-2.0, -0.5, 0.3), at(2.0, 0.5, 1.0)},
      {at(-1.5, 1.7), at(1.5, -1.5, -2.0)},
      {at(-0.6, 0.6, 3.0), at(0.6, -0.6, 0.0)},
      {at(0.5, 2.0), at(-0.5, -2.0, M_PI / 2)},
  };
  std::vector<PathOut> replies;
  for (const auto& [s, g] : good) {
    auto r = node.call(s, g, 0.0F);
    ASSERT_TRUE(r) << "no reply; log:\n" << server.log();
    SCOPED_TRACE("from (" + std::to_string(s.x) + ", " + std::to_string(s.y) + ")");
    expectValidPlan(*r, s, g, true, checker);
    replies.push_back(std::move(*r));
  }
  // Every successful plan also went out on /plan, in order: the reply's poses, and valid on
  // the grid as read from /plan.
  const auto plans = node.awaitPlans(good.size(), 10s);
  ASSERT_EQ(plans.size(), good.size());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    SCOPED_TRACE("plan " + std::to_string(i) + " on /plan");
    expectValidPlan(plans[i], good[i].first, good[i].second, true, checker);
    ASSERT_EQ(plans[i].poses.size(), replies[i].poses.size());
    for (std::size_t k = 0; k < plans[i].poses.size(); ++k) {
      EXPECT_EQ(plans[i].poses[k].x, replies[i].poses[k].x);
      EXPECT_EQ(plans[i].poses[k].y, replies[i].poses[k].y);
    }
  }

  // A goal inside a pillar (centre (0, 0)): moved to the nearest free point within the
  // tolerance, keeping its orientation; without tolerance, refused.
  const Pose2 pillar = at(0.0, 0.0, 0.7);
  auto moved = node.call(at(-2.0, -0.5), pillar, 0.5F);
  ASSERT_TRUE(moved);
  expectValidPlan(*moved, at(-2.0, -0.5), pillar, false, checker);
  ASSERT_FALSE(moved->poses.empty());
  const auto& end = moved->poses.back();
  EXPECT_GT(std::hypot(end.x, end.y), 0.2);
  EXPECT_LE(std::abs(end.x), 0.5 + 1e-9);
  EXPECT_LE(std::abs(end.y), 0.5 + 1e-9);
  EXPECT_TRUE(checker.pointFree({end.x, end.y}, kRobotRadius));
  auto strict = node.call(at(-2.0, -0.5), pillar, 0.0F);
  ASSERT_TRUE(strict);
  EXPECT_TRUE(strict->poses.empty());

  // Bad requests: an empty path each (never a timeout), the reason logged and on hppm's
  // status topic.
  struct Bad {
    Pose2 start, goal;
    float tolerance;
    std::string reason;  // in the log and in ServerStatus::last_failure
  };
  const std::vector<Bad> bad = {
      {at(-20.0, 0.0), at(2.0, 0.5), 0.0F, "is outside the map"},
      {at(-6.0, 0.0), at(2.0, 0.5), 0.0F, "start_not_free"},  // unknown space
      {at(0.0, 0.0), at(2.0, 0.5), 0.0F, "start_not_free"},   // in a pillar
      {at(-2.0, -0.5, 0.0, "odom"), at(2.0, 0.5), 0.0F, "frame only (no tf)"},
      {at(NAN, -0.5), at(2.0, 0.5), 0.0F, "start.pose.position.x: must be finite"},
      {at(-2.0, -0.5), at(2.0, 0.5), -1.0F, "tolerance: must be a finite number >= 0"},
      {at(-2.0, -0.5), at(2.0, 0.5, 0.0, "base_link"), 0.0F, "goal.header.frame_id"},
  };
  for (const auto& b : bad) {
    auto r = node.call(b.start, b.goal, b.tolerance);
    ASSERT_TRUE(r) << b.reason << ": no reply";
    EXPECT_TRUE(r->poses.empty()) << b.reason;
    EXPECT_EQ(r->frame, "map");
    const std::string failure = awaitFailure(kDomain, b.reason);
    EXPECT_NE(failure.find(b.reason), std::string::npos) << failure;
    EXPECT_NE(server.log().find(b.reason), std::string::npos) << b.reason;
  }
  EXPECT_NE(server.log().find("no map received on /map yet"), std::string::npos);
  const auto rest = node.takePlans();  // the tolerance plan only
  ASSERT_EQ(rest.size(), 1u);
  expectValidPlan(rest[0], at(-2.0, -0.5), pillar, false, checker);
  EXPECT_EQ(rest[0].poses.back().x, moved->poses.back().x);
  EXPECT_EQ(rest[0].poses.back().y, moved->poses.back().y);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(Ros2System, EveryMapMessageIsANewVersionAndBadMapsAreRefused) {
  constexpr std::uint32_t kDomain = 211;
  ServerProcess server(serverOptions(kDomain));
  ASSERT_TRUE(server.start()) << server.error();
  Node node({kDomain});
  ASSERT_TRUE(node.ok());
  ASSERT_TRUE(node.waitForService(30s));
  auto grid = rosGrid(turtlebotGrid());
  ASSERT_TRUE(node.publishMap(grid));
  ASSERT_TRUE(awaitHeld(kDomain, "ros/map", 1)) << server.log();
  auto open = node.call(at(-2.0, -0.5), at(2.0, 0.5), 0.0F);
  ASSERT_TRUE(open);
  EXPECT_FALSE(open->poses.empty());

  // Version 2: a wall across the arena at x = 0.4 (column 208): no path from left to right,
  // the reason (no_path) on the status topic.
  common::OccupancyGrid walled = turtlebotGrid();
  for (std::uint32_t row = 0; row < walled.height; ++row) {
    walled.cells[walled.index(208, row)] = common::CellState::Occupied;
  }
  ASSERT_TRUE(node.publishMap(rosGrid(walled)));
  ASSERT_TRUE(awaitHeld(kDomain, "ros/map", 2)) << server.log();
  auto blocked = node.call(at(-2.0, -0.5), at(2.0, 0.5), 0.0F);
  ASSERT_TRUE(blocked);
  EXPECT_TRUE(blocked->poses.empty());
  const std::string why = awaitFailure(kDomain, "no_path");
  EXPECT_NE(why.find("no_path"), std::string::npos) << why;
  const common::GridChecker wall_checker(walled, common::UnknownPolicy::Obstacle);
  auto same_side = node.call(at(-2.0, -0.5), at(-0.5, 1.8), 0.0F);
  ASSERT_TRUE(same_side);
  expectValidPlan(*same_side, at(-2.0, -0.5), at(-0.5, 1.8), true, wall_checker);

  // Refused maps keep version 2 and say why.
  auto rotated = grid;
  rotated.origin_qz = std::sin(0.25);
  rotated.origin_qw = std::cos(0.25);
  ASSERT_TRUE(node.publishMap(rotated));
  EXPECT_NE(awaitFailure(kDomain, "rotated grids are not supported").find("rotated"),
            std::string::npos);
  auto odom = grid;
  odom.frame = "odom";
  ASSERT_TRUE(node.publishMap(odom));
  EXPECT_NE(awaitFailure(kDomain, "takes maps in \"map\" only").find("odom"), std::string::npos);
  auto short_data = grid;
  short_data.data.pop_back();
  ASSERT_TRUE(node.publishMap(short_data));
  EXPECT_NE(awaitFailure(kDomain, "data: expected").find("data"), std::string::npos);
  auto bad_value = grid;
  bad_value.data[5] = -7;
  ASSERT_TRUE(node.publishMap(bad_value));
  EXPECT_NE(awaitFailure(kDomain, "data[5]").find("data[5]"), std::string::npos);
  // Still version 2: the wall still blocks.
  auto still = node.call(at(-2.0, -0.5), at(2.0, 0.5), 0.0F);
  ASSERT_TRUE(still);
  EXPECT_TRUE(still->poses.empty());
  EXPECT_FALSE(awaitHeld(kDomain, "ros/map", 3, 500ms));
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(Ros2System, RvizGoalFlowAndHppmPathsOnPlan) {
  constexpr std::uint32_t kDomain = 212;
  ServerProcess server(serverOptions(
      kDomain,
      R"("goal_topic": "/goal_pose", "goal_tolerance_m": 0.3, "publish_all_plans": true)"));
  ASSERT_TRUE(server.start()) << server.error();
  Node node({kDomain});
  ASSERT_TRUE(node.ok());
  const common::GridChecker checker(turtlebotGrid(), common::UnknownPolicy::Obstacle);
  ASSERT_TRUE(node.publishMap(rosGrid(turtlebotGrid())));
  ASSERT_TRUE(awaitHeld(kDomain, "ros/map", 1)) << server.log();
  ASSERT_TRUE(eventually([&] { return node.planPublishers() > 0; }));

  // A goal before any start pose: logged, nothing planned.
  ASSERT_TRUE(node.publishGoal(at(2.0, 0.5)));
  EXPECT_NE(awaitFailure(kDomain, "no start pose received on /initialpose").find("initialpose"),
            std::string::npos);

  // RViz: "2D Pose Estimate", then "2D Goal Pose" (twice: the second plan starts at the
  // same start pose).
  ASSERT_TRUE(node.publishStart(at(-2.0, -0.5)));
  // The start and goal topics are separate readers: no order between them on the wire.
  ASSERT_TRUE(eventually(
      [&] { return server.log().find("ros2 start pose on /initialpose") != std::string::npos; }));
  ASSERT_TRUE(node.publishGoal(at(2.0, 0.5, 1.0)));
  auto plans = node.awaitPlans(1, 30s);
  ASSERT_EQ(plans.size(), 1u) << server.log();
  expectValidPlan(plans[0], at(-2.0, -0.5), at(2.0, 0.5, 1.0), true, checker);
  ASSERT_TRUE(node.publishGoal(at(0.0, 0.05, -1.0)));  // in a pillar: the 0.3 m tolerance
  plans = node.awaitPlans(1, 30s);
  ASSERT_EQ(plans.size(), 1u) << server.log();
  expectValidPlan(plans[0], at(-2.0, -0.5), at(0.0, 0.05, -1.0), false, checker);
  // A goal in another frame: refused, nothing published.
  ASSERT_TRUE(node.publishGoal(at(1.0, 1.0, 0.0, "odom")));
  EXPECT_NE(awaitFailure(kDomain, "goal.header.frame_id is \"odom\"").find("odom"),
            std::string::npos);

  // publish_all_plans: an hppm-protocol request on ros/map shows on /plan as well.
  RawClient hppm(kDomain);
  ASSERT_TRUE(hppm.ok()) << hppm.error();
  const auto seq = hppm.send("ros/map", {-1.5, 1.7}, {1.5, -1.5});
  ASSERT_NE(seq, 0u);
  const auto& replies = hppm.collect(1);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies.begin()->second.result.status, common::StatusCode::Ok)
      << replies.begin()->second.result.message;
  plans = node.awaitPlans(1, 10s);
  ASSERT_EQ(plans.size(), 1u);
  ASSERT_GE(plans[0].poses.size(), 2u);
  // An hppm request has no goal orientation: the last pose keeps the last direction.
  const auto& last = plans[0].poses[plans[0].poses.size() - 1];
  const auto& before = plans[0].poses[plans[0].poses.size() - 2];
  expectValidPlan(plans[0], at(-1.5, 1.7),
                  at(1.5, -1.5, std::atan2(last.y - before.y, last.x - before.x)), true, checker);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(Ros2System, ClientsAreAnsweredByGuidWithAndWithoutClientIds) {
  constexpr std::uint32_t kDomain = 213;
  ServerProcess server(serverOptions(kDomain));
  ASSERT_TRUE(server.start()) << server.error();
  Node a({kDomain});
  Node b({kDomain, "/hppm/get_plan", false});  // an rmw without "clientid" user data
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_TRUE(a.publishMap(rosGrid(turtlebotGrid())));
  ASSERT_TRUE(awaitHeld(kDomain, "ros/map", 1)) << server.log();
  ASSERT_TRUE(a.waitForService(30s));
  ASSERT_TRUE(b.waitForService(30s));
  // Interleaved requests from both clients: each gets exactly its own replies (by guid and
  // seq), the other's replies reach it too and are skipped, as rmw_cyclonedds does.
  const auto a1 = a.sendRequest(at(-2.0, -0.5), at(2.0, 0.5), 0.0F);
  const auto b1 = b.sendRequest(at(-1.5, 1.7), at(1.5, -1.5), 0.0F);
  const auto a2 = a.sendRequest(at(0.0, 0.0), at(2.0, 0.5), 0.0F);  // start in a pillar
  const auto b2 = b.sendRequest(at(-0.6, 0.6), at(0.6, -0.6), 0.0F);
  auto ra2 = a.awaitReply(a2, 30s);
  auto ra1 = a.awaitReply(a1, 30s);
  auto rb1 = b.awaitReply(b1, 30s);
  auto rb2 = b.awaitReply(b2, 30s);
  ASSERT_TRUE(ra1 && ra2 && rb1 && rb2) << server.log();
  EXPECT_EQ(ra1->poses.back().x, 2.0);
  EXPECT_TRUE(ra2->poses.empty());
  EXPECT_EQ(rb1->poses.front().x, -1.5);
  EXPECT_EQ(rb2->poses.back().x, 0.6);
  // Each also receives the other's two replies, and skips them.
  EXPECT_TRUE(eventually([&] {
    a.drainReplies();
    return a.foreignReplies() >= 2;
  })) << a.foreignReplies();
  EXPECT_TRUE(eventually([&] {
    b.drainReplies();
    return b.foreignReplies() >= 2;
  })) << b.foreignReplies();
  EXPECT_NE(a.guid(), b.guid());
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(Ros2System, MapsOverTheCellLimitAreRefused) {
  constexpr std::uint32_t kDomain = 214;
  ServerProcess server(serverOptions(kDomain, R"("max_cells": 100000, "map_id": "robot/map")"));
  ASSERT_TRUE(server.start()) << server.error();
  Node node({kDomain});
  ASSERT_TRUE(node.ok());
  ASSERT_TRUE(node.publishMap(rosGrid(turtlebotGrid())));  // 147456 cells
  const std::string why = awaitFailure(kDomain, "exceeds ros2.max_cells");
  EXPECT_NE(why.find("request_too_large"), std::string::npos) << why;
  ASSERT_TRUE(node.waitForService(30s));
  auto r = node.call(at(-2.0, -0.5), at(2.0, 0.5), 0.0F);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->poses.empty());
  EXPECT_NE(awaitFailure(kDomain, "no map received").find("robot/map"), std::string::npos);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

}  // namespace hppm::test
