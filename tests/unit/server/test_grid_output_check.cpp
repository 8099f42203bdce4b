// Maps converted from an occupancy grid keep the grid (MapRegistry -> MapVersion::grid ->
// PlanJob::grid), and runJob checks every Ok path exactly on it: the grid is the independent
// judge of the circle cover.
#include <gtest/gtest.h>

#include "hppm/common/grid_check.hpp"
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

TEST(GridOutputCheck, RegistryKeepsTheGridWithItsVersion) {
  MapRegistry reg(2, 8, 1000);
  auto checker =
      std::make_shared<const common::GridChecker>(grid(), common::UnknownPolicy::Obstacle);
  ASSERT_TRUE(reg.add(circleMap({{5.5, 5.5, 0.8}}), 0, checker));
  ASSERT_TRUE(reg.add(circleMap({{5.5, 5.5, 0.8}})));
  EXPECT_EQ(reg.find("g", 1).value().grid, checker);
  EXPECT_EQ(reg.find("g", 2).value().grid, nullptr);
  EXPECT_EQ(reg.find("g").value().grid, nullptr);
  EXPECT_EQ(reg.list().front().version, 2u);
}

TEST(GridOutputCheck, AnOkPathThroughABlockedCellIsInvalid) {
  // A circle map that (wrongly) lacks the blocked cell: the circle check passes, the grid
  // check must not.
  MapRegistry reg(2, 8, 1000);
  auto checker =
      std::make_shared<const common::GridChecker>(grid(), common::UnknownPolicy::Obstacle);
  const auto held = reg.add(circleMap({{1.5, 8.5, 0.3}}), 0, checker);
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
  EXPECT_EQ(r.status, StatusCode::InvalidPath);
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
