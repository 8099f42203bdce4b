// Occupancy grids in the server, without DDS: preloading .yaml/.map files (sidecars, the
// reason for every file left alone), the registry keeping the grid, admission judging start
// and goal on the grid, the core backend planning on it, and runJob's exact grid check.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "hppm/common/grid_import.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/server/admission.hpp"
#include "hppm/server/job_runner.hpp"
#include "hppm/server/map_registry.hpp"
#include "test_backends.hpp"

namespace hppm::server {
namespace {

using common::StatusCode;
namespace fs = std::filesystem;

/// A folder with a map_server map (its image), a MovingAI map with a scenario, sidecars and
/// a stray file.
struct MapFolder {
  fs::path dir;
  MapFolder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("hppm-grid-maps-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    // 40 x 20 room at 0.05 m: walls all round, a pillar in the middle.
    std::string pgm = "P5\n40 20\n255\n";
    for (int r = 0; r < 20; ++r) {
      for (int c = 0; c < 40; ++c) {
        const bool wall =
            r == 0 || r == 19 || c == 0 || c == 39 || (c >= 18 && c < 22 && r >= 8 && r < 12);
        pgm.push_back(static_cast<char>(wall ? 0 : 254));
      }
    }
    write("room.pgm", pgm);
    write("room.yaml",
          "image: room.pgm\nresolution: 0.05\norigin: [1.0, 2.0, 0]\nnegate: 0\n"
          "occupied_thresh: 0.65\nfree_thresh: 0.25\n");
    write("maze.map", "type octile\r\nheight 3\r\nwidth 4\r\nmap\r\n....\r\n.@@.\r\n....\r\n");
    write("maze.map.hppm.json",
          R"({"name": "maze-small", "robot_radius": 0.25, "tolerance": 0.2})");
    write("maze.map.scen", "version 1\n");
    write("notes.txt", "hello");
  }
  ~MapFolder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir / name, std::ios::binary) << bytes;
  }
};

const PreloadOutcome& outcome(const std::vector<PreloadOutcome>& all, const std::string& name) {
  for (const auto& o : all) {
    if (fs::path(o.file).filename() == name) return o;
  }
  static PreloadOutcome none;
  ADD_FAILURE() << "no outcome for " << name;
  return none;
}

TEST(GridPreload, LoadsGridFilesWithDefaultsOrSidecarAndSaysWhyOthersAreSkipped) {
  MapFolder f;
  MapRegistry reg(2, 10, 200000);
  GridMapDefaults defaults;
  defaults.robot_radius = 0.1;
  const auto all = preloadMaps(reg, f.dir.string(), defaults);
  ASSERT_EQ(all.size(), 6u);
  const PreloadOutcome& room = outcome(all, "room.yaml");
  ASSERT_TRUE(room.loaded()) << room.status.toString();
  EXPECT_EQ(room.map.id, "room");  // the file name without its extension
  ASSERT_TRUE(room.map.grid);
  EXPECT_EQ(room.map.grid->robotRadius(), 0.1);
  EXPECT_EQ(room.map.grid->grid().origin.x, 1.0);
  EXPECT_GT(room.map.grid->coverStats().circles, 0u);
  const PreloadOutcome& maze = outcome(all, "maze.map");
  ASSERT_TRUE(maze.loaded()) << maze.status.toString();
  EXPECT_EQ(maze.map.id, "maze-small");  // from the sidecar
  EXPECT_EQ(maze.map.grid->robotRadius(), 0.25);
  EXPECT_DOUBLE_EQ(maze.map.grid->coverStats().tolerance, 0.2);
  EXPECT_EQ(outcome(all, "room.pgm").ignored, "image of room.yaml");
  EXPECT_NE(outcome(all, "maze.map.hppm.json").ignored.find("sidecar of maze.map"),
            std::string::npos);
  EXPECT_NE(outcome(all, "maze.map.scen").ignored.find("scenario"), std::string::npos);
  EXPECT_NE(outcome(all, "notes.txt").ignored.find("not a map file"), std::string::npos);
  // The registry holds both with their grids.
  auto found = reg.find("room");
  ASSERT_TRUE(found);
  EXPECT_TRUE(found.value().grid);
  EXPECT_EQ(found.value().map.get(), &found.value().grid->prepared());
}

