// Loopback pub/sub through hppm::dds (CYCLONEDDS_URI = the loopback profile, domain 41).
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "eventually.hpp"
#include "hppm/dds/convert.hpp"
#include "hppm/dds/entities.hpp"
#include "must.hpp"

using namespace hppm::dds;
using namespace std::chrono_literals;
using hppm::common::StatusCode;

using hppm::test::eventually;
using hppm::test::must;

namespace {

// Each test its own DDS domain (ctest runs them in parallel): kDomainBase + test index.
constexpr std::uint32_t kDomainBase = 41;

// Takes from `reader` until `count` messages arrived (or the failure bound passes).
template <typename M>
std::vector<Received<M>> takeCount(Reader<M>& reader, WaitSet& ws, std::size_t count) {
  std::vector<Received<M>> all;
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (all.size() < count && std::chrono::steady_clock::now() < end) {
    ws.wait(50ms);
    for (auto& r : reader.take()) all.push_back(std::move(r));
  }
  return all;
}

PlanReplyMsg reply(const ClientId& id, std::uint64_t seq) {
  PlanReplyMsg r;
  r.client_id = id;
  r.seq = seq;
  r.map_id = "m";
  r.result.status = StatusCode::Ok;
  r.result.path = {{0.0, 0.0}, {static_cast<double>(seq), 1.0}};
  r.result.length = 1.0;
  return r;
}

}  // namespace

TEST(Loopback, RequestArrivesIntactAndIdsAreGuids) {
  Participant server = must(Participant::create(kDomainBase + 0));
  Participant client = must(Participant::create(kDomainBase + 0));
  auto reader = must(Reader<PlanRequestMsg>::create(server));
  auto writer = must(Writer<PlanRequestMsg>::create(client));
  auto ws = must(WaitSet::create(server));
  ASSERT_TRUE(ws.attach(reader, 7).isOk());
  ASSERT_TRUE(eventually([&] { return writer.matchedReaders() > 0; }));

  PlanRequestMsg req;
  req.client_id = writer.guid();
  EXPECT_NE(req.client_id, ClientId{});
  req.seq = 1;
  req.map_id = "paper-200-s1";
  req.request.start = {0.1, 0.2};
  req.request.goal = {0.8, 0.9};
  ASSERT_TRUE(writer.write(req).isOk());

  const auto tokens = ws.wait(5s);
  ASSERT_EQ(tokens.size(), 1u);
  EXPECT_EQ(tokens[0], 7);
  auto got = takeCount(reader, ws, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].status.isOk());
  EXPECT_EQ(got[0].msg.client_id, req.client_id);
  EXPECT_EQ(got[0].msg.map_id, "paper-200-s1");
  EXPECT_EQ(got[0].msg.request.goal, req.request.goal);
  EXPECT_NE(got[0].publication_handle, 0u);
}

TEST(Loopback, InvalidSampleIsDeliveredWithStatusAndKey) {
  Participant p = must(Participant::create(kDomainBase + 1));
  auto reader = must(Reader<PlanRequestMsg>::create(p));
  auto writer = must(Writer<PlanRequestMsg>::create(p));
  auto ws = must(WaitSet::create(p));
  ASSERT_TRUE(ws.attach(reader, 1).isOk());
  ASSERT_TRUE(eventually([&] { return writer.matchedReaders() > 0; }));
  PlanRequestMsg req;
  req.client_id = writer.guid();
  req.seq = 5;
  req.map_id = "m";
  req.request.start = {std::nan(""), 0.0};
  ASSERT_TRUE(writer.write(req).isOk());
  auto got = takeCount(reader, ws, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].status.code(), StatusCode::InvalidRequest);
  EXPECT_EQ(got[0].msg.seq, 5u);
  EXPECT_EQ(got[0].msg.client_id, req.client_id);
}

