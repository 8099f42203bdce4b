#pragma once
/// @file grid_map.hpp
/// An occupancy grid ready for planning: its circle cover prepared for the HPPM planner, the
/// exact grid checker, and a proof of separation on the grid itself. planOnGrid() plans on the
/// circles and returns only paths that pass the exact grid check.
///
///   auto grid = loadGridFile("maps/depot.yaml");
///   auto map = GridMap::build(std::move(grid).value(), {.robot_radius = 0.2});
///   PlanResult r = planOnGrid(*map.value(), {start, goal, options}, stop, executor);
///
/// Immutable after build(); thread-safe to share between concurrent planOnGrid() calls.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hppm/common/grid_check.hpp"
#include "hppm/common/grid_cover.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/status.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/task_executor.hpp"

namespace hppm::common {

/// How a grid becomes a planning map.
struct GridMapOptions {
  double robot_radius = 0.0;  ///< map units (metres; cells for MovingAI maps), >= 0
  UnknownPolicy unknown = UnknownPolicy::Obstacle;
  double tolerance = 0.0;  ///< cover tolerance, map units; 0 = half a cell (grid_cover.hpp)
  std::string name;        ///< the map's name (id)
  /// Optional progress of the conversion, fraction in [0, 1] (GridCoverOptions::progress).
  std::function<void(double)> progress;
};

class GridMap {
 public:
  /// Converts (coverGrid), prepares the circles (PreparedMap::build) and labels the grid's
  /// free-space components at the robot radius.
  /// @return the map, or InvalidMap (grid or converted map invalid), InvalidOption (radius,
  /// tolerance).
  static Result<std::shared_ptr<const GridMap>> build(OccupancyGrid grid,
                                                      const GridMapOptions& options);

  const OccupancyGrid& grid() const noexcept { return grid_; }
  const GridCoverStats& coverStats() const noexcept { return stats_; }
  /// The converted map prepared for plan(): circles in map units, robot_radius set.
  const PreparedMap& prepared() const noexcept { return *prepared_; }
  const std::shared_ptr<const PreparedMap>& preparedPtr() const noexcept { return prepared_; }
  const GridChecker& checker() const noexcept { return checker_; }
  double robotRadius() const noexcept { return robot_radius_; }
  UnknownPolicy unknownPolicy() const noexcept { return unknown_; }

  /// True when a and b provably lie in different free regions of the grid at the robot
  /// radius: the cells that may contain a point with clearance >= the radius (exact
  /// clearance of the cell centre + half the cell diagonal) are flood-filled 8-connected
  /// once at build(); a and b in cells of different components (or in no such cell) cannot
  /// be joined by any valid path.
  bool provablySeparated(Vec2 a, Vec2 b) const noexcept;

 private:
  GridMap() = default;
  /// The labels of the cells whose closed squares contain p (up to 4; 0 = none free).
  int componentsAt(Vec2 p, std::uint32_t out[4]) const noexcept;

  OccupancyGrid grid_;
  GridCoverStats stats_;
  std::shared_ptr<const PreparedMap> prepared_;
  GridChecker checker_;
  double robot_radius_ = 0.0;
  UnknownPolicy unknown_ = UnknownPolicy::Obstacle;
  std::vector<std::uint32_t> component_;  ///< per cell; 0 = cannot hold a free point
};

/// Checks a request before planning, on the grid: options in range (validateOptions),
/// finite coordinates, start and goal at least the robot radius from every blocked cell and
/// inside the grid shrunk by it (the exact grid check, not the circles: a point in the
/// cover's tolerance band is still a valid start).
/// @return Ok, InvalidRequest, InvalidOption, StartNotFree or GoalNotFree, the message
/// naming the point and its clearance.
Status validateGridRequest(const GridMap& map, const PlanRequest& request);

/// Plans on an imported grid. Never throws. Steps:
/// 1. validateGridRequest(); a straight segment that passes the grid check is returned as is;
///    start and goal provably separated on the grid -> NoPath.
/// 2. A start or goal inside the cover's tolerance band (free on the grid, inside a grown
///    circle) is joined to the nearest circle-free point around it by a grid-checked segment.
/// 3. plan() on the circles; its path is shortened where the grid check allows (shortcuts,
///    then two sweeps pulling each vertex taut against the grid's blocked cells: the circles
///    reach up to the tolerance into free space, the grid does not).
/// 4. Every Ok path passes GridChecker::checkPath() at the robot radius before it is
///    returned; a failure there is a bug, reported as Internal with no path.
/// A NoPath of the circles that the grid does not confirm becomes Failed (a passage narrower
/// than the tolerance may exist; the message says so).
PlanResult planOnGrid(const GridMap& map, const PlanRequest& request, const StopCondition& stop,
                      TaskExecutor& executor);

}  // namespace hppm::common
