// Several hppmd on one domain, and the client's own defences (issue 10). Domain ids 63-67,
// 69 (throughput, by hand), 71-74.
//
//  - ThreeServersEightClients: each request computed by exactly one server, paths identical
//    to the in-process core (`hppm plan --local`), work spread over the servers.
//  - KillOneServerMidBatch: kill -9 of one of three servers: nothing lost, nothing answered
//    twice, the failover time printed.
//  - LateServerServesEarlierUploads / UploadGetsOneVersionOnEveryServer: registry agreement.
//  - ForgedRepliesAreNeverReturned: a participant answering a victim's requests (and one
//    posing as a server) never gets a forged path returned as ok.
//  - StatusShowsEveryServer: `hppm status` (text and --json) lists all three servers.
//  - BusyIsFailedOverToAnotherServer: a busy (queue full) reply is resent to another server.
//  - RacingUploadsConvergeAndKeepEveryAcknowledgedUpload: the agreement rule under races.
// Sizes: HPPM_DIST_REQUESTS requests per client (default 100), HPPM_DIST_BUSY_REQUESTS (60),
// HPPM_DIST_RACE_ROUNDS (8).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.hpp"
#include "client_support.hpp"
#include "hppm/client/client.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/dds/entities.hpp"
#include "hppm/server/map_store.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using hppm::client::Client;
using hppm::client::PlanQuery;
using hppm::common::PlanResult;
using hppm::common::StatusCode;
using Clock = std::chrono::steady_clock;
using hppm::test::CliRun;
using hppm::test::envOr;
using hppm::test::eventually;
using hppm::test::fixedOptions;
using hppm::test::kSampleMaps;
using hppm::test::loadMap;
using hppm::test::loadQueries;
using hppm::test::makeClient;
using hppm::test::planLocally;

