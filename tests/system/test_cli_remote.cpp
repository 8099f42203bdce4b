// `hppm status | maps | plan` through the real hppmd (domains 150-159, loopback profile).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "hppm/common/map_io.hpp"
#include "server_process.hpp"

namespace {

const std::string kMaps = std::string(HPPM_TEST_DATA_DIR) + "/maps/";

using hppm::test::CliRun;

CliRun runCli(const std::string& args) {
  return hppm::test::runHppmLine(args);
}

using hppm::test::lines;

hppm::test::ServerOptions serverOptions(std::uint32_t domain) {
  hppm::test::ServerOptions o;
  o.domain = domain;
  o.maps.clear();  // the maps arrive through `hppm maps upload`
  const std::string profile = HPPM_LOOPBACK_PROFILE;
  o.config = profile.substr(0, profile.rfind('/')) + "/hppmd.json";
  return o;
}

}  // namespace

TEST(CliRemote, UploadListShowAndPlanIdenticalToLocal) {
  hppm::test::ServerProcess server(serverOptions(150));
  ASSERT_TRUE(server.start()) << server.error();
  const std::string d = "--domain 150 ";

  EXPECT_EQ(runCli(d + "status").code, 0);
  const CliRun up = runCli(d + "maps upload " + kMaps + "paper-2000-s1.map.json");
  ASSERT_EQ(up.code, 0) << up.out;
  EXPECT_NE(up.out.find("paper-2000-s1"), std::string::npos) << up.out;

  const CliRun list = runCli(d + "maps list");
  ASSERT_EQ(list.code, 0);
  ASSERT_EQ(lines(list.out).size(), 1u) << list.out;
  EXPECT_EQ(lines(list.out)[0].rfind("paper-2000-s1 ", 0), 0u) << list.out;

  // `maps show` prints a map-v1 document equal to the uploaded file's map.
  const CliRun show = runCli(d + "maps show paper-2000-s1");
  ASSERT_EQ(show.code, 0);
  auto shown = hppm::common::parseMap(show.out);
  ASSERT_TRUE(shown.isOk()) << shown.status().toString();
  auto file = hppm::common::loadMapFile(kMaps + "paper-2000-s1.map.json");
  ASSERT_TRUE(file.isOk());
  EXPECT_EQ(hppm::common::serializeMap(shown.value()), hppm::common::serializeMap(file.value()));
  EXPECT_EQ(runCli(d + "maps show no-such-map").code, 3);

  // The contract: same queries through the server and --local give identical paths.
  const std::string queries = kMaps + "paper-2000-s1.queries.json";
  const CliRun remote = runCli(d + "plan --map paper-2000-s1 --queries " + queries + " --json");
  const CliRun local = runCli("plan --local --map " + kMaps + "paper-2000-s1.map.json --queries " +
                              queries + " --json");
  EXPECT_EQ(remote.code, local.code);
  const auto r = lines(remote.out);
  const auto l = lines(local.out);
  auto set = hppm::common::loadQueriesFile(queries);
  ASSERT_TRUE(set.isOk());
  ASSERT_EQ(r.size(), set.value().queries.size());
  ASSERT_EQ(r.size(), l.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    auto a = hppm::common::parsePathResult(r[i]);
    auto b = hppm::common::parsePathResult(l[i]);
    ASSERT_TRUE(a.isOk()) << r[i];
    ASSERT_TRUE(b.isOk()) << l[i];
    EXPECT_EQ(a.value().status, b.value().status) << i;
    EXPECT_EQ(a.value().path, b.value().path) << "query " << i;
    EXPECT_EQ(a.value().steps, b.value().steps) << "query " << i;
    if (!a.value().path.empty()) {
      EXPECT_EQ(a.value().path.front(), set.value().queries[i].start);
      EXPECT_EQ(a.value().path.back(), set.value().queries[i].goal);
    }
  }

  // Single query, human-readable, with an SVG.
  const std::string svg = std::string(HPPM_SYSTEST_LOG_DIR) + "/cli-remote-150.svg";
  const auto& q0 = set.value().queries[0];
  char pts[256];
  std::snprintf(pts, sizeof pts, "--start %.17g,%.17g --goal %.17g,%.17g", q0.start.x, q0.start.y,
                q0.goal.x, q0.goal.y);
  const CliRun one = runCli(d + "plan --map paper-2000-s1 " + pts + " --svg " + svg);
  EXPECT_EQ(one.code, 0) << one.out;
  EXPECT_NE(one.out.find("query 0: ok"), std::string::npos) << one.out;
  EXPECT_EQ(std::fopen(svg.c_str(), "r") != nullptr, true);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(CliRemote, ExitCodesWithoutServerAndOnBadInput) {
  // Nobody serves domain 151.
  EXPECT_EQ(runCli("--domain 151 status --timeout 0.3").code, 5);
  EXPECT_EQ(runCli("--domain 151 maps list --timeout 0.3").code, 5);
  EXPECT_EQ(runCli("--domain 151 plan --map m --start 0,0 --goal 1,1 --timeout 0.3").code, 5);
  EXPECT_EQ(runCli("--domain 151 maps upload /nonexistent.map.json --timeout 0.3").code, 3);
  EXPECT_EQ(runCli("--domain 151 maps frobnicate").code, 2);
  EXPECT_EQ(runCli("--domain 151 status --timeout -1").code, 2);
}
