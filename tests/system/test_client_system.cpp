// hppm::client against the real hppmd (one DDS domain per test, loopback profile).
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>
#include <vector>

#include "client_support.hpp"
#include "hppm/client/client.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/planner.hpp"
#include "raw_client.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using hppm::client::Client;
using hppm::client::PlanQuery;
using hppm::common::PlanResult;
using hppm::common::StatusCode;
using hppm::test::eventually;
using hppm::test::fixedOptions;
using hppm::test::kSampleMaps;
using hppm::test::loadMap;
using hppm::test::loadQueries;
using hppm::test::makeClient;
using hppm::test::planLocally;

namespace {

hppm::test::ServerOptions serverOptions(std::uint32_t domain, std::vector<std::string> args,
                                        bool no_maps) {
  hppm::test::ServerOptions o;
  o.domain = domain;
  o.args = std::move(args);
  // The shipped default configuration (config/hppmd.json, next to the loopback profile).
  const std::string profile = HPPM_LOOPBACK_PROFILE;
  o.config = profile.substr(0, profile.rfind('/')) + "/hppmd.json";
  if (no_maps) o.maps.clear();
  return o;
}

}  // namespace

TEST(ClientSystem, ConnectStatusUploadListAndGet) {
  hppm::test::ServerProcess server(serverOptions(140, {"--workers", "2"}, /*no_maps=*/true));
  ASSERT_TRUE(server.start()) << server.error();
  Client client = makeClient(140);
  ASSERT_TRUE(client.connect(20s).isOk());
  EXPECT_TRUE(client.connected());
  EXPECT_EQ(client.serverGeneration(), 1u);
  EXPECT_EQ(client.clientId().size(), 32u);

  auto status = client.serverStatus(5s);
  ASSERT_TRUE(status.isOk()) << status.status().toString();
  EXPECT_EQ(status.value().workers, 2u);
  EXPECT_FALSE(status.value().shutting_down);

  const auto map = loadMap("paper-200-s1");
  auto v1 = client.uploadMap(map, 10s);
  ASSERT_TRUE(v1.isOk()) << v1.status().toString();
  auto v2 = client.uploadMap(map, 10s);  // replacing: a new version
  ASSERT_TRUE(v2.isOk()) << v2.status().toString();
  EXPECT_GT(v2.value(), v1.value());

  hppm::common::Map bad = map;
  bad.name = "bad-map";
  bad.circles[0].r = -1.0;
  auto rejected = client.uploadMap(bad, 10s);
  ASSERT_FALSE(rejected.isOk());
  EXPECT_EQ(rejected.status().code(), StatusCode::InvalidMap) << rejected.status().toString();

  ASSERT_TRUE(eventually(
      [&] {
        auto s = client.serverStatus(1s);
        return s && s.value().maps_held >= 1;
      },
      10s));
  auto maps = client.listMaps(10s);
  ASSERT_TRUE(maps.isOk()) << maps.status().toString();
  ASSERT_EQ(maps.value().size(), 1u);
  EXPECT_EQ(maps.value()[0].id, "paper-200-s1");
  EXPECT_EQ(maps.value()[0].version, v2.value());
  EXPECT_EQ(maps.value()[0].circles, map.circles.size());

  auto got = client.getMap("paper-200-s1", 10s);
  ASSERT_TRUE(got.isOk()) << got.status().toString();
  ASSERT_EQ(got.value().circles.size(), map.circles.size());
  EXPECT_EQ(got.value().circles.back().r, map.circles.back().r);
  EXPECT_EQ(client.getMap("no-such-map", 2s).status().code(), StatusCode::UnknownMap);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ClientSystem, UploadThenPlanIsIdenticalToLocal) {
  hppm::test::ServerProcess server(serverOptions(141, {"--workers", "2"}, /*no_maps=*/true));
  ASSERT_TRUE(server.start()) << server.error();
  Client client = makeClient(141);
  ASSERT_TRUE(client.connect(20s).isOk());
  const auto map = loadMap("paper-200-s1");
  auto version = client.uploadMap(map, 10s);
  ASSERT_TRUE(version.isOk()) << version.status().toString();

  const auto queries = loadQueries("paper-200-s1");
  ASSERT_FALSE(queries.empty());
  const auto local = planLocally(map, queries);
  auto prepared = hppm::common::PreparedMap::build(map);
  ASSERT_TRUE(prepared.isOk());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    PlanQuery q{map.name, version.value(), queries[i].start, queries[i].goal, fixedOptions()};
    const PlanResult remote = client.plan(q, 30s);
    EXPECT_EQ(remote.status, local[i].status) << i << ": " << remote.message;
    EXPECT_EQ(remote.path, local[i].path) << "query " << i;  // bit-identical
    EXPECT_EQ(remote.steps, local[i].steps) << "query " << i;
    if (remote.status == StatusCode::Ok) {
      EXPECT_TRUE(hppm::common::validatePath(*prepared.value(), remote.path, queries[i].start,
                                             queries[i].goal)
                      .isOk());
      EXPECT_DOUBLE_EQ(remote.length, hppm::common::polylineLength(remote.path));
    }
  }
  // Unknown map and bad input: precise statuses through the client.
  PlanQuery unknown{"nope", 0, {0.1, 0.1}, {0.9, 0.9}, {}};
  EXPECT_EQ(client.plan(unknown, 10s).status, StatusCode::UnknownMap);
  PlanQuery nan_start{map.name, 0, {std::nan(""), 0.1}, {0.9, 0.9}, {}};
  EXPECT_EQ(client.plan(nan_start, 10s).status, StatusCode::InvalidRequest);
  PlanQuery empty_id{"", 0, {0.1, 0.1}, {0.9, 0.9}, {}};
  EXPECT_EQ(client.plan(empty_id, 10s).status, StatusCode::InvalidRequest);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ClientSystem, EightConcurrentClientsFiftyRequestsEach) {
  hppm::test::ServerProcess server(
      serverOptions(142, {"--workers", "2", "--queue-capacity", "1000"}, /*no_maps=*/false));
  ASSERT_TRUE(server.start()) << server.error();
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  ASSERT_FALSE(queries.empty());
  const auto local = planLocally(map, queries);

  constexpr int kClients = 8;
  constexpr int kRequests = 50;
  std::atomic<int> wrong{0}, answered{0};
  std::vector<std::thread> threads;
  std::vector<std::string> errors(kClients);
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      Client client = makeClient(142);
      if (!client.connect(20s)) {
        errors[c] = "connect failed";
        return;
      }
      // All 50 in flight at once: futures plus a few callbacks, answered in any order.
      std::vector<std::future<PlanResult>> futures;
      std::vector<std::size_t> which;
      for (int r = 0; r < kRequests; ++r) {
        const std::size_t qi = static_cast<std::size_t>(c * kRequests + r) % queries.size();
        PlanQuery q{map.name, 0, queries[qi].start, queries[qi].goal, fixedOptions()};
        futures.push_back(client.planAsync(q, 60s));
        which.push_back(qi);
      }
      for (int r = 0; r < kRequests; ++r) {
        const PlanResult res = futures[r].get();
        ++answered;
        const PlanResult& expect = local[which[r]];
        if (res.status != expect.status || res.path != expect.path) {
          ++wrong;
          errors[c] = "request " + std::to_string(r) + ": " +
                      std::string(hppm::common::statusName(res.status)) + " " + res.message;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int c = 0; c < kClients; ++c) EXPECT_TRUE(errors[c].empty()) << c << ": " << errors[c];
  EXPECT_EQ(answered.load(), kClients * kRequests);
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ClientSystem, OneClientManyThreadsAndCallbacks) {
  hppm::test::ServerProcess server(serverOptions(143, {"--workers", "2"}, /*no_maps=*/false));
  ASSERT_TRUE(server.start()) << server.error();
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  ASSERT_FALSE(queries.empty());
  const auto local = planLocally(map, queries);
  Client client = makeClient(143);
  ASSERT_TRUE(client.connect(20s).isOk());
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int r = 0; r < 10; ++r) {
        const std::size_t qi = static_cast<std::size_t>(t * 10 + r) % queries.size();
        PlanQuery q{map.name, 0, queries[qi].start, queries[qi].goal, fixedOptions()};
        if (client.plan(q, 60s).path != local[qi].path) ++wrong;
      }
    });
  }
  std::promise<void> all_done;
  std::atomic<int> callbacks{0};
  for (int r = 0; r < 10; ++r) {
    const std::size_t qi = static_cast<std::size_t>(r) % queries.size();
    PlanQuery q{map.name, 0, queries[qi].start, queries[qi].goal, fixedOptions()};
    client.planAsync(q, 60s, [&, qi](PlanResult res) {
      if (res.path != local[qi].path) ++wrong;
      if (++callbacks == 10) all_done.set_value();
      throw std::runtime_error("callbacks may throw; the client drops it");
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_EQ(all_done.get_future().wait_for(60s), std::future_status::ready);
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ClientSystem, AClientThatStopsReadingDoesNotDelayAnother) {
  hppm::test::ServerProcess server(
      serverOptions(144, {"--workers", "2", "--queue-capacity", "1000"}, /*no_maps=*/false));
  ASSERT_TRUE(server.start()) << server.error();
  const auto map = loadMap("paper-2000-s1");
  const auto queries = loadQueries("paper-2000-s1");
  ASSERT_FALSE(queries.empty());

  // The frozen client sends many requests and never takes a reply.
  hppm::test::RawClient frozen(144);
  ASSERT_TRUE(frozen.ok()) << frozen.error();
  constexpr int kFrozenRequests = 200;
  for (int i = 0; i < kFrozenRequests; ++i) {
    const auto& q = queries[static_cast<std::size_t>(i) % queries.size()];
    frozen.send(map.name, q.start, q.goal, fixedOptions());
  }
  // Meanwhile a normal client gets every answer within its (generous) per-request timeout.
  Client client = makeClient(144);
  ASSERT_TRUE(client.connect(20s).isOk());
  for (int i = 0; i < 20; ++i) {
    const auto& q = queries[static_cast<std::size_t>(i) % queries.size()];
    const PlanResult r = client.plan({map.name, 0, q.start, q.goal, fixedOptions()}, 60s);
    EXPECT_NE(r.status, StatusCode::Timeout) << i << ": " << r.message;
    EXPECT_NE(r.status, StatusCode::Busy) << i;
  }
  // The frozen client's replies were sent and are queued at its reader, all of them.
  const auto& replies = frozen.collect(kFrozenRequests, 60s);
  EXPECT_EQ(replies.size(), static_cast<std::size_t>(kFrozenRequests));
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(ClientSystem, ServerKillAndRestartIsDetectedAndRequestsResume) {
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  ASSERT_FALSE(queries.empty());
  PlanQuery q{map.name, 0, queries[0].start, queries[0].goal, fixedOptions()};
  Client client = makeClient(145);
  {
    hppm::test::ServerProcess first(serverOptions(145, {"--workers", "1"}, /*no_maps=*/false));
    ASSERT_TRUE(first.start()) << first.error();
    ASSERT_TRUE(client.connect(20s).isOk());
    ASSERT_EQ(client.plan(q, 30s).status, StatusCode::Ok);
    EXPECT_EQ(client.serverGeneration(), 1u);

    first.signal(SIGKILL);  // a crash: no goodbye on the wire
    EXPECT_NE(first.wait(10s), hppm::test::kStillRunning);
    // Liveliness (1 s lease) tells the client; the bound here only catches a hang.
    EXPECT_TRUE(eventually([&] { return !client.connected(); }, 10s));
    const PlanResult during = client.plan(q, 500ms);
    EXPECT_EQ(during.status, StatusCode::Timeout) << during.message;
  }
  // A request made while no server runs waits for the next one.
  auto pending = client.planAsync(q, 60s);
  hppm::test::ServerProcess second(serverOptions(145, {"--workers", "1"}, /*no_maps=*/false));
  ASSERT_TRUE(second.start()) << second.error();
  EXPECT_TRUE(eventually([&] { return client.connected(); }, 20s));
  EXPECT_EQ(client.serverGeneration(), 2u);
  const PlanResult resumed = pending.get();
  EXPECT_EQ(resumed.status, StatusCode::Ok) << resumed.message;
  EXPECT_EQ(client.plan(q, 30s).status, StatusCode::Ok);

  // A clean restart (SIGTERM) is seen at once and requests resume as well.
  EXPECT_EQ(second.stop(), 0) << second.log();
  EXPECT_TRUE(eventually([&] { return !client.connected(); }, 10s));
  hppm::test::ServerProcess third(serverOptions(145, {"--workers", "1"}, /*no_maps=*/false));
  ASSERT_TRUE(third.start()) << third.error();
  EXPECT_EQ(client.plan(q, 30s).status, StatusCode::Ok);
  EXPECT_EQ(client.serverGeneration(), 3u);
  EXPECT_EQ(third.stop(), 0) << third.log();
}

TEST(ClientSystem, NoServerMeansTimeoutNamingIt) {
  Client client = makeClient(146);
  const auto s = client.connect(300ms);
  EXPECT_EQ(s.code(), StatusCode::Timeout);
  EXPECT_NE(s.message().find("146"), std::string::npos) << s.message();
  const PlanResult r = client.plan({"m", 0, {0, 0}, {1, 1}, {}}, 200ms);
  EXPECT_EQ(r.status, StatusCode::Timeout);
  EXPECT_NE(r.message.find("no hppm server"), std::string::npos) << r.message;
  EXPECT_EQ(client.uploadMap(loadMap("paper-200-s1"), 200ms).status().code(), StatusCode::Timeout);
}
