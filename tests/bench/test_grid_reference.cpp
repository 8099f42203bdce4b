// The grid reference planner (grid_reference.hpp) against closed-form optima: a disk of radius r
// round one blocked cell's square (tangent segments and arcs of radius r round its corners).
// shortest() must return a grid-free path no shorter than the optimum (it is a valid path) and
// within 0.02 % of it (measured: 3e-5 and 5e-5; plan() alone is 1.9 % and 0.4 %
// above), and never longer than plan()'s path; both agree on solvability.
#include <gtest/gtest.h>

#include <cmath>

#include "grid_reference.hpp"

namespace hppm::bench {
namespace {

using common::CellState;
using common::OccupancyGrid;
using common::UnknownPolicy;
using common::Vec2;

OccupancyGrid oneBlockedCell() {
  OccupancyGrid g;
  g.width = g.height = 21;
  g.resolution = 1.0;
  g.cells.assign(21 * 21, CellState::Free);
  g.cells[10 * 21 + 10] = CellState::Occupied;  // the square [10, 11] x [10, 11]
  return g;
}

void expectNearOptimum(const GridReference& ref, Vec2 s, Vec2 t, double optimum) {
  const auto fast = ref.plan(s, t);
  const auto best = ref.shortest(s, t);
  ASSERT_TRUE(fast && best);
  EXPECT_TRUE(ref.checker().checkPath(*best, ref.robotRadius()));
  const double len = common::polylineLength(*best);
  EXPECT_GE(len, optimum - 1e-9);
  EXPECT_LE(len, optimum * (1 + 2e-4)) << "plan() length " << common::polylineLength(*fast);
  EXPECT_LE(len, common::polylineLength(*fast) + 1e-12);
}

TEST(GridReference, RoundOneSideOfASquare) {
  // Start and goal level with the square, the path passes over its top: a tangent, an arc round
  // corner (10, 11), the top side y = 11.5 from x = 10 to 11, and the mirror image.
  const double r = 0.5;
  const GridReference ref(oneBlockedCell(), UnknownPolicy::Obstacle, r);
  const Vec2 s{5.0, 10.5}, t{16.0, 10.5};
  const Vec2 c{10.0, 11.0};
  const double d = common::distance(s, c);
  const double tangent = std::sqrt(d * d - r * r);
  const double turn = std::atan2(c.y - s.y, c.x - s.x) + std::asin(r / d);
  EXPECT_GT(turn, 0.0);
  expectNearOptimum(ref, s, t, 2 * (tangent + r * turn) + 1.0);
}

TEST(GridReference, RoundOneCorner) {
  // Diagonally past the square: a tangent to the arc round corner (11, 10), the arc, a tangent.
  const double r = 0.5;
  const GridReference ref(oneBlockedCell(), UnknownPolicy::Obstacle, r);
  const Vec2 s{5.0, 5.0}, t{16.0, 16.0};
  const Vec2 c{11.0, 10.0};
  const double d = common::distance(s, c);
  const double dir1 = std::atan2(c.y - s.y, c.x - s.x) - std::asin(r / d);
  const double dir2 = M_PI / 2 - dir1;  // mirror image in the line y = x
  expectNearOptimum(ref, s, t, 2 * std::sqrt(d * d - r * r) + r * (dir2 - dir1));
}

TEST(GridReference, NoPathAgreesAndStraightLinesStayStraight) {
  OccupancyGrid g = oneBlockedCell();
  for (std::uint32_t j = 0; j < 21; ++j) g.cells[j * 21 + 10] = CellState::Occupied;  // a wall
  const GridReference ref(g, UnknownPolicy::Obstacle, 0.3);
  EXPECT_FALSE(ref.plan({5, 5}, {15, 5}));
  EXPECT_FALSE(ref.shortest({5, 5}, {15, 5}));
  EXPECT_FALSE(ref.thetaStar({5, 5}, {15, 5}));
  const auto line = ref.shortest({2, 2}, {8, 19});
  ASSERT_TRUE(line);
  EXPECT_EQ(line->size(), 2u);
}

}  // namespace
}  // namespace hppm::bench
