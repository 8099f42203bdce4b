// Persistence end to end (issue 10): hppmd --map-store keeps every acknowledged upload across
// restarts and crashes. Domain ids 60-62 and 79 (50-59: the client unit tests).
//
// MapStoreCrash: an upload storm against hppmd, kill -9 at a random moment, restart on the
// same store; after every restart each acknowledged (map id, version) is held with the
// content that was acknowledged, everything held is a map that was sent (nothing torn or
// half-written is loaded), and the log names no skipped map file other than leftover
// temporary files. Rounds: HPPM_CRASH_ROUNDS (default 3); seed: HPPM_CRASH_SEED (default:
// from the clock, printed).
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "client_support.hpp"
#include "hppm/client/client.hpp"
#include "server_process.hpp"

using namespace std::chrono_literals;
using hppm::client::Client;
using hppm::common::Map;
using hppm::common::StatusCode;
using hppm::test::envOr;

namespace {

// Requests in these tests fail within 20 s (a server restart is part of the tests).
Client makeClient(std::uint32_t domain) {
  return hppm::test::makeClient(domain, {}, 20s);
}

bool sameMap(const Map& a, const Map& b) {
  if (a.bounds.min.x != b.bounds.min.x || a.bounds.min.y != b.bounds.min.y ||
      a.bounds.max.x != b.bounds.max.x || a.bounds.max.y != b.bounds.max.y ||
      a.robot_radius != b.robot_radius || a.circles.size() != b.circles.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.circles.size(); ++i) {
    if (a.circles[i].x != b.circles[i].x || a.circles[i].y != b.circles[i].y ||
        a.circles[i].r != b.circles[i].r) {
      return false;
    }
  }
  return true;
}

Map randomMap(const std::string& id, std::mt19937_64& rng, int n = 0) {
  Map m;
  m.name = id;
  m.bounds = {{0.0, 0.0}, {100.0, 100.0}};
  m.robot_radius = 0.1;
  std::uniform_int_distribution<int> count(200, 6000);
  std::uniform_real_distribution<double> pos(1.0, 99.0), rad(0.05, 0.4);
  if (n == 0) n = count(rng);
  for (int i = 0; i < n; ++i) m.circles.push_back({pos(rng), pos(rng), rad(rng)});
  return m;
}

std::vector<std::string> lines(const std::string& text, const std::string& with) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(at, end - at);
    if (line.find(with) != std::string::npos) out.push_back(line);
    at = end + 1;
  }
  return out;
}

}  // namespace