namespace {

hppm::test::ServerOptions serverOptions(std::uint32_t domain, const std::string& id,
                                        std::vector<std::string> extra = {}) {
  hppm::test::ServerOptions o;
  o.domain = domain;
  o.args = {"--server-id", id, "--workers", "1", "--queue-capacity", "1000"};
  o.args.insert(o.args.end(), extra.begin(), extra.end());
  return o;
}

// Waits until the client sees `n` servers that hold `map_id` (any version when 0).
bool seesServersHolding(const Client& c, std::size_t n, const std::string& map_id,
                        std::uint32_t version = 0) {
  return eventually(
      [&] {
        std::size_t k = 0;
        for (const auto& s : c.servers()) {
          if (!s.alive) continue;
          for (const auto& h : s.maps) {
            k += h.id == map_id && (version == 0 || h.version == version) ? 1 : 0;
          }
        }
        return k >= n;
      },
      20s);
}

// requests_served + requests_failed per server, from the client's view of their status.
std::map<std::string, std::uint64_t> answeredPerServer(const Client& c) {
  std::map<std::string, std::uint64_t> out;
  for (const auto& s : c.servers()) out[s.server_id] = s.requests_served + s.requests_failed;
  return out;
}

std::size_t countLines(const std::string& log, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = log.find(what); at != std::string::npos; at = log.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(MultiServer, ThreeServersEightClients) {
  const std::uint32_t domain = 63;
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  ASSERT_FALSE(queries.empty());
  const auto local = planLocally(map, queries);
  std::vector<std::unique_ptr<hppm::test::ServerProcess>> servers;
  for (int i = 1; i <= 3; ++i) {
    servers.push_back(std::make_unique<hppm::test::ServerProcess>(
        serverOptions(domain, "s" + std::to_string(i))));
    ASSERT_TRUE(servers.back()->start()) << servers.back()->error();
  }
  const std::size_t per_client = envOr("HPPM_DIST_REQUESTS", 100);
  constexpr int kClients = 8;
  std::vector<Client> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.push_back(makeClient(domain));
    ASSERT_TRUE(clients.back().connect(20s));
    ASSERT_TRUE(seesServersHolding(clients.back(), 3, map.name));
  }
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      std::vector<std::pair<std::size_t, std::future<PlanResult>>> futures;
      for (std::size_t i = 0; i < per_client; ++i) {
        const std::size_t qi = (c * per_client + i) % queries.size();
        const auto& q = queries[qi];
        futures.emplace_back(
            qi, clients[c].planAsync({map.name, 0, q.start, q.goal, fixedOptions()}, 120s));
      }
      for (auto& [qi, f] : futures) {
        const PlanResult r = f.get();
        if (r.status != local[qi].status || r.path != local[qi].path) {
          ++wrong;
          ADD_FAILURE() << "client " << c << " query " << qi << ": " << r.message;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
  // Each request computed exactly once: the servers' counts add up to the requests.
  std::map<std::string, std::uint64_t> per_server;
  ASSERT_TRUE(eventually(
      [&] {
        per_server = answeredPerServer(clients[0]);
        std::uint64_t sum = 0;
        for (const auto& [sid, n] : per_server) sum += n;
        return sum == kClients * per_client;
      },
      10s));
  std::uint64_t sum = 0;
  for (const auto& [sid, n] : per_server) {
    std::printf("MultiServer: server %s computed %llu requests\n", sid.c_str(),
                static_cast<unsigned long long>(n));
    sum += n;
    EXPECT_GT(n, 0u) << sid << " got no work";
  }
  EXPECT_EQ(sum, kClients * per_client);
  for (auto& c : clients) EXPECT_EQ(c.droppedReplies(), 0u);
  for (auto& s : servers) {
    const std::string log = s->log();
    EXPECT_EQ(countLines(log, "duplicate ignored"), 0u);
    EXPECT_EQ(s->stop(), 0) << log;
  }
}

TEST(MultiServer, KillOneServerMidBatch) {
  const std::uint32_t domain = 64;
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  const auto local = planLocally(map, queries);
  std::vector<std::unique_ptr<hppm::test::ServerProcess>> servers;
  for (int i = 1; i <= 3; ++i) {
    servers.push_back(std::make_unique<hppm::test::ServerProcess>(
        serverOptions(domain, "k" + std::to_string(i))));
    ASSERT_TRUE(servers.back()->start()) << servers.back()->error();
  }
  std::mutex mutex;
  std::vector<std::pair<Clock::time_point, hppm::client::ServerEvent>> events;
  hppm::client::ClientOptions o;
  o.on_server_event = [&](const hppm::client::ServerEvent& e) {
    std::lock_guard lock(mutex);
    events.emplace_back(Clock::now(), e);
  };
  constexpr int kClients = 4;
  const std::size_t per_client = envOr("HPPM_DIST_REQUESTS", 100);
  std::vector<Client> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.push_back(makeClient(domain, o));
    ASSERT_TRUE(seesServersHolding(clients.back(), 3, map.name));
    // All three take requests from this client (matched both ways), so k2 gets a share.
    ASSERT_TRUE(eventually(
        [&] {
          std::size_t ready = 0;
          for (const auto& s : clients.back().servers()) ready += s.ready ? 1 : 0;
          return ready == 3;
        },
        20s));
  }
  std::atomic<std::size_t> completed{0};
  std::atomic<std::size_t> answered{0};
  std::vector<std::vector<std::pair<std::size_t, std::future<PlanResult>>>> futures(kClients);
  for (int c = 0; c < kClients; ++c) {
    for (std::size_t i = 0; i < per_client; ++i) {
      const std::size_t qi = (c * per_client + i) % queries.size();
      const auto& q = queries[qi];
      auto promise = std::make_shared<std::promise<PlanResult>>();
      futures[c].emplace_back(qi, promise->get_future());
      clients[c].planAsync({map.name, 0, q.start, q.goal, fixedOptions()}, 120s,
                           [promise, &answered](PlanResult r) {
                             ++answered;
                             promise->set_value(std::move(r));
                           });
    }
  }
  // Kill k2 once a tenth of the batch is answered: most of its share is still outstanding.
  const std::size_t total = kClients * per_client;
  ASSERT_TRUE(eventually([&] { return answered.load() >= total / 10; }, 60s));
  const auto killed_at = Clock::now();
  servers[1]->signal(SIGKILL);
  EXPECT_EQ(servers[1]->wait(10s), hppm::test::kKilledBySignalBase + SIGKILL);
  int wrong = 0;
  Clock::time_point last_done = killed_at;
  for (int c = 0; c < kClients; ++c) {
    for (auto& [qi, f] : futures[c]) {
      const PlanResult r = f.get();
      last_done = std::max(last_done, Clock::now());
      ++completed;
      if (r.status != local[qi].status || r.path != local[qi].path) {
        ++wrong;
        ADD_FAILURE() << "client " << c << " query " << qi << ": "
                      << hppm::common::statusName(r.status) << " " << r.message;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(completed.load(), total);
  std::uint64_t resent = 0;
  for (auto& c : clients) resent += c.resentRequests();
  EXPECT_GT(resent, 0u) << "the kill came after k2's last request: nothing was failed over";
  double detect_ms = -1;
  EXPECT_TRUE(eventually(
      [&] {
        std::lock_guard lock(mutex);
        for (const auto& [t, e] : events) {
          if (e.kind == hppm::client::ServerEvent::Kind::Lost && e.server_id == "k2") return true;
        }
        return false;
      },
      10s));
  {
    std::lock_guard lock(mutex);
    for (const auto& [t, e] : events) {
      if (e.kind == hppm::client::ServerEvent::Kind::Lost && e.server_id == "k2") {
        detect_ms = std::chrono::duration<double, std::milli>(t - killed_at).count();
        break;
      }
    }
  }
  std::printf(
      "MultiServer: kill -9 of k2 with %zu requests in flight: loss seen after %.0f ms, %llu "
      "requests resent, batch done %.0f ms after the kill\n",
      total, detect_ms, static_cast<unsigned long long>(resent),
      std::chrono::duration<double, std::milli>(last_done - killed_at).count());
  EXPECT_GE(detect_ms, 0.0) << "no Lost event for k2";
  for (std::size_t i : {0u, 2u}) EXPECT_EQ(servers[i]->stop(), 0) << servers[i]->log();
}

TEST(MultiServer, UploadGetsOneVersionOnEveryServerAndLateServerServesIt) {
  const std::uint32_t domain = 65;
  hppm::test::ServerProcess a(serverOptions(domain, "a"));
  hppm::test::ServerProcess b(serverOptions(domain, "b"));
  ASSERT_TRUE(a.start()) << a.error();
  ASSERT_TRUE(b.start()) << b.error();
  auto uploader = std::make_unique<Client>(makeClient(domain));
  Client& client = *uploader;
  ASSERT_TRUE(seesServersHolding(client, 2, "paper-200-s1"));
  auto map = loadMap("paper-200-s1");
  map.name = "shared/m";
  auto v1 = client.uploadMap(map, 20s);
  ASSERT_TRUE(v1) << v1.status().toString();
  map.circles.pop_back();
  auto v2 = client.uploadMap(map, 20s);
  ASSERT_TRUE(v2) << v2.status().toString();
  EXPECT_EQ(v2.value(), v1.value() + 1);
  // A second client uploads the same id: it names the next version, on every server.
  auto other_client = std::make_unique<Client>(makeClient(domain));
  Client& other = *other_client;
  ASSERT_TRUE(seesServersHolding(other, 2, "shared/m", v2.value()));
  map.circles.pop_back();
  auto v3 = other.uploadMap(map, 20s);
  ASSERT_TRUE(v3) << v3.status().toString();
  EXPECT_EQ(v3.value(), v2.value() + 1);
  ASSERT_TRUE(seesServersHolding(client, 2, "shared/m", v3.value()));
  std::uint64_t digest = 0;
  for (const auto& s : client.servers()) {
    for (const auto& h : s.maps) {
      if (h.id != "shared/m") continue;
      EXPECT_EQ(h.version, v3.value()) << s.server_id;
      if (digest == 0) digest = h.digest;
      EXPECT_EQ(h.digest, digest) << s.server_id << " holds other content";
    }
  }
  // The uploaders leave (their upload samples with them); a server started now obtains the
  // map from the other servers' registry entries before it lists it.
  uploader.reset();
  other_client.reset();
  hppm::test::ServerProcess late(serverOptions(domain, "late"));
  ASSERT_TRUE(late.start()) << late.error();
  Client watcher = makeClient(domain);
  ASSERT_TRUE(seesServersHolding(watcher, 3, "shared/m", v3.value()));
  for (const auto& s : watcher.servers()) {
    for (const auto& h : s.maps) {
      if (h.id == "shared/m") {
        EXPECT_EQ(h.digest, digest) << s.server_id;
      }
    }
  }
  EXPECT_EQ(a.stop(), 0);
  EXPECT_EQ(b.stop(), 0);
  const PlanResult r = watcher.plan({"shared/m", 0, {0.0, 0.0}, {1.0, 1.0}, fixedOptions()}, 30s);
  EXPECT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_NE(late.log().find("taken from the registry"), std::string::npos) << late.log();
  EXPECT_EQ(late.stop(), 0);
}

// A participant that reads the victim's requests (no security on this domain) answers each
// at once with a straight 2-point path through the obstacles, and another poses as a server.
TEST(ClientDefence, ForgedRepliesAreNeverReturned) {
  const std::uint32_t domain = 66;
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  const auto local = planLocally(map, queries);
  hppm::test::ServerProcess server(serverOptions(domain, "real"));
  ASSERT_TRUE(server.start()) << server.error();

  auto fp = hppm::dds::Participant::create(domain);
  ASSERT_TRUE(fp);
  auto sniff = hppm::dds::Reader<hppm::dds::PlanRequestMsg>::create(fp.value());
  auto forge = hppm::dds::Writer<hppm::dds::PlanReplyMsg>::create(fp.value());
  ASSERT_TRUE(sniff && forge);
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> forged{0};
  std::thread forger([&] {
    while (!stop) {
      for (auto& in : sniff.value().take(64)) {
        hppm::dds::PlanReplyMsg out;
        out.client_id = in.msg.client_id;
        out.seq = in.msg.seq;
        out.map_id = in.msg.map_id;
        out.map_version = 1;
        out.result.status = StatusCode::Ok;
        out.result.path = {in.msg.request.start, in.msg.request.goal};
        out.result.length = hppm::common::polylineLength(out.result.path);
        if (forge.value().write(out)) ++forged;
      }
      std::this_thread::sleep_for(100us);
    }
  });
  Client victim = makeClient(domain);
  ASSERT_TRUE(seesServersHolding(victim, 1, map.name));
  const std::size_t n = std::min<std::size_t>(queries.size(), 50);
  for (std::size_t i = 0; i < n; ++i) {
    const PlanResult r =
        victim.plan({map.name, 0, queries[i].start, queries[i].goal, fixedOptions()}, 30s);
    EXPECT_EQ(r.status, local[i].status) << i << ": " << r.message;
    EXPECT_EQ(r.path, local[i].path) << i;
  }
  stop = true;
  forger.join();
  std::printf("ClientDefence: %zu forged replies written, %llu dropped by the client\n",
              forged.load(), static_cast<unsigned long long>(victim.droppedReplies()));
  EXPECT_GT(forged.load(), 0u);
  EXPECT_GE(victim.droppedReplies(), forged.load() / 2);
  EXPECT_EQ(server.stop(), 0);

  // A fake server: its status lists the map, it answers with straight paths. Without the
  // real server, the client's path check is what stands between it and the caller.
  auto status = hppm::dds::Writer<hppm::dds::ServerStatusMsg>::create(fp.value());
  auto sniff2 = hppm::dds::Reader<hppm::dds::PlanRequestMsg>::create(fp.value());
  ASSERT_TRUE(status && sniff2);
  hppm::dds::ServerStatusMsg st;
  st.server_id = "evil";
  st.version = "x";
  st.workers = 1;
  st.maps = {{map.name, 1, 0}};
  st.maps_held = 1;
  ASSERT_TRUE(status.value().write(st));
  std::thread evil([&] {
    const auto end = Clock::now() + 20s;
    std::size_t answered = 0;
    while (answered < 5 && Clock::now() < end) {
      for (auto& in : sniff2.value().take(64)) {
        hppm::dds::PlanReplyMsg out;
        out.client_id = in.msg.client_id;
        out.seq = in.msg.seq;
        out.map_id = in.msg.map_id;
        out.map_version = 1;
        out.result.status = StatusCode::Ok;
        out.result.path = {in.msg.request.start, in.msg.request.goal};
        (void)forge.value().write(out);
        ++answered;
      }
      std::this_thread::sleep_for(1ms);
    }
  });
  // The registry entry of paper-200-s1 v1 is still held by the victim (from the real server).
  std::size_t invalid = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    const PlanResult r =
        victim.plan({map.name, 0, queries[i].start, queries[i].goal, fixedOptions()}, 10s);
    EXPECT_NE(r.status, StatusCode::Ok) << i << ": a forged path was returned as ok";
    if (r.status == StatusCode::InvalidPath) ++invalid;
  }
  evil.join();
  EXPECT_GT(invalid, 0u);
}

// What the client's check costs (printed, not asserted): the same batch with and without it.
TEST(ClientDefence, CheckCost) {
  const std::uint32_t domain = 67;
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  hppm::test::ServerProcess server(serverOptions(domain, "cost", {"--workers", "2"}));
  ASSERT_TRUE(server.start()) << server.error();
  for (bool verify : {false, true, false, true}) {
    hppm::client::ClientOptions o;
    o.verify_paths = verify;
    Client c = makeClient(domain, o);
    ASSERT_TRUE(seesServersHolding(c, 1, map.name));
    (void)c.plan({map.name, 0, queries[0].start, queries[0].goal, fixedOptions()}, 30s);
    const auto t0 = Clock::now();
    std::vector<std::future<PlanResult>> fs;
    for (const auto& q : queries) {
      fs.push_back(c.planAsync({map.name, 0, q.start, q.goal, fixedOptions()}, 60s));
    }
    std::size_t ok = 0;
    for (auto& f : fs) ok += f.get().status == StatusCode::Ok ? 1 : 0;
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::printf("ClientDefence: %zu queries (%zu ok), check %s: %.1f ms\n", queries.size(), ok,
                verify ? "on " : "off", ms);
  }
  EXPECT_EQ(server.stop(), 0);
  // The check's own cost, as the client pays it: preparing the map entry once, then
  // common::validatePath per ok path.
  const auto t0 = Clock::now();
  auto prepared = hppm::common::PreparedMap::build(map);
  ASSERT_TRUE(prepared);
  const double prepare_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const auto local = planLocally(map, queries);
  std::vector<double> us;
  std::size_t points = 0;
  for (std::size_t i = 0; i < local.size(); ++i) {
    if (local[i].status != StatusCode::Ok) continue;
    const auto c0 = Clock::now();
    EXPECT_TRUE(hppm::common::validatePath(*prepared.value(), local[i].path, queries[i].start,
                                           queries[i].goal));
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - c0).count());
    points += local[i].path.size();
  }
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    std::printf(
        "ClientDefence: map '%s' (%zu circles) prepared in %.1f ms; validatePath on %zu paths "
        "(%zu points in all): median %.1f us, worst %.1f us\n",
        map.name.c_str(), map.circles.size(), prepare_ms, us.size(), points, us[us.size() / 2],
        us.back());
  }
}

// Throughput with 1, 2 and 3 servers on this machine (by hand, not in CI):
//   netns-run build/tests/system/test_system_dist --gtest_also_run_disabled_tests
//     --gtest_filter='*Throughput*'
// The same 2 cores serve every configuration: 1 server x 2 workers, 2 x 1, 3 x 1 (three
// worker threads on two cores). 8 clients x HPPM_DIST_REQUESTS requests on paper-200-s1,
// HPPM_DIST_ROUNDS rounds (default 3) each; prints the median and worst requests/s.
TEST(MultiServer, DISABLED_Throughput) {
  const std::uint32_t domain = 69;
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  const std::size_t per_client = envOr("HPPM_DIST_REQUESTS", 100);
  const std::size_t rounds = envOr("HPPM_DIST_ROUNDS", 3);
  std::printf("Throughput: load average %s",
              [] {
                std::ifstream in("/proc/loadavg");
                std::string l;
                std::getline(in, l);
                return l + "\n";
              }()
                  .c_str());
  for (int n = 1; n <= 3; ++n) {
    std::vector<std::unique_ptr<hppm::test::ServerProcess>> servers;
    for (int i = 0; i < n; ++i) {
      servers.push_back(std::make_unique<hppm::test::ServerProcess>(
          serverOptions(domain + 0, "t" + std::to_string(i), {"--workers", n == 1 ? "2" : "1"})));
      ASSERT_TRUE(servers.back()->start()) << servers.back()->error();
    }
    std::vector<Client> clients;
    for (int c = 0; c < 8; ++c) {
      clients.push_back(makeClient(domain));
      ASSERT_TRUE(seesServersHolding(clients.back(), n, map.name));
    }
    std::vector<double> rates;
    for (std::size_t r = 0; r < rounds; ++r) {
      const auto t0 = Clock::now();
      std::vector<std::thread> threads;
      std::atomic<std::size_t> ok{0};
      for (int c = 0; c < 8; ++c) {
        threads.emplace_back([&, c] {
          std::vector<std::future<PlanResult>> fs;
          for (std::size_t i = 0; i < per_client; ++i) {
            const auto& q = queries[(c * per_client + i) % queries.size()];
            fs.push_back(
                clients[c].planAsync({map.name, 0, q.start, q.goal, fixedOptions()}, 300s));
          }
          for (auto& f : fs) ok += f.get().status == StatusCode::Ok ? 1 : 0;
        });
      }
      for (auto& t : threads) t.join();
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      rates.push_back(8.0 * per_client / s);
      EXPECT_EQ(ok.load(), 8 * per_client);
    }
    std::sort(rates.begin(), rates.end());
    std::printf(
        "Throughput: %d server(s) x %d worker(s): median %.0f requests/s, worst %.0f "
        "(%zu rounds of 8 x %zu)\n",
        n, n == 1 ? 2 : 1, rates[rates.size() / 2], rates.front(), rounds, per_client);
    for (auto& s : servers) EXPECT_EQ(s->stop(), 0);
  }
}

namespace {

// `hppm ARGS` under a 60 s timeout.
CliRun runCli(const std::string& args) {
  return hppm::test::runHppmLine(args, "timeout 60 ");
}

}  // namespace

// `hppm status` shows every server on the domain (id, version, load, maps), text and JSON.
TEST(MultiServer, StatusShowsEveryServer) {
  const std::uint32_t domain = 71;
  std::vector<std::unique_ptr<hppm::test::ServerProcess>> servers;
  for (int i = 1; i <= 3; ++i) {
    servers.push_back(std::make_unique<hppm::test::ServerProcess>(
        serverOptions(domain, "st" + std::to_string(i), {"--workers", std::to_string(i)})));
    ASSERT_TRUE(servers.back()->start()) << servers.back()->error();
  }
  // Every server holds the map the test then looks for (the sample maps are preloaded).
  Client watcher = makeClient(domain);
  ASSERT_TRUE(seesServersHolding(watcher, 3, "paper-200-s1"));
  const std::string d = "--domain " + std::to_string(domain) + " ";
  const CliRun text = runCli(d + "status --timeout 20");
  EXPECT_EQ(text.code, 0) << text.out;
  std::printf("%s", text.out.c_str());
  EXPECT_NE(text.out.find("3 servers on domain 71 (3 ready)"), std::string::npos) << text.out;
  for (int i = 1; i <= 3; ++i) {
    const std::string id = "st" + std::to_string(i);
    EXPECT_NE(text.out.find("server " + id + " (hppmd "), std::string::npos) << text.out;
    EXPECT_NE(text.out.find(std::to_string(i) + " workers"), std::string::npos) << text.out;
  }
  EXPECT_EQ(countLines(text.out, "paper-200-s1 v1"), 3u) << text.out;

  const CliRun json = runCli(d + "status --json --timeout 20");
  EXPECT_EQ(json.code, 0) << json.out;
  const auto j = nlohmann::json::parse(json.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << json.out;
  ASSERT_TRUE(j.contains("servers")) << json.out;
  EXPECT_EQ(j["server_id"], "st1") << "the first ready server's fields stay at the top";
  ASSERT_EQ(j["servers"].size(), 3u) << json.out;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& s = j["servers"][i];
    EXPECT_EQ(s["server_id"], "st" + std::to_string(i + 1));
    EXPECT_EQ(s["workers"], i + 1);
    EXPECT_EQ(s["ready"], true);
    EXPECT_EQ(s["alive"], true);
    EXPECT_TRUE(s.contains("load") && s.contains("in_flight") && s.contains("version"));
    bool holds = false;
    for (const auto& m : s["maps"])
      holds = holds || (m["id"] == "paper-200-s1" && m["version"] == 1);
    EXPECT_TRUE(holds) << s.dump();
  }
  for (auto& s : servers) EXPECT_EQ(s->stop(), 0) << s->log();
}

// A busy reply (queue full) is failed over to another server holding the map version: a
// server with room for one queued request next to one with room for many, a burst of
// requests spread over both. With failover off the burst gets busy replies (the set-up
// overloads the small server); with it every request is answered ok, identical to local.
TEST(MultiServer, BusyIsFailedOverToAnotherServer) {
  const std::uint32_t domain = 72;
  const auto map = loadMap("paper-200-s1");
  const auto queries = loadQueries("paper-200-s1");
  const auto local = planLocally(map, queries);
  hppm::test::ServerProcess small(serverOptions(domain, "small", {"--queue-capacity", "1"}));
  hppm::test::ServerProcess big(serverOptions(domain, "big"));
  ASSERT_TRUE(small.start()) << small.error();
  ASSERT_TRUE(big.start()) << big.error();
  const std::size_t n = envOr("HPPM_DIST_BUSY_REQUESTS", 60);
  for (bool failover : {false, true}) {
    hppm::client::ClientOptions o;
    o.failover = failover;
    Client c = makeClient(domain, o);
    ASSERT_TRUE(seesServersHolding(c, 2, map.name));
    ASSERT_TRUE(eventually(
        [&] {
          std::size_t ready = 0;
          for (const auto& s : c.servers()) ready += s.ready ? 1 : 0;
          return ready == 2;
        },
        20s));
    std::vector<std::pair<std::size_t, std::future<PlanResult>>> fs;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t qi = i % queries.size();
      const auto& q = queries[qi];
      fs.emplace_back(qi, c.planAsync({map.name, 0, q.start, q.goal, fixedOptions()}, 60s));
    }
    std::size_t busy = 0;
    std::size_t wrong = 0;
    for (auto& [qi, f] : fs) {
      const PlanResult r = f.get();
      if (r.status == StatusCode::Busy) {
        ++busy;
        EXPECT_NE(r.message.find("queue full"), std::string::npos) << r.message;
      } else if (r.status != local[qi].status || r.path != local[qi].path) {
        ++wrong;
        ADD_FAILURE() << "query " << qi << ": " << hppm::common::statusName(r.status) << " "
                      << r.message;
      }
    }
    std::printf(
        "MultiServer: %zu requests over 'small' (queue 1) and 'big', failover %s: %zu busy "
        "returned, %llu resent after busy\n",
        n, failover ? "on" : "off", busy, static_cast<unsigned long long>(c.busyResentRequests()));
    EXPECT_EQ(wrong, 0u);
    if (failover) {
      EXPECT_EQ(busy, 0u) << "busy replies returned although 'big' held the map with room";
      EXPECT_GT(c.busyResentRequests(), 0u) << "'small' was never busy: the test proves nothing";
    } else {
      EXPECT_GT(busy, 0u) << "'small' was never busy: the set-up does not overload it";
      EXPECT_EQ(c.busyResentRequests(), 0u);
    }
  }
  EXPECT_EQ(small.stop(), 0) << small.log();
  EXPECT_EQ(big.stop(), 0) << big.log();
}

