// Server-driven system test: seeded random requests, valid and invalid mixed, against one
// hppmd. Every request gets exactly one reply with a known status; the server survives and
// exits 0. Size from HPPM_PROPERTY_CASES (default 120). Domain id 135.
// ReplyWaitsForTheClientsReaderToBeDiscovered: domain 136.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "hppm/common/status.hpp"
#include "raw_client.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using common::StatusCode;
using namespace std::chrono_literals;

int cases() {
  const char* env = std::getenv("HPPM_PROPERTY_CASES");
  const int n = env ? std::atoi(env) : 0;
  return n > 0 ? n : 120;
}

bool knownCode(StatusCode c) {
  for (auto k : common::kAllStatusCodes) {
    if (k == c) return true;
  }
  return false;
}

TEST(ServerRobustness, RandomRequestsEachGetExactlyOneReply) {
  const std::string config =
      writeLogDirFile("robustness.json", R"({"planner": {"deadline_ms": 200}, "limits": {
                               "max_deadline_ms": 400, "max_string_length": 64},
                               "queue_capacity": 4096})");
  ServerProcess server({.domain = 135, .args = {"--fault-injection"}, .config = config});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(135);
  ASSERT_TRUE(client.ok()) << client.error();

  std::mt19937_64 rng(20261213);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::string> good_ids = {"paper-200-s1", "narrow-s1", "enclosed-s1", "fault-0",
                                             "fault-sleep-5"};
  const std::vector<std::string> bad_ids = {
      "unknown",       "", std::string(100, 'x'), "fault-204", "fault-throw", "fault-bad-path",
      "fault-nonsense"};
  const double bad_numbers[] = {nan, inf, -inf, 1e300, -1.0, 7.0};
  const int n = cases();
  std::vector<std::uint64_t> seqs;
  for (int i = 0; i < n; ++i) {
    // A valid request, then (every other time) one field broken.
    std::string id = good_ids[pick(static_cast<int>(good_ids.size()))];
    common::Vec2 start{uni(0, 1), uni(0, 1)};
    common::Vec2 goal{uni(0, 1), uni(0, 1)};
    common::PlannerOptions o;
    o.strategy = static_cast<common::Strategy>(pick(3));
    std::uint32_t version = 0;
    const double bad = bad_numbers[pick(6)];
    switch (pick(16)) {
      case 0:
        id = bad_ids[pick(static_cast<int>(bad_ids.size()))];
        break;
      case 1:
        start.x = bad;
        break;
      case 2:
        goal.y = bad;
        break;
      case 3:
        o.strategy = static_cast<common::Strategy>(3 + pick(250));
        break;
      case 4:
        o.deadline_ms = pick(2) ? bad : 1e9;
        break;
      case 5:
        o.max_steps = static_cast<std::uint32_t>(rng());
        break;
      case 6:
        o.obstacle_repulsion = bad;
        break;
      case 7:
        o.wall_repulsion = bad;
        break;
      case 8:
        o.initial_step = bad;
        break;
      case 9:
        version = 1 + static_cast<std::uint32_t>(pick(3));
        break;
      default:
        break;  // valid (start/goal may still be inside an obstacle)
    }
    const auto seq = client.send(id, start, goal, o, 0, version);
    ASSERT_NE(seq, 0u);
    seqs.push_back(seq);
  }
  const auto& r = client.collect(seqs.size(), 120s);
  ASSERT_EQ(r.size(), seqs.size());
  for (const auto& [seq, reply] : r) {
    const auto& res = reply.result;
    EXPECT_TRUE(knownCode(res.status)) << seq;
    if (res.status == StatusCode::Ok) {
      ASSERT_GE(res.path.size(), 2u);
      EXPECT_TRUE(std::isfinite(res.length));
    } else {
      EXPECT_TRUE(res.path.empty());
    }
  }
  EXPECT_EQ(client.duplicates(), 0u);
  EXPECT_TRUE(server.running()) << server.log();
  EXPECT_EQ(server.stop(), 0) << server.log();
}

// A client's reply reader is discovered after its request arrived (discovery announces a
// participant's endpoints one by one): the reply, VOLATILE, must not be written before the
// server's writer has matched that reader, or it is lost (client_writer.hpp). The reader is
// created 0.5 s after the request, long after the server answered (planning paper-200-s1
// takes milliseconds), and well within the server's 3 s hold.
TEST(ServerRobustness, ReplyWaitsForTheClientsReaderToBeDiscovered) {
  ServerProcess server({.domain = 136});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(136, 30s, RawClient::ReplyReader::Later);
  ASSERT_TRUE(client.ok()) << client.error();
  const std::uint64_t seq = client.send("paper-200-s1", {0.0, 0.0}, {1.0, 1.0});
  ASSERT_NE(seq, 0u);
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(client.openReplyReader()) << client.error();
  const auto& got = client.collect(1, 20s);
  ASSERT_EQ(got.count(seq), 1u) << server.log();
  EXPECT_EQ(got.at(seq).result.status, StatusCode::Ok) << got.at(seq).result.message;
  EXPECT_EQ(server.stop(), 0) << server.log();
}

}  // namespace
}  // namespace hppm::test
