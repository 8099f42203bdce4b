#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "hppm/server/map_registry.hpp"

namespace hppm::server {
namespace {

using common::StatusCode;

common::Map smallMap(const std::string& name, std::size_t circles = 1) {
  common::Map m;
  m.name = name;
  m.bounds = {{0, 0}, {1, 1}};
  for (std::size_t i = 0; i < circles; ++i) {
    m.circles.push_back({0.1 + 0.8 * static_cast<double>(i % 10) / 10.0,
                         0.1 + 0.8 * static_cast<double>(i / 10 % 10) / 10.0, 0.01});
  }
  return m;
}

TEST(MapRegistry, AssignsVersionsAndKeepsTheNewestN) {
  MapRegistry reg(2, 10, 1000);
  auto v1 = reg.add(smallMap("a"));
  ASSERT_TRUE(v1) << v1.status().toString();
  EXPECT_EQ(v1.value().version, 1u);
  auto v2 = reg.add(smallMap("a", 2));
  ASSERT_TRUE(v2);
  EXPECT_EQ(v2.value().version, 2u);
  auto v5 = reg.add(smallMap("a", 3), 5);  // explicit, newer
  ASSERT_TRUE(v5);
  EXPECT_EQ(v5.value().version, 5u);

  EXPECT_EQ(reg.find("a").value().version, 5u);  // 0 = newest
  EXPECT_EQ(reg.find("a").value().map->map().circles.size(), 3u);
  EXPECT_EQ(reg.find("a", 2).value().version, 2u);
  // Only two versions are kept: 1 was evicted.
  auto gone = reg.find("a", 1);
  ASSERT_FALSE(gone);
  EXPECT_EQ(gone.status().code(), StatusCode::MapVersionMismatch);
  EXPECT_NE(gone.status().message().find("held: 2, 5"), std::string::npos)
      << gone.status().message();
  // An evicted version stays alive for whoever still holds it.
  EXPECT_EQ(v1.value().map->map().circles.size(), 1u);
  EXPECT_EQ(reg.size(), 1u);
}

TEST(MapRegistry, RefusesOlderExplicitVersions) {
  MapRegistry reg(3, 10, 1000);
  ASSERT_TRUE(reg.add(smallMap("a"), 4));
  auto same = reg.add(smallMap("a"), 4);
  ASSERT_FALSE(same);
  EXPECT_EQ(same.status().code(), StatusCode::MapVersionMismatch);
  auto older = reg.add(smallMap("a"), 2);
  ASSERT_FALSE(older);
  EXPECT_EQ(older.status().code(), StatusCode::MapVersionMismatch);
  EXPECT_EQ(reg.find("a").value().version, 4u);
}

TEST(MapRegistry, LookupErrors) {
  MapRegistry reg(2, 10, 1000);
  auto unknown = reg.find("nope");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.status().code(), StatusCode::UnknownMap);
  EXPECT_NE(unknown.status().message().find("nope"), std::string::npos);
}

TEST(MapRegistry, UploadErrors) {
  MapRegistry reg(2, 2, 5);
  auto big = reg.add(smallMap("big", 6));
  ASSERT_FALSE(big);
  EXPECT_EQ(big.status().code(), StatusCode::RequestTooLarge);
  EXPECT_NE(big.status().message().find("at most 5"), std::string::npos);

  auto invalid = smallMap("bad");
  invalid.circles[0].r = -1.0;
  auto bad = reg.add(invalid);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), StatusCode::InvalidMap);
  EXPECT_NE(bad.status().message().find("circles[0].r"), std::string::npos)
      << bad.status().message();

  auto unnamed = reg.add(smallMap(""));
  ASSERT_FALSE(unnamed);
  EXPECT_EQ(unnamed.status().code(), StatusCode::InvalidMap);

  // The one map-id rule (common::validateMapId): nothing unsafe is ever held.
  for (const char* id : {"../x", "/etc/passwd", "a\nforged", "\x1b[2J", "a//b"}) {
    auto unsafe = reg.add(smallMap(id));
    ASSERT_FALSE(unsafe) << id;
    EXPECT_EQ(unsafe.status().code(), StatusCode::InvalidMap) << id;
    EXPECT_EQ(unsafe.status().message().rfind("name: ", 0), 0u) << unsafe.status().message();
  }
  EXPECT_EQ(reg.add(smallMap(std::string(129, 'l'))).status().code(), StatusCode::RequestTooLarge);
  EXPECT_EQ(reg.size(), 0u);

  ASSERT_TRUE(reg.add(smallMap("m1")));
  ASSERT_TRUE(reg.add(smallMap("m2")));
  auto third = reg.add(smallMap("m3"));  // max_maps = 2
  ASSERT_FALSE(third);
  EXPECT_EQ(third.status().code(), StatusCode::RequestTooLarge);
  ASSERT_TRUE(reg.add(smallMap("m1")));  // a new version of a held id is fine
  EXPECT_EQ(reg.size(), 2u);
  const auto list = reg.list();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].id, "m1");
  EXPECT_EQ(list[0].version, 2u);
  EXPECT_EQ(list[1].id, "m2");
}