TEST(Loopback, ContentFilterRoutesRepliesToTheirClient) {
  Participant server = must(Participant::create(kDomainBase + 2));
  Participant client = must(Participant::create(kDomainBase + 2));
  ClientId a = randomId();
  ClientId b = randomId();
  ASSERT_NE(a, b);
  auto writer = must(Writer<PlanReplyMsg>::create(server));
  auto ra = must(Reader<PlanReplyMsg>::create(client, {Limits{}, a}));
  auto rb = must(Reader<PlanReplyMsg>::create(client, {Limits{}, b}));
  auto ws = must(WaitSet::create(client));
  ASSERT_TRUE(ws.attach(ra, 1).isOk());
  ASSERT_TRUE(ws.attach(rb, 2).isOk());
  ASSERT_TRUE(eventually([&] { return writer.matchedReaders() >= 2; }));
  for (std::uint64_t s = 1; s <= 3; ++s) ASSERT_TRUE(writer.write(reply(a, s)).isOk());
  for (std::uint64_t s = 1; s <= 2; ++s) ASSERT_TRUE(writer.write(reply(b, 100 + s)).isOk());
  auto ga = takeCount(ra, ws, 3);
  auto gb = takeCount(rb, ws, 2);
  ASSERT_EQ(ga.size(), 3u);
  ASSERT_EQ(gb.size(), 2u);
  for (auto& r : ga) EXPECT_EQ(r.msg.client_id, a);
  for (auto& r : gb) {
    EXPECT_EQ(r.msg.client_id, b);
    EXPECT_GT(r.msg.seq, 100u);
  }
  std::this_thread::sleep_for(50ms);  // nothing else may arrive
  EXPECT_TRUE(ra.take().empty());
  EXPECT_TRUE(rb.take().empty());
}

TEST(Loopback, ReplyInstancesDoNotAccumulate) {
  // Every reply is its own instance (key client_id+seq); the writer unregisters it after
  // writing, and taking the data frees it on the reader: after a long loop neither side
  // still knows the old instances.
  Participant server = must(Participant::create(kDomainBase + 3));
  Participant client = must(Participant::create(kDomainBase + 3));
  const ClientId me = randomId();
  auto writer = must(Writer<PlanReplyMsg>::create(server));
  auto reader = must(Reader<PlanReplyMsg>::create(client, {Limits{}, me}));
  auto ws = must(WaitSet::create(client));
  ASSERT_TRUE(ws.attach(reader, 1).isOk());
  ASSERT_TRUE(eventually([&] { return writer.matchedReaders() > 0; }));
  constexpr std::uint64_t kCount = 2000;
  std::uint64_t received = 0;
  for (std::uint64_t s = 1; s <= kCount; ++s) {
    ASSERT_TRUE(writer.write(reply(me, s)).isOk());
    if (s % 50 == 0) received += takeCount(reader, ws, 50).size();
  }
  EXPECT_EQ(received, kCount);

  WireHolder<hppm_idl_PlanReply> key;
  ASSERT_TRUE(toWire(reply(me, 1), key).isOk());
  // Let the trailing unregister messages arrive, then consume their notifications.
  ASSERT_TRUE(eventually([&] {
    reader.take();
    return dds_lookup_instance(reader.handle(), &key.sample) == DDS_HANDLE_NIL;
  }));
  EXPECT_EQ(dds_lookup_instance(writer.handle(), &key.sample), DDS_HANDLE_NIL);
  ASSERT_TRUE(toWire(reply(me, kCount), key).isOk());
  EXPECT_TRUE(eventually([&] {
    reader.take();
    return dds_lookup_instance(reader.handle(), &key.sample) == DDS_HANDLE_NIL;
  }));
}

TEST(Loopback, TransientLocalStatusReachesLateReaderAndLivelinessIsReported) {
  Participant server = must(Participant::create(kDomainBase + 4));
  auto writer = must(Writer<ServerStatusMsg>::create(server));
  ServerStatusMsg st;
  st.server_id = "srv";
  st.version = "0.1.0";
  st.workers = 2;
  ASSERT_TRUE(writer.write(st).isOk());

  Participant client = must(Participant::create(kDomainBase + 4));
  auto reader = must(Reader<ServerStatusMsg>::create(client));
  auto ws = must(WaitSet::create(client));
  ASSERT_TRUE(ws.attach(reader, 1).isOk());
  auto got = takeCount(reader, ws, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].msg.server_id, "srv");
  EXPECT_EQ(got[0].msg.workers, 2u);
  EXPECT_TRUE(eventually([&] { return reader.aliveWriters() == 1; }));
  EXPECT_EQ(reader.matchedWriters(), 1u);
  writer = must(Writer<ServerStatusMsg>::create(server));  // the old writer is deleted
  EXPECT_TRUE(eventually([&] { return reader.matchedWriters() == 1; }));
}

TEST(Loopback, GuardConditionWakesWaitSet) {
  Participant p = must(Participant::create(kDomainBase + 5));
  auto guard = must(GuardCondition::create(p));
  auto ws = must(WaitSet::create(p));
  ASSERT_TRUE(ws.attach(guard, 99).isOk());
  EXPECT_TRUE(ws.wait(1ms).empty());
  std::thread t([&] { guard.trigger(); });
  const auto tokens = ws.wait(5s);
  t.join();
  ASSERT_EQ(tokens.size(), 1u);
  EXPECT_EQ(tokens[0], 99);
  EXPECT_TRUE(guard.reset());
  EXPECT_FALSE(guard.reset());
}
