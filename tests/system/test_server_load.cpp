// Server-driven system tests under load: a flood against a tiny queue. Domain ids 110-119.
#include <gtest/gtest.h>

#include <string>

#include "hppm/common/status.hpp"
#include "raw_client.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using common::StatusCode;
using namespace std::chrono_literals;

TEST(ServerLoad, FloodAgainstTinyQueueYieldsBusyAndLosesNoAcceptedRequest) {
  // One worker and room for two waiting jobs. The first requests hold the worker and the
  // queue for seconds (fault-sleep), so most of the burst that follows meets a full queue.
  ServerProcess server({.domain = 110,
                        .args = {"--fault-injection", "--workers", "1", "--queue-capacity", "2"},
                        .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  RawClient client(110);
  ASSERT_TRUE(client.ok()) << client.error();

  constexpr int kHolders = 3;
  constexpr int kFlood = 60;
  common::PlannerOptions options;
  options.deadline_ms = 30000;
  for (int i = 0; i < kHolders; ++i) {
    ASSERT_NE(client.send("fault-sleep-1500", {0, 0}, {1, 1}, options), 0u);
  }
  for (int i = 0; i < kFlood; ++i) {
    ASSERT_NE(client.send("fault-ok", {0, 0}, {1, 1}, options), 0u);
  }
  const auto& r = client.collect(kHolders + kFlood, 60s);
  ASSERT_EQ(r.size(), static_cast<std::size_t>(kHolders + kFlood));
  int ok = 0;
  int busy = 0;
  for (const auto& [seq, reply] : r) {
    const auto code = reply.result.status;
    EXPECT_TRUE(code == StatusCode::Ok || code == StatusCode::Busy)
        << "seq " << seq << ": " << common::statusName(code) << " " << reply.result.message;
    if (code == StatusCode::Ok) ++ok;
    if (code == StatusCode::Busy) ++busy;
  }
  // The first request meets an empty queue: it must be accepted and served.
  EXPECT_EQ(r.begin()->second.result.status, StatusCode::Ok);
  EXPECT_GE(busy, 1);
  EXPECT_GE(ok, 2);
  EXPECT_EQ(client.duplicates(), 0u);
  EXPECT_EQ(server.stop(), 0) << server.log();
  // The server's own count of busy replies matches what the client saw.
  EXPECT_NE(server.log().find("rejected " + std::to_string(busy) + ", dropped 0"),
            std::string::npos)
      << server.log().substr(server.log().size() > 2000 ? server.log().size() - 2000 : 0);
}

}  // namespace
}  // namespace hppm::test
