#pragma once
/// @file distance_transform.hpp
/// Private: exact distances from the points of the half-cell lattice to the free cells of a
/// grid, for the circle cover.
///
/// The lattice has the points (X / 2, Y / 2) for X in 0..2W and Y in 0..2H (cell units): the
/// corners, edge midpoints and centres of all cells. The distance of a lattice point to a
/// closed cell square is attained at a lattice point of that square (the clamp of the point
/// onto the square has half-integer coordinates), so the Euclidean distance transform of the
/// lattice with the lattice points of the free squares as features is the *exact* distance
/// to the union of free squares. Separable (Felzenszwalb and Huttenlocher's lower envelope of
/// parabolas), O(lattice points).

#include <cstdint>
#include <vector>

#include "hppm/common/occupancy_grid.hpp"

namespace hppm::common::detail {

class HalfLatticeDistance {
 public:
  /// `blocked[k]` for each cell, row-major, row 0 = smallest y.
  HalfLatticeDistance(std::uint32_t width, std::uint32_t height,
                      const std::vector<std::uint8_t>& blocked);

  int nx() const { return nx_; }  ///< 2W + 1
  int ny() const { return ny_; }  ///< 2H + 1
  /// Squared distance in half-cells (an integer), capped at kCap (= "at least that far").
  std::uint32_t d2(int X, int Y) const { return d2_[static_cast<std::size_t>(Y) * nx_ + X]; }
  /// Distance in cells.
  double distance(int X, int Y) const;
  /// True when no cell is free (every distance is infinite).
  bool noFeature() const { return no_feature_; }

  static constexpr std::uint32_t kCap = 0xFFFFFFFEu;

 private:
  int nx_ = 0, ny_ = 0;
  bool no_feature_ = true;
  std::vector<std::uint32_t> d2_;
};

/// Exact distance (cells) from every cell centre to the union of the closed squares of the
/// cells with `target[k] != 0` (row-major W x H), as a float per cell; +inf when there is no
/// target. Separable: per column the nearest target row gives the gap |dj| - 1/2, per row the
/// lower envelope of parabolas at the target columns evaluated half a cell to either side.
std::vector<float> centreDistanceToCells(std::uint32_t width, std::uint32_t height,
                                         const std::vector<std::uint8_t>& target);

}  // namespace hppm::common::detail