TEST(GridPreload, BadFilesAreReportedNotFatal) {
  MapFolder f;
  f.write("maze.map.hppm.json", R"({"robot_raduis": 0.25})");
  f.write("broken.yaml", "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  f.write("rotated.yaml", "image: room.pgm\nresolution: 0.05\norigin: [0, 0, 0.1]\n");
  MapRegistry reg(2, 10, 200000);
  const auto all = preloadMaps(reg, f.dir.string());
  const PreloadOutcome& maze = outcome(all, "maze.map");
  EXPECT_FALSE(maze.loaded());
  EXPECT_NE(maze.status.message().find("robot_raduis: unknown key"), std::string::npos)
      << maze.status.toString();
  EXPECT_EQ(outcome(all, "broken.yaml").status.code(), StatusCode::InvalidRequest);
  EXPECT_NE(outcome(all, "rotated.yaml").status.message().find("origin[2]"), std::string::npos);
  EXPECT_TRUE(outcome(all, "room.yaml").loaded());
  EXPECT_EQ(reg.size(), 1u);
  // The circle limit applies to the converted circles.
  MapRegistry small(2, 10, 3);
  const auto limited = preloadMaps(small, f.dir.string());
  EXPECT_EQ(outcome(limited, "room.yaml").status.code(), StatusCode::RequestTooLarge);
}

struct GridServerFixture {
  MapFolder folder;
  MapRegistry maps{2, 10, 200000};
  ServerConfig config;
  CorePlannerBackend core;
  std::shared_ptr<const common::GridMap> room;
  GridServerFixture() {
    GridMapDefaults d;
    d.robot_radius = 0.1;
    d.tolerance = 0.025;
    preloadMaps(maps, folder.dir.string(), d);
    room = maps.find("room").value().grid;
  }
  ReceivedRequest request(common::Vec2 a, common::Vec2 b) const {
    ReceivedRequest r;
    r.id.client.fill(1);
    r.id.seq = 9;
    r.map_id = "room";
    r.request.start = a;
    r.request.goal = b;
    return r;
  }
};

TEST(GridServer, AdmissionJudgesStartAndGoalOnTheGridAndTheBackendPlansOnIt) {
  GridServerFixture f;
  ASSERT_TRUE(f.room);
  // A start in the cover's tolerance band (free on the grid, inside a grown circle): the
  // circle check would refuse it, the grid accepts it.
  std::optional<common::Vec2> band;
  for (double y = 2.1; y < 2.9 && !band; y += 0.002) {
    const common::Vec2 p{1.05 + 0.1 + 0.002, y};
    if (f.room->checker().pointFree(p, 0.1) && !f.room->prepared().isFree(p)) band = p;
  }
  ASSERT_TRUE(band);
  const common::Vec2 goal{2.8, 2.2};
  auto job = admit(f.request(*band, goal), f.config, f.maps, f.core);
  ASSERT_TRUE(job) << job.status().toString();
  EXPECT_TRUE(job.value().grid);
  EXPECT_EQ(common::validateRequest(*job.value().map, job.value().request).code(),
            StatusCode::StartNotFree);
  common::InlineExecutor exec;
  const common::PlanResult r = runJob(f.core, job.value(), {}, exec, 1000, nullptr);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_TRUE(f.room->checker().checkPath(r.path, 0.1));
  // On the pillar, and too near the wall: refused at admission.
  EXPECT_EQ(admit(f.request({2.0, 2.5}, goal), f.config, f.maps, f.core).status().code(),
            StatusCode::StartNotFree);
  EXPECT_EQ(admit(f.request(goal, {1.08, 2.5}), f.config, f.maps, f.core).status().code(),
            StatusCode::GoalNotFree);
}

TEST(GridServer, RunJobRefusesAnOkPathThatFailsTheGridCheck) {
  GridServerFixture f;
  ASSERT_TRUE(f.room);
  auto job = admit(f.request({1.3, 2.5}, {2.8, 2.5}), f.config, f.maps, f.core);
  ASSERT_TRUE(job) << job.status().toString();
  // A (buggy) backend answering the straight line through the pillar.
  testing::ScriptedBackend straight([](const PlanJob& j, const common::StopCondition&) {
    common::PlanResult r;
    r.status = StatusCode::Ok;
    r.path = {j.request.start, j.request.goal};
    r.length = common::polylineLength(r.path);
    return r;
  });
  common::InlineExecutor exec;
  const common::PlanResult r = runJob(straight, job.value(), {}, exec, 1000, nullptr);
  EXPECT_EQ(r.status, StatusCode::Internal);
  EXPECT_NE(r.message.find("occupancy grid"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
  // The real backend goes round the pillar.
  const common::PlanResult ok = runJob(f.core, job.value(), {}, exec, 1000, nullptr);
  ASSERT_EQ(ok.status, StatusCode::Ok) << ok.message;
  EXPECT_GT(ok.path.size(), 2u);
}

}  // namespace
}  // namespace hppm::server
