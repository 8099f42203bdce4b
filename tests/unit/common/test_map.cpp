#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"

namespace hppm::common {
namespace {

Map unitMap() {
  // Aggregate initialisation: GCC 12 warns falsely (-Wrestrict) on `m.name = "t"` here.
  return Map{"t", {{0.0, 0.0}, {1.0, 1.0}}, 0.0, {{0.5, 0.5, 0.1}, {0.2, 0.8, 0.05}}};
}

void expectInvalid(const Map& m, const std::string& message) {
  const Status s = validateMap(m);
  EXPECT_EQ(s.code(), StatusCode::InvalidMap);
  EXPECT_EQ(s.message(), message);
}

TEST(Geometry, PolylineLength) {
  EXPECT_EQ(polylineLength({}), 0.0);
  EXPECT_EQ(polylineLength({{1, 1}}), 0.0);
  EXPECT_DOUBLE_EQ(polylineLength({{0, 0}, {3, 4}, {3, 5}}), 6.0);
}

TEST(Map, ValidMapIsOk) {
  EXPECT_TRUE(validateMap(unitMap()));
  Map empty = unitMap();
  empty.circles.clear();
  EXPECT_TRUE(validateMap(empty));
}

TEST(Map, ValidationNamesFieldAndIndex) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Map m = unitMap();
  m.circles[1].r = 0.0;
  expectInvalid(m, "circles[1].r: must be > 0 (got 0)");
  m = unitMap();
  m.circles[0].r = -0.1;
  expectInvalid(m, "circles[0].r: must be > 0 (got -0.1)");
  m = unitMap();
  m.circles[1].x = nan;
  expectInvalid(m, "circles[1].x: must be finite (got nan)");
  m = unitMap();
  m.circles[0].y = -inf;
  expectInvalid(m, "circles[0].y: must be finite (got -inf)");
  m = unitMap();
  m.bounds.max.y = inf;
  expectInvalid(m, "bounds.max[1]: must be finite (got inf)");
  m = unitMap();
  m.bounds.min.x = 1.0;
  expectInvalid(m, "bounds.min[0]: must be < bounds.max[0] (got 1 >= 1)");
  m = unitMap();
  m.bounds.min.y = 2.5;
  expectInvalid(m, "bounds.min[1]: must be < bounds.max[1] (got 2.5 >= 1)");
  m = unitMap();
  m.robot_radius = -0.01;
  expectInvalid(m, "robot_radius: must be >= 0 (got -0.01)");
  m = unitMap();
  m.robot_radius = 0.5;
  EXPECT_EQ(validateMap(m).code(), StatusCode::InvalidMap);
  EXPECT_EQ(validateMap(m).message().rfind("robot_radius: leaves no free space", 0), 0u);
  m = unitMap();
  m.bounds = {{-1e308, 0.0}, {1e308, 1.0}};
  EXPECT_EQ(validateMap(m).message().rfind("bounds: extent along axis 0 overflows", 0), 0u);
}

TEST(Map, ConfigSpaceGrowsCirclesAndShrinksBounds) {
  Map m = unitMap();
  m.robot_radius = 0.05;
  const ConfigSpace cs = toConfigSpace(m);
  EXPECT_DOUBLE_EQ(cs.bounds.min.x, 0.05);
  EXPECT_DOUBLE_EQ(cs.bounds.max.y, 0.95);
  ASSERT_EQ(cs.circles.size(), 2u);
  EXPECT_DOUBLE_EQ(cs.circles[0].r, 0.15);
  EXPECT_EQ(cs.circles[1].x, 0.2);
}

TEST(Map, IsFree) {
  Map m = unitMap();
  ConfigSpace cs = toConfigSpace(m);
  EXPECT_TRUE(isFree(cs, {0.0, 0.0}));  // closed bounds: the corner is inside
  EXPECT_TRUE(isFree(cs, {1.0, 1.0}));
  EXPECT_FALSE(isFree(cs, {1.0000001, 0.5}));
  EXPECT_FALSE(isFree(cs, {0.5, 0.5}));  // circle centre
  EXPECT_FALSE(isFree(cs, {0.59, 0.5}));
  EXPECT_TRUE(isFree(cs, {0.61, 0.5}));
  // Exactly on a circle (binary-exact numbers): not strictly outside, so not free.
  EXPECT_FALSE(isFree({cs.bounds, {{0.5, 0.5, 0.25}}}, {0.75, 0.5}));
  EXPECT_TRUE(isFree({cs.bounds, {{0.5, 0.5, 0.25}}}, {0.75, 0.5000001}));
  EXPECT_FALSE(isFree(cs, {std::nan(""), 0.5}));
  m.robot_radius = 0.05;
  cs = toConfigSpace(m);
  EXPECT_FALSE(isFree(cs, {0.0, 0.0}));  // outside the shrunk bounds
  EXPECT_TRUE(isFree(cs, {0.05, 0.05}));
  EXPECT_FALSE(isFree(cs, {0.64, 0.5}));  // inside the grown circle
  EXPECT_TRUE(isFree(cs, {0.66, 0.5}));
}

}  // namespace
}  // namespace hppm::common
