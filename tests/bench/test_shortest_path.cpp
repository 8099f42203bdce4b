// The benchmark's exact optimum decides every length ratio it reports, so it is tested here:
// closed forms, the shared maps' published optima (computed by another program), and the
// prunings against the unpruned graph on random maps.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "exact_checker.hpp"
#include "scenario_set.hpp"
#include "shortest_path.hpp"

#ifndef HPPM_TEST_MAPS_DIR
#error "HPPM_TEST_MAPS_DIR must be defined by the build"
#endif

namespace hppm::bench {
namespace {

using common::Bounds;
using common::Circle;
using common::Vec2;
using Kind = OptimumResult::Kind;

const Bounds kUnit{{0.0, 0.0}, {1.0, 1.0}};

TEST(ShortestPath, FreeSegmentIsTheDistance) {
  const ShortestPathSolver sp(kUnit, {{0.5, 0.9, 0.05}});
  const OptimumResult r = sp.solve({0.1, 0.1}, {0.9, 0.2});
  ASSERT_EQ(r.kind, Kind::Path);
  EXPECT_DOUBLE_EQ(r.length, std::hypot(0.8, 0.1));
}

TEST(ShortestPath, OneCircleOnTheLineClosedForm) {
  // s and g at distance a from the centre, on opposite sides: two tangents of length
  // sqrt(a^2 - r^2) and the arc between the tangent points, r (pi - 2 acos(r / a)).
  for (const double r : {0.05, 0.1, 0.2, 0.3}) {
    const double a = 0.4;
    const ShortestPathSolver sp(kUnit, {{0.5, 0.5, r}});
    const OptimumResult res = sp.solve({0.5 - a, 0.5}, {0.5 + a, 0.5});
    ASSERT_EQ(res.kind, Kind::Path) << r;
    const double expect =
        2.0 * std::sqrt(a * a - r * r) + r * (std::numbers::pi - 2.0 * std::acos(r / a));
    EXPECT_NEAR(res.length, expect, 1e-12) << r;
  }
}

TEST(ShortestPath, TwoOverlappingCirclesBlockTheArcBetweenThem) {
  // Two overlapping circles across the line: the path goes round the pair, never through
  // the crevice, so it is longer than round either circle alone.
  const std::vector<Circle> pair = {{0.5, 0.45, 0.1}, {0.5, 0.55, 0.1}};
  const ShortestPathSolver both(kUnit, pair);
  const ShortestPathSolver one(kUnit, {pair[0]});
  const Vec2 s{0.1, 0.5};
  const Vec2 g{0.9, 0.5};
  const OptimumResult rb = both.solve(s, g);
  const OptimumResult r1 = one.solve(s, g);
  ASSERT_EQ(rb.kind, Kind::Path);
  ASSERT_EQ(r1.kind, Kind::Path);
  EXPECT_GT(rb.length, r1.length + 1e-3);
  // By symmetry the optimum goes over the upper circle (or under the lower one): tangent
  // from s, arc, tangent to g. The upper tangent point seen from the centre (0.5, 0.55) lies
  // at angle pi + atan(0.05 / 0.4) - acos(r / a) (from +x), and the arc to its
  // mirror image spans 2 (that angle - pi/2).
  const double a = std::hypot(0.4, 0.05);
  const double tangent = std::sqrt(a * a - 0.01);
  const double angle = std::numbers::pi + std::atan2(0.05, 0.4) - std::acos(0.1 / a);
  const double expect = 2.0 * tangent + 0.1 * 2.0 * (angle - 0.5 * std::numbers::pi);
  EXPECT_NEAR(rb.length, expect, 1e-12);
}

TEST(ShortestPath, EnclosedGoalIsNoPath) {
  std::vector<Circle> ring;
  for (int k = 0; k < 40; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 40.0;
    ring.push_back({0.5 + 0.2 * std::cos(a), 0.5 + 0.2 * std::sin(a), 0.03});
  }
  const ShortestPathSolver sp(kUnit, ring);
  EXPECT_EQ(sp.solve({0.05, 0.05}, {0.5, 0.5}).kind, Kind::NoPath);
  EXPECT_EQ(sp.solve({0.45, 0.5}, {0.55, 0.52}).kind, Kind::Path);
}

TEST(ShortestPath, BoundsAreWalls) {
  // The circle's centre lies above the line s-g, so without bounds the path would pass below
  // it; the circle crosses the bottom side, so the optimum goes over the top: tangent, arc of
  // pi - 2 (beta - atan(0.05 / 0.4)) with beta = acos(r / a), tangent.
  const ShortestPathSolver sp(kUnit, {{0.5, 0.25, 0.3}});
  const OptimumResult r = sp.solve({0.1, 0.2}, {0.9, 0.2});
  ASSERT_EQ(r.kind, Kind::Path);
  const double a = std::hypot(0.4, 0.05);
  const double beta = std::acos(0.3 / a);
  const double over = 2.0 * std::sqrt(a * a - 0.09) +
                      0.3 * (std::numbers::pi - 2.0 * (beta - std::atan2(0.05, 0.4)));
  EXPECT_NEAR(r.length, over, 1e-12);
  // Sealed against both sides: no path.
  const ShortestPathSolver wall(kUnit, {{0.5, 0.0, 0.55}, {0.5, 1.0, 0.55}});
  EXPECT_EQ(wall.solve({0.1, 0.5}, {0.9, 0.5}).kind, Kind::NoPath);
}

// The shared maps' optimum files come from another program; agreement to rounding on every
// query (including the two no_path proofs of enclosed) is the strongest check available.
void expectSharedOptima(const std::string& name) {
  const Family f = loadFamily(HPPM_TEST_MAPS_DIR, name, 0);
  const ShortestPathSolver sp(f.map.bounds, f.map.circles);
  for (std::size_t q = 0; q < f.queries.size(); ++q) {
    const OptimumResult r = sp.solve(f.queries[q].start, f.queries[q].goal);
    if (!f.optimal[q]) {
      EXPECT_EQ(r.kind, Kind::NoPath) << name << " q" << q;
    } else {
      ASSERT_EQ(r.kind, Kind::Path) << name << " q" << q;
      EXPECT_NEAR(r.length, *f.optimal[q], 1e-9) << name << " q" << q;
    }
  }
}

TEST(ShortestPath, MatchesSharedOptimaPaper200) {
  expectSharedOptima("paper-200-s1");
}
TEST(ShortestPath, MatchesSharedOptimaEnclosed) {
  expectSharedOptima("enclosed-s1");
}
TEST(ShortestPath, MatchesSharedOptimaNarrow) {
  expectSharedOptima("narrow-s1");
}

// Pruned (ellipse + visibility ranges) and unpruned graphs agree on random maps with
// overlapping circles, circles crossing the sides, and enclosed points. Size from
// HPPM_SHORTEST_PATH_TRIALS (default 40).
TEST(ShortestPath, PruningDoesNotChangeTheOptimum) {
  int trials = 40;
  if (const char* v = std::getenv("HPPM_SHORTEST_PATH_TRIALS")) trials = std::atoi(v);
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int paths = 0;
  int no_paths = 0;
  for (int t = 0; t < trials; ++t) {
    const int n = 20 + static_cast<int>(u(rng) * 60);
    std::vector<Circle> circles;
    for (int k = 0; k < n; ++k) circles.push_back({u(rng), u(rng), 0.02 + 0.08 * u(rng)});
    const ExactChecker free(kUnit, circles);
    const ShortestPathSolver pruned(kUnit, circles, true);
    const ShortestPathSolver full(kUnit, circles, false);
    for (int q = 0; q < 4; ++q) {
      Vec2 s{u(rng), u(rng)};
      Vec2 g{u(rng), u(rng)};
      if (!free.pointFree(s) || !free.pointFree(g)) continue;
      const OptimumResult a = pruned.solve(s, g);
      const OptimumResult b = full.solve(s, g);
      ASSERT_EQ(a.kind, b.kind) << "trial " << t << " query " << q;
      if (a.kind == Kind::Path) {
        ++paths;
        EXPECT_NEAR(a.length, b.length, 1e-12) << "trial " << t << " query " << q;
      } else {
        ++no_paths;
      }
    }
  }
  EXPECT_GT(paths, trials);  // the sample exercises both outcomes
  if (trials >= 40) {
    EXPECT_GT(no_paths, 0);
  }
}

}  // namespace
}  // namespace hppm::bench
