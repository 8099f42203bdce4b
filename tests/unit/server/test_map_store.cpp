// MapStore: atomic files, reload with versions, bounds, corrupt and partial files skipped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "hppm/common/map_io.hpp"
#include "hppm/server/map_store.hpp"

namespace hppm::server {
namespace {

namespace fs = std::filesystem;
using common::StatusCode;

common::Map testMap(const std::string& name, std::size_t circles = 3, double shift = 0.0) {
  common::Map m;
  m.name = name;
  m.bounds = {{0, 0}, {10, 10}};
  m.robot_radius = 0.05;
  for (std::size_t i = 0; i < circles; ++i) {
    m.circles.push_back({1.0 + static_cast<double>(i % 8) + shift,
                         1.0 + static_cast<double>(i / 8 % 8) + 0.1 / 3.0, 0.25});
  }
  return m;
}

bool sameMap(const common::Map& a, const common::Map& b) {
  if (a.name != b.name || a.robot_radius != b.robot_radius || a.bounds.min.x != b.bounds.min.x ||
      a.bounds.min.y != b.bounds.min.y || a.bounds.max.x != b.bounds.max.x ||
      a.bounds.max.y != b.bounds.max.y || a.circles.size() != b.circles.size()) {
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

class MapStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hppm-store-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  MapStore open(MapStoreLimits limits = {}) {
    auto s = MapStore::open(dir_.string(), limits);
    EXPECT_TRUE(s) << s.status().toString();
    return std::move(s).value();
  }
  std::set<std::string> files() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.insert(e.path().filename().string());
    return out;
  }
  fs::path path(const std::string& id, std::uint32_t v) const {
    return dir_ / MapStore::fileName(id, v);
  }
  fs::path dir_;
};

TEST_F(MapStoreTest, PutThenLoadGivesEveryMapWithItsVersion) {
  {
    MapStore store = open();
    ASSERT_TRUE(store.put(testMap("a", 3), 1));
    ASSERT_TRUE(store.put(testMap("b", 5), 7));
    ASSERT_TRUE(store.put(testMap("a", 4), 2));
    EXPECT_EQ(store.mapCount(), 2u);
    EXPECT_EQ(store.versionCount(), 3u);
  }
  MapStore again = open();
  const StoreContents c = again.load();
  EXPECT_TRUE(c.skipped.empty());
  ASSERT_EQ(c.maps.size(), 3u);
  EXPECT_EQ(c.maps[0].map.name, "a");
  EXPECT_EQ(c.maps[0].version, 1u);
  EXPECT_TRUE(sameMap(c.maps[0].map, testMap("a", 3)));
  EXPECT_EQ(c.maps[1].version, 2u);
  EXPECT_TRUE(sameMap(c.maps[1].map, testMap("a", 4)));
  EXPECT_EQ(c.maps[2].map.name, "b");
  EXPECT_EQ(c.maps[2].version, 7u);
  EXPECT_EQ(c.maps[2].digest, mapDigest(testMap("b", 5)));
  // The accounting equals what is on disk.
  std::uint64_t on_disk = 0;
  for (const auto& f : files()) on_disk += fs::file_size(dir_ / f);
  EXPECT_EQ(again.bytes(), on_disk);
  EXPECT_EQ(again.bytes(), MapStore::fileBytes(testMap("a", 3), 1) +
                               MapStore::fileBytes(testMap("a", 4), 2) +
                               MapStore::fileBytes(testMap("b", 5), 7));
}

TEST_F(MapStoreTest, KeepsOnlyTheNewestVersionsOnDisk) {
  MapStore store = open({10, 2, 1 << 20});
  for (std::uint32_t v = 1; v <= 4; ++v) ASSERT_TRUE(store.put(testMap("a", v), v));
  EXPECT_EQ(files(),
            (std::set<std::string>{MapStore::fileName("a", 3), MapStore::fileName("a", 4)}));
  MapStore again = open({10, 2, 1 << 20});
  const auto c = again.load();
  ASSERT_EQ(c.maps.size(), 2u);
  EXPECT_EQ(c.maps[0].version, 3u);
  EXPECT_EQ(c.maps[1].version, 4u);
}

TEST_F(MapStoreTest, StoringTheSameVersionAgainReplacesIt) {
  MapStore store = open();
  ASSERT_TRUE(store.put(testMap("a", 2), 5));
  ASSERT_TRUE(store.put(testMap("a", 6), 5));
  EXPECT_EQ(store.versionCount(), 1u);
  EXPECT_EQ(store.bytes(), MapStore::fileBytes(testMap("a", 6), 5));
  const auto c = open().load();
  ASSERT_EQ(c.maps.size(), 1u);
  EXPECT_EQ(c.maps[0].map.circles.size(), 6u);
}

TEST_F(MapStoreTest, RefusesANewIdBeyondTheMapBound) {
  MapStore store = open({2, 2, 1 << 20});
  ASSERT_TRUE(store.put(testMap("a"), 1));
  ASSERT_TRUE(store.put(testMap("b"), 1));
  const auto st = store.put(testMap("c"), 1);
  EXPECT_EQ(st.code(), StatusCode::RequestTooLarge);
  EXPECT_NE(st.message().find("map store full"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("bound 2"), std::string::npos) << st.message();
  EXPECT_EQ(files().size(), 2u);               // nothing written
  EXPECT_TRUE(store.put(testMap("a", 4), 2));  // a known id still takes new versions
}

TEST_F(MapStoreTest, RefusesWritesBeyondTheByteBound) {
  const std::size_t one = MapStore::fileBytes(testMap("a", 20), 1);
  MapStore store = open({10, 2, 2 * one + 10});
  ASSERT_TRUE(store.put(testMap("a", 20), 1));
  ASSERT_TRUE(store.put(testMap("b", 20), 1));
  const auto st = store.put(testMap("c", 20), 1);
  EXPECT_EQ(st.code(), StatusCode::RequestTooLarge);
  EXPECT_NE(st.message().find("bytes"), std::string::npos) << st.message();
  EXPECT_FALSE(store.check("c", 1, one));
  // A new version that evicts an equally large old one fits (versions_kept 1 here).
  MapStore tight = open({10, 1, 2 * one + 10});
  (void)tight.load();
  EXPECT_TRUE(tight.check("a", 2, one)) << tight.check("a", 2, one).toString();
  EXPECT_EQ(files().size(), 2u);
}

TEST_F(MapStoreTest, SkipsCorruptAndPartialFilesNamingThem) {
  {
    MapStore store = open();
    for (const char* id : {"good", "truncated", "flipped", "renamed", "trailing"}) {
      ASSERT_TRUE(store.put(testMap(id, 6), 1));
    }
  }
  // Partial: the write stopped halfway (as a crash inside a non-atomic write would leave it).
  const auto truncated = path("truncated", 1);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  // One flipped byte inside the document.
  {
    std::fstream f(path("flipped", 1), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(path("flipped", 1)) - 10));
    f.put('7');
  }
  // Trailing junk after the document.
  { std::ofstream(path("trailing", 1), std::ios::app) << "xx"; }
  // A valid file under the wrong name.
  fs::rename(path("renamed", 1), dir_ / MapStore::fileName("other", 1));
  // Garbage, a foreign header, an empty file, a leftover temporary file, a stray file.
  { std::ofstream(dir_ / MapStore::fileName("garbage", 1)) << "\x01\x02garbage"; }
  { std::ofstream(dir_ / MapStore::fileName("foreign", 1)) << "hppm-map-store/9 version=1\n{}"; }
  { std::ofstream(dir_ / MapStore::fileName("empty", 1)); }
  const std::string tmp = "." + MapStore::fileName("good", 2) + ".tmp-123-0";
  { std::ofstream(dir_ / tmp) << "half a wri"; }
  { std::ofstream(dir_ / "notes.txt") << "operator notes"; }

  MapStore store = open();
  const auto c = store.load();
  ASSERT_EQ(c.maps.size(), 1u);
  EXPECT_EQ(c.maps[0].map.name, "good");
  std::map<std::string, std::string> why;
  for (const auto& s : c.skipped) why[fs::path(s.file).filename().string()] = s.reason;
  EXPECT_NE(why[MapStore::fileName("truncated", 1)].find("partial"), std::string::npos);
  EXPECT_NE(why[MapStore::fileName("flipped", 1)].find("checksum"), std::string::npos);
  EXPECT_NE(why[MapStore::fileName("trailing", 1)].find("trailing"), std::string::npos);
  EXPECT_NE(why[MapStore::fileName("other", 1)].find("file name does not match"),
            std::string::npos);
  EXPECT_NE(why[MapStore::fileName("garbage", 1)].find("header"), std::string::npos);
  EXPECT_NE(why[MapStore::fileName("foreign", 1)].find("header"), std::string::npos);
  EXPECT_NE(why[MapStore::fileName("empty", 1)].find("header"), std::string::npos);
  EXPECT_NE(why[tmp].find("temporary"), std::string::npos);
  EXPECT_NE(why["notes.txt"].find("not a map store file"), std::string::npos);
  EXPECT_EQ(c.skipped.size(), 9u);
  EXPECT_FALSE(fs::exists(dir_ / tmp));  // leftover temporary files are deleted
  EXPECT_EQ(store.mapCount(), 1u);
  EXPECT_EQ(store.bytes(), fs::file_size(path("good", 1)));
}

TEST_F(MapStoreTest, LoadKeepsTheNewestWithinSmallerBounds) {
  {
    MapStore store = open({10, 5, 1 << 20});
    for (std::uint32_t v = 1; v <= 3; ++v) ASSERT_TRUE(store.put(testMap("a", v), v));
    ASSERT_TRUE(store.put(testMap("b"), 1));
    ASSERT_TRUE(store.put(testMap("c"), 1));
  }
  MapStore small = open({2, 2, 1 << 20});
  const auto c = small.load();
  ASSERT_EQ(c.maps.size(), 3u);  // a v2, a v3, b v1
  EXPECT_EQ(c.maps[0].version, 2u);
  EXPECT_EQ(c.maps[1].version, 3u);
  EXPECT_EQ(c.maps[2].map.name, "b");
  ASSERT_EQ(c.skipped.size(), 2u);  // a v1 (versions), c (ids)
  // A superseded version is deleted (a crash between a put's rename and its eviction leaves
  // one behind); a map over the id bound is kept on disk (a larger bound may come back).
  for (const auto& k : c.skipped) {
    const bool superseded = k.file == path("a", 1).string();
    EXPECT_EQ(k.removed, superseded) << k.file;
    EXPECT_EQ(fs::exists(k.file), !superseded) << k.file;
  }
}

TEST_F(MapStoreTest, FileNamesAreSafeUniqueAndBounded) {
  const std::string long_a(128, 'a');
  std::string long_b = long_a;
  long_b.back() = 'b';
  const std::string slashes(128, '/');
  std::set<std::string> names;
  for (const std::string& id :
       {std::string("paper-200-s1"), std::string("../etc/passwd"), std::string("a/b"),
        std::string("a%2Fb"), std::string(".hidden"), std::string("caf\xc3\xa9"),
        std::string("line\nbreak"), long_a, long_b, slashes}) {
    const std::string n = MapStore::fileName(id, 4294967295u);
    EXPECT_LE(n.size(), 200u) << n;
    EXPECT_EQ(n.find('/'), std::string::npos) << n;
    EXPECT_NE(n[0], '.') << n;
    for (char c : n) EXPECT_TRUE(c > 0x20 && c < 0x7f) << n;
    EXPECT_TRUE(names.insert(n).second) << "collision: " << n;
  }
  EXPECT_EQ(MapStore::fileName("paper-200-s1", 3), "paper-200-s1.v3.hppm-map");
  // Unusual ids round-trip through a store.
  MapStore store = open();
  for (const std::string& id : {std::string("a/b"), long_a, std::string("caf\xc3\xa9")}) {
    ASSERT_TRUE(store.put(testMap(id), 1));
  }
  const auto c = open().load();
  EXPECT_TRUE(c.skipped.empty());
  ASSERT_EQ(c.maps.size(), 3u);
}

TEST_F(MapStoreTest, DigestIsContentIdentity) {
  const auto a = testMap("x", 5);
  auto renamed = a;
  renamed.name = "y";
  EXPECT_EQ(mapDigest(a), mapDigest(renamed));
  auto moved = a;
  moved.circles[4].x = std::nextafter(moved.circles[4].x, 100.0);
  EXPECT_NE(mapDigest(a), mapDigest(moved));
  auto radius = a;
  radius.robot_radius = 0.0;
  EXPECT_NE(mapDigest(a), mapDigest(radius));
  auto fewer = a;
  fewer.circles.pop_back();
  EXPECT_NE(mapDigest(a), mapDigest(fewer));
  // Survives the map-v1 text round trip (serializeMap writes shortest round-trip doubles).
  auto parsed = common::parseMap(common::serializeMap(a));
  ASSERT_TRUE(parsed);
  EXPECT_EQ(mapDigest(parsed.value()), mapDigest(a));
  EXPECT_EQ(digestHex(0x1234), "0000000000001234");
}

TEST_F(MapStoreTest, AFailedWriteKeepsThePreviousState) {
  MapStore store = open();
  ASSERT_TRUE(store.put(testMap("a"), 1));
  // A non-empty folder where the new file must go: the rename fails (also for root).
  fs::create_directories(path("a", 2) / "blocker");
  const auto st = store.put(testMap("a", 5), 2);
  EXPECT_EQ(st.code(), StatusCode::Internal);
  EXPECT_NE(st.message().find(path("a", 2).string()), std::string::npos) << st.message();
  EXPECT_EQ(store.versionCount(), 1u);
  fs::remove_all(path("a", 2));
  EXPECT_EQ(files(), (std::set<std::string>{MapStore::fileName("a", 1)}));  // no temporary left
  const auto c = open().load();
  ASSERT_EQ(c.maps.size(), 1u);
  EXPECT_EQ(c.maps[0].version, 1u);
}

TEST_F(MapStoreTest, OpenNamesAFolderItCannotUse) {
  { std::ofstream(dir_.string() + "-file") << "x"; }
  auto s = MapStore::open(dir_.string() + "-file", {});
  EXPECT_FALSE(s);
  EXPECT_NE(s.status().message().find("map_store"), std::string::npos);
  fs::remove(dir_.string() + "-file");
}

}  // namespace
}  // namespace hppm::server
