// The grid -> circles cover: conservative (exact subdivision proof that every blocked square
// is covered), tight (every circle's radius exceeds its centre's exact distance to free space
// by at most the tolerance), compact, and passages stay open. Hand-made grids plus a seeded
// property test whose size comes from HPPM_GRID_PROPERTY_CASES (default 30).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "grid_proof.hpp"
#include "hppm/common/grid_check.hpp"
#include "hppm/common/grid_cover.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/worker_pool.hpp"

namespace hppm::common {
namespace {

constexpr CellState F = CellState::Free, O = CellState::Occupied, U = CellState::Unknown;

/// A grid from rows given top first ('#' occupied, '?' unknown, '.' free).
OccupancyGrid gridFromText(const std::vector<std::string>& rows, double res = 1.0,
                           Vec2 origin = {0, 0}) {
  OccupancyGrid g;
  g.height = static_cast<std::uint32_t>(rows.size());
  g.width = static_cast<std::uint32_t>(rows[0].size());
  g.resolution = res;
  g.origin = origin;
  g.cells.resize(static_cast<std::size_t>(g.width) * g.height);
  for (std::uint32_t r = 0; r < g.height; ++r) {
    for (std::uint32_t c = 0; c < g.width; ++c) {
      const char ch = rows[r][c];
      g.cells[g.index(c, g.height - 1 - r)] = ch == '#' ? O : ch == '?' ? U : F;
    }
  }
  return g;
}

GridCover cover(const OccupancyGrid& g, double tol = 0.0,
                UnknownPolicy policy = UnknownPolicy::Obstacle, double robot_radius = 0.0) {
  GridCoverOptions o;
  o.tolerance = tol;
  o.unknown = policy;
  o.robot_radius = robot_radius;
  o.name = "t";
  auto c = coverGrid(g, o);
  EXPECT_TRUE(c) << c.status().toString();
  return c ? c.value() : GridCover{};
}

/// Both guarantees, proved exactly.
void expectSound(const OccupancyGrid& g, const GridCover& c, UnknownPolicy policy,
                 const std::string& what = "") {
  const auto proof = test::proveCovered(g, c.map, policy);
  EXPECT_TRUE(proof.covered) << what << ": " << proof.first_failure;
  const double intrusion = test::maxIntrusion(g, c.map, policy);
  EXPECT_LE(intrusion, c.stats.tolerance * (1 + 1e-9) + 1e-12) << what;
  EXPECT_LE(c.stats.max_intrusion, c.stats.tolerance * (1 + 1e-9)) << what;
  // The converter's own figure is the same bound (computed independently here).
  EXPECT_NEAR(c.stats.max_intrusion, intrusion, 1e-9 * g.resolution + 1e-12) << what;
  Map circles_only = c.map;  // a radius wider than the grid leaves no free space at all
  circles_only.robot_radius = 0.0;
  EXPECT_TRUE(validateMap(circles_only)) << what << ": " << validateMap(circles_only).toString();
  EXPECT_EQ(c.stats.circles, c.map.circles.size());
}

TEST(GridCover, OneCell) {
  const auto g = gridFromText({"...", ".#.", "..."});
  const auto c = cover(g);
  expectSound(g, c, UnknownPolicy::Obstacle);
  EXPECT_EQ(c.map.circles.size(), 1u);
  EXPECT_EQ(c.stats.blocked_cells, 1u);
  // The circumscribed disk of the cell: radius sqrt(2)/2 (+ margin), intrusion (sqrt2-1)/2.
  EXPECT_NEAR(c.map.circles[0].r, std::sqrt(0.5), 1e-5);
  EXPECT_NEAR(c.stats.max_intrusion, std::sqrt(0.5) - 0.5, 1e-5);
  EXPECT_EQ(c.map.bounds.min, (Vec2{0, 0}));
  EXPECT_EQ(c.map.bounds.max, (Vec2{3, 3}));
}

TEST(GridCover, EmptyAndFull) {
  const auto free_grid = gridFromText({"....", "...."});
  EXPECT_TRUE(cover(free_grid).map.circles.empty());
  const auto full = gridFromText({"####", "####"}, 0.05, {-1, 2});
  const auto c = cover(full);
  ASSERT_EQ(c.map.circles.size(), 1u);
  expectSound(full, c, UnknownPolicy::Obstacle);
  EXPECT_EQ(c.stats.max_intrusion, 0.0);
}

TEST(GridCover, Checkerboard) {
  std::vector<std::string> rows;
  for (int r = 0; r < 12; ++r) {
    std::string s;
    for (int col = 0; col < 12; ++col) s += (r + col) % 2 == 0 ? '#' : '.';
    rows.push_back(s);
  }
  const auto g = gridFromText(rows, 0.05, {-0.3, 0.7});
  for (double tol_cells : {0.5, 0.25, 0.1}) {
    const auto c = cover(g, tol_cells * 0.05);
    expectSound(g, c, UnknownPolicy::Obstacle, "tol " + std::to_string(tol_cells));
    // Every free cell's centre stays outside every circle: the board stays passable.
    for (std::uint32_t j = 0; j < g.height; ++j) {
      for (std::uint32_t i = 0; i < g.width; ++i) {
        if (g.blocked(i, j, UnknownPolicy::Obstacle)) continue;
        const Vec2 p{-0.3 + (i + 0.5) * 0.05, 0.7 + (j + 0.5) * 0.05};
        for (const Circle& k : c.map.circles) {
          EXPECT_GE(distance(p, {k.x, k.y}), k.r - 1e-12) << "free cell " << i << "," << j;
        }
      }
    }
  }
}

TEST(GridCover, ToleranceAndOptionErrors) {
  const auto g = gridFromText({"......", ".####.", ".####.", "......"});
  const auto loose = cover(g, 0.0);
  EXPECT_DOUBLE_EQ(loose.stats.tolerance, 0.5);
  const auto tight = cover(g, 0.1);
  expectSound(g, loose, UnknownPolicy::Obstacle, "loose");
  expectSound(g, tight, UnknownPolicy::Obstacle, "tight");
  EXPECT_GE(tight.map.circles.size(), loose.map.circles.size());
  GridCoverOptions o;
  o.tolerance = 0.05;
  EXPECT_EQ(coverGrid(g, o).status().code(), StatusCode::InvalidOption);
  o.tolerance = -1;
  EXPECT_EQ(coverGrid(g, o).status().code(), StatusCode::InvalidOption);
  o.tolerance = 0;
  o.robot_radius = std::nan("");
  EXPECT_EQ(coverGrid(g, o).status().code(), StatusCode::InvalidOption);
  OccupancyGrid bad = g;
  bad.cells.pop_back();
  EXPECT_EQ(coverGrid(bad, {}).status().code(), StatusCode::InvalidMap);
}

TEST(GridCover, UnknownPolicy) {
  const auto g = gridFromText({"??????", "?....?", "?.#..?", "??????"});
  const auto obstacle = cover(g, 0.0, UnknownPolicy::Obstacle);
  const auto freed = cover(g, 0.0, UnknownPolicy::Free);
  expectSound(g, obstacle, UnknownPolicy::Obstacle, "obstacle");
  expectSound(g, freed, UnknownPolicy::Free, "free");
  EXPECT_EQ(obstacle.stats.blocked_cells, 17u);
  EXPECT_EQ(freed.stats.blocked_cells, 1u);
  EXPECT_EQ(freed.map.circles.size(), 1u);
}

TEST(GridCover, CompactOnLargeObstacles) {
  // A 60 x 60 block and a 100 x 4 wall in free space.
  OccupancyGrid g;
  g.width = 120;
  g.height = 100;
  g.cells.assign(120 * 100, F);
  for (std::uint32_t j = 10; j < 70; ++j) {
    for (std::uint32_t i = 10; i < 70; ++i) g.cells[g.index(i, j)] = O;
  }
  for (std::uint32_t j = 85; j < 89; ++j) {
    for (std::uint32_t i = 5; i < 105; ++i) g.cells[g.index(i, j)] = O;
  }
  const auto c = cover(g);
  expectSound(g, c, UnknownPolicy::Obstacle);
  EXPECT_LT(c.map.circles.size(), c.stats.blocked_cells / 20) << c.map.circles.size();
}

TEST(GridCover, DeterministicAndProgress) {
  const auto g = gridFromText({"#..#..##", "#..#...#", "####..#.", "........"});
  GridCoverOptions o;
  std::vector<double> seen;
  o.progress = [&](double f) { seen.push_back(f); };
  const auto a = coverGrid(g, o);
  const auto b = coverGrid(g, {});
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a.value().map.circles.size(), b.value().map.circles.size());
  for (std::size_t k = 0; k < a.value().map.circles.size(); ++k) {
    EXPECT_EQ(a.value().map.circles[k].x, b.value().map.circles[k].x);
    EXPECT_EQ(a.value().map.circles[k].r, b.value().map.circles[k].r);
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), 1.0);
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GE(seen[k], seen[k - 1]);
}

