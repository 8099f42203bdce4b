// Wire <-> message conversion: exact round trips and validation on receipt.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "hppm/dds/convert.hpp"

using hppm::common::StatusCode;
using namespace hppm::dds;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ClientId someId() {
  ClientId id{};
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::uint8_t>(0xA0 + i);
  return id;
}

hppm::common::Map someMap() {
  hppm::common::Map m;
  m.name = "paper-200-s1";
  m.bounds = {{0.0, -1.0}, {2.5, 1.0}};
  m.robot_radius = 0.01;
  m.circles = {{0.41, 0.27, 0.031}, {1.0 / 3.0, 0.1, 1e-3}};
  return m;
}

PlanRequestMsg someRequest() {
  PlanRequestMsg r;
  r.client_id = someId();
  r.seq = 42;
  r.map_id = "paper-200-s1";
  r.map_version = 3;
  r.request.start = {0.1, 0.2};
  r.request.goal = {0.9, 0.8};
  r.request.options.strategy = hppm::common::Strategy::Paper;
  r.request.options.deadline_ms = 250.0;
  r.request.options.max_steps = 5000;
  r.request.options.obstacle_repulsion = 0.5;
  r.request.options.wall_repulsion = 0.25;
  r.request.options.initial_step = 0.01;
  r.target_server = "hppmd-2";
  return r;
}

PlanReplyMsg someReply() {
  PlanReplyMsg r;
  r.client_id = someId();
  r.seq = 7;
  r.map_id = "m";
  r.map_version = 2;
  r.total_time_ms = 4.5;
  r.result.status = StatusCode::Ok;
  r.result.path = {{0.1, 0.2}, {0.5, 0.5}, {0.9, 0.8}};
  r.result.length = hppm::common::polylineLength(r.result.path);
  r.result.steps = 1234;
  r.result.time_ms = 3.25;
  r.result.strategy = hppm::common::Strategy::Robust;
  hppm::common::SubmapStats s;
  s.id = 1;
  s.start = {0.1, 0.2};
  s.goal = {0.5, 0.5};
  s.obstacles = 12;
  s.steps = 600;
  s.time_ms = 1.5;
  s.status = StatusCode::StepLimit;
  s.length = 0.7;
  r.result.submaps = {s};
  return r;
}

void expectMapEq(const hppm::common::Map& a, const hppm::common::Map& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.bounds.min, b.bounds.min);
  EXPECT_EQ(a.bounds.max, b.bounds.max);
  EXPECT_EQ(a.robot_radius, b.robot_radius);
  ASSERT_EQ(a.circles.size(), b.circles.size());
  for (std::size_t i = 0; i < a.circles.size(); ++i) {
    EXPECT_EQ(a.circles[i].x, b.circles[i].x);
    EXPECT_EQ(a.circles[i].y, b.circles[i].y);
    EXPECT_EQ(a.circles[i].r, b.circles[i].r);
  }
}

}  // namespace

TEST(Convert, MapUploadRoundTrip) {
  MapUploadMsg in{someId(), 9, 4, someMap()};
  WireHolder<hppm_idl_MapUpload> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  EXPECT_EQ(w.sample.circles._length, 2u);
  MapUploadMsg out;
  ASSERT_TRUE(fromWire(w.sample, Limits{}, out).isOk());
  EXPECT_EQ(out.client_id, in.client_id);
  EXPECT_EQ(out.seq, 9u);
  EXPECT_EQ(out.version, 4u);
  expectMapEq(out.map, in.map);
}

TEST(Convert, MapEntryRoundTrip) {
  MapEntryMsg in{5, someMap()};
  WireHolder<hppm_idl_MapEntry> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  MapEntryMsg out;
  ASSERT_TRUE(fromWire(w.sample, Limits{}, out).isOk());
  EXPECT_EQ(out.version, 5u);
  expectMapEq(out.map, in.map);
}

TEST(Convert, MapAckRoundTrip) {
  MapUploadAckMsg in{someId(),  11, "m1", 0, {StatusCode::InvalidMap, "circles[0].r: must be > 0"},
                     "server-a"};
  WireHolder<hppm_idl_MapUploadAck> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  MapUploadAckMsg out;
  ASSERT_TRUE(fromWire(w.sample, Limits{}, out).isOk());
  EXPECT_EQ(out.client_id, in.client_id);
  EXPECT_EQ(out.seq, 11u);
  EXPECT_EQ(out.map_id, "m1");
  EXPECT_EQ(out.server_id, "server-a");
  EXPECT_EQ(out.status.code(), StatusCode::InvalidMap);
  EXPECT_EQ(out.status.message(), "circles[0].r: must be > 0");
}

