#pragma once
/// @file grid_reference.hpp
/// The grid planner reference for real maps (bench_real_maps, test_real_maps): A* on the
/// grid inflated by the robot radius, then any-angle shortening with the exact grid check.
///
/// - A cell is traversable when the exact distance from its centre to every blocked cell
///   square and to the grid's edge is >= the robot radius (computed here by brute force,
///   independently of the converter).
/// - A* over traversable cells, 8-connected, a diagonal step only when both side cells are
///   traversable (no corner cutting), octile heuristic, ties broken deterministically.
/// - Start and goal connect to the traversable cells of their own 3 x 3 neighbourhood whose
///   centres they see (grid-checked segment).
/// - The polyline start -> cell centres -> goal is shortened greedily (from each kept vertex
///   to the farthest later vertex a grid-checked segment reaches), repeated until it no
///   longer changes.
/// "Grid-solvable" in the benchmarks means: this reference finds a path.
///
/// shortest() is the length reference of bench_real_maps: plan()'s path and a Theta* path (the
/// same cells, any-angle edges through grid-checked sight lines), each pulled taut (vertices
/// slid towards the chord of their neighbours as far as the exact grid check allows, segments
/// split so the path can wrap round corners, redundant vertices dropped), the shorter of the
/// two. Every path it returns passes the exact grid check, so its length is an upper bound on
/// the true shortest path at the robot radius; test_grid_reference checks it against closed-form
/// optima (tangents and arcs round a cell's grown square).

#include <cstdint>
#include <optional>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/grid_check.hpp"
#include "hppm/common/occupancy_grid.hpp"

namespace hppm::bench {

class GridReference {
 public:
  GridReference(const common::OccupancyGrid& grid, common::UnknownPolicy policy,
                double robot_radius);

  /// The shortened path, or nullopt when A* finds none.
  std::optional<common::Polyline> plan(common::Vec2 start, common::Vec2 goal) const;

  /// The length reference (see the file comment): nullopt exactly when plan() finds none.
  std::optional<common::Polyline> shortest(common::Vec2 start, common::Vec2 goal) const;

  /// Theta* over the same cells (nullopt when plan() finds none), not pulled taut.
  std::optional<common::Polyline> thetaStar(common::Vec2 start, common::Vec2 goal) const;

  /// Pulls a grid-free path taut; the result is grid-free and no longer than the input.
  common::Polyline taut(common::Polyline path) const;

  /// Traversable cell (centre clearance >= radius).
  bool traversable(std::uint32_t col, std::uint32_t row) const {
    return ok_[static_cast<std::size_t>(row) * w_ + col] != 0;
  }
  const common::GridChecker& checker() const { return checker_; }
  double robotRadius() const { return r_; }

 private:
  std::vector<std::pair<std::size_t, double>> attach(common::Vec2 p) const;
  /// Calls fn(neighbour cell, diagonal) for every move of the 8-connected lattice from cell
  /// `c` to a traversable cell, diagonals only when both side cells are traversable.
  template <typename Fn>
  void forMoves(std::size_t c, Fn&& fn) const {
    const long long ci = static_cast<long long>(c % w_), cj = static_cast<long long>(c / w_);
    auto free = [&](long long i, long long j) {
      return i >= 0 && j >= 0 && i < w_ && j < h_ &&
             traversable(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    };
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const long long ni = ci + di, nj = cj + dj;
        if (!free(ni, nj)) continue;
        const bool diagonal = di != 0 && dj != 0;
        if (diagonal && (!free(ci + di, cj) || !free(ci, cj + dj))) continue;
        fn(static_cast<std::size_t>(nj) * w_ + static_cast<std::size_t>(ni), diagonal);
      }
    }
  }
  common::Vec2 centre(std::uint32_t i, std::uint32_t j) const {
    return {origin_.x + (i + 0.5) * res_, origin_.y + (j + 0.5) * res_};
  }
  std::uint32_t w_ = 0, h_ = 0;
  double res_ = 1.0, r_ = 0.0;
  common::Vec2 origin_;
  std::vector<std::uint8_t> ok_;
  common::GridChecker checker_;
};

}  // namespace hppm::bench
