#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hppm/server/config.hpp"

namespace hppm::server {
namespace {

using common::StatusCode;

std::string errorOf(const std::string& json) {
  auto r = parseConfig(json);
  EXPECT_FALSE(r.isOk()) << json;
  if (r) return {};
  EXPECT_EQ(r.status().code(), StatusCode::InvalidRequest);
  return r.status().message();
}

TEST(Config, EmptyObjectGivesDefaults) {
  auto r = parseConfig("{}");
  ASSERT_TRUE(r) << r.status().toString();
  const ServerConfig& c = r.value();
  EXPECT_EQ(c.workers, 2u);
  EXPECT_EQ(c.queue_capacity, 64u);
  EXPECT_GT(c.planner.deadline_ms, 0.0);
  EXPECT_FALSE(c.fault_injection);
}

TEST(Config, RepositoryDefaultConfigIsValid) {
  auto r = loadConfigFile(std::string(HPPM_SOURCE_DIR) + "/config/hppmd.json");
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_EQ(r.value().domain_id, 0u);
  EXPECT_EQ(r.value().log_level, "info");
  EXPECT_EQ(r.value().planner.deadline_ms, 5000.0);
}

TEST(Config, ReadsEveryField) {
  auto r = parseConfig(R"({
    "domain_id": 7, "server_id": "s1", "workers": 3, "queue_capacity": 5,
    "limits": {"max_circles": 10, "max_path_points": 20, "max_string_length": 30,
               "max_deadline_ms": 400},
    "planner": {"deadline_ms": 300, "max_steps": 9, "obstacle_repulsion": 0.5,
                "wall_repulsion": 0.25, "initial_step": 0.01},
    "map_versions_kept": 4, "max_maps": 6, "log_level": "debug", "status_period_ms": 100,
    "shutdown_grace_ms": 0, "dedupe_window": 8, "max_clients_tracked": 9,
    "fault_injection": true, "map_store": "/tmp/hppm-store", "map_store_max_bytes": 5000000000,
    "health_file": "/tmp/hppmd.health",
    "_comment": "ignored"})");
  ASSERT_TRUE(r) << r.status().toString();
  const ServerConfig& c = r.value();
  EXPECT_EQ(c.map_store, "/tmp/hppm-store");
  EXPECT_EQ(c.map_store_max_bytes, 5000000000ull);
  EXPECT_EQ(c.health_file, "/tmp/hppmd.health");
  EXPECT_EQ(c.domain_id, 7u);
  EXPECT_EQ(c.server_id, "s1");
  EXPECT_EQ(c.workers, 3u);
  EXPECT_EQ(c.queue_capacity, 5u);
  EXPECT_EQ(c.limits.max_circles, 10u);
  EXPECT_EQ(c.limits.max_path_points, 20u);
  EXPECT_EQ(c.limits.max_string_length, 30u);
  EXPECT_EQ(c.limits.max_deadline_ms, 400.0);
  EXPECT_EQ(c.planner.deadline_ms, 300.0);
  EXPECT_EQ(c.planner.max_steps, 9u);
  EXPECT_EQ(c.planner.obstacle_repulsion, 0.5);
  EXPECT_EQ(c.planner.wall_repulsion, 0.25);
  EXPECT_EQ(c.planner.initial_step, 0.01);
  EXPECT_EQ(c.map_versions_kept, 4u);
  EXPECT_EQ(c.max_maps, 6u);
  EXPECT_EQ(c.log_level, "debug");
  EXPECT_EQ(c.status_period_ms, 100u);
  EXPECT_EQ(c.shutdown_grace_ms, 0u);
  EXPECT_EQ(c.dedupe_window, 8u);
  EXPECT_EQ(c.max_clients_tracked, 9u);
  EXPECT_TRUE(c.fault_injection);
}

TEST(Config, ErrorsNameTheJsonPath) {
  EXPECT_EQ(errorOf(R"({"workers": 0})"), "workers: must be an integer in [1, 256] (got 0)");
  EXPECT_EQ(errorOf(R"({"workers": 2.5})"), "workers: must be an integer in [1, 256] (got 2.5)");
  EXPECT_EQ(errorOf(R"({"workers": "2"})"), "workers: must be an integer in [1, 256] (got \"2\")");
  EXPECT_EQ(errorOf(R"({"domain_id": -1})"), "domain_id: must be an integer in [0, 232] (got -1)");
  EXPECT_EQ(errorOf(R"({"limits": {"max_circles": 0}})"),
            "limits.max_circles: must be an integer in [1, 200000] (got 0)");
  EXPECT_EQ(errorOf(R"({"limits": {"max_string_length": 129}})"),
            "limits.max_string_length: must be an integer in [1, 128] (got 129)");
  EXPECT_EQ(errorOf(R"({"limits": {"nope": 1}})"), "limits.nope: unknown key (got 1)");
  EXPECT_EQ(errorOf(R"({"limits": 3})"), "limits: must be an object (got 3)");
  EXPECT_EQ(errorOf(R"({"planner": {"initial_step": 0.7}})"),
            "planner.initial_step: must be a number in [0, 0.5] (got 0.7)");
  EXPECT_EQ(errorOf(R"({"planner": {"deadline_ms": 0}})"),
            "planner.deadline_ms: must be a number in (0, 3.6e+06] (got 0)");
  EXPECT_EQ(errorOf(R"({"fault_injection": 1})"), "fault_injection: must be true or false (got 1)");
  EXPECT_EQ(errorOf(R"({"log_level": "loud"})"),
            "log_level: must be one of trace, debug, info, warn, error, critical, off "
            "(got \"loud\")");
  EXPECT_EQ(errorOf(R"({"wrokers": 2})"), "wrokers: unknown key (got 2)");
  EXPECT_EQ(errorOf("[1, 2]"), "(document): must be a JSON object (got [1,2])");
  EXPECT_NE(errorOf(R"({"workers": )").find("(document): not valid JSON"), std::string::npos);
  EXPECT_EQ(errorOf(R"({"map_dir": "/nonexistent/dir"})"),
            "map_dir: not a readable directory (got \"/nonexistent/dir\")");
}

TEST(Config, CrossFieldRule) {
  // The default deadline may not exceed the cap every request deadline is held to.
  const auto msg =
      errorOf(R"({"limits": {"max_deadline_ms": 100}, "planner": {"deadline_ms": 200}})");
  EXPECT_EQ(msg.rfind("planner.deadline_ms: must be in (0, limits.max_deadline_ms = 100]", 0), 0u)
      << msg;
}

TEST(Config, RelativePathsResolveAgainstTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / "hppm-test-config";
  std::filesystem::create_directories(dir / "maps");
  std::ofstream(dir / "profile.xml") << "<CycloneDDS/>";
  std::ofstream(dir / "c.json") << R"({"map_dir": "maps", "dds_profile": "profile.xml"})";
  auto r = loadConfigFile((dir / "c.json").string());
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_EQ(r.value().map_dir, (dir / "maps").string());
  EXPECT_EQ(r.value().dds_profile, (dir / "profile.xml").string());
  // A file error names the file.
  auto bad = loadConfigFile((dir / "missing.json").string());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("missing.json"), std::string::npos);
  std::ofstream(dir / "bad.json") << R"({"workers": 0})";
  auto bad2 = loadConfigFile((dir / "bad.json").string());
  ASSERT_FALSE(bad2);
  EXPECT_EQ(bad2.status().message(),
            (dir / "bad.json").string() + ": workers: must be an integer in [1, 256] (got 0)");
}

