// Golden tests of the ROS 2 wire types: fixed samples of every type hppmd sends or receives,
// written through hppm::ros2 and taken as raw CDR (dds_takecdr) off a loopback participant,
// compared with the bytes cdr_builder.hpp spells out by hand from the ROS 2 definitions;
// and the other way round, hand-made bytes (laid out as rmw_cyclonedds serialises them,
// without trailing padding) injected with dds_writecdr and read back as values.
//
// DDS domain ids: tests/unit/ros2 uses 200-209 (this file: 200).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "cdr_builder.hpp"
#include "eventually.hpp"
#include "hppm/ros2/endpoints.hpp"
#include "must.hpp"

using namespace hppm::ros2;
using hppm::test::CdrBuilder;
using namespace std::chrono_literals;

using hppm::test::eventually;
using hppm::test::must;

namespace {

constexpr std::uint32_t kDomain = 200;

std::string hex(const std::vector<std::uint8_t>& b) {
  std::string s;
  char buf[4];
  for (std::size_t i = 0; i < b.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%02x", b[i]);
    s += buf;
    s += (i % 16 == 15) ? '\n' : ' ';
  }
  return s;
}

hppm::dds::Participant& participant() {
  static hppm::dds::Participant p = must(hppm::dds::Participant::create(kDomain));
  return p;
}

// One writer and one reader of M on a fresh topic, in one participant.
template <typename M>
struct Loop {
  Writer<M> writer;
  Reader<M> reader;
  explicit Loop(const std::string& topic)
      : writer(must(Writer<M>::create(participant(), {topic, {true, false, 10}, ""}))),
        reader(must(Reader<M>::create(participant(), {topic, {true, false, 10}, ""}))) {
    EXPECT_TRUE(eventually([&] { return writer.matchedReaders() > 0; }));
  }

  // Writes `msg` and takes it back as its serialised form (encapsulation header + body).
  std::vector<std::uint8_t> roundTripBytes(const M& msg, const ddsi_sertype** type = nullptr) {
    EXPECT_TRUE(writer.write(msg).isOk());
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    std::vector<std::uint8_t> out;
    if (!eventually(
            [&] { return dds_takecdr(reader.handle(), &sd, 1, &info, DDS_ANY_STATE) == 1; })) {
      ADD_FAILURE() << "no sample";
      return out;
    }
    out.resize(ddsi_serdata_size(sd));
    ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
    if (type) *type = sd->type;
    ddsi_serdata_unref(sd);
    return out;
  }

  // Injects raw CDR through the writer and reads it back as a value.
  M fromBytes(const std::vector<std::uint8_t>& bytes, const ddsi_sertype* type) {
    ddsrt_iovec_t iov;
    iov.iov_base = const_cast<std::uint8_t*>(bytes.data());
    iov.iov_len = static_cast<ddsrt_iov_len_t>(bytes.size());
    ddsi_serdata* sd = ddsi_serdata_from_ser_iov(type, SDK_DATA, 1, &iov, bytes.size());
    EXPECT_NE(sd, nullptr) << "bytes rejected by the deserializer";
    M got{};
    if (!sd) return got;
    EXPECT_GE(dds_writecdr(writer.handle(), sd), 0);
    std::vector<Received<M>> in;
    EXPECT_TRUE(eventually([&] {
      for (auto& r : reader.take()) in.push_back(std::move(r));
      return !in.empty();
    }));
    if (!in.empty()) got = std::move(in.front().msg);
    return got;
  }
};

// Cyclone pads a sample to a multiple of 4 bytes and counts the padding in the options
// field (XTypes 1.3, 7.6.3.1.2); rmw_cyclonedds writes options 0 and no padding, and both
// readers accept either. `rmw` is the layout as rmw writes it; this is what Cyclone sends.
std::vector<std::uint8_t> asCycloneWrites(CdrBuilder rmw) {
  const std::size_t pad = (4 - rmw.bodySize() % 4) % 4;
  rmw.padBodyTo(4).paddingInOptions(static_cast<std::uint8_t>(pad));
  return rmw.bytes();
}

// ---- the layouts, field by field from the ROS 2 definitions -----------------------------

void header(CdrBuilder& b, const hppm::ros2::Header& h) {
  b.i32(h.stamp.sec).u32(h.stamp.nanosec).str(h.frame_id);  // Time stamp; string frame_id
}
void pose(CdrBuilder& b, const Pose& p) {
  b.f64(p.position.x).f64(p.position.y).f64(p.position.z);  // Point position
  b.f64(p.orientation.x).f64(p.orientation.y).f64(p.orientation.z).f64(p.orientation.w);
}
void poseStamped(CdrBuilder& b, const PoseStamped& p) {
  header(b, p.header);
  pose(b, p.pose);
}
void path(CdrBuilder& b, const Path& p) {
  header(b, p.header);
  b.u32(static_cast<std::uint32_t>(p.poses.size()));  // PoseStamped[] poses
  for (const auto& ps : p.poses) poseStamped(b, ps);
}

PoseStamped samplePose(const std::string& frame, double k) {
  PoseStamped p;
  p.header.stamp = {1700000000, 250000000};
  p.header.frame_id = frame;
  p.pose.position = {1.5 * k, -2.25 * k, 0.125};
  p.pose.orientation = {0.0, 0.0, std::sin(0.3 * k), std::cos(0.3 * k)};
  return p;
}

}  // namespace

