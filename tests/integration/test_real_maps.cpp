// Every shared real map (tests/data/maps/real/, copies of ../shared/maps/real/ with their
// licences): it imports with the counts SOURCES.md states, converts with an exact proof of
// coverage and tightness, and plans sampled queries (and MovingAI scenario queries) whose ok
// paths are all re-checked exactly on the grid; no_path answers must agree with the grid
// reference planner, and at least 99 % of the queries the reference solves are solved.
// Queries per map: HPPM_REAL_MAP_QUERIES (default 12).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../unit/common/grid_proof.hpp"
#include "grid_reference.hpp"
#include "hppm/common/grid_cover.hpp"
#include "hppm/common/grid_import.hpp"
#include "hppm/common/grid_map.hpp"
#include "hppm/common/task_executor.hpp"

namespace hppm::common {
namespace {

const std::string kDir = std::string(HPPM_TEST_DATA_DIR) + "/maps/real/";

struct RealMap {
  const char* file;
  double robot_radius;   ///< 0.2 m for the 0.05 m/px ROS maps; 0.25 cells for MovingAI
  const char* scenario;  ///< MovingAI scenario file, or nullptr
};

constexpr RealMap kMaps[] = {
    {"robotis-turtlebot3_world/map.yaml", 0.2, nullptr},
    {"cob-ipa-apartment/map.yaml", 0.2, nullptr},
    {"nav2-depot/depot.yaml", 0.2, nullptr},
    {"benchmr-freiburg/freiburg.yaml", 0.2, nullptr},
    {"benchmr-freiburg/freiburg-png.yaml", 0.2, nullptr},
    {"movingai-arena/arena.map", 0.25, "movingai-arena/arena.map.scen"},
    {"movingai-den312d/den312d.map", 0.25, "movingai-den312d/den312d.map.scen"},
    {"movingai-Berlin_1_256/Berlin_1_256.map", 0.25, "movingai-Berlin_1_256/Berlin_1_256.map.scen"},
};

int queriesPerMap() {
  const char* env = std::getenv("HPPM_REAL_MAP_QUERIES");
  const int n = env ? std::atoi(env) : 0;
  return n > 0 ? n : 12;
}

TEST(RealMaps, CountsAsSourcesStates) {
  auto counts = [](const char* f) {
    auto g = loadGridFile(kDir + f);
    EXPECT_TRUE(g) << g.status().toString();
    return g ? countCells(g.value()) : GridCounts{};
  };
  // turtlebot3_world: 139,517 blocked when unknown cells are obstacles (issue 8).
  EXPECT_EQ(counts("robotis-turtlebot3_world/map.yaml").blocked(UnknownPolicy::Obstacle), 139517u);
  // depot: grey 205 is free under its own free_thresh 0.25: no unknown cells, 3.2 % occupied.
  const GridCounts depot = counts("nav2-depot/depot.yaml");
  EXPECT_EQ(depot.unknown, 0u);
  EXPECT_NEAR(static_cast<double>(depot.occupied) / (604 * 307), 0.032, 0.001);
  // freiburg: 6.2 % occupied, 41.8 % free, 51.9 % unknown.
  const GridCounts fr = counts("benchmr-freiburg/freiburg.yaml");
  EXPECT_NEAR(static_cast<double>(fr.occupied) / (911 * 368), 0.062, 0.001);
  EXPECT_NEAR(static_cast<double>(fr.free) / (911 * 368), 0.418, 0.001);
  // The 16-bit PNG and its 8-bit grey PGM agree but for rounding at the thresholds.
  auto png = loadGridFile(kDir + "benchmr-freiburg/freiburg-png.yaml");
  auto pgm = loadGridFile(kDir + "benchmr-freiburg/freiburg.yaml");
  ASSERT_TRUE(png && pgm);
  std::size_t differ = 0;
  for (std::size_t k = 0; k < png.value().cells.size(); ++k) {
    differ += png.value().cells[k] != pgm.value().cells[k];
  }
  EXPECT_LT(differ, png.value().cells.size() / 1000);
  // MovingAI passable counts (CRLF in Berlin).
  EXPECT_EQ(counts("movingai-arena/arena.map").free, 2054u);
  EXPECT_EQ(counts("movingai-den312d/den312d.map").free, 2445u);
  EXPECT_EQ(counts("movingai-Berlin_1_256/Berlin_1_256.map").free, 47540u);
  const GridCounts cob = counts("cob-ipa-apartment/map.yaml");
  EXPECT_NEAR(static_cast<double>(cob.unknown) / (544 * 768), 0.69, 0.01);
}

/// Scenario queries: every `step`-th line, cell centres in world coordinates.
std::vector<Query> scenarioQueries(const std::string& file, const OccupancyGrid& g, int n) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // version 1
  std::vector<Query> all;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    int bucket, w, h;
    std::string map;
    double sx, sy, gx, gy, opt;
    if (!(s >> bucket >> map >> w >> h >> sx >> sy >> gx >> gy >> opt)) continue;
    auto centre = [&](double x, double y) { return Vec2{x + 0.5, g.height - y - 0.5}; };
    all.push_back({centre(sx, sy), centre(gx, gy)});
  }
  std::vector<Query> out;
  const std::size_t step = std::max<std::size_t>(1, all.size() / static_cast<std::size_t>(n));
  for (std::size_t k = step - 1; k < all.size(); k += step) out.push_back(all[k]);
  return out;
}

