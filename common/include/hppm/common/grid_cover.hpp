#pragma once
/// @file grid_cover.hpp
/// Occupancy grid -> circles: the converter that turns a robot map into an hppm Map.
///
/// Guarantees (proved by tests with exact geometry, see tests/unit/common/test_grid_cover.cpp):
/// - Conservative: every point of every blocked cell's closed square lies in some circle, with
///   a margin of 1e-6 cells, so a path that keeps clear of the circles grown by the robot
///   radius keeps at least that radius from every blocked cell.
/// - Tight: every circle reaches at most `tolerance` into free space: its radius exceeds the
///   distance from its centre to the nearest free cell's square by at most the tolerance
///   (which bounds the distance of every point of the circle from the blocked cells).
/// - Compact: large disks inside big obstacles and unknown regions, small ones along
///   boundaries (circles / blocked cells is reported).
/// - Passages stay open: where the first cover closes a passage that the robot (of
///   options.robot_radius) fits through on the grid, the tolerance is lowered locally (down to
///   kMinCoverToleranceCells) and the cover redone there.
/// Blocked = occupied, plus unknown under UnknownPolicy::Obstacle; the area outside the grid
/// counts as blocked (circles may reach across the grid's border, which is the map's bounds).

#include <cstddef>
#include <functional>
#include <string>

#include "hppm/common/map.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// The smallest tolerance the converter accepts, in cells: below it a quarter-cell piece of a
/// blocked cell could need more than one circle of its own.
inline constexpr double kMinCoverToleranceCells = 0.1;

/// Options of one conversion.
struct GridCoverOptions {
  UnknownPolicy unknown = UnknownPolicy::Obstacle;
  /// How far a circle may reach into free space, map units; 0 = half a cell. At least
  /// kMinCoverToleranceCells * resolution.
  double tolerance = 0.0;
  /// The robot radius written into the map (map units, >= 0); the cover itself does not
  /// depend on it.
  double robot_radius = 0.0;
  std::string name;  ///< Map::name
  /// Optional progress report, called with the fraction done in [0, 1] (about 100 times for a
  /// large grid, from the converting thread). The CLI prints it when stderr is a terminal.
  std::function<void(double)> progress;
};

/// What a conversion did.
struct GridCoverStats {
  std::size_t cells = 0;          ///< width * height
  std::size_t blocked_cells = 0;  ///< occupied (+ unknown when they are obstacles)
  std::size_t occupied_cells = 0;
  std::size_t unknown_cells = 0;
  std::size_t free_cells = 0;  ///< cells that are not blocked
  std::size_t circles = 0;
  double tolerance = 0.0;  ///< map units, as used
  /// Largest intrusion into free space over all circles, map units: max(0, r - distance from
  /// the centre to the nearest free cell square); <= tolerance.
  double max_intrusion = 0.0;
  /// Passages the robot fits through (at the robot radius, cell-centre test) that the first
  /// cover closed, and how many of them the repair could not reopen (the tolerance there went
  /// down to the minimum). See grid_cover.cpp, repairPassages.
  std::size_t passages_tightened = 0;
  std::size_t passages_still_closed = 0;
  double time_ms = 0.0;  ///< wall time of the conversion
};

/// A converted grid: the map (bounds = the grid's extent, circles in map units) and stats.
struct GridCover {
  Map map;
  GridCoverStats stats;
};

/// Converts a grid. Deterministic (the same grid and options give the same circles).
/// Memory: about 20 bytes per cell while converting.
/// @return the cover, InvalidMap when validateGrid() refuses the grid, InvalidOption for a
/// tolerance below kMinCoverToleranceCells cells or a negative / non-finite robot radius or
/// tolerance.
Result<GridCover> coverGrid(const OccupancyGrid& grid, const GridCoverOptions& options);

}  // namespace hppm::common
