#include <gtest/gtest.h>

#include <thread>

#include "hppm/server/bounded_queue.hpp"
#include "hppm/server/dedupe_window.hpp"
#include "hppm/server/latency_stats.hpp"

namespace hppm::server {
namespace {

TEST(BoundedQueue, RefusesWhenFullAndKeepsFifoOrder) {
  BoundedQueue<int> q(3);
  for (int i = 1; i <= 3; ++i) {
    int v = i;
    EXPECT_TRUE(q.tryPush(v));
  }
  int extra = 4;
  EXPECT_FALSE(q.tryPush(extra));
  EXPECT_EQ(extra, 4);  // untouched on refusal
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.tryPop(), 1);
  EXPECT_TRUE(q.tryPush(extra));
  EXPECT_EQ(q.tryPop(), 2);
  EXPECT_EQ(q.tryPop(), 3);
  EXPECT_EQ(q.tryPop(), 4);
  EXPECT_EQ(q.tryPop(), std::nullopt);
}

TEST(BoundedQueue, CloseRefusesPushesButDrains) {
  BoundedQueue<int> q(2);
  int v = 7;
  ASSERT_TRUE(q.tryPush(v));
  std::thread waiter;
  q.close();
  int w = 8;
  EXPECT_FALSE(q.tryPush(w));
  EXPECT_EQ(q.pop(), 7);
  EXPECT_EQ(q.pop(), std::nullopt);  // closed and empty: does not block
}

TEST(BoundedQueue, PopWakesOnPushFromAnotherThread) {
  BoundedQueue<int> q(1);
  std::optional<int> got;
  std::thread consumer([&] { got = q.pop(); });
  int v = 5;
  while (!q.tryPush(v)) std::this_thread::yield();
  consumer.join();
  EXPECT_EQ(got, 5);
}

RequestId rid(std::uint8_t client, std::uint64_t seq) {
  RequestId id;
  id.client.fill(client);
  id.seq = seq;
  return id;
}

TEST(DedupeWindow, AnswersEachPairOnce) {
  DedupeWindow d(4, 10);
  EXPECT_TRUE(d.firstTime(rid(1, 1)));
  EXPECT_FALSE(d.firstTime(rid(1, 1)));
  EXPECT_TRUE(d.firstTime(rid(2, 1)));  // same seq, other client
  EXPECT_TRUE(d.firstTime(rid(1, 2)));
  EXPECT_FALSE(d.firstTime(rid(2, 1)));
}

TEST(DedupeWindow, MemoryIsBoundedPerClientAndInClients) {
  DedupeWindow d(3, 2);
  for (std::uint64_t s = 1; s <= 4; ++s) EXPECT_TRUE(d.firstTime(rid(1, s)));
  // seq 1 fell out of the 3-wide window; 2..4 are still remembered.
  EXPECT_FALSE(d.firstTime(rid(1, 4)));
  EXPECT_FALSE(d.firstTime(rid(1, 2)));
  EXPECT_TRUE(d.firstTime(rid(1, 1)));
  // Two clients at most: a third evicts the least recently active (client 2, not 1).
  EXPECT_TRUE(d.firstTime(rid(2, 1)));
  EXPECT_FALSE(d.firstTime(rid(1, 1)));  // touches client 1
  EXPECT_TRUE(d.firstTime(rid(3, 1)));
  EXPECT_EQ(d.clientsTracked(), 2u);
  EXPECT_TRUE(d.firstTime(rid(2, 1)));  // forgotten with its client
  EXPECT_EQ(d.clientsTracked(), 2u);
}

TEST(RequestId, PrintsHexAndSeq) {
  RequestId id;
  for (std::size_t i = 0; i < id.client.size(); ++i)
    id.client[i] = static_cast<std::uint8_t>(i * 17);
  id.seq = 42;
  EXPECT_EQ(id.toString(), "00112233445566778899aabbccddeeff:42");
}

TEST(LatencyStats, NearestRankPercentilesOverTheWindow) {
  LatencyStats s(100);
  EXPECT_EQ(s.percentiles().samples, 0u);
  for (int i = 1; i <= 100; ++i) s.add(i);
  auto p = s.percentiles();
  EXPECT_EQ(p.samples, 100u);
  EXPECT_EQ(p.p50_ms, 50.0);
  EXPECT_EQ(p.p90_ms, 90.0);
  EXPECT_EQ(p.p99_ms, 99.0);
  for (int i = 0; i < 100; ++i) s.add(1000.0);  // the old samples roll out
  p = s.percentiles();
  EXPECT_EQ(p.p50_ms, 1000.0);
  EXPECT_EQ(p.samples, 100u);
}

}  // namespace
}  // namespace hppm::server
