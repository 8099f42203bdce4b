// Server-driven system tests of the life cycle: start-up config errors, ServerStatus, and
// shutdown with requests in flight. Domain ids 120-129.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "hppm/common/status.hpp"
#include "hppm/dds/entities.hpp"
#include "raw_client.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using common::StatusCode;
using namespace std::chrono_literals;

struct BadConfigCase {
  const char* file;
  const char* json;
  const char* expected;  // must appear in stderr
};

TEST(ServerLifecycle, BadConfigExitsNonZeroNamingTheJsonPath) {
  const BadConfigCase cases[] = {
      {"bad-workers.json", R"({"workers": 0})", "workers: must be an integer in [1, 256] (got 0)"},
      {"bad-limits.json", R"({"limits": {"max_circles": -3}})",
       "limits.max_circles: must be an integer in [1, 200000] (got -3)"},
      {"bad-planner.json", R"({"planner": {"deadline_ms": "soon"}})", "planner.deadline_ms:"},
      {"bad-key.json", R"({"wrokers": 2})", "wrokers: unknown key"},
      {"bad-syntax.json", R"({"workers": 2,)", "not valid JSON"},
      {"bad-level.json", R"({"log_level": "loud"})", "log_level: must be one of"},
  };
  std::uint32_t domain = 120;
  for (const auto& c : cases) {
    ServerProcess server({.domain = domain, .config = writeLogDirFile(c.file, c.json), .maps = ""});
    EXPECT_FALSE(server.start()) << c.file;
    EXPECT_EQ(server.wait(10s), 2) << c.file << "\n" << server.log();
    EXPECT_NE(server.log().find(c.expected), std::string::npos)
        << c.file << ": expected \"" << c.expected << "\" in:\n"
        << server.log();
  }
  // Flags are validated the same way, and a missing config file is named.
  ServerProcess bad_flag({.domain = domain, .args = {"--workers", "0"}, .maps = ""});
  EXPECT_FALSE(bad_flag.start());
  EXPECT_EQ(bad_flag.wait(10s), 2);
  EXPECT_NE(bad_flag.log().find("--workers: must be an integer in [1, 256]"), std::string::npos)
      << bad_flag.log();
  ServerProcess missing({.domain = domain, .config = "/nonexistent/hppmd.json", .maps = ""});
  EXPECT_FALSE(missing.start());
  EXPECT_EQ(missing.wait(10s), 2);
  EXPECT_NE(missing.log().find("/nonexistent/hppmd.json"), std::string::npos) << missing.log();
}

TEST(ServerLifecycle, DefaultConfigFileStartsAndPublishesStatus) {
  ServerProcess server({.domain = 121,
                        .args = {"--workers", "2", "--server-id", "status-test"},
                        .config = std::string(HPPM_SOURCE_DIR) + "/config/hppmd.json"});
  ASSERT_TRUE(server.start()) << server.error();
  auto participant = dds::Participant::create(121);
  ASSERT_TRUE(participant) << participant.status().toString();
  auto reader = dds::Reader<dds::ServerStatusMsg>::create(participant.value());
  ASSERT_TRUE(reader);
  std::optional<dds::ServerStatusMsg> status;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (!status && std::chrono::steady_clock::now() < until) {
    for (auto& in : reader.value().take()) {
      if (in.status) status = in.msg;
    }
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->server_id, "status-test");
  EXPECT_EQ(status->workers, 2u);
  EXPECT_EQ(status->queue_capacity, 64u);  // config/hppmd.json
  EXPECT_EQ(status->maps_held, 5u);        // the sample maps
  EXPECT_FALSE(status->shutting_down);
  EXPECT_GT(reader.value().aliveWriters(), 0u);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ServerLifecycle, ShutdownRepliesToEveryAcceptedRequest) {
  // One worker, grace 300 ms: the running job outlives the grace and is cancelled; the
  // queued ones are cancelled before they plan; every one of them gets its reply.
  const auto config = writeLogDirFile("shutdown.json", R"({"shutdown_grace_ms": 300})");
  ServerProcess server({.domain = 122,
                        .args = {"--fault-injection", "--workers", "1"},
                        .config = config,
                        .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(122);
  ASSERT_TRUE(client.ok()) << client.error();

  common::PlannerOptions options;
  options.deadline_ms = 60000;
  constexpr int kInFlight = 6;
  for (int i = 0; i < kInFlight; ++i) {
    ASSERT_NE(client.send("fault-sleep-20000", {0, 0}, {1, 1}, options), 0u);
  }
  // Wait until the server has accepted them all (its debug log is off; the first reply
  // cannot come before 20 s), then stop it.
  std::this_thread::sleep_for(300ms);
  server.signal(SIGTERM);
  // Requests after the stop request are refused (shutting_down) or, if they raced the
  // signal, accepted and cancelled: either way answered.
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (server.log().find("shutdown requested") == std::string::npos &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(5ms);
  }
  const auto late = client.send("fault-ok", {0, 0}, {1, 1}, options);
  ASSERT_NE(late, 0u);
  const auto& r = client.collect(kInFlight + 1, 30s);
  EXPECT_EQ(server.wait(30s), 0) << server.log();
  ASSERT_EQ(r.size(), static_cast<std::size_t>(kInFlight + 1)) << server.log();
  for (const auto& [seq, reply] : r) {
    if (seq == late) {
      EXPECT_EQ(reply.result.status, StatusCode::ShuttingDown) << reply.result.message;
    } else {
      EXPECT_EQ(reply.result.status, StatusCode::Cancelled)
          << "seq " << seq << ": " << reply.result.message;
    }
  }
  EXPECT_EQ(client.duplicates(), 0u);
}

TEST(ServerLifecycle, SigintAlsoShutsDownCleanly) {
  ServerProcess server({.domain = 123, .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  EXPECT_EQ(server.stop(30s, SIGINT), 0) << server.log();
  EXPECT_NE(server.log().find("received SIGINT"), std::string::npos);
}

}  // namespace
}  // namespace hppm::test
