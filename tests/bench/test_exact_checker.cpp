// The benchmark's own collision checker decides whether a planner's path counts as valid, so
// it is tested here: hand-made edge cases, and the grid against a brute-force scan.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "exact_checker.hpp"

namespace hppm::bench {
namespace {

using common::Bounds;
using common::Circle;
using common::Vec2;

const Bounds kUnit{{0.0, 0.0}, {1.0, 1.0}};

bool bruteSegmentFree(const std::vector<Circle>& circles, const Bounds& b, Vec2 p, Vec2 q) {
  if (!b.contains(p) || !b.contains(q)) return false;
  for (const Circle& c : circles) {
    // Distance by projection parameter, written independently of the checker.
    const double dx = q.x - p.x;
    const double dy = q.y - p.y;
    const double l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((c.x - p.x) * dx + (c.y - p.y) * dy) / l2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double ex = p.x + t * dx - c.x;
    const double ey = p.y + t * dy - c.y;
    if (ex * ex + ey * ey <= c.r * c.r) return false;
  }
  return true;
}

TEST(ExactChecker, PointOnCircleIsNotFree) {
  const ExactChecker checker(kUnit, {{0.5, 0.5, 0.25}});
  EXPECT_FALSE(checker.pointFree({0.75, 0.5}));  // |p - c| == r: not free (map-v1: strictly >)
  EXPECT_TRUE(checker.pointFree({0.7500001, 0.5}));
  EXPECT_FALSE(checker.pointFree({0.5, 0.5}));
  EXPECT_TRUE(checker.pointFree({0.0, 0.0}));  // closed bounds
  EXPECT_FALSE(checker.pointFree({-1e-12, 0.5}));
  EXPECT_FALSE(checker.pointFree({NAN, 0.5}));
}

TEST(ExactChecker, SegmentThroughSmallCircleBetweenEndpointsIsCaught) {
  // A sampling checker with a coarse step would miss this tiny circle in the middle.
  const ExactChecker checker(kUnit, {{0.5, 0.5, 1e-6}});
  EXPECT_FALSE(checker.segmentFree({0.0, 0.5}, {1.0, 0.5}));
  EXPECT_FALSE(checker.segmentFree({0.0, 0.0}, {1.0, 1.0}));
  EXPECT_TRUE(checker.segmentFree({0.0, 0.5 + 2e-6}, {1.0, 0.5 + 2e-6}));
}

TEST(ExactChecker, TangentSegmentIsNotFree) {
  const ExactChecker checker(kUnit, {{0.5, 0.5, 0.25}});
  EXPECT_FALSE(checker.segmentFree({0.1, 0.75}, {0.9, 0.75}));
  EXPECT_TRUE(checker.segmentFree({0.1, 0.7500001}, {0.9, 0.7500001}));
}

TEST(ExactChecker, ValidatePathChecksEndpointsAndSegments) {
  const ExactChecker checker(kUnit, {{0.5, 0.5, 0.1}});
  const Vec2 s{0.1, 0.1};
  const Vec2 g{0.9, 0.9};
  EXPECT_FALSE(checker.validatePath({s, g}, s, g).empty());             // through the circle
  EXPECT_TRUE(checker.validatePath({s, {0.9, 0.1}, g}, s, g).empty());  // around it
  EXPECT_FALSE(checker.validatePath({s, {0.9, 0.1}, {0.9, 0.90001}}, s, g).empty());  // end
  EXPECT_FALSE(checker.validatePath({s}, s, g).empty());
  EXPECT_FALSE(checker.validatePath({s, {1.1, 0.1}, g}, s, g).empty());  // leaves the bounds
}

TEST(ExactChecker, GridAgreesWithBruteForceOnRandomMaps) {
  int cases = 20;
  if (const char* v = std::getenv("HPPM_PROPERTY_CASES")) cases = std::max(1, std::atoi(v));
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int m = 0; m < cases; ++m) {
    const int n = 1 + static_cast<int>(u(rng) * 400);
    const double rmax = 0.002 + 0.08 * u(rng);
    std::vector<Circle> circles;
    for (int i = 0; i < n; ++i) circles.push_back({u(rng), u(rng), 1e-4 + rmax * u(rng)});
    const ExactChecker checker(kUnit, circles);
    for (int k = 0; k < 400; ++k) {
      Vec2 p{u(rng), u(rng)};
      Vec2 q{u(rng), u(rng)};
      if (k % 4 == 1) q = p + Vec2{0.01 * (u(rng) - 0.5), 0.01 * (u(rng) - 0.5)};
      if (k % 4 == 2) q.x = p.x;  // vertical
      if (k % 4 == 3) q.y = p.y;  // horizontal
      ASSERT_EQ(checker.segmentFree(p, q), bruteSegmentFree(circles, kUnit, p, q))
          << "map " << m << " segment (" << p.x << "," << p.y << ")-(" << q.x << "," << q.y << ")";
      // firstContact: the segment up to just before the contact is free, and when the
      // segment is not free the contact point itself is not free (within rounding).
      const double t = checker.firstContact(p, q);
      if (checker.segmentFree(p, q)) {
        EXPECT_EQ(t, 1.0);
      } else if (t > 1e-9) {
        const Vec2 before = p + (t * (1.0 - 1e-7)) * (q - p);
        EXPECT_TRUE(bruteSegmentFree(circles, kUnit, p, before));
        const Vec2 after = p + std::min(1.0, t * (1.0 + 1e-7) + 1e-12) * (q - p);
        EXPECT_FALSE(bruteSegmentFree(circles, kUnit, p, after));
      }
    }
  }
}

}  // namespace
}  // namespace hppm::bench
