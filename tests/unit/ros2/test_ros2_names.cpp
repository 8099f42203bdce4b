// ROS 2 name mapping and rmw_cyclonedds's service pairing conventions (names.hpp). No DDS.
#include <gtest/gtest.h>

#include "hppm/ros2/names.hpp"

using namespace hppm::ros2;

TEST(Ros2Names, TopicsAndServicesMapAsRmwCycloneddsDoes) {
  EXPECT_EQ(topicDdsName("/map"), "rt/map");
  EXPECT_EQ(topicDdsName("/robot1/plan"), "rt/robot1/plan");
  EXPECT_EQ(requestDdsName("/hppm/get_plan"), "rq/hppm/get_planRequest");
  EXPECT_EQ(replyDdsName("/hppm/get_plan"), "rr/hppm/get_planReply");
}

TEST(Ros2Names, FullyQualifiedNames) {
  EXPECT_EQ(fullyQualifiedName("/map", "t").value(), "/map");
  EXPECT_EQ(fullyQualifiedName("plan", "t").value(), "/plan");
  EXPECT_EQ(fullyQualifiedName("/a_1/B2/c", "t").value(), "/a_1/B2/c");
  for (const char* bad : {"", "/", "/map/", "//map", "/a//b", "/2d/map", "/map~", "~/x", "/{node}",
                          "/ma p", "/map-1", "/é"}) {
    auto r = fullyQualifiedName(bad, "ros2.map_topic");
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.status().code(), hppm::common::StatusCode::InvalidRequest);
    EXPECT_EQ(r.status().message().rfind("ros2.map_topic: ", 0), 0u) << r.status().message();
  }
  EXPECT_FALSE(fullyQualifiedName("/" + std::string(200, 'a'), "t"));
}

TEST(Ros2Names, ServiceIdsPrintLikeCsidToString) {
  std::array<std::uint8_t, 16> guid{};
  for (std::size_t i = 0; i < 16; ++i) guid[i] = static_cast<std::uint8_t>(i * 17);
  const ServiceId id = makeServiceId(guid, 0x01020304);
  EXPECT_EQ(id[0], 0);
  EXPECT_EQ(id[11], 11 * 17);
  EXPECT_EQ(id[12], 1);
  EXPECT_EQ(id[15], 4);
  // First byte zero-padded (std::setw(2) applies to the first output only), the rest not.
  EXPECT_EQ(serviceIdString(id), "00.11.22.33.44.55.66.77.88.99.aa.bb.1.2.3.4");
  EXPECT_EQ(serviceUserData(id), "serviceid=00.11.22.33.44.55.66.77.88.99.aa.bb.1.2.3.4;");
  EXPECT_EQ(clientUserData(id).rfind("clientid=00.11.", 0), 0u);
}

TEST(Ros2Names, UserDataValues) {
  EXPECT_EQ(userDataValue("clientid=1.2.3;", "clientid"), "1.2.3");
  EXPECT_EQ(userDataValue("enclave=/;clientid=ab;", "clientid"), "ab");
  EXPECT_EQ(userDataValue("clientid=ab", "clientid"), "ab");
  EXPECT_EQ(userDataValue("serviceid=ab;", "clientid"), std::nullopt);
  EXPECT_EQ(userDataValue("", "clientid"), std::nullopt);
  EXPECT_EQ(userDataValue("clientid=;", "clientid"), "");
}
