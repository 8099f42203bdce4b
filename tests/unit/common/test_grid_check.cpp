// The exact grid-side path check, against hand-computed distances and a brute-force oracle
// (every blocked square, exact segment-square distance computed here independently).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "hppm/common/grid_check.hpp"

namespace hppm::common {
namespace {

constexpr CellState F = CellState::Free, O = CellState::Occupied, U = CellState::Unknown;

OccupancyGrid emptyGrid(std::uint32_t w, std::uint32_t h, double res = 1.0, Vec2 origin = {0, 0}) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = res;
  g.origin = origin;
  g.cells.assign(static_cast<std::size_t>(w) * h, F);
  return g;
}

TEST(GridCheck, DistanceToASquareIsExact) {
  auto g = emptyGrid(12, 12);
  g.cells[g.index(5, 5)] = O;  // square [5,6] x [5,6]
  const GridChecker c(g, UnknownPolicy::Obstacle);
  // Horizontal pass 1.0 above the square: free at r = 1, not at r slightly more.
  EXPECT_TRUE(c.segmentFree({1, 7}, {11, 7}, 1.0));
  EXPECT_FALSE(c.segmentFree({1, 7}, {11, 7}, 1.0 + 1e-9));
  // Diagonal pass by the corner (6, 6): the line x + y = 14 is 2/sqrt(2) = 1.414 away.
  EXPECT_TRUE(c.segmentFree({10, 4}, {4, 10}, std::sqrt(2.0) - 1e-9));
  EXPECT_FALSE(c.segmentFree({10, 4}, {4, 10}, std::sqrt(2.0) + 1e-9));
  // Through the square.
  EXPECT_FALSE(c.segmentFree({1, 5.5}, {11, 5.5}, 0.0));
  GridViolation v;
  ASSERT_TRUE(c.findViolation({1, 5.5}, {11, 5.5}, 0.5, v));
  EXPECT_FALSE(v.outside);
  EXPECT_EQ(v.col, 5u);
  EXPECT_EQ(v.row, 5u);
  EXPECT_EQ(v.distance, 0.0);
  // Radius 0: touching the closed square fails, passing a hair away does not.
  EXPECT_FALSE(c.segmentFree({1, 6}, {11, 6}, 0.0));
  EXPECT_TRUE(c.segmentFree({1, 6 + 1e-9}, {11, 6 + 1e-9}, 0.0));
  // A point.
  EXPECT_TRUE(c.pointFree({8, 5.5}, 2.0));
  EXPECT_FALSE(c.pointFree({8, 5.5}, 2.0 + 1e-9));
  EXPECT_DOUBLE_EQ(c.clearance({8, 5.5}, 100), 2.0);
}

TEST(GridCheck, BoundsShrinkByTheRadius) {
  const auto g = emptyGrid(20, 20, 0.05, {-1, -1});  // extent [-1, 0] x [-1, 0]
  const GridChecker c(g, UnknownPolicy::Obstacle);
  EXPECT_TRUE(c.pointFree({-0.79, -0.79}, 0.2));
  EXPECT_FALSE(c.pointFree({-0.81, -0.5}, 0.2));
  EXPECT_FALSE(c.pointFree({-0.5, -0.19}, 0.2));
  const Status s = c.checkPath({{-0.5, -0.5}, {-0.5, -0.1}}, 0.2);
  EXPECT_EQ(s.code(), StatusCode::InvalidPath);
  EXPECT_NE(s.message().find("segment 0"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("outside the grid"), std::string::npos) << s.message();
  EXPECT_NEAR(c.clearance({-0.9, -0.5}, 1.0), 0.1, 1e-12);
  EXPECT_EQ(c.clearance({-2, -0.5}, 1.0), 0.0);
}

TEST(GridCheck, UnknownPolicyAndMessages) {
  auto g = emptyGrid(10, 10, 0.5, {2, 3});
  g.cells[g.index(4, 4)] = U;
  const GridChecker obstacle(g, UnknownPolicy::Obstacle), freed(g, UnknownPolicy::Free);
  const Polyline path{{2.5, 5.25}, {3.0, 5.25}, {6.5, 5.25}};  // row 4 spans y in [5, 5.5]
  EXPECT_TRUE(freed.checkPath(path, 0.2));
  const Status s = obstacle.checkPath(path, 0.2);
  ASSERT_EQ(s.code(), StatusCode::InvalidPath);
  EXPECT_NE(s.message().find("segment 1 (vertex 1 -> 2)"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("blocked cell (4, 4)"), std::string::npos) << s.message();
  EXPECT_EQ(obstacle.checkPath({{3, 5}}, 0.1).code(), StatusCode::InvalidPath);
  EXPECT_EQ(obstacle.checkPath({{3, 5}, {std::nan(""), 5}}, 0.1).code(), StatusCode::InvalidPath);
}

// Brute-force oracle, written independently: dense sampling is not exact, so use the closed
// form again but over every blocked cell.
double oracleDistance(const OccupancyGrid& g, Vec2 a, Vec2 b) {
  auto segPoint2 = [](Vec2 p, Vec2 s0, Vec2 s1) {
    const Vec2 d = s1 - s0;
    const double l2 = dot(d, d);
    const double t = l2 > 0 ? std::clamp(dot(p - s0, d) / l2, 0.0, 1.0) : 0.0;
    const Vec2 q = s0 + t * d;
    return dot(p - q, p - q);
  };
  double best = 1e300;
  for (std::uint32_t j = 0; j < g.height; ++j) {
    for (std::uint32_t i = 0; i < g.width; ++i) {
      if (!g.blocked(i, j, UnknownPolicy::Obstacle)) continue;
      const Bounds q = g.cellBounds(i, j);
      // Intersection: a point of the segment inside the square (sample-free test via the
      // separating axis theorem for a segment and a box).
      const Vec2 c{(q.min.x + q.max.x) / 2, (q.min.y + q.max.y) / 2};
      const double hx = (q.max.x - q.min.x) / 2, hy = (q.max.y - q.min.y) / 2;
      const Vec2 m = 0.5 * (a + b) - c, d = 0.5 * (b - a);
      const bool sep = std::abs(m.x) > hx + std::abs(d.x) || std::abs(m.y) > hy + std::abs(d.y) ||
                       std::abs(m.x * d.y - m.y * d.x) > hx * std::abs(d.y) + hy * std::abs(d.x);
      if (!sep) return 0.0;
      auto pbox = [&](Vec2 p) {
        const double dx = std::max({q.min.x - p.x, 0.0, p.x - q.max.x});
        const double dy = std::max({q.min.y - p.y, 0.0, p.y - q.max.y});
        return dx * dx + dy * dy;
      };
      double d2 = std::min(pbox(a), pbox(b));
      for (Vec2 k : {q.min, q.max, Vec2{q.min.x, q.max.y}, Vec2{q.max.x, q.min.y}}) {
        d2 = std::min(d2, segPoint2(k, a, b));
      }
      best = std::min(best, std::sqrt(d2));
    }
  }
  return best;
}

TEST(GridCheckProperty, AgreesWithBruteForce) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 40; ++k) {
    auto g = emptyGrid(30, 20, 0.05, {-0.7, 0.3});
    for (auto& c : g.cells) c = rng() % 9 == 0 ? O : F;
    const GridChecker checker(g, UnknownPolicy::Obstacle);
    std::uniform_real_distribution<double> ux(-0.7, -0.7 + 1.5), uy(0.3, 0.3 + 1.0);
    for (int s = 0; s < 50; ++s) {
      const Vec2 a{ux(rng), uy(rng)};
      const Vec2 b = s % 5 == 0 ? a : Vec2{ux(rng), uy(rng)};
      const double d = oracleDistance(g, a, b);
      const double r = std::uniform_real_distribution<double>(0.0, 0.12)(rng);
      const Bounds e = g.extent();
      const bool inside =
          std::min({a.x - e.min.x, e.max.x - a.x, a.y - e.min.y, e.max.y - a.y, b.x - e.min.x,
                    e.max.x - b.x, b.y - e.min.y, e.max.y - b.y}) >= r;
      const bool expect_free = inside && d >= r && d > 0;
      // Skip knife-edge cases (within rounding of the radius).
      if (std::abs(d - r) < 1e-12) continue;
      EXPECT_EQ(checker.segmentFree(a, b, r), expect_free)
          << "case " << k << "." << s << " d=" << d << " r=" << r;
      if (s % 5 == 0 && inside) {
        const double edge = std::min({a.x - e.min.x, e.max.x - a.x, a.y - e.min.y, e.max.y - a.y});
        EXPECT_NEAR(checker.clearance(a, 10.0), std::min(d, edge), 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace hppm::common