// The builder itself, against bytes typed in from the definitions: a PoseStamped with
// stamp {7 s, 500000000 ns}, frame "map", position (1, 2, 0), identity orientation.
TEST(Ros2Wire, BuilderMatchesAHandTypedPoseStamped) {
  const std::vector<std::uint8_t> expected = {
      0x00, 0x01, 0x00, 0x00,                          // CDR_LE, options 0
      0x07, 0x00, 0x00, 0x00,                          // body 0: stamp.sec = 7
      0x00, 0x65, 0xcd, 0x1d,                          // body 4: stamp.nanosec = 5e8
      0x04, 0x00, 0x00, 0x00,                          // body 8: frame_id length 4 (with NUL)
      'm',  'a',  'p',  0x00,                          // body 12
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf0, 0x3f,  // body 16 (8-aligned): x = 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // y = 2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // z = 0.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // orientation.x
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // orientation.y
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // orientation.z
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf0, 0x3f,  // orientation.w = 1.0
  };
  PoseStamped p;
  p.header.stamp = {7, 500000000};
  p.header.frame_id = "map";
  p.pose.position = {1.0, 2.0, 0.0};
  CdrBuilder b;
  poseStamped(b, p);
  EXPECT_EQ(b.bytes(), expected) << hex(b.bytes());

  Loop<PoseStamped> loop("rt/golden_pose_literal");
  EXPECT_EQ(loop.roundTripBytes(p), expected);  // 68-byte body: no trailing padding
}

TEST(Ros2Wire, PoseStampedPadsAfterAnOddLengthFrame) {
  // frame "odom_x": length 7 with NUL ends at body 19; the first double starts at 24.
  const PoseStamped p = samplePose("odom_x", 1.0);
  CdrBuilder b;
  poseStamped(b, p);
  EXPECT_EQ(b.bytes()[4 + 19], 0);
  EXPECT_EQ(b.bodySize(), 24u + 7 * 8);

  Loop<PoseStamped> loop("rt/golden_pose");
  const ddsi_sertype* type = nullptr;
  const auto got = loop.roundTripBytes(p, &type);
  EXPECT_EQ(got, asCycloneWrites(b)) << "got\n" << hex(got) << "\nexpected\n" << hex(b.bytes());
  const PoseStamped back = loop.fromBytes(b.bytes(), type);
  EXPECT_EQ(back.header.frame_id, "odom_x");
  EXPECT_EQ(back.header.stamp.sec, 1700000000);
  EXPECT_EQ(back.header.stamp.nanosec, 250000000u);
  EXPECT_EQ(back.pose.position.y, -2.25);
  EXPECT_EQ(back.pose.orientation.z, p.pose.orientation.z);
}

