// hppmd with occupancy-grid maps in its map folder (`--maps DIR` with map_server .yaml and
// MovingAI .map files, a sidecar), planned on through hppm::client: the log names every file
// it loaded or skipped, ok paths pass the exact grid check, a start in the cover's tolerance
// band is accepted, and hppm maps upload FILE.yaml converts client-side. Domain ids 20-29
// (the grid work's range 20-39).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "client_support.hpp"
#include "hppm/client/client.hpp"
#include "hppm/common/grid_check.hpp"
#include "hppm/common/grid_import.hpp"
#include "server_process.hpp"

namespace hppm::test {
namespace {

using common::StatusCode;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kReal = std::string(HPPM_TEST_DATA_DIR) + "/maps/real/";

/// A map folder: depot (map_server, server defaults), arena (MovingAI, with a sidecar), the
/// arena scenario, and a stray file.
struct Folder {
  fs::path dir;
  Folder() {
    dir = fs::temp_directory_path() / ("hppm-grid-server-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(kReal + "nav2-depot/depot.yaml", dir / "depot.yaml");
    fs::copy_file(kReal + "nav2-depot/depot.pgm", dir / "depot.pgm");
    fs::copy_file(kReal + "movingai-arena/arena.map", dir / "arena.map");
    fs::copy_file(kReal + "movingai-arena/arena.map.scen", dir / "arena.map.scen");
    std::ofstream(dir / "arena.map.hppm.json") << R"({"robot_radius": 0.25, "name": "arena"})";
    std::ofstream(dir / "README.txt") << "not a map";
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

TEST(GridDaemon, LoadsGridFilesLogsSkippedOnesAndChecksPathsOnTheGrid) {
  Folder folder;
  ServerProcess server({.domain = 20, .maps = folder.dir.string()});
  ASSERT_TRUE(server.start()) << server.error() << server.log();
  const std::string log = server.log();
  EXPECT_NE(log.find("preloaded map 'depot' v1 from"), std::string::npos) << log;
  EXPECT_NE(log.find("occupancy grid 604x307"), std::string::npos) << log;
  EXPECT_NE(log.find("preloaded map 'arena' v1"), std::string::npos) << log;
  EXPECT_NE(log.find("depot.pgm skipped: image of depot.yaml"), std::string::npos) << log;
  EXPECT_NE(log.find("arena.map.hppm.json skipped: options sidecar of arena.map"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("arena.map.scen skipped: a MovingAI scenario file"), std::string::npos) << log;
  EXPECT_NE(log.find("README.txt skipped: not a map file"), std::string::npos) << log;

  client::Client c = makeClient(20);
  auto grid = common::loadGridFile((folder.dir / "depot.yaml").string());
  ASSERT_TRUE(grid);
  const common::GridChecker checker(grid.value(), common::UnknownPolicy::Obstacle);
  common::PlannerOptions opts;
  opts.deadline_ms = 20000;
  const common::Vec2 a{2.0, 2.0}, b{28.0, 13.0};
  const common::PlanResult r = c.plan({"depot", 0, a, b, opts}, 30s);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_EQ(r.path.front(), a);
  EXPECT_EQ(r.path.back(), b);
  EXPECT_TRUE(checker.checkPath(r.path, 0.2)) << checker.checkPath(r.path, 0.2).toString();
  // Grid-side admission: a start 0.05 m from the grid's edge is start_not_free.
  const common::PlanResult inside = c.plan({"depot", 0, {0.05, 5.0}, b, opts}, 30s);
  EXPECT_EQ(inside.status, StatusCode::StartNotFree) << inside.message;
  // MovingAI map in cells, radius from the sidecar.
  const common::PlanResult m = c.plan({"arena", 0, {1.5, 37.5}, {47.5, 10.5}, opts}, 30s);
  EXPECT_EQ(m.status, StatusCode::Ok) << m.message;
  // The registry shows the converted circles and the sidecar's robot radius.
  auto maps = c.listMaps(10s);
  ASSERT_TRUE(maps);
  bool seen = false;
  for (const auto& info : maps.value()) {
    if (info.id == "arena") {
      seen = true;
      EXPECT_EQ(info.robot_radius, 0.25);
      EXPECT_GT(info.circles, 0u);
    }
  }
  EXPECT_TRUE(seen);
  EXPECT_EQ(server.stop(), 0) << server.log();
}

TEST(GridDaemon, UploadOfAGridConvertsClientSide) {
  ServerProcess server({.domain = 21, .maps = ""});
  ASSERT_TRUE(server.start()) << server.error() << server.log();
  const std::string cmd = std::string("'") + HPPM_CLI_PATH + "' --domain 21 maps upload '" + kReal +
                          "nav2-depot/depot.yaml' --robot-radius 0.2 --name depot-up " +
                          "--timeout 20 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[1024];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  ASSERT_EQ(WEXITSTATUS(status), 0) << out;
  EXPECT_NE(out.find("uploaded depot-up version 1"), std::string::npos) << out;
  client::Client c = makeClient(21);
  common::PlannerOptions opts;
  opts.deadline_ms = 20000;
  const common::PlanResult r = c.plan({"depot-up", 0, {2.0, 2.0}, {28.0, 13.0}, opts}, 30s);
  EXPECT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_EQ(server.stop(), 0) << server.log();
}

}  // namespace
}  // namespace hppm::test
