// The built `hppm` CLI on occupancy-grid maps: `maps import`, `plan --local --map FILE.yaml|
// FILE.map`, the grid SVG layer, and the usage and input errors (exit codes 2 and 3).
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "hppm/common/grid_check.hpp"
#include "hppm/common/grid_import.hpp"
#include "hppm/common/map_io.hpp"

namespace {

using namespace hppm::common;
using Json = nlohmann::json;

const std::string kReal = std::string(HPPM_TEST_DATA_DIR) + "/maps/real/";

using hppm::test::CliRun;
using hppm::test::readAll;

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "hppm_grid_" + std::to_string(::getpid()) + "_" + name;
}

CliRun hppm(const std::vector<std::string>& args) {
  return hppm::test::runHppm(args);
}

/// Runs `hppm ARGS...` on a pseudo-terminal (stdout and stderr both on it) with
/// HPPM_PROGRESS_AFTER_MS set; CliRun::out holds everything the terminal received.
CliRun hppmOnTerminal(const std::vector<std::string>& args, const char* progress_after_ms) {
  CliRun run;
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return run;
  if (pid == 0) {
    ::setenv("HPPM_PROGRESS_AFTER_MS", progress_after_ms, 1);
    std::vector<char*> argv{const_cast<char*>(HPPM_CLI_PATH)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(HPPM_CLI_PATH, argv.data());
    ::_exit(127);
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) {
      run.out.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has exited and closed the terminal
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

TEST(CliGrid, ConversionProgressOnATerminalOnly) {
  // On a terminal the conversion shows "converting FILE: NN%" on stderr, rewritten in place
  // (after HPPM_PROGRESS_AFTER_MS, default 500 ms; 0 here so the test does not depend on the
  // machine's speed) and clears the line when done; into a file it writes no progress.
  const std::string yaml = kReal + "cob-ipa-apartment/map.yaml";
  const std::string out = temp("cob-progress.map.json");
  const CliRun tty =
      hppmOnTerminal({"maps", "import", yaml, "--robot-radius", "0.2", "-o", out}, "0");
  EXPECT_EQ(tty.code, 0) << tty.out;
  EXPECT_NE(tty.out.find("\rconverting " + yaml + ":   0%"), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find("\rconverting " + yaml + ": 100%"), std::string::npos) << tty.out;
  EXPECT_NE(tty.out.find("circles"), std::string::npos) << tty.out;  // the report follows
  const CliRun file = hppm({"maps", "import", yaml, "--robot-radius", "0.2", "-o", out});
  EXPECT_EQ(file.code, 0) << file.err;
  EXPECT_EQ(file.err.find("converting"), std::string::npos) << file.err;
  std::remove(out.c_str());
}

TEST(CliGrid, ImportWritesTheMapAndReportsTheConversion) {
  const std::string out = temp("depot.map.json"), svg = temp("depot.svg");
  const CliRun r = hppm({"maps", "import", kReal + "nav2-depot/depot.yaml", "-o", out, "--svg", svg,
                         "--robot-radius", "0.2"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* part : {"cells 185428", "blocked cells 5947", "circles ", "largest intrusion",
                           "tolerance 0.025", "time "}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " missing in:\n" << r.out;
  }
  auto map = loadMapFile(out);
  ASSERT_TRUE(map) << map.status().toString();
  EXPECT_EQ(map.value().name, "depot");
  EXPECT_EQ(map.value().robot_radius, 0.2);
  EXPECT_EQ(map.value().bounds.max.x, 604 * 0.05);
  EXPECT_GT(map.value().circles.size(), 1000u);
  EXPECT_NE(readAll(svg).find("data:image/png;base64,"), std::string::npos);
  // --unknown free, --name, --tolerance.
  const CliRun f = hppm({"maps", "import", kReal + "robotis-turtlebot3_world/map.yaml", "-o", out,
                         "--unknown", "free", "--name", "tb3", "--tolerance", "0.01"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("as free"), std::string::npos) << f.out;
  EXPECT_EQ(loadMapFile(out).value().name, "tb3");
  std::remove(out.c_str());
  std::remove(svg.c_str());
}

TEST(CliGrid, PlansOnAMapServerMapInWorldCoordinates) {
  const std::string yaml = kReal + "cob-ipa-apartment/map.yaml";
  const std::string svg = temp("cob.svg");
  const CliRun r = hppm({"plan", "--local", "--map", yaml, "--robot-radius", "0.2", "--start",
                         "-7.9,10.5", "--goal", "-9.9,12.5", "--json", "--svg", svg});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Json j = Json::parse(r.out.substr(0, r.out.find('\n')));
  ASSERT_EQ(j["status"], "ok") << r.out;
  Polyline path;
  for (const auto& p : j["path"]) path.push_back({p[0].get<double>(), p[1].get<double>()});
  EXPECT_EQ(path.front(), (Vec2{-7.9, 10.5}));
  EXPECT_EQ(path.back(), (Vec2{-9.9, 12.5}));
  EXPECT_GT(path.size(), 2u);
  auto grid = loadGridFile(yaml);
  ASSERT_TRUE(grid);
  const GridChecker checker(grid.value(), UnknownPolicy::Obstacle);
  EXPECT_TRUE(checker.checkPath(path, 0.2)) << checker.checkPath(path, 0.2).toString();
  EXPECT_NE(readAll(svg).find("<image class=\"grid\""), std::string::npos);
  std::remove(svg.c_str());
}

TEST(CliGrid, PlansOnAMovingAiMapInCells) {
  const std::string queries = temp("arena.queries.json");
  std::ofstream(queries) << R"({"format": "hppm-queries/1", "map": "arena", "queries": [
      {"start": [1.5, 37.5], "goal": [47.5, 10.5]}, {"start": [24.5, 24.5], "goal": [2.5, 2.5]}]})";
  const CliRun r = hppm({"plan", "--local", "--map", kReal + "movingai-arena/arena.map",
                         "--robot-radius", "0.25", "--queries", queries});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("query 1: ok"), std::string::npos) << r.out;
  std::remove(queries.c_str());
}

TEST(CliGrid, UsageErrorsExit2) {
  const std::string yaml = kReal + "nav2-depot/depot.yaml";
  auto expect = [](const CliRun& r, const char* part) {
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  };
  expect(hppm({"plan", "--local", "--map", yaml, "--start", "1,1", "--goal", "2,2"}),
         "--robot-radius R is required");
  expect(hppm({"plan", "--map", yaml, "--robot-radius", "0.2", "--start", "1,1", "--goal", "2,2"}),
         "plans with --local");
  expect(hppm({"plan", "--local", "--map",
               std::string(HPPM_TEST_DATA_DIR) + "/maps/paper-200-s1.map.json", "--robot-radius",
               "0.2", "--start", "0,0", "--goal", "1,1"}),
         "go with an occupancy-grid");
  expect(hppm({"plan", "--local", "--map", yaml, "--robot-radius", "-1", "--start", "1,1", "--goal",
               "2,2"}),
         "--robot-radius: must be >= 0");
  expect(hppm({"plan", "--local", "--map", yaml, "--robot-radius", "0.2", "--unknown", "maybe",
               "--start", "1,1", "--goal", "2,2"}),
         "--unknown: expected obstacle or free");
  expect(hppm({"plan", "--local", "--map", yaml, "--robot-radius", "0.2", "--tolerance", "0.001",
               "--start", "1,1", "--goal", "2,2"}),
         "tolerance: must be at least");
  expect(hppm({"maps", "import", yaml}), "import needs -o");
  expect(hppm({"maps", "import", std::string(HPPM_TEST_DATA_DIR) + "/maps/paper-200-s1.map.json",
               "-o", "x.map.json"}),
         "is not an occupancy grid");
  expect(hppm({"maps", "upload", yaml}), "needs --robot-radius");
  expect(hppm({"maps", "list", "-o", "x"}), "-o and --svg go with import");
}

TEST(CliGrid, BadGridFilesExit3NamingFileAndField) {
  const std::string dir = temp("bad");
  std::ofstream(dir + ".yaml") << "image: " << kReal << "nav2-depot/depot.pgm\nresolution: 0.05\n"
                               << "origin: [0, 0, 0.3]\n";
  const CliRun r = hppm({"plan", "--local", "--map", dir + ".yaml", "--robot-radius", "0.2",
                         "--start", "1,1", "--goal", "2,2"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find(dir + ".yaml: origin[2]: a rotated map is not supported"), std::string::npos)
      << r.err;
  std::ofstream(dir + ".map") << "type octile\nheight 1\nwidth 2\nmap\n.x\n";
  const CliRun m = hppm({"maps", "import", dir + ".map", "-o", dir + ".map.json"});
  EXPECT_EQ(m.code, 3);
  EXPECT_NE(m.err.find("line 5, column 2: unknown terrain 'x'"), std::string::npos) << m.err;
  std::remove((dir + ".yaml").c_str());
  std::remove((dir + ".map").c_str());
}

TEST(CliGrid, StartNotFreeOnTheGridIsAQueryResult) {
  const CliRun r =
      hppm({"plan", "--local", "--map", kReal + "nav2-depot/depot.yaml", "--robot-radius", "0.2",
            "--start", "0.05,0.05", "--goal", "5,5", "--json"});
  EXPECT_EQ(r.code, 1) << r.err;
  const Json j = Json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(j["status"], "invalid_request");
  EXPECT_NE(j["message"].get<std::string>().find("start_not_free"), std::string::npos) << r.out;
}

}  // namespace