class RealMapTest : public ::testing::TestWithParam<RealMap> {};

TEST_P(RealMapTest, ConvertsProvablyAndEveryPathPassesTheGridCheck) {
  const RealMap& rm = GetParam();
  auto loaded = loadGridFile(kDir + rm.file);
  ASSERT_TRUE(loaded) << loaded.status().toString();
  const OccupancyGrid& grid = loaded.value();

  GridMapOptions opts;
  opts.robot_radius = rm.robot_radius;
  opts.name = "real";
  auto built = GridMap::build(grid, opts);
  ASSERT_TRUE(built) << built.status().toString();
  const GridMap& map = *built.value();
  const GridCoverStats& st = map.coverStats();

  // The cover: exact proofs, and compact enough for hppmd's limits (200000 circles).
  const test::CoverProof proof =
      test::proveCovered(grid, map.prepared().map(), UnknownPolicy::Obstacle);
  EXPECT_TRUE(proof.covered) << proof.first_failure;
  EXPECT_EQ(proof.cells_checked, st.blocked_cells);
  const double intrusion = test::maxIntrusion(grid, map.prepared().map(), UnknownPolicy::Obstacle);
  EXPECT_LE(intrusion, st.tolerance * (1 + 1e-9));
  EXPECT_LE(st.circles, 200000u);
  EXPECT_LT(static_cast<double>(st.circles), 0.7 * static_cast<double>(st.blocked_cells));

  // Queries: sampled in free space at the robot radius, plus scenario queries.
  const bench::GridReference reference(grid, UnknownPolicy::Obstacle, rm.robot_radius);
  const int n = queriesPerMap();
  std::vector<Query> queries;
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto sample = [&]() {
    for (;;) {
      const auto i = static_cast<std::uint32_t>(rng() % grid.width);
      const auto j = static_cast<std::uint32_t>(rng() % grid.height);
      if (grid.blocked(i, j, UnknownPolicy::Obstacle)) continue;
      const Vec2 p{grid.origin.x + (i + u01(rng)) * grid.resolution,
                   grid.origin.y + (j + u01(rng)) * grid.resolution};
      if (map.checker().pointFree(p, rm.robot_radius)) return p;
    }
  };
  for (int k = 0; k < n; ++k) queries.push_back({sample(), sample()});
  if (rm.scenario) {
    for (const Query& q : scenarioQueries(kDir + rm.scenario, grid, n)) queries.push_back(q);
  }

  InlineExecutor exec;
  int solvable = 0, solved = 0;
  for (std::size_t k = 0; k < queries.size(); ++k) {
    const Query& q = queries[k];
    PlannerOptions po;
    po.deadline_ms = 60000;  // generous: sanitizer builds are slow; the bench measures speed
    const PlanResult r = planOnGrid(map, {q.start, q.goal, po}, StopCondition{}, exec);
    const auto ref = reference.plan(q.start, q.goal);
    const std::string what = std::string(rm.file) + " query " + std::to_string(k);
    if (r.status == StatusCode::Ok) {
      ASSERT_GE(r.path.size(), 2u) << what;
      EXPECT_EQ(r.path.front(), q.start) << what;
      EXPECT_EQ(r.path.back(), q.goal) << what;
      // Independent re-check with a fresh checker.
      const GridChecker judge(grid, UnknownPolicy::Obstacle);
      EXPECT_TRUE(judge.checkPath(r.path, rm.robot_radius))
          << what << ": " << judge.checkPath(r.path, rm.robot_radius).toString();
    }
    if (r.status == StatusCode::NoPath) {
      EXPECT_FALSE(ref.has_value()) << what << ": no_path, but the reference found a path";
    }
    EXPECT_NE(r.status, StatusCode::Internal) << what << ": " << r.message;
    if (ref) {
      ++solvable;
      solved += r.status == StatusCode::Ok;
    }
  }
  ASSERT_GT(solvable, 0);
  EXPECT_GE(solved, 0.99 * solvable)
      << rm.file << ": " << solved << " of " << solvable << " grid-solvable queries solved";
}

INSTANTIATE_TEST_SUITE_P(Shared, RealMapTest, ::testing::ValuesIn(kMaps),
                         [](const ::testing::TestParamInfo<RealMap>& param) {
                           std::string s = param.param.file;
                           std::string out;
                           for (char c : s)
                             out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return out;
                         });

}  // namespace
}  // namespace hppm::common
