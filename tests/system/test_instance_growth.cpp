// Issue 11 (soak): the heap a server keeps per short-lived client stays bounded. DDS domains 86
// and 87 (harden's range 80-99).
//
// This process plays the server at the hppm::dds layer (the request reader and reply writer
// hppmd uses, with the topics' real keys and QoS); each client is a separate process
// (dds_churn_client: new participant, COUNT requests, a reply to each, exit), as every `hppm`
// CLI call is. Cyclone DDS 0.10.2 never frees a writer's instance-map entry of an instance it
// has written (cyclonedds issue 1487): with one instance per message (key client_id+seq, as
// until 2026-12-20) this process's heap grew by ~350 B per reply, ~40 KB per client of 100
// requests; with one instance per client (key client_id) what stays is Cyclone's own
// per-participant bookkeeping, a few KB per client (measured 2.1 KB; 35 KB with the old keys).
// The bound sits between the two. Every third client leaves right after sending (a batch
// cancelled by SIGINT): the server still answers it, and what it keeps for the client that
// is gone must be bounded too.
#include <gtest/gtest.h>
#include <malloc.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "hppm/dds/entities.hpp"

extern char** environ;

using namespace hppm::dds;
using namespace std::chrono_literals;

namespace {

constexpr std::uint32_t kDomain = 86;

std::size_t heapInUse() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

pid_t spawnClient(std::uint64_t count, bool cancel, std::uint32_t domain_id = kDomain) {
  const std::string domain = std::to_string(domain_id);
  const std::string n = std::to_string(count);
  std::vector<char*> argv{const_cast<char*>(HPPM_CHURN_CLIENT_PATH),
                          const_cast<char*>(domain.c_str()), const_cast<char*>(n.c_str())};
  if (cancel) argv.push_back(const_cast<char*>("cancel"));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, HPPM_CHURN_CLIENT_PATH, nullptr, nullptr, argv.data(), environ) != 0) {
    return -1;
  }
  return pid;
}

}  // namespace

TEST(InstanceGrowth, ServerHeapPerShortLivedClientIsBounded) {
  constexpr int kWarmUp = 10;   // clients before the first measurement (pools, caches)
  constexpr int kClients = 50;  // clients in total
  constexpr std::uint64_t kRequests = 100;
  constexpr std::size_t kMaxBytesPerClient = 12 * 1024;
  // Under ASan the heap is ASan's own and mallinfo2 reads 0: nothing to measure there.
  if (heapInUse() == 0) GTEST_SKIP() << "mallinfo2 does not see this allocator (sanitizer build)";

  auto participant = Participant::create(kDomain);
  ASSERT_TRUE(participant) << participant.status().toString();
  auto requests = Reader<PlanRequestMsg>::create(participant.value());
  ASSERT_TRUE(requests) << requests.status().toString();
  auto replies = Writer<PlanReplyMsg>::create(participant.value());
  ASSERT_TRUE(replies) << replies.status().toString();
  auto ws = WaitSet::create(participant.value());
  ASSERT_TRUE(ws);
  ASSERT_TRUE(ws.value().attach(requests.value(), 1));

  std::uint64_t answered = 0;
  std::uint64_t expected = 0;  // at least: the replies the waiting clients got
  std::size_t heap_after_warm_up = 0;
  for (int c = 0; c < kClients; ++c) {
    const bool cancel = c % 3 == 2;
    if (!cancel) expected += kRequests;
    const pid_t pid = spawnClient(kRequests, cancel);
    ASSERT_GT(pid, 0) << "posix_spawn " << HPPM_CHURN_CLIENT_PATH;
    int status = -1;
    bool exited = false;
    std::vector<PlanRequestMsg> pending;
    // Failure bound only: the client gives up by itself after 30 s.
    const auto give_up = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < give_up) {
      ws.value().wait(10ms);
      for (auto& in : requests.value().take(64)) {
        if (in.valid_data) pending.push_back(std::move(in.msg));
      }
      // Answer once our reply writer has matched the client's reply reader: discovery may
      // announce the client's request writer first, and a reply written before the match
      // would not reach it (volatile topic).
      if (!pending.empty() && replies.value().matchedReaders() > 0) {
        for (const auto& rq : pending) {
          PlanReplyMsg r;
          r.client_id = rq.client_id;
          r.seq = rq.seq;
          r.map_id = rq.map_id;
          r.result.status = hppm::common::StatusCode::NoPath;
          r.result.message = "no path (test_instance_growth)";
          ASSERT_TRUE(replies.value().write(r));
          ++answered;
        }
        pending.clear();
      }
      if (!exited && waitpid(pid, &status, WNOHANG) == pid) exited = true;
      // The client's participant is gone from discovery: its endpoints are unmatched.
      if (exited && requests.value().matchedWriters() == 0 &&
          replies.value().matchedReaders() == 0) {
        break;
      }
    }
    ASSERT_TRUE(exited) << "client " << c << " did not exit";
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "client " << c << " did not get every reply exactly once (status " << status << ")";
    (void)requests.value().take(64);  // the trailing instance-state notifications
    if (c + 1 == kWarmUp) heap_after_warm_up = heapInUse();
  }
  EXPECT_GE(answered, expected);
  EXPECT_LE(answered, kClients * kRequests);
  const std::size_t heap_end = heapInUse();
  const std::size_t grown = heap_end > heap_after_warm_up ? heap_end - heap_after_warm_up : 0;
  const std::size_t per_client = grown / (kClients - kWarmUp);
  std::printf(
      "heap in use after %d clients: %zu B, after %d: %zu B; %zu B per client of %llu "
      "requests (bound %zu)\n",
      kWarmUp, heap_after_warm_up, kClients, heap_end, per_client,
      static_cast<unsigned long long>(kRequests), kMaxBytesPerClient);
  EXPECT_LT(per_client, kMaxBytesPerClient);
}