/// A diagonal wall from the bottom-left to the top-right corner (cells touching at corners,
/// closed even for a point robot), optionally with one cell removed.
OccupancyGrid diagonalWall(int n, int gap) {
  OccupancyGrid g;
  g.width = g.height = static_cast<std::uint32_t>(n);
  g.cells.assign(static_cast<std::size_t>(n) * n, F);
  for (int k = 0; k < n; ++k) {
    if (k != gap) g.cells[g.index(k, k)] = O;
  }
  return g;
}

TEST(GridCover, OneCellGapInADiagonalWallStaysOpen) {
  // The gap between cells (g-1, g-1) and (g+1, g+1) is sqrt(2) wide; with intrusion <= 0.5
  // on either side at least 0.41 cells remain, so a robot of radius 0.1 cell passes.
  const int n = 21, gap = 10;
  const auto g = diagonalWall(n, gap);
  const auto c = cover(g);
  expectSound(g, c, UnknownPolicy::Obstacle);
  Map m = c.map;
  m.robot_radius = 0.1;
  auto prepared = PreparedMap::build(m);
  ASSERT_TRUE(prepared) << prepared.status().toString();
  const GridChecker checker(g, UnknownPolicy::Obstacle);
  const Vec2 start{15.5, 3.5}, goal{3.5, 15.5};
  ASSERT_TRUE(checker.pointFree(start, 0.1));
  ASSERT_TRUE(checker.pointFree(goal, 0.1));
  // Straight through the gap's centre is free on the circles, too.
  const Vec2 g0{gap + 0.5 + 1.5, gap + 0.5 - 1.5}, g1{gap + 0.5 - 1.5, gap + 0.5 + 1.5};
  EXPECT_TRUE(checker.segmentFree(g0, g1, 0.1));
  EXPECT_TRUE(validatePath(prepared.value()->space(), {g0, g1}, g0, g1)) << "gap closed";
  InlineExecutor exec;
  PlannerOptions opts;
  opts.deadline_ms = 20000;
  const PlanResult r = plan(*prepared.value(), {start, goal, opts}, StopCondition{}, exec);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_TRUE(checker.checkPath(r.path, 0.1)) << checker.checkPath(r.path, 0.1).toString();

  // Without the gap the wall is closed for the grid and for the circles.
  const auto closed = diagonalWall(n, -1);
  const auto cc = cover(closed);
  expectSound(closed, cc, UnknownPolicy::Obstacle);
  Map mc = cc.map;
  mc.robot_radius = 0.1;
  auto pc = PreparedMap::build(mc);
  ASSERT_TRUE(pc);
  const PlanResult rc = plan(*pc.value(), {start, goal, opts}, StopCondition{}, exec);
  EXPECT_NE(rc.status, StatusCode::Ok);
  EXPECT_FALSE(GridChecker(closed, UnknownPolicy::Obstacle).segmentFree(g0, g1, 0.0));
}