TEST(MapRegistry, ConcurrentUploadsAndLookups) {
  MapRegistry reg(3, 100, 1000);
  ASSERT_TRUE(reg.add(smallMap("shared")));
  constexpr int kWriters = 2;
  constexpr int kUploads = 30;
  std::atomic<bool> done{false};
  std::atomic<int> lookups_ok{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < kWriters; ++w) {
    threads.emplace_back([&] {
      for (int i = 0; i < kUploads; ++i) ASSERT_TRUE(reg.add(smallMap("shared", 1 + i % 5)));
    });
  }
  for (int r = 0; r < 2; ++r) {
    threads.emplace_back([&] {
      std::uint32_t last = 0;
      // At least 100 lookups each, and on until the uploads are over.
      for (int n = 0; n < 100 || !done.load(); ++n) {
        auto f = reg.find("shared");
        ASSERT_TRUE(f);
        // Versions only grow, and each held map is intact.
        EXPECT_GE(f.value().version, last);
        last = f.value().version;
        EXPECT_GE(f.value().map->map().circles.size(), 1u);
        lookups_ok.fetch_add(1);
      }
    });
  }
  for (int w = 0; w < kWriters; ++w) threads[w].join();
  done = true;
  for (std::size_t i = kWriters; i < threads.size(); ++i) threads[i].join();
  // Every upload got its own version: 1 + 60 versions were assigned, no duplicates.
  EXPECT_EQ(reg.find("shared").value().version, 1u + kWriters * kUploads);
  EXPECT_GE(lookups_ok.load(), 200);
}