TEST(Ros2Wire, PoseWithCovarianceStamped) {
  PoseWithCovarianceStamped m;
  m.header.stamp = {12, 34};
  m.header.frame_id = "map";
  m.pose = samplePose("", 2.0).pose;
  for (std::size_t i = 0; i < 36; ++i) m.covariance[i] = 0.01 * static_cast<double>(i);
  CdrBuilder b;
  header(b, m.header);
  pose(b, m.pose);
  for (double c : m.covariance) b.f64(c);  // float64[36]: no length prefix
  EXPECT_EQ(b.bodySize(), 16u + 7 * 8 + 36 * 8);

  Loop<PoseWithCovarianceStamped> loop("rt/golden_initialpose");
  const ddsi_sertype* type = nullptr;
  EXPECT_EQ(loop.roundTripBytes(m, &type), asCycloneWrites(b));
  const auto back = loop.fromBytes(b.bytes(), type);
  EXPECT_EQ(back.covariance, m.covariance);
  EXPECT_EQ(back.pose.position.x, m.pose.position.x);
}

TEST(Ros2Wire, PathWithThreePoses) {
  Path m;
  m.header.stamp = {5, 6};
  m.header.frame_id = "map";
  for (int i = 0; i < 3; ++i) m.poses.push_back(samplePose("map", i));
  CdrBuilder b;
  path(b, m);
  // header 16 bytes, count at 16, first pose at 20 (4-aligned is enough for its int32).
  EXPECT_EQ(b.bytes()[4 + 16], 3);

  Loop<Path> loop("rt/golden_plan");
  const ddsi_sertype* type = nullptr;
  const auto got = loop.roundTripBytes(m, &type);
  EXPECT_EQ(got, asCycloneWrites(b)) << "got\n" << hex(got) << "\nexpected\n" << hex(b.bytes());
  const Path back = loop.fromBytes(b.bytes(), type);
  ASSERT_EQ(back.poses.size(), 3u);
  EXPECT_EQ(back.poses[2].pose.position.x, m.poses[2].pose.position.x);
  EXPECT_EQ(back.poses[1].header.frame_id, "map");
}

TEST(Ros2Wire, EmptyPath) {
  Path m;
  m.header.frame_id = "map";
  CdrBuilder b;
  path(b, m);
  EXPECT_EQ(b.bodySize(), 16u + 4);
  Loop<Path> loop("rt/golden_empty_plan");
  EXPECT_EQ(loop.roundTripBytes(m), asCycloneWrites(b));
}

TEST(Ros2Wire, OccupancyGridWithOddCellCount) {
  OccupancyGrid m;
  m.header.stamp = {100, 200};
  m.header.frame_id = "map";
  m.info.map_load_time = {99, 1};
  m.info.resolution = 0.05F;
  m.info.width = 3;
  m.info.height = 3;
  m.info.origin.position = {-10.0, -10.0, 0.0};
  m.data = {0, 100, -1, 0, 0, 100, -1, -1, 50};
  CdrBuilder b;
  header(b, m.header);
  b.i32(m.info.map_load_time.sec).u32(m.info.map_load_time.nanosec);  // MapMetaData
  b.f32(m.info.resolution).u32(m.info.width).u32(m.info.height);      // float32, uint32 x2
  pose(b, m.info.origin);                                             // 8-aligned: body 40
  b.u32(static_cast<std::uint32_t>(m.data.size()));                   // int8[] data
  for (auto v : m.data) b.i8(v);
  EXPECT_EQ(b.bodySize(), 16u + 20 + 4 + 56 + 4 + 9);  // 20 + 4 pad bytes before origin

  Loop<OccupancyGrid> loop("rt/golden_map");
  const ddsi_sertype* type = nullptr;
  const auto got = loop.roundTripBytes(m, &type);
  EXPECT_EQ(got, asCycloneWrites(b)) << "got\n" << hex(got) << "\nexpected\n" << hex(b.bytes());
  const OccupancyGrid back = loop.fromBytes(b.bytes(), type);
  EXPECT_EQ(back.data, m.data);
  EXPECT_EQ(back.info.resolution, 0.05F);
  EXPECT_EQ(back.info.width, 3u);
  EXPECT_EQ(back.info.origin.position.x, -10.0);
}

