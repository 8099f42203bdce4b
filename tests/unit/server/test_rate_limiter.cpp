#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "hppm/server/rate_limiter.hpp"

namespace hppm::server {
namespace {

using Clock = TokenBucket::Clock;
using std::chrono::milliseconds;

TEST(TokenBucket, BurstThenRefillAtTheRate) {
  TokenBucket b(10.0, 3.0);  // 10 per second, burst 3
  const auto t0 = Clock::time_point{} + std::chrono::hours(1);
  EXPECT_TRUE(b.tryTake(t0));
  EXPECT_TRUE(b.tryTake(t0));
  EXPECT_TRUE(b.tryTake(t0));
  EXPECT_FALSE(b.tryTake(t0));
  EXPECT_FALSE(b.tryTake(t0 + milliseconds(50)));  // half a token
  EXPECT_TRUE(b.tryTake(t0 + milliseconds(100)));  // one token refilled
  EXPECT_FALSE(b.tryTake(t0 + milliseconds(100)));
  EXPECT_TRUE(b.tryTake(t0 + milliseconds(10000)));  // capped at the burst
  EXPECT_TRUE(b.tryTake(t0 + milliseconds(10000)));
  EXPECT_TRUE(b.tryTake(t0 + milliseconds(10000)));
  EXPECT_FALSE(b.tryTake(t0 + milliseconds(10000)));
}

TEST(RateLimitedLog, SuppressesAFloodAndReportsTheCount) {
  std::ostringstream out;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(out);
  auto logger = std::make_shared<spdlog::logger>("test", sink);
  logger->set_pattern("%l %v");
  RateLimitedLog log(logger, 1.0, 2.0);
  const auto t0 = Clock::time_point{} + std::chrono::hours(1);
  int logged = 0;
  for (int i = 0; i < 1000; ++i) logged += log.error("bad sample " + std::to_string(i), t0);
  EXPECT_EQ(logged, 2);
  EXPECT_EQ(log.suppressed(), 998u);
  EXPECT_TRUE(log.warn("later", t0 + milliseconds(1000)));
  const std::string text = out.str();
  EXPECT_NE(text.find("error bad sample 0"), std::string::npos) << text;
  EXPECT_NE(text.find("error bad sample 1"), std::string::npos);
  EXPECT_EQ(text.find("bad sample 2"), std::string::npos);
  EXPECT_NE(text.find("warning later (998 similar lines suppressed)"), std::string::npos) << text;
}

}  // namespace
}  // namespace hppm::server
