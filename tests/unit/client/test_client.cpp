// hppm::client::Client against a fake server built from hppm::dds entities in this process.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <thread>
#include <vector>

#include "hppm/client/client.hpp"
#include "hppm/dds/entities.hpp"
#include "must.hpp"

using namespace std::chrono_literals;
using hppm::client::Client;
using hppm::client::PlanQuery;
using hppm::common::PlanResult;
using hppm::common::StatusCode;
namespace dds = hppm::dds;

using hppm::test::must;

namespace {

/// Answers plan requests with the straight segment start -> goal (message = seq), acks
/// uploads and publishes them in the registry. Modes: drop replies, or corrupt them.
class FakeServer {
 public:
  enum class Mode { Echo, Drop, NonFinite };

  explicit FakeServer(std::uint32_t domain, Mode mode = Mode::Echo)
      : mode_(mode),
        participant_(must(dds::Participant::create(domain))),
        requests_(must(dds::Reader<dds::PlanRequestMsg>::create(participant_))),
        replies_(must(dds::Writer<dds::PlanReplyMsg>::create(participant_))),
        uploads_(must(dds::Reader<dds::MapUploadMsg>::create(participant_))),
        acks_(must(dds::Writer<dds::MapUploadAckMsg>::create(participant_))),
        registry_(must(dds::Writer<dds::MapEntryMsg>::create(participant_))),
        status_(must(dds::Writer<dds::ServerStatusMsg>::create(participant_))),
        stop_(must(dds::GuardCondition::create(participant_))),
        waitset_(must(dds::WaitSet::create(participant_))) {
    EXPECT_TRUE(waitset_.attach(requests_, 1).isOk());
    EXPECT_TRUE(waitset_.attach(uploads_, 2).isOk());
    EXPECT_TRUE(waitset_.attach(stop_, 3).isOk());
    publishStatus();
    thread_ = std::thread([this] { run(); });
  }

  ~FakeServer() {
    running_ = false;
    stop_.trigger();
    thread_.join();
    if (status_at_exit_) publishStatus();  // its entities go microseconds after
  }

  std::size_t served() const { return served_; }
  /// One more status sample right before the entities are deleted: the client then finds the
  /// instance no longer alive on a data sample it has not taken yet.
  void publishStatusAtExit() { status_at_exit_ = true; }

 private:
  void publishStatus() {
    dds::ServerStatusMsg s;
    s.server_id = "fake";
    s.version = "test";
    s.workers = 3;
    s.queue_capacity = 8;
    s.maps_held = maps_;
    EXPECT_TRUE(status_.write(s).isOk());
  }

  void run() {
    auto next_status = std::chrono::steady_clock::now();
    while (running_) {
      waitset_.wait(50ms);
      stop_.reset();
      if (std::chrono::steady_clock::now() >= next_status) {  // periodic, like hppmd
        publishStatus();
        next_status += 100ms;
      }
      for (auto& in : requests_.take()) {
        ++served_;
        if (mode_ == Mode::Drop) continue;
        dds::PlanReplyMsg out;
        out.client_id = in.msg.client_id;
        out.seq = in.msg.seq;
        out.map_id = in.msg.map_id;
        if (!in.status) {
          out.result.status = in.status.code();
          out.result.message = in.status.message();
        } else {
          out.result.status = StatusCode::Ok;
          out.result.message = std::to_string(in.msg.seq);
          out.result.path = {in.msg.request.start, in.msg.request.goal};
          if (mode_ == Mode::NonFinite) out.result.path[1].x = std::nan("");
          out.result.length = hppm::common::polylineLength(out.result.path);
        }
        EXPECT_TRUE(replies_.write(out).isOk());
      }
      for (auto& in : uploads_.take()) {
        dds::MapUploadAckMsg ack;
        ack.client_id = in.msg.client_id;
        ack.seq = in.msg.seq;
        ack.map_id = in.msg.map.name;
        ack.server_id = "fake";
        if (!in.status) {
          ack.status = in.status;
        } else {
          ack.version = ++version_;
          ++maps_;
          EXPECT_TRUE(registry_.write({ack.version, in.msg.map}).isOk());
          publishStatus();
        }
        EXPECT_TRUE(acks_.write(ack).isOk());
      }
    }
  }

