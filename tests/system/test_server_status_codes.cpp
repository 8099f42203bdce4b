// Server-driven system tests: the precise status of each kind of bad request, and every
// status code end to end through the fault-injecting backend. Domain ids 100-109.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "hppm/common/status.hpp"
#include "raw_client.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using common::StatusCode;
using namespace std::chrono_literals;

StatusCode statusOf(const dds::PlanReplyMsg& r) {
  return r.result.status;
}

TEST(ServerStatusCodes, UnknownMapAndVersionMismatch) {
  ServerProcess server({.domain = 100});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(100);
  ASSERT_TRUE(client.ok()) << client.error();

  const auto s1 = client.send("no-such-map", {0, 0}, {1, 1});
  const auto s2 = client.send("paper-200-s1", {0, 0}, {1, 1}, {}, 0, /*map_version=*/7);
  const auto& replies = client.collect(2);
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(statusOf(replies.at(s1)), StatusCode::UnknownMap) << replies.at(s1).result.message;
  EXPECT_NE(replies.at(s1).result.message.find("no-such-map"), std::string::npos);
  EXPECT_EQ(statusOf(replies.at(s2)), StatusCode::MapVersionMismatch);
  EXPECT_NE(replies.at(s2).result.message.find("held: 1"), std::string::npos)
      << replies.at(s2).result.message;
  EXPECT_TRUE(replies.at(s1).result.path.empty());
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ServerStatusCodes, InvalidRequestsGetTheirPreciseStatus) {
  ServerProcess server({.domain = 101});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(101);
  ASSERT_TRUE(client.ok()) << client.error();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  common::PlannerOptions bad_option;
  bad_option.initial_step = 0.9;  // documented range [0, 0.5]
  const auto s_nan = client.send("paper-200-s1", {nan, 0}, {1, 1});
  const auto s_start = client.send("paper-200-s1", {-0.5, 0.5}, {1, 1});
  const auto s_goal = client.send("paper-200-s1", {0, 0}, {1.5, 1});
  const auto s_option = client.send("paper-200-s1", {0, 0}, {1, 1}, bad_option);
  const auto s_empty = client.send("", {0, 0}, {1, 1});
  const auto& r = client.collect(5);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(statusOf(r.at(s_nan)), StatusCode::InvalidRequest) << r.at(s_nan).result.message;
  EXPECT_NE(r.at(s_nan).result.message.find("start.x"), std::string::npos);
  EXPECT_EQ(statusOf(r.at(s_start)), StatusCode::StartNotFree) << r.at(s_start).result.message;
  EXPECT_EQ(statusOf(r.at(s_goal)), StatusCode::GoalNotFree) << r.at(s_goal).result.message;
  EXPECT_EQ(statusOf(r.at(s_option)), StatusCode::InvalidOption) << r.at(s_option).result.message;
  EXPECT_NE(r.at(s_option).result.message.find("initial_step"), std::string::npos);
  EXPECT_EQ(statusOf(r.at(s_empty)), StatusCode::InvalidRequest) << r.at(s_empty).result.message;
  EXPECT_EQ(server.stop(), 0) << server.log();
  // The malformed sample was logged with its request id.
  EXPECT_NE(server.log().find(dds::toHex(client.id()) + ":" + std::to_string(s_nan)),
            std::string::npos);
}