TEST(MapRegistry, PreloadsTheSampleMapsAndSkipsBadFiles) {
  MapRegistry reg(2, 100, 50000);
  const auto outcomes = preloadMaps(reg, std::string(HPPM_TEST_DATA_DIR) + "/maps");
  std::size_t loaded = 0;
  for (const auto& o : outcomes) {
    EXPECT_TRUE(o.status) << o.file << ": " << o.status.toString();
    // Every other file (queries, optima) is reported with the reason it was left alone.
    if (!o.loaded()) {
      EXPECT_NE(o.ignored.find("not a map file"), std::string::npos) << o.file;
    }
    loaded += o.loaded() ? 1 : 0;
  }
  EXPECT_EQ(loaded, 5u);
  EXPECT_TRUE(reg.find("paper-200-s1"));
  EXPECT_TRUE(reg.find("scale-20000-s1"));

  // Per process: ctest runs test cases in parallel, other checkouts run them too.
  const auto dir =
      std::filesystem::temp_directory_path() / ("hppm-test-preload-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a-bad.map.json") << R"({"format": "hppm-map/1", "name": "x"})";
  std::ofstream(dir / "b-good.map.json")
      << R"({"format": "hppm-map/1", "name": "good", "bounds": {"min": [0, 0], "max": [1, 1]},
            "circles": [{"x": 0.5, "y": 0.5, "r": 0.1}]})";
  std::ofstream(dir / "c-escape.map.json")
      << R"({"format": "hppm-map/1", "name": "../escape", "bounds": {"min": [0, 0], "max": [1, 1]},
            "circles": []})";
  std::ofstream(dir / "ignored.json") << "{}";
  MapRegistry reg2(2, 100, 50000);
  const auto o2 = preloadMaps(reg2, dir.string());
  ASSERT_EQ(o2.size(), 4u);
  EXPECT_FALSE(o2[0].status);
  EXPECT_EQ(o2[0].status.code(), StatusCode::InvalidMap);
  EXPECT_TRUE(o2[1].loaded()) << o2[1].status.toString();
  EXPECT_EQ(o2[2].status.code(), StatusCode::InvalidMap);  // a file's name is an id too
  EXPECT_EQ(o2[2].status.message(), "name: '..' path segment not allowed");
  EXPECT_FALSE(o2[3].loaded());
  EXPECT_TRUE(o2[3].status);
  EXPECT_NE(o2[3].ignored.find("not a map file"), std::string::npos) << o2[3].ignored;
  EXPECT_EQ(reg2.size(), 1u);
  EXPECT_TRUE(reg2.find("good"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hppm::server

namespace hppm::server {
namespace {

// A map of n circles spread over a grid (no overlaps), robot radius 0.
common::Map spreadMap(const std::string& name, std::size_t n) {
  common::Map m;
  m.name = name;
  const double side = std::ceil(std::sqrt(static_cast<double>(n)));
  m.bounds = {{0, 0}, {side, side}};
  for (std::size_t i = 0; i < n; ++i) {
    m.circles.push_back({0.5 + static_cast<double>(i % static_cast<std::size_t>(side)),
                         0.5 + static_cast<double>(i / static_cast<std::size_t>(side)), 0.2});
  }
  return m;
}

TEST(MapRegistryBudget, CountsTheBytesOfEveryHeldVersion) {
  MapRegistry reg(2, 10, 100000, std::uint64_t{1} << 30);
  auto a = reg.add(spreadMap("a", 2000));
  ASSERT_TRUE(a) << a.status().toString();
  // At least the circles themselves, their grown and normalised copies (3 x 24 bytes each).
  EXPECT_GE(a.value().bytes, 2000u * 3 * sizeof(common::Circle));
  EXPECT_EQ(reg.heldBytes(), a.value().bytes);
  EXPECT_EQ(reg.find("a").value().bytes, a.value().bytes);
  // The cap on the lazily filled roadmap cache is counted from the start.
  const std::size_t a_lazy = a.value().map->lazyHeapBound();
  EXPECT_GT(a_lazy, 0u);
  EXPECT_GE(a.value().bytes, 2000u * 3 * sizeof(common::Circle) + a_lazy);
  // A bigger map costs more.
  auto b = reg.add(spreadMap("b", 8000));
  ASSERT_TRUE(b);
  EXPECT_GT(b.value().bytes - b.value().map->lazyHeapBound(), 2 * (a.value().bytes - a_lazy));
  EXPECT_EQ(reg.heldBytes(), a.value().bytes + b.value().bytes);
  // Versions beyond versions_kept leave the account when evicted.
  ASSERT_TRUE(reg.add(spreadMap("a", 2000)));
  auto a3 = reg.add(spreadMap("a", 2000));
  ASSERT_TRUE(a3);
  EXPECT_EQ(reg.find("a", 1).status().code(), StatusCode::MapVersionMismatch);
  const std::uint64_t a_two = reg.find("a", 2).value().bytes + a3.value().bytes;
  EXPECT_EQ(reg.heldBytes(), a_two + b.value().bytes);
}

TEST(MapRegistryBudget, RefusesAnUploadOverTheBudgetPrecisely) {
  // Measure one map's cost, then allow room for exactly two of them.
  std::size_t one = 0;
  {
    MapRegistry probe(1, 10, 100000, std::uint64_t{1} << 30);
    one = probe.add(spreadMap("probe", 3000)).value().bytes;
  }
  MapRegistry reg(1, 10, 100000, 2 * one + one / 2);
  ASSERT_TRUE(reg.add(spreadMap("a", 3000)));
  ASSERT_TRUE(reg.add(spreadMap("b", 3000)));
  const std::uint64_t before = reg.heldBytes();
  auto c = reg.add(spreadMap("c", 3000));
  ASSERT_FALSE(c);
  EXPECT_EQ(c.status().code(), StatusCode::MapMemoryFull);
  EXPECT_NE(c.status().message().find("max_map_memory_mib"), std::string::npos)
      << c.status().message();
  EXPECT_NE(c.status().message().find("2 map ids held"), std::string::npos) << c.status().message();
  // Nothing changed: the refused id is not held, the account is the same.
  EXPECT_EQ(reg.find("c").status().code(), StatusCode::UnknownMap);
  EXPECT_EQ(reg.size(), 2u);
  EXPECT_EQ(reg.heldBytes(), before);
  // A new version of a held id replaces the old one (versions_kept 1): it fits.
  auto a2 = reg.add(spreadMap("a", 3000));
  ASSERT_TRUE(a2) << a2.status().toString();
  EXPECT_EQ(a2.value().version, 2u);
  // A map over the whole budget on its own is too large, whatever is held (the budget is
  // 2.5 maps of 3000 circles, each ~4 MB of it the roadmap cache's cap).
  auto huge = reg.add(spreadMap("huge", 100000));
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.status().code(), StatusCode::RequestTooLarge);
  EXPECT_NE(huge.status().message().find("over the whole budget"), std::string::npos)
      << huge.status().message();
}

}  // namespace
}  // namespace hppm::server
