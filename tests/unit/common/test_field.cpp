// Obstacle field W (eqs. 8-9, 15-16): values, analytic gradient vs finite differences,
// prohibited areas, walls, exact segment tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hppm/common/field.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/tuning.hpp"
#include "numerics/repulsion.hpp"
#include "numerics/spatial_grid.hpp"

namespace hppm::common {
namespace {

// Central differences of W with a step relative to the local scale.
void expectGradientMatches(const ObstacleField& f, double x, double y) {
  const FieldSample s = f.evaluate(x, y);
  ASSERT_FALSE(s.blocked());
  const double h = 1e-6;
  const double wx = (f.evaluate(x + h, y).w - f.evaluate(x - h, y).w) / (2 * h);
  const double wy = (f.evaluate(x, y + h).w - f.evaluate(x, y - h).w) / (2 * h);
  const double scale = std::max({1.0, std::abs(s.wx), std::abs(s.wy)});
  EXPECT_NEAR(s.wx, wx, 1e-5 * scale) << "at " << x << ", " << y;
  EXPECT_NEAR(s.wy, wy, 1e-5 * scale) << "at " << x << ", " << y;
}

TEST(Field, EmptyFieldIsZero) {
  ObstacleField f;
  const FieldSample s = f.evaluate(0.3, -2.0);
  EXPECT_EQ(s.w, 0.0);
  EXPECT_EQ(s.wx, 0.0);
  EXPECT_EQ(s.wy, 0.0);
  EXPECT_FALSE(s.blocked());
}

TEST(Field, SingleCircleValueMatchesEquation8) {
  const std::vector<Circle> c{{0.5, 0.5, 0.1}};
  const std::vector<double> p{0.02};
  ObstacleField f(c, p);
  const double x = 0.8, y = 0.6;
  const double C = (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) - 0.01;
  const FieldSample s = f.evaluate(x, y);
  EXPECT_DOUBLE_EQ(s.w, 0.02 / (std::abs(C) + C));
  EXPECT_DOUBLE_EQ(s.wx, -0.02 * (x - 0.5) / (C * C));
  EXPECT_DOUBLE_EQ(s.wy, -0.02 * (y - 0.5) / (C * C));
  EXPECT_DOUBLE_EQ(s.min_c, C);
}

TEST(Field, GradientMatchesFiniteDifferencesCircles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Circle> circles;
  std::vector<double> p;
  for (int i = 0; i < 37; ++i) {  // not a multiple of the lane width: exercises padding
    circles.push_back({u(rng), u(rng), 0.01 + 0.03 * u(rng)});
    p.push_back((u(rng) - 0.5) * 1e-3);
  }
  ObstacleField f(circles, p);
  int tested = 0;
  for (int k = 0; k < 400 && tested < 100; ++k) {
    const double x = u(rng), y = u(rng);
    if (f.evaluate(x, y).blocked() || f.evaluate(x, y).min_c < 1e-3) continue;
    expectGradientMatches(f, x, y);
    ++tested;
  }
  EXPECT_GE(tested, 50);
}

TEST(Field, GradientMatchesFiniteDifferencesWalls) {
  // The walls legs are traced with (split and signed by the side of AB, magnitudes from the
  // rule) and the same walls with overridden magnitudes.
  const Bounds rect{{0.0, 0.0}, {1.0, 0.8}};
  std::vector<SuperellipseWall> walls = detail::legWalls(rect, {0.1, 0.2}, {0.9, 0.6}, {});
  for (const SuperellipseWall& w : detail::legWalls(rect, {0.1, 0.7}, {0.8, 0.1}, {0.03, 0.02})) {
    walls.push_back(w);
  }
  ObstacleField f({}, {}, walls);
  for (double x : {0.05, 0.3, 0.5, 0.93}) {
    for (double y : {0.04, 0.2, 0.4, 0.75}) expectGradientMatches(f, x, y);
  }
}

TEST(Field, WallValueMatchesEquation16) {
  const SuperellipseWall w{{0.0, -1.0}, 2.0, 0.5, 3, 0.1};
  ObstacleField f({}, {}, std::vector<SuperellipseWall>{w});
  const double x = 0.4, y = -0.3;
  const double R = std::pow(0.4 / 2.0, 6) + std::pow(0.7 / 0.5, 6) - 1.0;
  EXPECT_NEAR(f.evaluate(x, y).w, 0.1 / (2 * R), 1e-15);
  EXPECT_NEAR(f.evaluate(x, y).min_c, R, 1e-14);
}

TEST(Field, ProhibitedAreasAreReportedNotNaN) {
  const std::vector<Circle> c{{0.5, 0.5, 0.1}};
  const std::vector<double> p{1.0};
  ObstacleField f(c, p);
  EXPECT_TRUE(f.evaluate(0.5, 0.5).blocked());  // centre
  EXPECT_TRUE(f.evaluate(0.6, 0.5).blocked());  // boundary: C = 0
  EXPECT_TRUE(f.evaluate(0.55, 0.52).blocked());
  EXPECT_FALSE(f.evaluate(0.61, 0.5).blocked());
  EXPECT_TRUE(f.evaluate(std::nan(""), 0.5).blocked());
  // Just outside the boundary W overflows to inf: still reported as blocked, never inf.
  const FieldSample s = f.evaluate(std::nextafter(0.6, 1.0), 0.5);
  if (!s.blocked()) {
    EXPECT_TRUE(std::isfinite(s.w));
    EXPECT_TRUE(std::isfinite(s.wx));
  }
}

TEST(Field, SegmentFreeMatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Circle> circles;
  for (int i = 0; i < 300; ++i) circles.push_back({u(rng), u(rng), 0.002 + 0.02 * u(rng)});
  const std::vector<double> p(circles.size(), 1e-5);
  ObstacleField f(circles, p);
  detail::CircleGrid grid(circles);
  for (int k = 0; k < 3000; ++k) {
    const Vec2 a{u(rng) * 1.2 - 0.1, u(rng) * 1.2 - 0.1};
    const Vec2 b = k % 3 == 0 ? Vec2{a.x + 0.02 * (u(rng) - 0.5), a.y + 0.02 * (u(rng) - 0.5)}
                              : Vec2{u(rng) * 1.2 - 0.1, u(rng) * 1.2 - 0.1};
    std::ptrdiff_t first = -1;
    for (std::size_t i = 0; i < circles.size(); ++i) {
      const Circle& c = circles[i];
      if (detail::segmentDistanceSquared(a, b, {c.x, c.y}) <= c.r * c.r) {
        first = static_cast<std::ptrdiff_t>(i);
        break;
      }
    }
    ASSERT_EQ(f.segmentFree(a, b), first < 0) << k;
    ASSERT_EQ(grid.firstHitBySegment(a, b), first) << k;
  }
}

// The grid's line pre-test (CircleGrid::misses) must never reject a circle the exact test
// would call hit: segments grazing circles at distance r (1 +- a few ulps ... 1e-6), with and
// without clearance, near the origin and far from it, against a brute force over every circle.
TEST(Field, SegmentPreTestNeverRejectsAGrazingHit) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0, misses = 0;
  for (const double offset : {0.0, 1000.0, -3.5e4}) {
    std::vector<Circle> circles;
    for (int i = 0; i < 200; ++i) {
      circles.push_back({offset + u(rng), offset + u(rng), 0.001 + 0.03 * u(rng)});
    }
    for (const double clearance : {0.0, 0.004}) {
      detail::CircleGrid grid(circles, clearance);
      for (int k = 0; k < 4000; ++k) {
        const Circle& c = circles[static_cast<std::size_t>(k) % circles.size()];
        const double rr = c.r + clearance;
        const double ang = 6.283185307179586 * u(rng);
        const Vec2 n{std::cos(ang), std::sin(ang)};
        const Vec2 t{-n.y, n.x};
        // Tangent point at distance rr (1 + rel) from the centre, rel from -1e-6 to 1e-6 on a
        // log scale, down to exact grazing.
        const double mag = std::pow(10.0, -6.0 - 10.0 * u(rng));
        const double rel = k % 5 == 0 ? 0.0 : (k % 2 == 0 ? mag : -mag);
        const Vec2 foot{c.x + rr * (1.0 + rel) * n.x, c.y + rr * (1.0 + rel) * n.y};
        const double s0 = 0.3 * u(rng), s1 = 0.3 * u(rng);
        const Vec2 a = foot - s0 * t, b = foot + s1 * t;
        bool brute_free = true;
        std::ptrdiff_t first = -1;
        for (std::size_t i = 0; i < circles.size(); ++i) {
          const Circle& o = circles[i];
          const double ro = o.r + clearance;
          if (detail::segmentDistanceSquared(a, b, {o.x, o.y}) <= ro * ro) {
            brute_free = false;
            first = static_cast<std::ptrdiff_t>(i);
            break;
          }
        }
        ASSERT_EQ(grid.segmentFree(a, b, clearance), brute_free)
            << "offset " << offset << " clearance " << clearance << " k " << k;
        ASSERT_EQ(grid.firstHitBySegment(a, b, clearance), first) << k;
        (brute_free ? misses : hits)++;
      }
    }
  }
  // Both outcomes occur often: the test looks at the boundary from both sides.
  EXPECT_GT(hits, 3000);
  EXPECT_GT(misses, 1000);
}

// Walls of one exponent are evaluated four at a time (field.cpp wallTerms); the sums must be
// the scalar loop's doubles exactly: eq. 16's R and eq. 15's p / (2R) per wall, summed in
// wall order.
TEST(Field, WallTermsFourAtATimeAreTheScalarSumsBitForBit) {
  const Bounds rect{{0.0, 0.0}, {1.0, 0.8}};
  std::vector<SuperellipseWall> walls = detail::legWalls(rect, {0.1, 0.2}, {0.9, 0.6}, {});
  for (const SuperellipseWall& w : detail::legWalls(rect, {0.1, 0.7}, {0.8, 0.1}, {0.03, 0.02})) {
    walls.push_back(w);
  }
  ASSERT_GE(walls.size(), 7u);
  // 1, 3, 6, 7: padding lanes exercised; 4: none.
  for (std::size_t count : {std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{6},
                            std::size_t{7}, walls.size()}) {
    const std::vector<SuperellipseWall> ws(walls.begin(), walls.begin() + count);
    ObstacleField f({}, {}, ws);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.1, 1.1);
    for (int k = 0; k < 500; ++k) {
      const double x = u(rng), y = u(rng);
      double w = 0.0, wx = 0.0, wy = 0.0, min_c = std::numeric_limits<double>::max();
      for (const SuperellipseWall& wall : ws) {
        const double ia = 1.0 / wall.alpha, ib = 1.0 / wall.beta, hp = 0.5 * wall.p;
        auto even = [&](double v, double& value, double& derivative) {
          const double v2 = v * v;
          double pw = 1.0;
          for (int e = 1; e < wall.eta; ++e) pw *= v2;
          value = pw * v2;
          derivative = 2.0 * wall.eta * pw * v;
        };
        double pu, du, pv, dv;
        even((x - wall.centre.x) * ia, pu, du);
        even((y - wall.centre.y) * ib, pv, dv);
        const double r = pu + pv - 1.0;
        const double inv = 1.0 / r;
        const double t = hp * inv;
        w += t;
        wx -= t * inv * du * ia;
        wy -= t * inv * dv * ib;
        min_c = (r < min_c || r != r) ? r : min_c;
      }
      const FieldSample s = f.evaluate(x, y);
      if (!std::isfinite(w) || !std::isfinite(wx) || !std::isfinite(wy)) {
        EXPECT_TRUE(s.blocked());
        continue;
      }
      EXPECT_EQ(s.w, w) << count << " walls at " << x << ", " << y;
      EXPECT_EQ(s.wx, wx);
      EXPECT_EQ(s.wy, wy);
      EXPECT_EQ(s.min_c, min_c);
    }
  }
}