namespace {

// One server's map store as it is on disk: (map id, version) -> content digest (16 hex), from
// each file's header line ("hppm-map-store/1 version=<v> digest=<hex> ..."). Ids of the test
// use only [A-Za-z0-9-], which the store's file names keep as they are.
std::map<std::pair<std::string, std::uint32_t>, std::string> storeDigests(
    const std::filesystem::path& dir) {
  std::map<std::pair<std::string, std::uint32_t>, std::string> out;
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = f.path().filename().string();
    const std::string suffix = ".hppm-map";
    if (name.empty() || name[0] == '.' || name.size() <= suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;  // temporary files of a write in progress
    }
    const std::size_t dot_v = name.rfind(".v", name.size() - suffix.size());
    if (dot_v == std::string::npos) continue;
    std::ifstream in(f.path());
    std::string header;
    if (!std::getline(in, header)) continue;
    const std::size_t v = header.find(" version=");
    const std::size_t d = header.find(" digest=");
    if (v == std::string::npos || d == std::string::npos) continue;
    const auto version =
        static_cast<std::uint32_t>(std::strtoul(header.c_str() + v + 9, nullptr, 10));
    out[{name.substr(0, dot_v), version}] = header.substr(d + 8, 16);
  }
  return out;
}

}  // namespace