TEST(Config, CommandLineOverridesTheFile) {
  auto cli =
      parseCommandLine({"--config", "x.json", "--domain", "9", "--workers", "4", "--queue-capacity",
                        "3", "--log-level", "warn", "--fault-injection", "--server-id", "abc"});
  ASSERT_TRUE(cli) << cli.status().toString();
  EXPECT_EQ(cli.value().config_path, "x.json");
  ServerConfig c;
  ASSERT_TRUE(applyCommandLine(cli.value(), c));
  EXPECT_EQ(c.domain_id, 9u);
  EXPECT_EQ(c.workers, 4u);
  EXPECT_EQ(c.queue_capacity, 3u);
  EXPECT_EQ(c.log_level, "warn");
  EXPECT_TRUE(c.fault_injection);
  EXPECT_EQ(c.server_id, "abc");
}

TEST(Config, CommandLineErrorsNameTheFlag) {
  auto e = [](std::vector<std::string> args) {
    auto r = parseCommandLine(args);
    EXPECT_FALSE(r);
    return r ? std::string() : r.status().message();
  };
  EXPECT_EQ(e({"--workers", "0"}), "--workers: must be an integer in [1, 256] (got \"0\")");
  EXPECT_EQ(e({"--workers", "-1"}), "--workers: must be an integer in [1, 256] (got \"-1\")");
  EXPECT_EQ(e({"--domain", "7x"}), "--domain: must be an integer in [0, 232] (got \"7x\")");
  EXPECT_EQ(e({"--domain"}), "--domain: missing value");
  EXPECT_EQ(e({"--frobnicate"}), "--frobnicate: unknown argument (see --help)");
  auto cli = parseCommandLine({"--maps", "/nonexistent/maps"});
  ASSERT_TRUE(cli);
  ServerConfig c;
  const auto st = applyCommandLine(cli.value(), c);
  EXPECT_EQ(st.message(), "--maps: not a readable directory (got \"/nonexistent/maps\")");
  auto lvl = parseCommandLine({"--log-level", "loud"});
  ASSERT_TRUE(lvl);
  EXPECT_EQ(applyCommandLine(lvl.value(), c).message().rfind("--log-level: must be one of", 0), 0u);
}

TEST(Config, MapStoreFlagAndBadBytes) {
  auto cli = parseCommandLine({"--map-store", "/tmp/x-store", "--health-file", "/tmp/h"});
  ASSERT_TRUE(cli) << cli.status().toString();
  ServerConfig c;
  ASSERT_TRUE(applyCommandLine(cli.value(), c));
  EXPECT_EQ(c.map_store, "/tmp/x-store");
  EXPECT_EQ(c.health_file, "/tmp/h");
  auto bad = parseConfig(R"({"map_store_max_bytes": 0})");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("map_store_max_bytes"), std::string::npos);
  EXPECT_FALSE(parseConfig(R"({"map_store_max_bytes": -5})"));
}

}  // namespace
}  // namespace hppm::server