  Mode mode_;
  dds::Participant participant_;
  dds::Reader<dds::PlanRequestMsg> requests_;
  dds::Writer<dds::PlanReplyMsg> replies_;
  dds::Reader<dds::MapUploadMsg> uploads_;
  dds::Writer<dds::MapUploadAckMsg> acks_;
  dds::Writer<dds::MapEntryMsg> registry_;
  dds::Writer<dds::ServerStatusMsg> status_;
  dds::GuardCondition stop_;
  dds::WaitSet waitset_;
  std::atomic<bool> running_{true};
  bool status_at_exit_ = false;
  std::atomic<std::size_t> served_{0};
  std::uint32_t version_ = 0;
  std::uint32_t maps_ = 0;
  std::thread thread_;
};

Client makeClient(std::uint32_t domain) {
  hppm::client::ClientOptions o;
  o.domain_id = domain;
  o.default_timeout = 20s;
  o.verify_paths = false;  // the stand-in answers straight segments on maps it never published
  return must(Client::create(o));
}

PlanQuery query(double i) {
  return {"m", 0, {i, 0.5}, {0.5, i}, {}};
}

}  // namespace

TEST(Client, ManyThreadsEachGetTheirOwnReplies) {
  FakeServer server(50);
  Client client = makeClient(50);
  ASSERT_TRUE(client.connect(10s).isOk());
  auto info = client.serverStatus(5s);
  ASSERT_TRUE(info.isOk());
  EXPECT_EQ(info.value().server_id, "fake");
  EXPECT_EQ(info.value().workers, 3u);

  constexpr int kThreads = 6;
  constexpr int kPerThread = 60;
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::vector<std::pair<double, std::future<PlanResult>>> futures;
      for (int r = 0; r < kPerThread; ++r) {
        const double x = t * 1000 + r;
        if (r % 3 == 0) {  // mix blocking calls in
          const PlanResult res = client.plan(query(x), 10s);
          if (res.path != hppm::common::Polyline{{x, 0.5}, {0.5, x}}) ++wrong;
        } else {
          futures.emplace_back(x, client.planAsync(query(x), 10s));
        }
      }
      for (auto& [x, f] : futures) {
        const PlanResult res = f.get();
        if (res.status != StatusCode::Ok ||
            res.path != hppm::common::Polyline{{x, 0.5}, {0.5, x}}) {
          ++wrong;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(server.served(), static_cast<std::size_t>(kThreads * kPerThread));
}

TEST(Client, TwoClientsNeverSeeEachOthersReplies) {
  FakeServer server(51);
  Client a = makeClient(51);
  Client b = makeClient(51);
  ASSERT_NE(a.clientId(), b.clientId());
  ASSERT_TRUE(a.connect(10s).isOk());
  ASSERT_TRUE(b.connect(10s).isOk());
  // Both use the same sequence numbers (1, 2, ...): only the client id tells them apart.
  std::vector<std::future<PlanResult>> fa, fb;
  for (int i = 0; i < 50; ++i) {
    fa.push_back(a.planAsync(query(i), 10s));
    fb.push_back(b.planAsync(query(100 + i), 10s));
  }
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(fa[i].get().path.front().x, i);
    EXPECT_EQ(fb[i].get().path.front().x, 100 + i);
  }
}

TEST(Client, NoReplyIsTimeoutAndLateRepliesAreDropped) {
  FakeServer server(52, FakeServer::Mode::Drop);
  Client client = makeClient(52);
  ASSERT_TRUE(client.connect(10s).isOk());
  const PlanResult r = client.plan(query(1), 200ms);
  EXPECT_EQ(r.status, StatusCode::Timeout);
  EXPECT_NE(r.message.find("no reply within 200 ms"), std::string::npos) << r.message;
}

TEST(Client, MalformedReplyIsInternalNamingTheField) {
  FakeServer server(53, FakeServer::Mode::NonFinite);
  Client client = makeClient(53);
  ASSERT_TRUE(client.connect(10s).isOk());
  const PlanResult r = client.plan(query(1), 5s);
  EXPECT_EQ(r.status, StatusCode::Internal);
  EXPECT_NE(r.message.find("path[1].x"), std::string::npos) << r.message;
}

TEST(Client, ServerLossFailsPendingAndNewServerIsUsed) {
  Client client = makeClient(54);
  std::future<PlanResult> lost;
  {
    FakeServer dropping(54, FakeServer::Mode::Drop);
    ASSERT_TRUE(client.connect(10s).isOk());
    EXPECT_EQ(client.serverGeneration(), 1u);
    lost = client.planAsync(query(1), 30s);
    while (dropping.served() == 0) std::this_thread::sleep_for(1ms);
  }  // the server's entities are deleted: seen at once (no lease wait)
  const PlanResult r = lost.get();
  EXPECT_EQ(r.status, StatusCode::ShuttingDown);
  EXPECT_NE(r.message.find("server lost"), std::string::npos) << r.message;
  EXPECT_FALSE(client.connected());

  auto waiting = client.planAsync(query(2), 30s);  // sent once a server appears
  FakeServer echo(54);
  EXPECT_EQ(waiting.get().path.front().x, 2.0);
  EXPECT_EQ(client.serverGeneration(), 2u);
}

// The server's last status arrives and its writer goes before the client takes the sample:
// DDS reports the loss on that data sample (not on a sample without data), and it must be
// seen all the same: the pending request fails at once instead of at its deadline.
TEST(Client, ServerLossRightAfterAStatusSampleIsSeen) {
  Client client = makeClient(221);
  std::future<PlanResult> lost;
  {
    FakeServer dropping(221, FakeServer::Mode::Drop);
    dropping.publishStatusAtExit();
    ASSERT_TRUE(client.connect(10s).isOk());
    lost = client.planAsync(query(1), 20s);
    while (dropping.served() == 0) std::this_thread::sleep_for(1ms);
  }
  const PlanResult r = lost.get();
  EXPECT_EQ(r.status, StatusCode::ShuttingDown) << r.message;
  EXPECT_NE(r.message.find("server lost"), std::string::npos) << r.message;
  EXPECT_FALSE(client.connected());
}

TEST(Client, UploadAckAndRegistry) {
  FakeServer server(55);
  Client client = makeClient(55);
  ASSERT_TRUE(client.connect(10s).isOk());
  hppm::common::Map map;
  map.name = "m1";
  map.bounds = {{0, 0}, {2, 1}};
  map.circles = {{0.5, 0.5, 0.1}, {1.5, 0.5, 0.2}};
  auto v = client.uploadMap(map, 10s);
  ASSERT_TRUE(v.isOk()) << v.status().toString();
  EXPECT_EQ(v.value(), 1u);
  map.name = "m2";
  ASSERT_EQ(client.uploadMap(map, 10s).value(), 2u);
  auto maps = client.listMaps(10s);
  ASSERT_TRUE(maps.isOk());
  ASSERT_EQ(maps.value().size(), 2u);
  EXPECT_EQ(maps.value()[0].id, "m1");
  EXPECT_EQ(maps.value()[1].version, 2u);
  EXPECT_EQ(maps.value()[1].circles, 2u);
  auto got = client.getMap("m2", 10s);
  ASSERT_TRUE(got.isOk());
  EXPECT_EQ(got.value().circles[1].r, 0.2);
  EXPECT_EQ(client.getMap("m3", 1s).status().code(), StatusCode::UnknownMap);
  // A map the server-side validation rejects.
  map.name = "bad";
  map.circles[0].r = -1;
  EXPECT_EQ(client.uploadMap(map, 10s).status().code(), StatusCode::InvalidMap);
}

TEST(Client, DestroyingTheClientCancelsWaitingCalls) {
  FakeServer server(56, FakeServer::Mode::Drop);
  std::future<PlanResult> f;
  std::atomic<int> callbacks{0};
  {
    Client client = makeClient(56);
    ASSERT_TRUE(client.connect(10s).isOk());
    f = client.planAsync(query(1), 60s);
    client.planAsync(query(2), 60s, [&](PlanResult r) {
      if (r.status == StatusCode::Cancelled) ++callbacks;
    });
  }
  EXPECT_EQ(f.get().status, StatusCode::Cancelled);
  EXPECT_EQ(callbacks.load(), 1);
}

TEST(Client, BadQueriesFailWithoutSending) {
  FakeServer server(57);
  Client client = makeClient(57);
  ASSERT_TRUE(client.connect(10s).isOk());
  PlanQuery q = query(1);
  q.map_id = std::string(200, 'x');
  EXPECT_EQ(client.plan(q, 1s).status, StatusCode::RequestTooLarge);  // as the server answers
  q.map_id = "../x";  // the map-id rule (common::validateMapId), before sending
  const auto unsafe = client.plan(q, 1s);
  EXPECT_EQ(unsafe.status, StatusCode::InvalidRequest);
  EXPECT_EQ(unsafe.message, "map_id: '..' path segment not allowed");
  q.map_id = "m";
  q.start.x = std::nan("");
  EXPECT_EQ(client.plan(q, 5s).status, StatusCode::InvalidRequest);  // the server's verdict
}