TEST(GridCover, APassageTheRobotFitsThroughIsReopened) {
  // Two rooms joined by a corridor one cell wide and five long; a robot of radius 0.4 cell
  // fits (corridor for its centre: 0.2 cell), but circles reaching half a cell into the
  // corridor from both walls close it. The repair lowers the tolerance there.
  const auto g = gridFromText({"#################", "#.....#####.....#", "#.....#####.....#",
                               "#...............#", "#.....#####.....#", "#.....#####.....#",
                               "#################"});
  GridCoverOptions o;
  o.robot_radius = 0.4;
  auto c = coverGrid(g, o);
  ASSERT_TRUE(c);
  expectSound(g, c.value(), UnknownPolicy::Obstacle);
  EXPECT_GT(c.value().stats.passages_tightened, 0u);
  EXPECT_EQ(c.value().stats.passages_still_closed, 0u);
  // The corridor's centre line is free of the circles grown by the radius.
  Map m = c.value().map;
  auto prepared = PreparedMap::build(m);
  ASSERT_TRUE(prepared) << prepared.status().toString();
  for (double x = 6.5; x <= 10.5; x += 0.25) {
    EXPECT_TRUE(prepared.value()->isFree({x, 3.5})) << "corridor closed at x = " << x;
  }
  const GridChecker checker(g, UnknownPolicy::Obstacle);
  InlineExecutor exec;
  PlannerOptions po;
  po.deadline_ms = 20000;
  const PlanResult r =
      plan(*prepared.value(), {{3.0, 2.5}, {14.0, 4.5}, po}, StopCondition{}, exec);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_TRUE(checker.checkPath(r.path, 0.4)) << checker.checkPath(r.path, 0.4).toString();
  // A point robot fits with the uniform tolerance: nothing to reopen.
  auto plain = coverGrid(g, {});
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain.value().stats.passages_tightened, 0u);
}