TEST(Convert, PlanRequestRoundTrip) {
  const PlanRequestMsg in = someRequest();
  WireHolder<hppm_idl_PlanRequest> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  PlanRequestMsg out;
  ASSERT_TRUE(fromWire(w.sample, Limits{}, out).isOk());
  EXPECT_EQ(out.client_id, in.client_id);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.map_id, in.map_id);
  EXPECT_EQ(out.map_version, in.map_version);
  EXPECT_EQ(out.request.start, in.request.start);
  EXPECT_EQ(out.request.goal, in.request.goal);
  const auto& a = out.request.options;
  const auto& b = in.request.options;
  EXPECT_EQ(a.strategy, b.strategy);
  EXPECT_EQ(a.deadline_ms, b.deadline_ms);
  EXPECT_EQ(a.max_steps, b.max_steps);
  EXPECT_EQ(a.obstacle_repulsion, b.obstacle_repulsion);
  EXPECT_EQ(a.wall_repulsion, b.wall_repulsion);
  EXPECT_EQ(a.initial_step, b.initial_step);
  EXPECT_EQ(out.target_server, "hppmd-2");
}

TEST(Convert, PlanReplyRoundTrip) {
  const PlanReplyMsg in = someReply();
  WireHolder<hppm_idl_PlanReply> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  PlanReplyMsg out;
  ASSERT_TRUE(fromWire(w.sample, Limits{}, out).isOk());
  EXPECT_EQ(out.client_id, in.client_id);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.map_id, in.map_id);
  EXPECT_EQ(out.map_version, in.map_version);
  EXPECT_EQ(out.total_time_ms, in.total_time_ms);
  EXPECT_EQ(out.result.status, in.result.status);
  EXPECT_EQ(out.result.path, in.result.path);
  EXPECT_EQ(out.result.length, in.result.length);
  EXPECT_EQ(out.result.steps, in.result.steps);
  EXPECT_EQ(out.result.time_ms, in.result.time_ms);
  EXPECT_EQ(out.result.strategy, in.result.strategy);
  ASSERT_EQ(out.result.submaps.size(), 1u);
  const auto& s = out.result.submaps[0];
  EXPECT_EQ(s.id, 1u);
  EXPECT_EQ(s.goal, (hppm::common::Vec2{0.5, 0.5}));
  EXPECT_EQ(s.obstacles, 12u);
  EXPECT_EQ(s.steps, 600u);
  EXPECT_EQ(s.status, StatusCode::StepLimit);
  EXPECT_EQ(s.length, 0.7);
}

TEST(Convert, ServerStatusRoundTrip) {
  ServerStatusMsg in;
  in.server_id = "hppmd-1";
  in.version = "0.1.0";
  in.uptime_s = 12.5;
  in.maps_held = 3;
  in.workers = 2;
  in.queue_depth = 1;
  in.queue_capacity = 64;
  in.requests_served = 100;
  in.requests_failed = 2;
  in.requests_rejected = 5;
  in.samples_dropped = 1;
  in.latency_p50_ms = 1.0;
  in.latency_p90_ms = 2.0;
  in.latency_p99_ms = 3.0;
  in.shutting_down = true;
  in.in_flight = 2;
  in.maps = {{"a", 3, 0x0123456789abcdefull}, {"b/c", 1, 7}};
  in.maps_listed_all = false;
  WireHolder<hppm_idl_ServerStatus> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  ServerStatusMsg out;
  ASSERT_TRUE(fromWire(w.sample, Limits{}, out).isOk());
  EXPECT_EQ(out.server_id, in.server_id);
  EXPECT_EQ(out.version, in.version);
  EXPECT_EQ(out.requests_rejected, 5u);
  EXPECT_EQ(out.latency_p99_ms, 3.0);
  EXPECT_TRUE(out.shutting_down);
  EXPECT_EQ(out.in_flight, 2u);
  ASSERT_EQ(out.maps.size(), 2u);
  EXPECT_EQ(out.maps[0].map_id, "a");
  EXPECT_EQ(out.maps[0].version, 3u);
  EXPECT_EQ(out.maps[0].digest, 0x0123456789abcdefull);
  EXPECT_EQ(out.maps[1].map_id, "b/c");
  EXPECT_FALSE(out.maps_listed_all);
  // Over the bound: refused by name, never cut silently.
  in.maps.resize(kMaxStatusMaps + 1, {"x", 1, 1});
  WireHolder<hppm_idl_ServerStatus> big;
  const auto st = toWire(in, big);
  EXPECT_EQ(st.code(), StatusCode::RequestTooLarge);
  EXPECT_NE(st.message().find("maps"), std::string::npos) << st.message();
}

