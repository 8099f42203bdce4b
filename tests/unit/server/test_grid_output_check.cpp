// Maps converted from an occupancy grid keep the grid (MapRegistry -> MapVersion::grid ->
// PlanJob::grid), and runJob checks every Ok path exactly on it: the grid is the independent
// judge of the circle cover.
#include <gtest/gtest.h>

#include "hppm/common/grid_map.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/server/job_runner.hpp"
#include "hppm/server/map_registry.hpp"
#include "test_backends.hpp"

namespace hppm::server {
namespace {

using common::CellState;
using common::StatusCode;

// 10 x 10 cells of 1 m, one blocked cell (5, 5).
common::OccupancyGrid grid() {
  common::OccupancyGrid g;
  g.width = 10;
  g.height = 10;
  g.resolution = 1.0;
  g.cells.assign(100, CellState::Free);
  g.cells[g.index(5, 5)] = CellState::Occupied;
  return g;
}

common::Map circleMap(std::vector<common::Circle> circles) {
  return common::Map{std::string(1, 'g'), {{0.0, 0.0}, {10.0, 10.0}}, 0.2, std::move(circles)};
}

std::shared_ptr<const common::GridMap> gridMap() {
  common::GridMapOptions o;
  o.robot_radius = 0.2;
  o.name = "g";
  return common::GridMap::build(grid(), o).value();
}

TEST(GridOutputCheck, RegistryKeepsTheGridWithItsVersion) {
  MapRegistry reg(2, 8, 1000);
  const auto g = gridMap();
  ASSERT_TRUE(reg.addGrid(g));
  ASSERT_TRUE(reg.add(circleMap({{5.5, 5.5, 0.8}})));
  EXPECT_EQ(reg.find("g", 1).value().grid, g);
  EXPECT_EQ(reg.find("g", 1).value().map.get(), &g->prepared());
  EXPECT_EQ(reg.find("g", 2).value().grid, nullptr);
  EXPECT_EQ(reg.find("g").value().grid, nullptr);
  EXPECT_EQ(reg.list().front().version, 2u);
}

TEST(GridOutputCheck, AnOkPathThroughABlockedCellIsInternal) {
  // A (buggy) backend answering a path through the blocked cell: the grid check must refuse
  // it, whatever planned it, as a bug (internal), never returning the path.
  MapRegistry reg(2, 8, 1000);
  const auto held = reg.addGrid(gridMap());
  ASSERT_TRUE(held);
  PlanJob job;
  job.map_id = "g";
  job.map = held.value().map;
  job.grid = held.value().grid;
  job.request.start = {1.0, 5.5};
  job.request.goal = {9.0, 5.5};
  testing::ScriptedBackend straight([](const PlanJob& j, const common::StopCondition&) {
    common::PlanResult r;
    r.status = StatusCode::Ok;
    r.path = {j.request.start, j.request.goal};
    r.length = common::polylineLength(r.path);
    return r;
  });
  common::InlineExecutor exec;
  const auto r = runJob(straight, job, {}, exec, 100, nullptr);
  EXPECT_EQ(r.status, StatusCode::Internal);
  EXPECT_NE(r.message.find("grid check"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());

  job.request.goal = {9.0, 2.5};  // clear of cell (5, 5) by more than the robot radius
  job.request.start = {1.0, 2.5};
  EXPECT_EQ(runJob(straight, job, {}, exec, 100, nullptr).status, StatusCode::Ok);
  job.grid = nullptr;  // without a grid, no grid check (the backend answers for the circles)
  job.request.start = {1.0, 5.5};
  job.request.goal = {9.0, 5.5};
  EXPECT_EQ(runJob(straight, job, {}, exec, 100, nullptr).status, StatusCode::Ok);
}

}  // namespace
}  // namespace hppm::server