TEST(Field, SegmentDistanceGrazing) {
  // Segment tangent to the unit circle: distance exactly r -> not free (closed disk).
  EXPECT_DOUBLE_EQ(detail::segmentDistanceSquared({-2, 1}, {2, 1}, {0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(detail::segmentDistanceSquared({2, 0}, {3, 0}, {0, 0}), 4.0);  // endpoint
  EXPECT_DOUBLE_EQ(detail::segmentDistanceSquared({1, 1}, {1, 1}, {0, 0}), 2.0);  // degenerate
}

TEST(Repulsion, SignsFollowTheSideOfTheLine) {
  const Vec2 a{0.0, 0.0}, b{1.0, 1.0};
  // Two far-apart circles on either side of the diagonal get opposite signs.
  const std::vector<Circle> c{{0.8, 0.2, 0.01}, {0.2, 0.8, 0.01}};
  const auto p = detail::obstacleRepulsions(c, a, b, {});
  EXPECT_GT(p[0] * p[1] * -1.0, 0.0);
  EXPECT_EQ(p[0] > 0.0, detail::signedSide(a, b, {0.8, 0.2}) > 0.0);
  // Overrides set the magnitude.
  const auto q = detail::obstacleRepulsions(c, a, b, {0.06, 0.0});
  EXPECT_DOUBLE_EQ(std::abs(q[0]), 0.06);
  // The sign convention flips with the slopes (4, 1) for 2nd/4th quadrant goals, but the
  // sign stays tied to l0: check it is the sign of grad l0 . (c - a).
  EXPECT_EQ(detail::signedSide({0, 1}, {1, 0}, {0.9, 0.9}) > 0.0,
            detail::signedSide({0, 1}, {1, 0}, {0.1, 0.1}) < 0.0);
}

// Small sets are clustered all pairs with all, larger ones through a hash grid: the same
// labels (each component's lowest index). 64 circles (all pairs) vs the same 64 plus one far
// away (hash grid), on clustered random sets.
TEST(Repulsion, ClustersAreTheSameWhicheverWayThePairsAreFound) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int merged = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Circle> c;
    for (int k = 0; k < 64; ++k) c.push_back({0.3 * u(rng), 0.3 * u(rng), 0.005 + 0.02 * u(rng)});
    const std::vector<std::uint32_t> small = detail::clusterCircles(c);
    c.push_back({5.0, 5.0, 0.01});
    const std::vector<std::uint32_t> large = detail::clusterCircles(c);
    ASSERT_EQ(large.size(), 65u);
    EXPECT_EQ(large.back(), 64u);
    for (std::size_t k = 0; k < 64; ++k) {
      ASSERT_EQ(small[k], large[k]) << "trial " << trial << " circle " << k;
      if (small[k] != k) ++merged;
    }
  }
  EXPECT_GT(merged, 500);  // the sets do cluster
}

TEST(Repulsion, OverlappingCirclesShareOneSign) {
  const Vec2 a{0.0, 0.5}, b{1.0, 0.5};
  // A chain of overlapping circles straddling the line, mostly above it.
  const std::vector<Circle> c{
      {0.5, 0.49, 0.02}, {0.5, 0.52, 0.02}, {0.5, 0.55, 0.02}, {0.2, 0.3, 0.02}};
  const auto cl = detail::clusterCircles(c);
  EXPECT_EQ(cl[0], cl[1]);
  EXPECT_EQ(cl[1], cl[2]);
  EXPECT_NE(cl[3], cl[0]);
  const auto p = detail::obstacleRepulsions(c, a, b, {});
  EXPECT_EQ(p[0] > 0.0, p[1] > 0.0);
  EXPECT_EQ(p[0] > 0.0, p[2] > 0.0);
  // The cluster's extent midpoint is above the line: same sign as a circle far above.
  EXPECT_EQ(p[0] > 0.0, detail::signedSide(a, b, {0.5, 0.9}) > 0.0);
}

// Each wall's |p| is the rule's kWallRepulsionGain * s capped for the endpoint imbalance
// (repulsion.cpp) with R of eq. 16 at A and B exactly as a field holding that wall alone
// evaluates it (legWalls computes R without building such a field; bit-identical).
TEST(Repulsion, LegWallMagnitudesAreCappedWithTheFieldsOwnR) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int capped = 0, walls_seen = 0;
  for (int q = 0; q < 300; ++q) {
    const double w = 0.02 + u(rng), h = 0.02 + u(rng);
    const Vec2 lo{u(rng), u(rng)};
    const Bounds r{lo, {lo.x + w, lo.y + h}};
    // End points anywhere inside, also right at a side (where the cap bites).
    auto inside = [&](bool at_side) {
      Vec2 p{r.min.x + w * u(rng), r.min.y + h * u(rng)};
      if (at_side) p.x = r.min.x + 1e-4 * w * u(rng);
      return p;
    };
    const Vec2 a = inside(q % 3 == 0), b = inside(false);
    const double s = detail::linearScale(a, b), len = std::hypot(b.x - a.x, b.y - a.y);
    for (const SuperellipseWall& wall : detail::legWalls(r, a, b, {})) {
      SuperellipseWall unit = wall;
      unit.p = 1.0;
      const ObstacleField one({}, {}, std::vector<SuperellipseWall>{unit});
      const double ra = one.evaluate(a).min_c, rb = one.evaluate(b).min_c;
      double expected = tuning::kWallRepulsionGain * s;
      if (ra > 0.0 && rb > 0.0) {
        const double diff = std::abs(0.5 / ra - 0.5 / rb);
        const double limit = tuning::kEndpointImbalance * (s * len);
        if (diff * expected > limit) {
          expected = limit / diff;
          ++capped;
        }
      }
      EXPECT_EQ(std::abs(wall.p), expected) << "leg " << q;
      ++walls_seen;
    }
  }
  EXPECT_GT(capped, 10);
  EXPECT_GT(walls_seen, 1200);
}

