// Planning on an imported grid (GridMap, planOnGrid): grid-side start/goal validation,
// escapes from the cover's tolerance band, the no_path proof on the grid, honest failure
// when only the circles separate, the sidecar file, and the SVG grid layer.
#include <gtest/gtest.h>

#include <cmath>

#include "hppm/common/grid_map.hpp"
#include "hppm/common/grid_sidecar.hpp"
#include "hppm/common/svg.hpp"
#include "hppm/common/task_executor.hpp"

namespace hppm::common {
namespace {

constexpr CellState F = CellState::Free, O = CellState::Occupied;

/// 40 x 20 cells at 0.05 m: a vertical wall at column 20 with a door of `door` cells
/// (rows 8 .. 8 + door - 1), and optionally a closed box around (5..10, 5..10).
OccupancyGrid doorGrid(int door, bool box = false) {
  OccupancyGrid g;
  g.width = 40;
  g.height = 20;
  g.resolution = 0.05;
  g.origin = {-1.0, 2.0};
  g.cells.assign(40 * 20, F);
  for (std::uint32_t j = 0; j < 20; ++j) {
    if (static_cast<int>(j) >= 8 && static_cast<int>(j) < 8 + door) continue;
    g.cells[g.index(20, j)] = O;
  }
  if (box) {
    for (std::uint32_t k = 3; k <= 12; ++k) {
      g.cells[g.index(3, k)] = g.cells[g.index(12, k)] = O;
      g.cells[g.index(k, 3)] = g.cells[g.index(k, 12)] = O;
    }
  }
  return g;
}

Vec2 world(const OccupancyGrid& g, double u, double v) {
  return {g.origin.x + u * g.resolution, g.origin.y + v * g.resolution};
}

std::shared_ptr<const GridMap> build(const OccupancyGrid& g, double r, double tol = 0.0) {
  GridMapOptions o;
  o.robot_radius = r;
  o.tolerance = tol;
  o.name = "door";
  auto m = GridMap::build(g, o);
  EXPECT_TRUE(m) << m.status().toString();
  return m ? m.value() : nullptr;
}

PlanResult planIt(const GridMap& m, Vec2 a, Vec2 b) {
  InlineExecutor exec;
  PlannerOptions o;
  o.deadline_ms = 20000;
  return planOnGrid(m, {a, b, o}, StopCondition{}, exec);
}

TEST(GridMap, PlansThroughTheDoorAndEveryPathPassesTheGridCheck) {
  const auto g = doorGrid(8);
  const auto m = build(g, 0.1);
  ASSERT_TRUE(m);
  const Vec2 a = world(g, 5.5, 2.5), b = world(g, 35.5, 17.5);
  const PlanResult r = planIt(*m, a, b);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_EQ(r.path.front(), a);
  EXPECT_EQ(r.path.back(), b);
  EXPECT_TRUE(m->checker().checkPath(r.path, 0.1));
  EXPECT_DOUBLE_EQ(r.length, polylineLength(r.path));
  // A clear straight line is answered as is.
  const PlanResult s = planIt(*m, world(g, 2.5, 2.5), world(g, 15.5, 17.5));
  ASSERT_EQ(s.status, StatusCode::Ok);
  EXPECT_EQ(s.path.size(), 2u);
}

TEST(GridMap, PathsArePulledTautOnTheGridNotOnTheCircles) {
  // One blocked cell (the square [10, 11]^2 of a 21 x 21 grid at resolution 1), robot radius
  // 0.5, start and goal level with it: the shortest path is a tangent, an arc round corner
  // (10, 11), the top side y = 11.5 and the mirror image. The circles reach up to half a cell
  // further into free space than the cell; the path is pulled taut against the cell itself.
  OccupancyGrid g;
  g.width = g.height = 21;
  g.resolution = 1.0;
  g.cells.assign(21 * 21, F);
  g.cells[g.index(10, 10)] = O;
  const double r = 0.5;
  const auto m = build(g, r);
  ASSERT_TRUE(m);
  const Vec2 s{5.0, 10.5}, t{16.0, 10.5}, c{10.0, 11.0};
  const double d = distance(s, c);
  const double turn = std::atan2(c.y - s.y, c.x - s.x) + std::asin(r / d);
  const double optimum = 2 * (std::sqrt(d * d - r * r) + r * turn) + 1.0;
  const PlanResult p = planIt(*m, s, t);
  ASSERT_EQ(p.status, StatusCode::Ok) << p.message;
  EXPECT_TRUE(m->checker().checkPath(p.path, r));
  EXPECT_GE(p.length, optimum - 1e-9);
  // Measured: 0.22 % above the optimum; 0.71 % without the pulling on the grid.
  EXPECT_LE(p.length, optimum * 1.004) << "optimum " << optimum;
}

TEST(GridMap, StartAndGoalAreJudgedOnTheGrid) {
  const auto g = doorGrid(8);
  const auto m = build(g, 0.1);
  ASSERT_TRUE(m);
  // Inside the wall, and too near it (clearance 0.05 < 0.1).
  const PlanResult in_wall = planIt(*m, world(g, 20.5, 2.5), world(g, 35.5, 17.5));
  EXPECT_EQ(in_wall.status, StatusCode::StartNotFree);
  EXPECT_NE(in_wall.message.find("clearance"), std::string::npos) << in_wall.message;
  const PlanResult near = planIt(*m, world(g, 5.5, 2.5), world(g, 22.0, 2.5));
  EXPECT_EQ(near.status, StatusCode::GoalNotFree);
  // Outside the grid shrunk by the radius.
  EXPECT_EQ(planIt(*m, world(g, 0.5, 2.5), world(g, 35.5, 17.5)).status, StatusCode::StartNotFree);
  PlanRequest bad{{std::nan(""), 0}, world(g, 5.5, 2.5), {}};
  EXPECT_EQ(validateGridRequest(*m, bad).code(), StatusCode::InvalidRequest);
}

TEST(GridMap, AStartInTheToleranceBandEscapesToTheCircles) {
  // Tolerance 0.5 cell: points with clearance just above the radius lie inside grown circles.
  const auto g = doorGrid(8);
  const auto m = build(g, 0.1, 0.025);
  ASSERT_TRUE(m);
  // Walk along the wall at clearance r + 0.002 until a point is inside the cover's band.
  std::optional<Vec2> band;
  for (double v = 0.5; v < 7.5 && !band; v += 0.01) {
    const Vec2 p = world(g, 20.0 - (0.1 + 0.002) / 0.05, v);
    if (m->checker().pointFree(p, 0.1) && !m->prepared().isFree(p)) band = p;
  }
  ASSERT_TRUE(band) << "no band point found";
  const Vec2 goal = world(g, 35.5, 17.5);
  const PlanResult r = planIt(*m, *band, goal);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  EXPECT_EQ(r.path.front(), *band);
  EXPECT_TRUE(m->checker().checkPath(r.path, 0.1));
  // And as a goal.
  const PlanResult back = planIt(*m, goal, *band);
  ASSERT_EQ(back.status, StatusCode::Ok) << back.message;
  EXPECT_EQ(back.path.back(), *band);
}

TEST(GridMap, NoPathIsProvedOnTheGrid) {
  const auto g = doorGrid(0, true);  // no door: the wall closes the map; plus a closed box
  const auto m = build(g, 0.1);
  ASSERT_TRUE(m);
  const PlanResult across = planIt(*m, world(g, 5.5, 15.5), world(g, 35.5, 15.5));
  EXPECT_EQ(across.status, StatusCode::NoPath);
  EXPECT_NE(across.message.find("proved on the grid"), std::string::npos) << across.message;
  const PlanResult boxed = planIt(*m, world(g, 7.5, 7.5), world(g, 15.5, 15.5));
  EXPECT_EQ(boxed.status, StatusCode::NoPath);
  EXPECT_TRUE(m->provablySeparated(world(g, 7.5, 7.5), world(g, 15.5, 15.5)));
  EXPECT_FALSE(m->provablySeparated(world(g, 15.5, 15.5), world(g, 18.5, 2.5)));
}

TEST(GridMap, ACircleOnlySeparationIsReportedAsFailedNotNoPath) {
  // A door just wider than the robot: 2 cells = 0.1 m for a radius of 0.045 (a 0.01 m
  // corridor for the robot's centre), closed by the circles at the door's ends (they may
  // reach 0.025 into it), open on the grid: not no_path, which would be a false proof.
  const auto g = doorGrid(2);
  const auto m = build(g, 0.045, 0.025);
  ASSERT_TRUE(m);
  const Vec2 a = world(g, 5.5, 9.0), b = world(g, 35.5, 9.0);
  ASSERT_FALSE(m->provablySeparated(a, b));
  ASSERT_TRUE(m->checker().segmentFree(a, b, 0.045));  // straight through the door on the grid
  const Vec2 c = world(g, 5.5, 3.5), d = world(g, 35.5, 3.5);
  const PlanResult r = planIt(*m, c, d);
  EXPECT_EQ(r.status, StatusCode::Failed) << r.message;
  EXPECT_NE(r.message.find("tolerance"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
}

TEST(GridMap, BuildErrors) {
  auto g = doorGrid(8);
  GridMapOptions o;
  o.robot_radius = -1;
  EXPECT_EQ(GridMap::build(g, o).status().code(), StatusCode::InvalidOption);
  o.robot_radius = 10.0;  // larger than the map: the shrunk bounds are empty
  o.name.assign(1, 'x');
  EXPECT_EQ(GridMap::build(g, o).status().code(), StatusCode::InvalidMap);
  g.cells.pop_back();
  o.robot_radius = 0.1;
  EXPECT_EQ(GridMap::build(g, o).status().code(), StatusCode::InvalidMap);
}

TEST(GridSidecar, KeysAndErrors) {
  auto s = parseGridSidecar(
      R"({"format": "hppm-grid-options/1", "name": "depot", "robot_radius": 0.3,
          "unknown": "free", "tolerance": 0.01})",
      "d.yaml.hppm.json");
  ASSERT_TRUE(s) << s.status().toString();
  EXPECT_EQ(*s.value().name, "depot");
  EXPECT_EQ(*s.value().robot_radius, 0.3);
  EXPECT_EQ(*s.value().unknown, UnknownPolicy::Free);
  EXPECT_EQ(*s.value().tolerance, 0.01);
  EXPECT_FALSE(parseGridSidecar("{}", "e").value().name);
  auto err = [](const char* text) {
    return parseGridSidecar(text, "f.hppm.json").status().message();
  };
  EXPECT_NE(err(R"({"robot_raduis": 1})").find("f.hppm.json: robot_raduis: unknown key"),
            std::string::npos);
  EXPECT_NE(err(R"({"robot_radius": -1})").find("robot_radius: must be"), std::string::npos);
  EXPECT_NE(err(R"({"unknown": "maybe"})").find("unknown: expected"), std::string::npos);
  EXPECT_NE(err(R"({"format": "x"})").find("format"), std::string::npos);
  EXPECT_NE(err("[1, 2]").find("expected a JSON object"), std::string::npos);
  EXPECT_NE(err("{").find("not valid JSON"), std::string::npos);
}

TEST(GridSvg, DrawsTheGridUnderneath) {
  const auto g = doorGrid(8);
  const auto m = build(g, 0.1);
  ASSERT_TRUE(m);
  SvgOptions o;
  o.grid = &m->grid();
  const std::string svg = renderSvg(m->prepared().map(), {}, o);
  // One embedded PNG ("iVBORw0KGgo" is the base64 of the PNG signature), then the circles.
  const auto img = svg.find("<image class=\"grid\"");
  ASSERT_NE(img, std::string::npos);
  EXPECT_NE(svg.find("data:image/png;base64,iVBORw0KGgo", img), std::string::npos);
  EXPECT_LT(img, svg.find("<circle class=\"obstacle\""));
  EXPECT_EQ(renderSvg(m->prepared().map(), {}, {}).find("<image"), std::string::npos);
}

}  // namespace
}  // namespace hppm::common