TEST(Ros2Wire, GetPlanRequestFrame) {
  GetPlanRequest m;
  m.header = {0x1122334455667788ULL, 42};
  m.start = samplePose("map", 1.0);
  m.goal = samplePose("map", 3.0);
  m.tolerance = 0.5F;
  CdrBuilder b;
  b.u64(m.header.guid).i64(m.header.seq);  // rmw_cyclonedds's cdds_request_header_t
  poseStamped(b, m.start);                 // GetPlan_Request_: start, goal, tolerance
  poseStamped(b, m.goal);
  b.f32(m.tolerance);
  EXPECT_EQ(b.bodySize(), 16u + 2 * 72 + 4);

  Loop<GetPlanRequest> loop("rq/golden/get_planRequest");
  const ddsi_sertype* type = nullptr;
  EXPECT_EQ(loop.roundTripBytes(m, &type), asCycloneWrites(b));
  const GetPlanRequest back = loop.fromBytes(b.bytes(), type);
  EXPECT_EQ(back.header.guid, m.header.guid);
  EXPECT_EQ(back.header.seq, 42);
  EXPECT_EQ(back.tolerance, 0.5F);
  EXPECT_EQ(back.goal.pose.position.x, m.goal.pose.position.x);
}

TEST(Ros2Wire, GetPlanResponseFrame) {
  GetPlanResponse m;
  m.header = {77, -3};
  m.plan.header.frame_id = "map";
  m.plan.poses = {samplePose("map", 0.0), samplePose("map", 1.0)};
  CdrBuilder b;
  b.u64(m.header.guid).i64(m.header.seq);
  path(b, m.plan);  // GetPlan_Response_: Path plan
  Loop<GetPlanResponse> loop("rr/golden/get_planReply");
  const ddsi_sertype* type = nullptr;
  EXPECT_EQ(loop.roundTripBytes(m, &type), asCycloneWrites(b));
  const GetPlanResponse back = loop.fromBytes(b.bytes(), type);
  EXPECT_EQ(back.header.guid, 77u);
  EXPECT_EQ(back.header.seq, -3);
  ASSERT_EQ(back.plan.poses.size(), 2u);
}

// What a ROS 2 peer matches on: the DDS type names (no type information is sent).
TEST(Ros2Wire, TypeNamesAreRos2s) {
  auto typeName = [](Entity endpoint) {
    char buf[256] = {};
    dds_get_type_name(dds_get_topic(endpoint), buf, sizeof buf);
    return std::string(buf);
  };
  auto map = must(Reader<OccupancyGrid>::create(participant(), {"rt/names_map", {}, ""}));
  auto plan = must(Writer<Path>::create(participant(), {"rt/names_plan", {}, ""}));
  auto goal = must(Reader<PoseStamped>::create(participant(), {"rt/names_goal", {}, ""}));
  auto init =
      must(Reader<PoseWithCovarianceStamped>::create(participant(), {"rt/names_init", {}, ""}));
  auto rq = must(Reader<GetPlanRequest>::create(participant(), {"rq/names/srvRequest", {}, ""}));
  auto rr = must(Writer<GetPlanResponse>::create(participant(), {"rr/names/srvReply", {}, ""}));
  EXPECT_EQ(typeName(map.handle()), "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_EQ(typeName(plan.handle()), "nav_msgs::msg::dds_::Path_");
  EXPECT_EQ(typeName(goal.handle()), "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(typeName(init.handle()), "geometry_msgs::msg::dds_::PoseWithCovarianceStamped_");
  EXPECT_EQ(typeName(rq.handle()), "nav_msgs::srv::dds_::GetPlan_Request_");
  EXPECT_EQ(typeName(rr.handle()), "nav_msgs::srv::dds_::GetPlan_Response_");
}

TEST(Ros2Wire, NulInAFrameIdIsRefused) {
  auto w = must(Writer<Path>::create(participant(), {"rt/nul_plan", {}, ""}));
  Path p;
  p.header.frame_id = std::string("ma\0p", 4);
  EXPECT_EQ(w.write(p).code(), hppm::common::StatusCode::InvalidRequest);
}