TEST(Repulsion, LegWallsAreSplitWhereTheLineLeavesAndSignedBySide) {
  const Bounds rect{{0.0, 0.0}, {1.0, 1.0}};
  const Vec2 a{0.2, 0.3}, b{0.8, 0.6};
  const auto walls = detail::legWalls(rect, a, b, {});
  // The infinite line AB crosses the left and right sides' supporting lines (within the
  // overlap) and the bottom and top ones beyond the corners: 4 splits -> 8 pieces, or fewer
  // when a crossing lies outside a side's span.
  EXPECT_GE(walls.size(), 6u);
  EXPECT_LE(walls.size(), 8u);
  ObstacleField f({}, {}, walls);
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      EXPECT_FALSE(f.evaluate(i / 40.0, j / 40.0).blocked()) << i << ", " << j;
    }
  }
  // Beyond the gap, every side and every corner is prohibited: the walls close the region.
  const double g = 0.01;
  for (Vec2 p : {Vec2{0.5, -g}, Vec2{1.0 + g, 0.5}, Vec2{0.5, 1.0 + g}, Vec2{-g, 0.5}, Vec2{-g, -g},
                 Vec2{1.0 + g, 1.0 + g}, Vec2{-g, 1.0 + g}, Vec2{1.0 + g, -g},
                 Vec2{-g, 0.2} /* where AB crosses the left side: the split's junction */}) {
    EXPECT_TRUE(f.evaluate(p).blocked()) << p.x << ", " << p.y;
  }
  // The same holds for a non-square rectangle and a line parallel to a side.
  const Bounds wide{{-2.0, 1.0}, {3.0, 2.5}};
  const ObstacleField h({}, {}, detail::legWalls(wide, {-1.0, 2.0}, {2.0, 2.0}, {}));
  for (int i = 0; i <= 50; ++i) {
    for (int j = 0; j <= 50; ++j) {
      const double x = wide.min.x + wide.width() * i / 50.0;
      const double y = wide.min.y + wide.height() * j / 50.0;
      EXPECT_FALSE(h.evaluate(x, y).blocked()) << x << ", " << y;
    }
  }
  // (1% of the longer side out: at the junctions of a split side the pieces' rounded ends
  // leave the face up to ~0.33% of it farther out, still closed.)
  const double gw = 0.01 * 5.0;
  for (Vec2 p : {Vec2{0.5, 1.0 - gw}, Vec2{3.0 + gw, 2.0}, Vec2{0.5, 2.5 + gw},
                 Vec2{-2.0 - gw, 2.0}, Vec2{-2.0 - gw, 1.0 - gw}, Vec2{3.0 + gw, 2.5 + gw}}) {
    EXPECT_TRUE(h.evaluate(p).blocked()) << p.x << ", " << p.y;
  }
  // Each piece's face (the boundary point nearest its centre) is on the side of AB that
  // matches its sign, as for the obstacles.
  for (const SuperellipseWall& w : walls) {
    const Vec2 face{std::clamp(w.centre.x, 0.0, 1.0), std::clamp(w.centre.y, 0.0, 1.0)};
    if (std::abs(detail::signedSide(a, b, face)) < 0.05) continue;  // near the crossing
    EXPECT_EQ(w.p > 0.0, detail::signedSide(a, b, face) > 0.0) << w.centre.x << ", " << w.centre.y;
  }
}

}  // namespace
}  // namespace hppm::common