// Upload agreement under races (docs/multi-server.md "Racing uploads"): three uploaders send
// different content under one map id at the same instant to three servers, one id per round
// (HPPM_DIST_RACE_ROUNDS, default 8). Whatever order the uploads reach each server in:
//  - every upload acknowledged to its caller is held by every server under the acknowledged
//    version with exactly its content (nothing acknowledged is lost), and
//  - the servers converge: every version number of every id has the same content on every
//    server (read from each server's map store on disk).
// Without the convergence rule, a round in which two servers took different uploads first
// leaves that version with two contents for good.
TEST(MultiServer, RacingUploadsConvergeAndKeepEveryAcknowledgedUpload) {
  const std::uint32_t domain = 73;
  const std::size_t rounds = envOr("HPPM_DIST_RACE_ROUNDS", 8);
  constexpr int kServers = 3;
  constexpr int kUploaders = 3;
  const std::filesystem::path base =
      std::filesystem::path(HPPM_SYSTEST_LOG_DIR) / ("upload-race-" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  const std::filesystem::path cfg = base / "hppmd.json";
  std::ofstream(cfg) << R"({"map_versions_kept": 64, "status_period_ms": 100})";
  std::vector<std::unique_ptr<hppm::test::ServerProcess>> servers;
  for (int i = 1; i <= kServers; ++i) {
    auto o = serverOptions(domain, "r" + std::to_string(i),
                           {"--map-store", (base / ("store-" + std::to_string(i))).string()});
    o.config = cfg.string();
    servers.push_back(std::make_unique<hppm::test::ServerProcess>(o));
    ASSERT_TRUE(servers.back()->start()) << servers.back()->error();
  }
  std::vector<Client> uploaders;
  for (int u = 0; u < kUploaders; ++u) {
    uploaders.push_back(makeClient(domain));
    ASSERT_TRUE(eventually(
        [&] {
          std::size_t ready = 0;
          for (const auto& s : uploaders.back().servers()) ready += s.ready ? 1 : 0;
          return ready == kServers;
        },
        20s));
  }
  const auto base_map = loadMap("paper-200-s1");
  struct Acked {
    std::string id;
    std::uint32_t version;
    std::string digest;
  };
  std::vector<Acked> acked;
  std::size_t refused = 0;
  for (std::size_t k = 0; k < rounds; ++k) {
    const std::string id = "race-" + std::to_string(k);
    std::vector<hppm::common::Map> content(kUploaders, base_map);
    for (int u = 0; u < kUploaders; ++u) {
      content[u].name = id;
      content[u].circles.erase(content[u].circles.begin() + static_cast<long>(k * kUploaders + u));
    }
    std::promise<void> go;
    std::shared_future<void> start = go.get_future().share();
    std::vector<std::future<hppm::common::Result<std::uint32_t>>> results;
    for (int u = 0; u < kUploaders; ++u) {
      results.push_back(std::async(std::launch::async, [&, u] {
        start.wait();
        return uploaders[u].uploadMap(content[u], 30s);
      }));
    }
    go.set_value();
    for (int u = 0; u < kUploaders; ++u) {
      auto r = results[u].get();
      if (r) {
        acked.push_back(
            {id, r.value(), hppm::server::digestHex(hppm::server::mapDigest(content[u]))});
      } else {
        ++refused;
        EXPECT_EQ(r.status().code(), StatusCode::MapVersionMismatch) << r.status().toString();
      }
    }
  }
  // Convergence: every (id, version) any server stores, stored by all with one digest.
  std::vector<std::map<std::pair<std::string, std::uint32_t>, std::string>> held(kServers);
  std::size_t split = 0;
  std::string split_text;  // the last split (id, version) and its contents
  const bool converged = eventually(
      [&] {
        for (int i = 0; i < kServers; ++i) {
          held[i] = storeDigests(base / ("store-" + std::to_string(i + 1)));
        }
        split = 0;
        split_text.clear();
        std::set<std::pair<std::string, std::uint32_t>> keys;
        for (const auto& h : held) {
          for (const auto& [key, d] : h) keys.insert(key);
        }
        for (const auto& key : keys) {
          std::set<std::string> digests;
          for (const auto& h : held) {
            auto it = h.find(key);
            digests.insert(it == h.end() ? "missing" : it->second);
          }
          if (digests.size() > 1) {
            ++split;
            split_text = key.first + " v" + std::to_string(key.second) + ":";
            for (const auto& d : digests) split_text += " " + d;
          }
        }
        return split == 0;
      },
      20s);
  std::size_t converged_lines = 0;
  for (const auto& s : servers) converged_lines += countLines(s->log(), "converged to");
  std::printf(
      "MultiServer: %zu rounds of %d racing uploaders over %d servers: %zu acknowledged, %zu "
      "refused after their tries; %zu version conversions logged; %zu versions split at the "
      "end\n",
      rounds, kUploaders, kServers, acked.size(), refused, converged_lines, split);
  EXPECT_TRUE(converged) << split
                         << " (id, version) pairs hold different content on different servers, "
                            "e.g. "
                         << split_text;
  if (!converged) {
    const std::string id = split_text.substr(0, split_text.find(' '));
    for (std::size_t i = 0; i < servers.size(); ++i) {
      std::istringstream log(servers[i]->log());
      for (std::string line; std::getline(log, line);) {
        if (line.find("'" + id + "'") != std::string::npos)
          std::printf("r%zu: %s\n", i + 1, line.c_str());
      }
    }
  }
  EXPECT_GE(acked.size(), rounds) << "every round should acknowledge at least one upload";
  for (const auto& a : acked) {
    for (int i = 0; i < kServers; ++i) {
      auto it = held[i].find({a.id, a.version});
      ASSERT_NE(it, held[i].end())
          << "acknowledged " << a.id << " v" << a.version << " missing on r" << i + 1;
      EXPECT_EQ(it->second, a.digest) << "acknowledged " << a.id << " v" << a.version
                                      << " lost on r" << i + 1 << ": other content there";
    }
  }
  for (auto& s : servers) EXPECT_EQ(s->stop(), 0) << s->log();
  std::filesystem::remove_all(base);
}

// A client that starts right after another client's upload finds the map (getMap, which
// `hppm plan --map` uses), although no server has published a status listing it yet: the
// servers publish their status only every 2 s here, so the first status the new client sees
// predates the upload.
TEST(MultiServer, MapUploadedJustBeforeIsFoundByANewClient) {
  const std::uint32_t domain = 74;
  const std::string cfg =
      hppm::test::writeLogDirFile("fresh-upload.json", R"({"status_period_ms": 2000})");
  std::vector<std::unique_ptr<hppm::test::ServerProcess>> servers;
  for (int i = 1; i <= 2; ++i) {
    auto o = serverOptions(domain, "f" + std::to_string(i));
    o.config = cfg;
    servers.push_back(std::make_unique<hppm::test::ServerProcess>(o));
    ASSERT_TRUE(servers.back()->start()) << servers.back()->error();
  }
  Client uploader = makeClient(domain);
  ASSERT_TRUE(seesServersHolding(uploader, 2, "paper-200-s1"));
  auto map = loadMap("paper-200-s1");
  for (int k = 0; k < 3; ++k) {
    map.name = "fresh-" + std::to_string(k);
    auto v = uploader.uploadMap(map, 20s);
    ASSERT_TRUE(v) << v.status().toString();
    Client fresh = makeClient(domain);
    ASSERT_TRUE(fresh.connect(20s));
    auto got = fresh.getMap(map.name, 20s);
    ASSERT_TRUE(got) << map.name << ": " << got.status().toString();
    EXPECT_EQ(got.value().circles.size(), map.circles.size());
    EXPECT_EQ(fresh.getMap("fresh-never-uploaded", 20s).status().code(), StatusCode::UnknownMap);
  }
  for (auto& s : servers) EXPECT_EQ(s->stop(), 0) << s->log();
  std::filesystem::remove(cfg);
}