TEST(Convert, AckAndEntryCarryServerIdAndGridCover) {
  MapUploadAckMsg ack;
  ack.client_id = someId();
  ack.seq = 9;
  ack.map_id = "m";
  ack.version = 4;
  ack.server_id = "hppmd-3";
  WireHolder<hppm_idl_MapUploadAck> wa;
  ASSERT_TRUE(toWire(ack, wa).isOk());
  MapUploadAckMsg back;
  ASSERT_TRUE(fromWire(wa.sample, Limits{}, back).isOk());
  EXPECT_EQ(back.server_id, "hppmd-3");
  EXPECT_EQ(back.version, 4u);
  MapEntryMsg e;
  e.version = 2;
  e.map = someMap();
  e.map.name = "g";
  e.grid_cover = true;
  WireHolder<hppm_idl_MapEntry> we;
  ASSERT_TRUE(toWire(e, we).isOk());
  MapEntryMsg eb;
  ASSERT_TRUE(fromWire(we.sample, Limits{}, eb).isOk());
  EXPECT_TRUE(eb.grid_cover);
  EXPECT_EQ(eb.version, 2u);
}

TEST(Convert, NonFiniteRequestFieldsAreNamed) {
  struct Case {
    void (*poke)(hppm_idl_PlanRequest&);
    const char* field;
  };
  const Case cases[] = {
      {[](hppm_idl_PlanRequest& w) { w.start.x = kNaN; }, "start.x"},
      {[](hppm_idl_PlanRequest& w) { w.goal.y = kInf; }, "goal.y"},
      {[](hppm_idl_PlanRequest& w) { w.options.deadline_ms = kNaN; }, "options.deadline_ms"},
      {[](hppm_idl_PlanRequest& w) { w.options.obstacle_repulsion = -kInf; },
       "options.obstacle_repulsion"},
      {[](hppm_idl_PlanRequest& w) { w.options.wall_repulsion = kNaN; }, "options.wall_repulsion"},
      {[](hppm_idl_PlanRequest& w) { w.options.initial_step = kNaN; }, "options.initial_step"},
  };
  for (const Case& c : cases) {
    WireHolder<hppm_idl_PlanRequest> w;
    ASSERT_TRUE(toWire(someRequest(), w).isOk());
    c.poke(w.sample);
    PlanRequestMsg out;
    const auto st = fromWire(w.sample, Limits{}, out);
    EXPECT_EQ(st.code(), StatusCode::InvalidRequest) << c.field;
    EXPECT_NE(st.message().find(c.field), std::string::npos) << st.message();
    // Key fields survive so the server can still address its error reply.
    EXPECT_EQ(out.client_id, someId());
    EXPECT_EQ(out.seq, 42u);
  }
}

TEST(Convert, UnknownStrategyIsInvalidOption) {
  WireHolder<hppm_idl_PlanRequest> w;
  ASSERT_TRUE(toWire(someRequest(), w).isOk());
  w.sample.options.strategy = 9;
  PlanRequestMsg out;
  const auto st = fromWire(w.sample, Limits{}, out);
  EXPECT_EQ(st.code(), StatusCode::InvalidOption);
  EXPECT_NE(st.message().find("options.strategy"), std::string::npos);
}

TEST(Convert, EmptyAndOverlongMapIds) {
  WireHolder<hppm_idl_PlanRequest> w;
  ASSERT_TRUE(toWire(someRequest(), w).isOk());
  w.sample.map_id[0] = '\0';
  PlanRequestMsg out;
  EXPECT_EQ(fromWire(w.sample, Limits{}, out).code(), StatusCode::InvalidRequest);

  // Unterminated within the bound (a corrupt sample): rejected, not over-read.
  std::memset(w.sample.map_id, 'a', sizeof w.sample.map_id);
  EXPECT_EQ(fromWire(w.sample, Limits{}, out).code(), StatusCode::InvalidRequest);

  // Over the configured limit.
  Limits tight;
  tight.max_map_id_length = 4;
  ASSERT_TRUE(toWire(someRequest(), w).isOk());
  const auto st = fromWire(w.sample, tight, out);
  EXPECT_EQ(st.code(), StatusCode::RequestTooLarge);
  EXPECT_NE(st.message().find("map_id"), std::string::npos);

  // Sending side: an id over the IDL bound is refused before writing.
  PlanRequestMsg big = someRequest();
  big.map_id = std::string(129, 'x');
  WireHolder<hppm_idl_PlanRequest> w2;
  EXPECT_EQ(toWire(big, w2).code(), StatusCode::InvalidRequest);
}

