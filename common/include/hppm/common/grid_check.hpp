#pragma once
/// @file grid_check.hpp
/// The exact grid-side path check: a path is valid on an occupancy grid when every segment's
/// exact Euclidean distance to every blocked cell's closed square is >= the robot radius and
/// every vertex lies in the grid's rectangle shrunk by the robot radius (outside the grid is
/// unknown, hence blocked). Shares no code with the circle cover or the circle validator:
/// it is the independent judge of paths planned on circles converted from the grid.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// Where a segment fails the grid check.
struct GridViolation {
  std::size_t segment = 0;         ///< segment index (vertex segment -> segment + 1)
  bool outside = false;            ///< a vertex lies outside the grid shrunk by the radius
  std::uint32_t col = 0, row = 0;  ///< the blocked cell (when !outside)
  double distance = 0.0;           ///< exact distance to that cell's square, map units
};

/// Immutable after construction; thread-safe to share.
class GridChecker {
 public:
  /// An empty checker: every point is outside (no grid).
  GridChecker() = default;
  /// Keeps its own copy of the blocked cells (occupied, plus unknown under
  /// UnknownPolicy::Obstacle). Precondition: validateGrid(grid) is Ok.
  GridChecker(const OccupancyGrid& grid, UnknownPolicy policy);

  /// True when the closed segment [a, b] keeps distance >= robot_radius (map units) from every
  /// blocked cell's closed square and both ends lie in the grid shrunk by robot_radius. With
  /// robot_radius 0 the segment must not touch a blocked square (distance > 0).
  bool segmentFree(Vec2 a, Vec2 b, double robot_radius) const noexcept;
  /// segmentFree(p, p, robot_radius).
  bool pointFree(Vec2 p, double robot_radius) const noexcept {
    return segmentFree(p, p, robot_radius);
  }

  /// The first violation of segment [a, b], if any (the nearest blocked cell of the first
  /// failing row scanned, not necessarily the globally nearest).
  bool findViolation(Vec2 a, Vec2 b, double robot_radius, GridViolation& out) const noexcept;

  /// Checks a whole path: >= 2 finite vertices, every segment free.
  /// @return Ok, or InvalidPath naming the segment, the cell and the distance, e.g.
  /// "segment 3 (vertex 3 -> 4) passes 0.1234 m from blocked cell (41, 17) (col, row; needs
  /// >= 0.2)".
  Status checkPath(const Polyline& path, double robot_radius) const;

  /// Exact distance (map units) from p to the nearest blocked cell square or to the grid's
  /// boundary, whichever is nearer; p outside the grid gives 0. Searches up to `max_distance`
  /// and returns max_distance when nothing is nearer.
  double clearance(Vec2 p, double max_distance) const noexcept;

  std::uint32_t width() const noexcept { return width_; }
  std::uint32_t height() const noexcept { return height_; }
  double resolution() const noexcept { return res_; }
  Vec2 origin() const noexcept { return origin_; }
  bool blocked(std::uint32_t col, std::uint32_t row) const noexcept {
    return blocked_[static_cast<std::size_t>(row) * width_ + col] != 0;
  }

 private:
  std::uint32_t width_ = 0, height_ = 0;
  double res_ = 1.0;
  Vec2 origin_;
  std::vector<std::uint8_t> blocked_;
};

}  // namespace hppm::common
