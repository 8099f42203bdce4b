// Server-driven system tests of the map registry over DDS: upload, replace, versions, the
// TRANSIENT_LOCAL registry topic, and upload errors. Domain ids 130-134.
#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <string>

#include "hppm/common/status.hpp"
#include "hppm/dds/entities.hpp"
#include "raw_client.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using common::StatusCode;
using namespace std::chrono_literals;

/// Uploads maps and waits for the acks.
class Uploader {
 public:
  explicit Uploader(std::uint32_t domain)
      : participant_(dds::Participant::create(domain).value()),
        writer_(dds::Writer<dds::MapUploadMsg>::create(participant_).value()),
        acks_(dds::Reader<dds::MapUploadAckMsg>::create(participant_, options(writer_.guid()))
                  .value()) {
    const auto until = std::chrono::steady_clock::now() + 10s;
    while ((writer_.matchedReaders() == 0 || acks_.matchedWriters() == 0) &&
           std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(5ms);
    }
  }

  std::optional<dds::MapUploadAckMsg> upload(const common::Map& map, std::uint32_t version = 0) {
    dds::MapUploadMsg m;
    m.client_id = writer_.guid();
    m.seq = ++seq_;
    m.version = version;
    m.map = map;
    if (!writer_.write(m)) return std::nullopt;
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < until) {
      for (auto& in : acks_.take()) {
        if (in.status && in.msg.seq == m.seq) return in.msg;
      }
      std::this_thread::sleep_for(2ms);
    }
    return std::nullopt;
  }

 private:
  static dds::ReaderOptions options(const dds::ClientId& id) {
    dds::ReaderOptions o;
    o.only_client = id;
    return o;
  }
  dds::Participant participant_;
  dds::Writer<dds::MapUploadMsg> writer_;
  dds::Reader<dds::MapUploadAckMsg> acks_;
  std::uint64_t seq_ = 0;
};

common::Map smallMap(const std::string& name, std::size_t circles) {
  common::Map m;
  m.name = name;
  m.bounds = {{0, 0}, {1, 1}};
  for (std::size_t i = 0; i < circles; ++i) {
    m.circles.push_back({0.2 + 0.06 * static_cast<double>(i % 10),
                         0.3 + 0.4 * static_cast<double>(i / 10) / 30.0, 0.002});
  }
  return m;
}

/// Reads the registry topic until `id` shows `version` (or the timeout).
std::optional<dds::MapEntryMsg> awaitEntry(std::uint32_t domain, const std::string& id,
                                           std::uint32_t version) {
  auto p = dds::Participant::create(domain);
  if (!p) return std::nullopt;
  auto r = dds::Reader<dds::MapEntryMsg>::create(p.value());
  if (!r) return std::nullopt;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < until) {
    for (auto& in : r.value().take()) {
      if (in.status && in.msg.map.name == id && in.msg.version == version) return in.msg;
    }
    std::this_thread::sleep_for(5ms);
  }
  return std::nullopt;
}

TEST(ServerMaps, UploadReplaceAndPlanOnEachHeldVersion) {
  const std::string config = writeLogDirFile(
      "maps-limits.json", R"({"limits": {"max_circles": 250}, "map_versions_kept": 2})");
  ServerProcess server({.domain = 130, .config = config});
  ASSERT_TRUE(server.start()) << server.error();
  // A late joiner sees the preloaded maps on the TRANSIENT_LOCAL registry topic (the sample
  // maps with more than 250 circles were refused at preload).
  EXPECT_TRUE(awaitEntry(130, "paper-200-s1", 1).has_value());

  Uploader up(130);
  auto a1 = up.upload(smallMap("up", 3));
  ASSERT_TRUE(a1.has_value());
  EXPECT_EQ(a1->status.code(), StatusCode::Ok) << a1->status.toString();
  EXPECT_EQ(a1->version, 1u);
  EXPECT_EQ(a1->map_id, "up");
  auto a2 = up.upload(smallMap("up", 4));  // replace: the next version
  ASSERT_TRUE(a2.has_value());
  EXPECT_EQ(a2->version, 2u);
  auto entry = awaitEntry(130, "up", 2);
  ASSERT_TRUE(entry.has_value());
  EXPECT_EQ(entry->map.circles.size(), 4u);

  auto stale = up.upload(smallMap("up", 1), 2);  // explicit version not newer
  ASSERT_TRUE(stale.has_value());
  EXPECT_EQ(stale->status.code(), StatusCode::MapVersionMismatch);
  EXPECT_EQ(stale->version, 2u);  // a refusal names the newest version held
  auto too_big = up.upload(smallMap("big", 251));
  ASSERT_TRUE(too_big.has_value());
  EXPECT_EQ(too_big->status.code(), StatusCode::RequestTooLarge) << too_big->status.toString();
  auto invalid_map = smallMap("inv", 1);
  invalid_map.circles[0].r = -0.5;
  auto inv = up.upload(invalid_map);
  ASSERT_TRUE(inv.has_value());
  EXPECT_EQ(inv->status.code(), StatusCode::InvalidMap) << inv->status.toString();

  RawClient client(130);
  ASSERT_TRUE(client.ok()) << client.error();
  const auto s_new = client.send("up", {0.05, 0.05}, {0.95, 0.95});
  const auto s_v1 = client.send("up", {0.05, 0.05}, {0.95, 0.95}, {}, 0, 1);
  const auto s_big = client.send("big", {0.05, 0.05}, {0.95, 0.95});
  const auto& r = client.collect(3);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.at(s_new).result.status, StatusCode::Ok) << r.at(s_new).result.message;
  EXPECT_EQ(r.at(s_new).map_version, 2u);
  EXPECT_EQ(r.at(s_v1).result.status, StatusCode::Ok) << r.at(s_v1).result.message;
  EXPECT_EQ(r.at(s_v1).map_version, 1u);
  EXPECT_EQ(r.at(s_big).result.status, StatusCode::UnknownMap);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

}  // namespace
}  // namespace hppm::test