TEST(Convert, UnsafeMapIdsAreRefusedOnReceipt) {
  // The one map-id rule (common/map_id.hpp) on every received id: plan requests and uploads.
  for (const char* id : {"../x", "/etc/passwd", "evil\nline", "esc\x1b[31m", "a//b"}) {
    PlanRequestMsg req = someRequest();
    req.map_id = id;
    WireHolder<hppm_idl_PlanRequest> w;
    ASSERT_TRUE(toWire(req, w).isOk()) << id;
    PlanRequestMsg out;
    const auto st = fromWire(w.sample, Limits{}, out);
    EXPECT_EQ(st.code(), StatusCode::InvalidRequest) << id;
    EXPECT_EQ(st.message().rfind("map_id: ", 0), 0u) << st.message();
    EXPECT_EQ(st.message().find('\n'), std::string::npos) << st.message();
    EXPECT_EQ(out.seq, 42u);  // still addressable for the error reply

    MapUploadMsg up{someId(), 5, 0, someMap()};
    up.map.name = id;
    WireHolder<hppm_idl_MapUpload> wu;
    ASSERT_TRUE(toWire(up, wu).isOk()) << id;
    MapUploadMsg uout;
    EXPECT_EQ(fromWire(wu.sample, Limits{}, uout).code(), StatusCode::InvalidMap) << id;
  }
}

TEST(Convert, TooManyCirclesIsRequestTooLarge) {
  MapUploadMsg in{someId(), 1, 0, someMap()};
  WireHolder<hppm_idl_MapUpload> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  Limits tight;
  tight.max_circles = 1;
  MapUploadMsg out;
  const auto st = fromWire(w.sample, tight, out);
  EXPECT_EQ(st.code(), StatusCode::RequestTooLarge);
  EXPECT_NE(st.message().find("circles"), std::string::npos);
  EXPECT_EQ(out.seq, 1u);
}

TEST(Convert, BadMapGeometryIsInvalidMap) {
  MapUploadMsg in{someId(), 1, 0, someMap()};
  WireHolder<hppm_idl_MapUpload> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  w.circles[1].r = kNaN;
  MapUploadMsg out;
  auto st = fromWire(w.sample, Limits{}, out);
  EXPECT_EQ(st.code(), StatusCode::InvalidMap);
  EXPECT_NE(st.message().find("circles[1]"), std::string::npos) << st.message();

  ASSERT_TRUE(toWire(in, w).isOk());
  w.sample.bounds_max.x = -5.0;  // min >= max
  st = fromWire(w.sample, Limits{}, out);
  EXPECT_EQ(st.code(), StatusCode::InvalidMap);
}

TEST(Convert, ReplyValidation) {
  Limits tight;
  tight.max_path_points = 2;
  {
    WireHolder<hppm_idl_PlanReply> w;
    ASSERT_TRUE(toWire(someReply(), w).isOk());
    PlanReplyMsg out;
    const auto st = fromWire(w.sample, tight, out);
    EXPECT_EQ(st.code(), StatusCode::RequestTooLarge);
    EXPECT_NE(st.message().find("path"), std::string::npos);
  }
  {
    WireHolder<hppm_idl_PlanReply> w;
    ASSERT_TRUE(toWire(someReply(), w).isOk());
    w.path[2].y = kNaN;
    PlanReplyMsg out;
    const auto st = fromWire(w.sample, Limits{}, out);
    EXPECT_EQ(st.code(), StatusCode::InvalidRequest);
    EXPECT_NE(st.message().find("path[2].y"), std::string::npos) << st.message();
  }
  {
    WireHolder<hppm_idl_PlanReply> w;
    ASSERT_TRUE(toWire(someReply(), w).isOk());
    w.sample.status = 12345;
    PlanReplyMsg out;
    EXPECT_EQ(fromWire(w.sample, Limits{}, out).code(), StatusCode::InvalidRequest);
  }
}

TEST(Convert, LongMessagesAreCutAtUtf8Boundary) {
  PlanReplyMsg in = someReply();
  in.result.status = StatusCode::Failed;
  in.result.path.clear();
  in.result.message = std::string(4095, 'a') + "\xC3\xA9" + "tail";  // é straddles the bound
  WireHolder<hppm_idl_PlanReply> w;
  ASSERT_TRUE(toWire(in, w).isOk());
  PlanReplyMsg out;
  ASSERT_TRUE(fromWire(w.sample, Limits{}, out).isOk());
  EXPECT_EQ(out.result.message, std::string(4095, 'a'));
}

TEST(Convert, ClientIdHexAndHash) {
  const ClientId id = someId();
  EXPECT_EQ(toHex(id), "a0a1a2a3a4a5a6a7a8a9aaabacadaeaf");
  ClientId other = id;
  other[15] ^= 1;
  EXPECT_NE(ClientIdHash{}(id), ClientIdHash{}(other));
}
