// Hardening against hostile input and faults, end to end with the real hppmd (issue 11).
// DDS domain ids 80-99 are this file's (harden's range; see server_process.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>

#include "hppm/client/client.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/status.hpp"
#include "raw_client.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using common::StatusCode;

// Domain 80: map ids that would forge log lines or drive a terminal.
TEST(Hardening, HostileMapIdsAreRefusedAndLoggedEscaped) {
  ServerProcess server({.domain = 80, .args = {"--log-level", "debug"}});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(80);
  ASSERT_TRUE(client.ok()) << client.error();
  const std::string forged = "evil\n[2026-01-01T00:00:00.000] [info] FORGED LINE";
  const std::string ids[] = {forged, "\x1b[2J\x1b[31mred", "../x", "/etc/passwd"};
  for (const auto& id : ids) ASSERT_NE(client.send(id, {0.0, 0.0}, {1.0, 1.0}), 0u);
  const auto& replies = client.collect(4);
  ASSERT_EQ(replies.size(), 4u);
  for (const auto& [seq, reply] : replies) {
    EXPECT_EQ(reply.result.status, StatusCode::InvalidRequest) << seq;
    EXPECT_EQ(reply.result.message.rfind("map_id: ", 0), 0u) << reply.result.message;
  }
  EXPECT_EQ(server.stop(), 0) << server.log();
  const std::string log = server.log();
  EXPECT_EQ(log.find('\x1b'), std::string::npos) << "an escape byte reached the log";
  EXPECT_EQ(log.find("\n[2026-01-01T00:00:00.000] [info] FORGED"), std::string::npos) << log;
  EXPECT_NE(log.find("evil\\n[2026-01-01T00:00:00.000] [info] FORGED LINE"), std::string::npos)
      << log;
  EXPECT_NE(log.find("\\x1b[2J"), std::string::npos) << log;
}

// Domain 85: the map memory budget through the real service. 24 MiB for all maps: copies of
// paper-2000-s1 (2000 circles: 0.4 MiB prepared plus the roadmap cache's cap of ~8 MiB,
// PreparedMap::lazyHeapBound) are stored until one does not fit beside
// the others, which is refused as map_memory_full with the budget named; a map over the whole
// budget is request_too_large; the server keeps serving the maps it holds.
TEST(Hardening, UploadsOverTheMapMemoryBudgetAreRefusedPrecisely) {
  const std::string config = writeLogDirFile("budget.json", R"({"max_map_memory_mib": 24})");
  ServerProcess server({.domain = 85, .config = config, .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  client::ClientOptions options;
  options.domain_id = 85;
  auto created = client::Client::create(options);
  ASSERT_TRUE(created) << created.status().toString();
  client::Client& c = created.value();
  ASSERT_TRUE(c.connect(std::chrono::seconds(20)));
  auto map = common::loadMapFile(std::string(HPPM_TEST_DATA_DIR) + "/maps/paper-2000-s1.map.json");
  ASSERT_TRUE(map);
  int stored = 0;
  common::Status refused;
  for (int i = 0; i < 64 && refused.isOk(); ++i) {
    common::Map m = map.value();
    m.name = "budget-" + std::to_string(i);
    auto v = c.uploadMap(m, std::chrono::seconds(30));
    if (v) {
      ++stored;
    } else {
      refused = v.status();
    }
  }
  EXPECT_GE(stored, 1);
  EXPECT_EQ(refused.code(), StatusCode::MapMemoryFull) << refused.toString();
  EXPECT_NE(refused.message().find("max_map_memory_mib"), std::string::npos) << refused.message();
  // 100000 circles (~22 MiB prepared plus the cache's cap): over the whole budget on its own.
  common::Map big;
  big.name = "budget-big";
  big.bounds = {{0.0, 0.0}, {320.0, 320.0}};
  for (int i = 0; i < 100000; ++i) big.circles.push_back({0.5 + i % 316, 0.5 + i / 316, 0.2});
  auto too_large = c.uploadMap(big, std::chrono::seconds(60));
  ASSERT_FALSE(too_large);
  EXPECT_EQ(too_large.status().code(), StatusCode::RequestTooLarge)
      << too_large.status().toString();
  EXPECT_NE(too_large.status().message().find("over the whole budget"), std::string::npos)
      << too_large.status().message();
  // What is held still plans.
  const auto r = c.plan({"budget-0", 0, {0.0, 0.0}, {1.0, 1.0}, {}}, std::chrono::seconds(30));
  EXPECT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_EQ(server.stop(), 0) << server.log();
}

}  // namespace
}  // namespace hppm::test