TEST(MapStoreCrash, EveryAckedUploadSurvivesKillNine) {
  const std::uint32_t domain = 60;
  const auto rounds = envOr("HPPM_CRASH_ROUNDS", 3);
  const auto seed = envOr(
      "HPPM_CRASH_SEED",
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::printf("MapStoreCrash: %llu rounds, seed %llu (HPPM_CRASH_ROUNDS, HPPM_CRASH_SEED)\n",
              static_cast<unsigned long long>(rounds), static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  const std::filesystem::path store = std::filesystem::path(HPPM_SYSTEST_LOG_DIR) /
                                      ("map-store-crash-" + std::to_string(::getpid()));
  std::filesystem::remove_all(store);
  const std::vector<std::string> args = {"--map-store", store.string(), "--workers", "1"};

  std::mutex mutex;
  std::map<std::string, std::map<std::uint32_t, Map>> acked;  // id -> version -> content
  std::map<std::string, std::vector<Map>> sent;               // id -> every content sent
  std::size_t total_acked = 0;
  std::size_t kills_mid_upload = 0;
  std::size_t torn_writes_cleaned = 0;  // temporary files of writes cut by the kill
  std::size_t superseded_cleaned = 0;   // evictions cut by the kill

  for (std::uint64_t round = 0; round <= rounds; ++round) {
    hppm::test::ServerProcess server({.domain = domain, .args = args, .maps = ""});
    ASSERT_TRUE(server.start()) << server.error();
    Client client = makeClient(domain);
    ASSERT_TRUE(client.connect(20s)) << "round " << round;

    // 1. Everything acknowledged so far is held, at its version and with its content.
    const std::string log = server.log();
    for (const auto& line : lines(log, "map store: file")) {
      if (line.find("temporary file of an interrupted write") != std::string::npos) {
        ++torn_writes_cleaned;
        continue;
      }
      // Killed between storing a version and deleting the one it evicts: superseded.
      if (line.find("older than the 2 newest versions kept (deleted)") != std::string::npos) {
        ++superseded_cleaned;
        continue;
      }
      ADD_FAILURE() << "round " << round
                    << ": a map file other than a temporary one was skipped: " << line;
    }
    EXPECT_TRUE(lines(log, "not loaded").empty()) << log;
    auto listed = client.listMaps(20s);
    ASSERT_TRUE(listed) << listed.status().toString();
    std::map<std::string, std::uint32_t> newest;
    for (const auto& m : listed.value()) newest[m.id] = m.version;
    for (const auto& [id, versions] : acked) {
      const auto& [version, content] = *versions.rbegin();
      ASSERT_TRUE(newest.count(id))
          << "round " << round << ": acked map '" << id << "' v" << version << " lost";
      EXPECT_GE(newest[id], version) << id;
      // The acked (or held after the last restart) version is still held: versions_kept 2,
      // and at most one unacked upload of an id can have been written after it in the round
      // (the storm waits for each ack and stops at the first failure).
      hppm::client::PlanQuery q{id, version, {0.5, 0.5}, {99.5, 99.5}, {}};
      // A definite answer on that version: planned and checked by the client on the entry
      // it holds for it (an older held version too), not a timeout or an unverifiable reply.
      q.options.deadline_ms = 5000;
      const auto r = client.plan(q, 20s);
      EXPECT_TRUE(r.status == StatusCode::Ok || r.status == StatusCode::NoPath ||
                  r.status == StatusCode::StartNotFree || r.status == StatusCode::GoalNotFree)
          << "round " << round << ": '" << id << "' v" << version << ": "
          << hppm::common::statusName(r.status) << ": " << r.message;
      auto got = client.getMap(id, 20s);
      ASSERT_TRUE(got) << got.status().toString();
      if (newest[id] == version) {
        EXPECT_TRUE(sameMap(got.value(), content))
            << "round " << round << ": '" << id << "' v" << version << " content differs";
      } else {
        bool known = false;
        for (const auto& m : sent[id]) known = known || sameMap(got.value(), m);
        EXPECT_TRUE(known) << "'" << id << "' v" << newest[id] << " is no map that was sent";
      }
    }
    for (const auto& [id, v] : newest) {
      EXPECT_TRUE(sent.count(id)) << "held map '" << id << "' was never uploaded";
    }
    // A version held after a restart is durable, acknowledged or not: from now on it must
    // survive like an acked one. (Without this, a kill after the write of an unacked v3 in
    // one round and again after v4 in the next leaves 3 and 4 held and the acked v2 evicted,
    // which versions_kept 2 allows.)
    for (const auto& [id, v] : newest) {
      auto& versions = acked[id];
      if (!versions.empty() && versions.rbegin()->first >= v) continue;
      auto got = client.getMap(id, 20s);
      ASSERT_TRUE(got) << got.status().toString();
      versions[v] = got.value();
    }
    if (round == rounds) {
      EXPECT_EQ(server.stop(), 0) << server.log();
      break;
    }

    // 2. Upload storm, then kill -9 at a random moment.
    std::atomic<bool> stop{false};
    std::atomic<bool> in_upload{false};
    std::mt19937_64 storm_rng(rng());
    std::thread storm([&] {
      for (int k = 0; !stop.load(); ++k) {
        const std::string id = "storm/m" + std::to_string(k % 9);
        Map m = randomMap(id, storm_rng);
        {
          std::lock_guard lock(mutex);
          sent[id].push_back(m);
        }
        in_upload = true;
        auto v = client.uploadMap(m, 3s);
        in_upload = false;
        if (!v) break;  // the server is gone
        std::lock_guard lock(mutex);
        acked[id][v.value()] = m;
        ++total_acked;
      }
    });
    std::uniform_int_distribution<int> delay_ms(150, 1200);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    if (in_upload.load()) ++kills_mid_upload;
    server.signal(SIGKILL);
    EXPECT_EQ(server.wait(10s), hppm::test::kKilledBySignalBase + SIGKILL);
    stop = true;
    storm.join();
  }
  std::printf(
      "MapStoreCrash: %zu uploads acknowledged over %llu kills (%zu during an upload, %zu "
      "interrupted writes and %zu interrupted evictions cleaned up at restart)\n",
      total_acked, static_cast<unsigned long long>(rounds), kills_mid_upload, torn_writes_cleaned,
      superseded_cleaned);
  EXPECT_GT(total_acked, 0u);
  std::filesystem::remove_all(store);
}

// The store's bound gives a clear status, and nothing over it is written or held.
TEST(MapStoreCrash, FullStoreRefusesUploadWithClearStatus) {
  const std::uint32_t domain = 61;
  const std::filesystem::path store = std::filesystem::path(HPPM_SYSTEST_LOG_DIR) /
                                      ("map-store-full-" + std::to_string(::getpid()));
  std::filesystem::remove_all(store);
  const std::filesystem::path cfg = store.string() + ".json";
  {
    std::ofstream out(cfg);
    out << R"({"map_store": ")" << store.string() << R"(", "map_store_max_bytes": 200000})";
  }
  hppm::test::ServerProcess server({.domain = domain, .config = cfg.string(), .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  Client client = makeClient(domain);
  ASSERT_TRUE(client.connect(20s));
  std::mt19937_64 rng(7);
  Map small = randomMap("full/a", rng, 100);
  auto v1 = client.uploadMap(small, 10s);
  ASSERT_TRUE(v1) << v1.status().toString();
  Map big = randomMap("full/b", rng, 5000);  // ~5000 * 3 numbers: over 200000 bytes
  auto v2 = client.uploadMap(big, 10s);
  ASSERT_FALSE(v2);
  EXPECT_EQ(v2.status().code(), StatusCode::RequestTooLarge);
  EXPECT_NE(v2.status().message().find("map store full"), std::string::npos)
      << v2.status().message();
  auto listed = client.listMaps(10s);
  ASSERT_TRUE(listed);
  ASSERT_EQ(listed.value().size(), 1u);
  EXPECT_EQ(listed.value()[0].id, "full/a");
  EXPECT_EQ(server.stop(), 0);
  // Restart: the accepted one is back, the refused one never existed.
  hppm::test::ServerProcess again({.domain = domain, .config = cfg.string(), .maps = ""});
  ASSERT_TRUE(again.start()) << again.error();
  Client c2 = makeClient(domain);
  ASSERT_TRUE(c2.connect(20s));
  auto back = c2.getMap("full/a", 10s);
  ASSERT_TRUE(back) << back.status().toString();
  EXPECT_TRUE(sameMap(back.value(), small));
  EXPECT_EQ(c2.getMap("full/b", 3s).status().code(), StatusCode::UnknownMap);
  EXPECT_EQ(again.stop(), 0);
  std::filesystem::remove_all(store);
  std::filesystem::remove(cfg);
}

// After a restart both held versions are on the registry topic again (one instance per
// (id, version)): a client that joins then gets an answer checked on the older version too,
// and a version evicted by a newer upload disappears from the topic.
TEST(MapStoreCrash, LateClientPlansOnEveryHeldVersion) {
  const std::uint32_t domain = 79;
  const std::filesystem::path store = std::filesystem::path(HPPM_SYSTEST_LOG_DIR) /
                                      ("map-store-versions-" + std::to_string(::getpid()));
  std::filesystem::remove_all(store);
  const std::vector<std::string> args = {"--map-store", store.string()};
  std::mt19937_64 rng(11);
  std::vector<Map> sent;
  {
    hppm::test::ServerProcess server({.domain = domain, .args = args, .maps = ""});
    ASSERT_TRUE(server.start()) << server.error();
    Client client = makeClient(domain);
    ASSERT_TRUE(client.connect(20s));
    for (int k = 0; k < 2; ++k) {
      sent.push_back(randomMap("versions/m", rng, 300));
      auto v = client.uploadMap(sent.back(), 10s);
      ASSERT_TRUE(v) << v.status().toString();
      EXPECT_EQ(v.value(), static_cast<std::uint32_t>(k + 1));
    }
    EXPECT_EQ(server.stop(), 0);
  }
  hppm::test::ServerProcess server({.domain = domain, .args = args, .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  auto planOn = [&](Client& c, std::uint32_t version) {
    hppm::client::PlanQuery q{"versions/m", version, {0.5, 0.5}, {99.5, 99.5}, {}};
    q.options.deadline_ms = 5000;
    return c.plan(q, 10s);
  };
  {
    Client late = makeClient(domain);
    ASSERT_TRUE(late.connect(20s));
    for (std::uint32_t v : {1u, 2u}) {
      const auto r = planOn(late, v);
      EXPECT_EQ(r.status, StatusCode::Ok)
          << "v" << v << ": " << hppm::common::statusName(r.status) << ": " << r.message;
    }
    sent.push_back(randomMap("versions/m", rng, 300));
    auto v3 = late.uploadMap(sent.back(), 10s);
    ASSERT_TRUE(v3) << v3.status().toString();
    EXPECT_EQ(v3.value(), 3u);
  }
  // Another late client: v1 is evicted (versions_kept 2), v2 and v3 are held and checkable.
  Client later = makeClient(domain);
  ASSERT_TRUE(later.connect(20s));
  EXPECT_EQ(planOn(later, 1).status, StatusCode::MapVersionMismatch);
  for (std::uint32_t v : {2u, 3u}) {
    const auto r = planOn(later, v);
    EXPECT_EQ(r.status, StatusCode::Ok)
        << "v" << v << ": " << hppm::common::statusName(r.status) << ": " << r.message;
  }
  EXPECT_EQ(server.stop(), 0);
  std::filesystem::remove_all(store);
}

// The health file a container HEALTHCHECK reads: rewritten with every status publication.
TEST(HealthFile, RewrittenWhileTheServerRuns) {
  const std::uint32_t domain = 62;
  const std::filesystem::path health =
      std::filesystem::path(HPPM_SYSTEST_LOG_DIR) / ("hppmd-health-" + std::to_string(::getpid()));
  const std::filesystem::path cfg = health.string() + ".json";
  {
    std::ofstream out(cfg);
    out << R"({"health_file": ")" << health.string() << R"(", "status_period_ms": 100})";
  }
  std::filesystem::remove(health);
  hppm::test::ServerProcess server(
      {.domain = domain, .args = {"--server-id", "healthy"}, .config = cfg.string(), .maps = ""});
  ASSERT_TRUE(server.start()) << server.error();
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(std::filesystem::exists(health));
  const auto first = std::filesystem::last_write_time(health);
  std::ifstream in(health);
  std::string id;
  in >> id;
  EXPECT_EQ(id, "healthy");
  std::this_thread::sleep_for(300ms);
  EXPECT_GT(std::filesystem::last_write_time(health), first);
  EXPECT_EQ(server.stop(), 0);
  std::filesystem::remove(health);
  std::filesystem::remove(cfg);
}
