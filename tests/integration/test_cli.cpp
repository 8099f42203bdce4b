// Runs the built `hppm` executable (path from CMake: HPPM_CLI_PATH) and checks its
// contract: exit codes, map-v1 JSON lines in query order, SVG output, error messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "hppm/common/map_io.hpp"

namespace {

using namespace hppm::common;
using Json = nlohmann::json;

const std::string kMaps = std::string(HPPM_TEST_DATA_DIR) + "/maps/";

using hppm::test::CliRun;
using hppm::test::readAll;

CliRun hppm(const std::vector<std::string>& args) {
  return hppm::test::runHppm(args);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Independent validity check of an ok path (map-v1.md): vertices free, every segment
// clear of every grown circle, everything inside the shrunk bounds.
double segmentPointDistance(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::fmin(1.0, std::fmax(0.0, t));
  return distance(a + t * ab, p);
}

void expectValidPath(const Map& map, const Polyline& path, Vec2 start, Vec2 goal) {
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
  const ConfigSpace cs = toConfigSpace(map);
  for (std::size_t i = 0; i < path.size(); ++i) {
    ASSERT_TRUE(isFree(cs, path[i])) << "vertex " << i;
    if (i == 0) continue;
    for (std::size_t c = 0; c < cs.circles.size(); ++c) {
      const Circle& k = cs.circles[c];
      ASSERT_GT(segmentPointDistance(path[i - 1], path[i], {k.x, k.y}), k.r)
          << "segment " << i << " hits circle " << c;
    }
  }
}

TEST(Cli, Help) {
  CliRun r = hppm({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Exit codes:"), std::string::npos);
  EXPECT_NE(r.out.find("plan"), std::string::npos);
  r = hppm({"plan", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--queries FILE"), std::string::npos);
  EXPECT_NE(r.out.find("--strategy"), std::string::npos);
  r = hppm({"help", "plan"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--queries FILE"), std::string::npos);
  r = hppm({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("hppm ", 0), 0u);
}

TEST(Cli, UsageErrorsExit2) {
  const std::string map = kMaps + "paper-200-s1.map.json";
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"frobnicate"},
      {"--bogus", "plan"},
      {"--domain", "x", "plan"},
      {"--domain"},
      {"plan", "--local"},
      {"plan", "--local", "--map", map},
      {"plan", "--local", "--map", map, "--start", "0,0"},
      {"plan", "--local", "--map", map, "--start", "0,x", "--goal", "1,1"},
      {"plan", "--local", "--map", map, "--start", "0", "--goal", "1,1"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1,1"},
      {"plan", "--local", "--map", map, "--start", "nan,0", "--goal", "1,1"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1", "--strategy", "fast"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1", "--threads", "0"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1", "--deadline-ms", "-1"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1", "--max-steps", "-5"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1", "--obstacle-repulsion",
       "-1"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1", "--frob"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal", "1,1", "--queries",
       kMaps + "paper-200-s1.queries.json"},
      {"plan", "--local", "--map", map, "--start", "0,0", "--goal"},
  };
  for (const auto& args : cases) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    const CliRun r = hppm(args);
    EXPECT_EQ(r.code, 2) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << joined;
    EXPECT_TRUE(r.out.empty()) << joined;
  }
}

TEST(Cli, BadMapFileExits3NamingTheField) {
  Json doc = Json::parse(readAll(kMaps + "paper-200-s1.map.json"));
  doc["circles"][17]["r"] = 0;
  std::string path = writeTemp("bad_r.map.json", doc.dump());
  CliRun r = hppm({"plan", "--local", "--map", path, "--start", "0,0", "--goal", "1,1", "--json"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("circles[17].r: must be > 0 (got 0)"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  doc = Json::parse(readAll(kMaps + "paper-200-s1.map.json"));
  doc["format"] = "hppm-map/0";
  path = writeTemp("bad_format.map.json", doc.dump());
  r = hppm({"plan", "--local", "--map", path, "--start", "0,0", "--goal", "1,1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("format: expected \"hppm-map/1\" (got \"hppm-map/0\")"), std::string::npos)
      << r.err;

  path = writeTemp("overflow.map.json",
                   R"({"format":"hppm-map/1","name":"o","bounds":{"min":[0,0],"max":[1,1]},)"
                   R"("circles":[{"x":0.5,"y":0.5,"r":0.1},{"x":0.2,"y":1e999,"r":0.1}]})");
  r = hppm({"plan", "--local", "--map", path, "--start", "0,0", "--goal", "1,1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("circles[1].y: must be finite (got inf)"), std::string::npos) << r.err;

  path = writeTemp("minmax.map.json",
                   R"({"format":"hppm-map/1","name":"o","bounds":{"min":[0,2],"max":[1,1]},)"
                   R"("circles":[]})");
  r = hppm({"plan", "--local", "--map", path, "--start", "0,0", "--goal", "1,1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("bounds.min[1]: must be < bounds.max[1] (got 2 >= 1)"), std::string::npos)
      << r.err;

  r = hppm({"plan", "--local", "--map", kMaps + "does-not-exist.map.json", "--start", "0,0",
            "--goal", "1,1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("cannot open file"), std::string::npos) << r.err;
}

TEST(Cli, BadQueriesFileExits3) {
  const std::string path = writeTemp(
      "bad.queries.json",
      R"({"format":"hppm-queries/1","queries":[{"start":[0,0],"goal":[1,1]},{"start":[0,"a"],"goal":[1,1]}]})");
  const CliRun r = hppm(
      {"plan", "--local", "--map", kMaps + "paper-200-s1.map.json", "--queries", path, "--json"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("queries[1].start[1]: expected a number (got string)"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(Cli, HostileFilesAreRefusedWithinTheirLimits) {
  // 5 MB of '[' (it took 708 MB and 5.7 s when the whole DOM was built first).
  std::string path = writeTemp("deep.map.json", std::string(5u << 20, '['));
  CliRun r = hppm({"plan", "--local", "--map", path, "--start", "0,0", "--goal", "1,1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("nested deeper than 16 levels"), std::string::npos) << r.err;
  std::remove(path.c_str());

  Json doc = Json::parse(readAll(kMaps + "paper-200-s1.map.json"));
  std::string text = doc.dump();
  text.replace(text.find("\"robot_radius\""), 14, "\"robot_radius\":0.5,\"robot_radius\"");
  path = writeTemp("dup.map.json", text);
  r = hppm({"plan", "--local", "--map", path, "--start", "0,0", "--goal", "1,1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("robot_radius: duplicate key"), std::string::npos) << r.err;

  // An unsafe map id is refused before any server is contacted.
  doc["name"] = "../../etc/x";
  path = writeTemp("unsafe.map.json", doc.dump());
  r = hppm({"--domain", "80", "maps", "upload", path, "--timeout", "1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("name: '..' path segment not allowed"), std::string::npos) << r.err;
  doc["name"] = "evil\n\x1b[2J";
  path = writeTemp("escape.map.json", doc.dump());
  r = hppm({"--domain", "80", "maps", "upload", path, "--timeout", "1"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("byte 4 ('\\n') is not allowed"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
}

// One parseable line per query, in query order, whatever the outcome; exit 0 iff all ok.
void checkBatch(const std::string& name, const std::string& strategy) {
  const Result<Map> map = loadMapFile(kMaps + name + ".map.json");
  ASSERT_TRUE(map);
  const Result<QuerySet> queries = loadQueriesFile(kMaps + name + ".queries.json");
  ASSERT_TRUE(queries);
  const CliRun r = hppm({"plan", "--local", "--map", kMaps + name + ".map.json", "--queries",
                         kMaps + name + ".queries.json", "--json", "--strategy", strategy});
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), queries.value().queries.size()) << r.err;
  bool all_ok = true;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Json j = Json::parse(out[i]);
    ASSERT_EQ(j.size(), 6u) << out[i];
    const Result<PlanResult> pr = parsePathResult(out[i]);
    ASSERT_TRUE(pr) << pr.status().toString();
    const Query& q = queries.value().queries[i];
    if (pr.value().status == StatusCode::Ok) {
      expectValidPath(map.value(), pr.value().path, q.start, q.goal);
      EXPECT_NEAR(pr.value().length, polylineLength(pr.value().path), 1e-9);
    } else {
      all_ok = false;
      EXPECT_TRUE(pr.value().path.empty()) << i;
      EXPECT_FALSE(pr.value().message.empty()) << i;
    }
  }
  EXPECT_EQ(r.code, all_ok ? 0 : 1) << r.err;
}

TEST(Cli, JsonBatchPaper200Direct) {
  checkBatch("paper-200-s1", "direct");
}
TEST(Cli, JsonBatchPaper200Default) {
  checkBatch("paper-200-s1", "robust");
}
TEST(Cli, JsonBatchPaper2000Direct) {
  checkBatch("paper-2000-s1", "direct");
}
TEST(Cli, JsonBatchEnclosedRobust) {
  checkBatch("enclosed-s1", "robust");
}

TEST(Cli, ResultsDoNotDependOnThreads) {
  const std::string map = kMaps + "paper-200-s1.map.json";
  const std::string queries = kMaps + "paper-200-s1.queries.json";
  const CliRun one =
      hppm({"plan", "--local", "--map", map, "--queries", queries, "--json", "--threads", "1"});
  const CliRun two =
      hppm({"plan", "--local", "--map", map, "--queries", queries, "--json", "--threads", "3"});
  const auto a = lines(one.out), b = lines(two.out);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    Json ja = Json::parse(a[i]), jb = Json::parse(b[i]);
    ja.erase("time_ms");
    jb.erase("time_ms");
    EXPECT_EQ(ja, jb) << "query " << i;  // bit-identical paths (JSON doubles round-trip)
  }
  EXPECT_EQ(one.code, two.code);
}

TEST(Cli, StartOrGoalNotFreeIsAnInvalidRequestLine) {
  const std::string map = kMaps + "paper-200-s1.map.json";
  const Result<Map> m = loadMapFile(map);
  ASSERT_TRUE(m);
  const Circle c = m.value().circles[0];
  const std::string inside = std::to_string(c.x) + "," + std::to_string(c.y);
  struct Case {
    std::string start, goal, code;
  };
  for (const Case& k :
       {Case{inside, "1,1", "start_not_free"}, Case{"0,0", inside, "goal_not_free"},
        Case{"-0.5,0.5", "1,1", "start_not_free"}, Case{"0,0", "1,1.25", "goal_not_free"}}) {
    const CliRun r =
        hppm({"plan", "--local", "--map", map, "--start", k.start, "--goal", k.goal, "--json"});
    EXPECT_EQ(r.code, 1) << k.start << " " << k.goal << " " << r.err;
    const auto out = lines(r.out);
    ASSERT_EQ(out.size(), 1u);
    const Json j = Json::parse(out[0]);
    EXPECT_EQ(j["status"], "invalid_request");
    EXPECT_EQ(j["message"].get<std::string>().rfind(k.code + ":", 0), 0u) << out[0];
    EXPECT_TRUE(j["path"].empty());
  }
}

TEST(Cli, HumanReadableOutput) {
  const CliRun r = hppm({"plan", "--local", "--map", kMaps + "paper-200-s1.map.json", "--queries",
                         kMaps + "paper-200-s1.queries.json", "--strategy", "direct"});
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
  EXPECT_NE(r.out.find("map paper-200-s1: 200 circles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("query 0: "), std::string::npos);
  EXPECT_NE(r.out.find("summary: "), std::string::npos);
  EXPECT_EQ(r.out.find("{\"status\""), std::string::npos);
}

TEST(Cli, SvgWritten) {
  const std::string svg = ::testing::TempDir() + std::to_string(::getpid()) + "_cli_batch.svg";
  std::remove(svg.c_str());
  const CliRun r = hppm({"plan", "--local", "--map", kMaps + "paper-200-s1.map.json", "--queries",
                         kMaps + "paper-200-s1.queries.json", "--json", "--svg", svg});
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
  const std::string text = readAll(svg);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  std::size_t obstacles = 0;
  for (auto p = text.find("class=\"obstacle\""); p != std::string::npos;
       p = text.find("class=\"obstacle\"", p + 1)) {
    ++obstacles;
  }
  EXPECT_EQ(obstacles, 200u);
  std::size_t ok = 0, starts = 0;
  for (const auto& line : lines(r.out)) ok += Json::parse(line)["status"] == "ok" ? 1 : 0;
  for (auto p = text.find("class=\"start\""); p != std::string::npos;
       p = text.find("class=\"start\"", p + 1)) {
    ++starts;
  }
  EXPECT_EQ(starts, lines(r.out).size());
  std::size_t paths = 0;
  for (auto p = text.find("<polyline class=\"path\""); p != std::string::npos;
       p = text.find("<polyline class=\"path\"", p + 1)) {
    ++paths;
  }
  EXPECT_EQ(paths, ok);
}

TEST(Cli, UnwritableSvgExits4) {
  const CliRun r = hppm({"plan", "--local", "--map", kMaps + "paper-200-s1.map.json", "--start",
                         "0,0", "--goal", "1,1", "--json", "--svg", "/nonexistent-dir/x.svg"});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("/nonexistent-dir/x.svg"), std::string::npos);
  EXPECT_EQ(lines(r.out).size(), 1u);  // the result is still printed
}

}  // namespace
