// Hardening against hostile input and faults, end to end with the real hppmd (issue 11).
// DDS domain ids 80-99 are this file's (harden's range; see server_process.hpp).
#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace hppm::test