// The per-client instance keeps the old guarantees: a client that stops acknowledging (SIGSTOP)
// gets every reply once it runs again, and replies to another client meanwhile never block.
// Replies are written by 8 threads at once (as hppmd's workers do). A KEEP_ALL reply writer
// blocked every client behind the stopped one; a KEEP_LAST writer that does not unregister
// after each write pruned unacknowledged replies (measured: 1220 of 3000 arrived).
TEST(InstanceGrowth, StoppedClientGetsEveryReplyAndBlocksNoOther) {
  constexpr std::uint64_t kRequests = 3000;
  constexpr int kThreads = 8;
  auto participant = Participant::create(kDomain + 1);
  ASSERT_TRUE(participant) << participant.status().toString();
  auto requests = Reader<PlanRequestMsg>::create(participant.value());
  ASSERT_TRUE(requests);
  auto replies = Writer<PlanReplyMsg>::create(participant.value());
  ASSERT_TRUE(replies);
  auto ws = WaitSet::create(participant.value());
  ASSERT_TRUE(ws);
  ASSERT_TRUE(ws.value().attach(requests.value(), 1));

  std::map<ClientId, std::vector<std::uint64_t>> received;
  // Takes requests until `client_count` clients sent all of theirs (failure bound 30 s).
  auto collect = [&](std::size_t client_count) {
    const auto give_up = std::chrono::steady_clock::now() + 30s;
    auto complete = [&] {
      std::size_t n = 0;
      for (const auto& [id, seqs] : received) n += seqs.size() == kRequests ? 1 : 0;
      return n;
    };
    while (complete() < client_count && std::chrono::steady_clock::now() < give_up) {
      ws.value().wait(10ms);
      for (auto& in : requests.value().take(256)) {
        if (in.valid_data) received[in.msg.client_id].push_back(in.msg.seq);
      }
    }
    return complete() == client_count;
  };
  const pid_t stopped = spawnClient(kRequests, false, kDomain + 1);
  ASSERT_GT(stopped, 0);
  ASSERT_TRUE(collect(1)) << "the first client's requests did not all arrive";
  ASSERT_EQ(kill(stopped, SIGSTOP), 0);
  const pid_t running = spawnClient(kRequests, false, kDomain + 1);
  ASSERT_GT(running, 0);
  ASSERT_TRUE(collect(2)) << "the second client's requests did not all arrive";

  // Every reply, the two clients interleaved, from kThreads threads at once. A path of 200
  // points makes the stopped client's unacknowledged replies (~5 MB) far exceed Cyclone's
  // writer-history high-water mark.
  std::vector<PlanReplyMsg> todo;
  for (std::uint64_t i = 0; i < kRequests; ++i) {
    for (const auto& [id, seqs] : received) {
      PlanReplyMsg r;
      r.client_id = id;
      r.seq = seqs[i];
      r.map_id = "churn";
      r.result.status = hppm::common::StatusCode::Ok;
      for (int k = 0; k < 200; ++k) r.result.path.push_back({k * 0.01, 0.5});
      r.result.length = 1.99;
      todo.push_back(std::move(r));
    }
  }
  // Our reply writer matched both clients' readers (see the test above).
  const auto match_by = std::chrono::steady_clock::now() + 30s;
  while (replies.value().matchedReaders() < 2 && std::chrono::steady_clock::now() < match_by) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(replies.value().matchedReaders(), 2u);
  std::atomic<int> failed_writes{0};
  std::vector<std::thread> writers;
  for (int t = 0; t < kThreads; ++t) {
    writers.emplace_back([&, t] {
      for (std::size_t i = t; i < todo.size(); i += kThreads) {
        if (!replies.value().write(todo[i])) failed_writes.fetch_add(1);
      }
    });
  }
  for (auto& w : writers) w.join();
  EXPECT_EQ(failed_writes.load(), 0) << "writes failed (blocked past max_blocking_time?)";

  auto waitExit = [](pid_t pid) {
    int status = -1;
    const auto give_up = std::chrono::steady_clock::now() + 40s;
    while (std::chrono::steady_clock::now() < give_up) {
      if (waitpid(pid, &status, WNOHANG) == pid)
        return WIFEXITED(status) ? WEXITSTATUS(status) : 99;
      std::this_thread::sleep_for(10ms);
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  };
  // The running client completes while the other is still stopped.
  EXPECT_EQ(waitExit(running), 0) << "the running client did not get its replies";
  EXPECT_EQ(kill(stopped, SIGCONT), 0);
  EXPECT_EQ(waitExit(stopped), 0) << "the stopped client lost replies";
}