int propertyCases() {
  const char* env = std::getenv("HPPM_GRID_PROPERTY_CASES");
  if (env == nullptr) return 30;
  const int n = std::atoi(env);
  return n > 0 ? n : 30;
}

TEST(GridCoverProperty, RandomGridsAreCoveredExactlyAndTightly) {
  const int cases = propertyCases();
  std::mt19937_64 rng(20261216);
  for (int k = 0; k < cases; ++k) {
    OccupancyGrid g;
    g.width = 1 + static_cast<std::uint32_t>(rng() % 60);
    g.height = 1 + static_cast<std::uint32_t>(rng() % 60);
    const double res_choices[] = {1.0, 0.05, 0.1, 0.025, 0.37};
    g.resolution = res_choices[rng() % 5];
    g.origin = {std::uniform_real_distribution<double>(-30, 30)(rng),
                std::uniform_real_distribution<double>(-30, 30)(rng)};
    g.cells.assign(static_cast<std::size_t>(g.width) * g.height, F);
    // Mixture: speckle, blobs (rectangles), and a few thin walls.
    const double speckle = std::uniform_real_distribution<double>(0, 0.5)(rng);
    for (auto& cell : g.cells) {
      const double u = std::uniform_real_distribution<double>(0, 1)(rng);
      cell = u < speckle ? (u < speckle * 0.7 ? O : U) : F;
    }
    const int blobs = static_cast<int>(rng() % 6);
    for (int b = 0; b < blobs; ++b) {
      const std::uint32_t x0 = static_cast<std::uint32_t>(rng() % g.width),
                          y0 = static_cast<std::uint32_t>(rng() % g.height);
      const std::uint32_t w = 1 + static_cast<std::uint32_t>(rng() % 20),
                          h = 1 + static_cast<std::uint32_t>(rng() % 20);
      const CellState s = rng() % 3 == 0 ? U : O;
      for (std::uint32_t j = y0; j < std::min(g.height, y0 + h); ++j) {
        for (std::uint32_t i = x0; i < std::min(g.width, x0 + w); ++i) g.cells[g.index(i, j)] = s;
      }
    }
    const UnknownPolicy policy = rng() % 2 == 0 ? UnknownPolicy::Obstacle : UnknownPolicy::Free;
    const double tol_cells = std::uniform_real_distribution<double>(0.1, 1.5)(rng);
    // The robot radius drives the passage repair (lowered tolerances, disks replaced).
    const double rc = std::uniform_real_distribution<double>(0.0, 2.0)(rng);
    const auto c = cover(g, tol_cells * g.resolution, policy, rc * g.resolution);
    const std::string what = "case " + std::to_string(k) + " (" + std::to_string(g.width) + "x" +
                             std::to_string(g.height) + ", tol " + std::to_string(tol_cells) + ")";
    expectSound(g, c, policy, what);
    // From (sqrt(2) - 1) / 2 cells on, one disk can cover a cell alone: never more circles
    // than blocked cells then (unless the passage repair lowered the tolerance somewhere).
    if (tol_cells >= 0.21 && c.stats.passages_tightened == 0) {
      EXPECT_LE(c.map.circles.size(), std::max<std::size_t>(1, c.stats.blocked_cells)) << what;
    }
    if (HasFailure()) return;
  }
}

}  // namespace
}  // namespace hppm::common