TEST(ServerStatusCodes, OversizedRequestIsRequestTooLarge) {
  const auto config = writeLogDirFile("oversized.json", R"({"limits": {"max_string_length": 16}})");
  ServerProcess server({.domain = 102, .config = config});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(102);
  ASSERT_TRUE(client.ok()) << client.error();

  const std::string long_id(100, 'm');  // within the IDL bound (128), over the limit (16)
  const auto s_long = client.send(long_id, {0, 0}, {1, 1});
  const auto s_fits = client.send("paper-200-s1", {0, 0}, {1, 1});
  const auto& r = client.collect(2);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(statusOf(r.at(s_long)), StatusCode::RequestTooLarge) << r.at(s_long).result.message;
  EXPECT_NE(r.at(s_long).result.message.find("16"), std::string::npos);
  // A request within the limits is still served by the same server.
  EXPECT_EQ(statusOf(r.at(s_fits)), StatusCode::Ok) << r.at(s_fits).result.message;
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ServerStatusCodes, PlansARealPathOnAPreloadedMap) {
  ServerProcess server({.domain = 103});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(103);
  ASSERT_TRUE(client.ok()) << client.error();
  const auto seq = client.send("paper-200-s1", {0, 0}, {1, 1});
  const auto& r = client.collect(1);
  ASSERT_EQ(r.count(seq), 1u);
  const auto& reply = r.at(seq);
  ASSERT_EQ(statusOf(reply), StatusCode::Ok) << reply.result.message;
  ASSERT_GE(reply.result.path.size(), 2u);
  EXPECT_EQ(reply.result.path.front(), (common::Vec2{0, 0}));
  EXPECT_EQ(reply.result.path.back(), (common::Vec2{1, 1}));
  EXPECT_NEAR(reply.result.length, common::polylineLength(reply.result.path), 1e-9);
  EXPECT_GT(reply.result.length, 1.43291);  // the exact optimum: every valid path is longer
  EXPECT_EQ(reply.map_id, "paper-200-s1");
  EXPECT_EQ(reply.map_version, 1u);
  EXPECT_GE(reply.total_time_ms, 0.0);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ServerStatusCodes, FaultInjectionDrivesEveryStatusCodeEndToEnd) {
  ServerProcess server({.domain = 104, .args = {"--fault-injection"}, .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(104);
  ASSERT_TRUE(client.ok()) << client.error();

  std::map<std::uint64_t, StatusCode> expected;
  for (auto code : common::kAllStatusCodes) {
    const auto seq =
        client.send("fault-" + std::to_string(static_cast<unsigned>(code)), {0.1, 0.2}, {0.9, 0.8});
    ASSERT_NE(seq, 0u);
    expected[seq] = code;
  }
  // By name, and the firewall cases: exceptions -> internal, broken outputs -> caught.
  expected[client.send("fault-timeout", {0, 0}, {1, 1})] = StatusCode::Timeout;
  expected[client.send("fault-throw", {0, 0}, {1, 1})] = StatusCode::Internal;
  expected[client.send("fault-throw-other", {0, 0}, {1, 1})] = StatusCode::Internal;
  expected[client.send("fault-bad-path", {0, 0}, {1, 1})] = StatusCode::InvalidPath;
  expected[client.send("fault-huge-path", {0, 0}, {1, 1})] = StatusCode::RequestTooLarge;
  expected[client.send("fault-no-such-fault", {0, 0}, {1, 1})] = StatusCode::InvalidRequest;
  // Without the fault backend's id prefix, the map registry answers as usual.
  expected[client.send("not-a-fault", {0, 0}, {1, 1})] = StatusCode::UnknownMap;

  const auto& r = client.collect(expected.size());
  ASSERT_EQ(r.size(), expected.size());
  for (const auto& [seq, code] : expected) {
    ASSERT_EQ(r.count(seq), 1u) << "no reply to seq " << seq;
    EXPECT_EQ(statusOf(r.at(seq)), code)
        << "seq " << seq << " map " << r.at(seq).map_id << ": " << r.at(seq).result.message;
    if (code == StatusCode::Ok) {
      EXPECT_EQ(r.at(seq).result.path.size(), 2u);
    } else {
      EXPECT_TRUE(r.at(seq).result.path.empty()) << common::statusName(code);
    }
  }
  EXPECT_EQ(client.duplicates(), 0u);
  EXPECT_EQ(server.stop(), 0) << server.log();
  // The firewall logged the exception with the request id.
  EXPECT_NE(server.log().find("planner threw: injected exception"), std::string::npos);
}

TEST(ServerStatusCodes, DuplicateRequestIsAnsweredOnce) {
  ServerProcess server({.domain = 105});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(105);
  ASSERT_TRUE(client.ok()) << client.error();
  // Rejected at intake, so replies leave in intake order on one writer: once the reply to
  // seq 11 is here, a second reply to seq 10 would have arrived before it.
  ASSERT_EQ(client.send("no-such-map", {0, 0}, {1, 1}, {}, 10), 10u);
  ASSERT_EQ(client.send("no-such-map", {0, 0}, {1, 1}, {}, 10), 10u);
  ASSERT_EQ(client.send("no-such-map", {0, 0}, {1, 1}, {}, 11), 11u);
  const auto& r = client.collect(2);
  ASSERT_EQ(r.size(), 2u);
  client.poll();
  EXPECT_EQ(client.duplicates(), 0u);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

}  // namespace
}  // namespace hppm::test
