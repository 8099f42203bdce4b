#pragma once
/// @file grid_proof.hpp
/// Test helpers: exact-geometry proofs about a circle cover of an occupancy grid, written
/// independently of the converter (they share no code with common/src/grid/).
///
/// - proveCovered(): every blocked cell's closed square lies in the union of the circles.
///   Proof by subdivision: a square is covered when one closed disk contains its four corners
///   (a disk is convex), checked with a margin that dominates floating-point rounding; else
///   it is split in four down to a depth limit (failure = not proved). Sound: a success is a
///   proof; it is complete for covers with a positive margin, as the converter's are.
/// - maxIntrusion(): for every circle, r - (exact distance from its centre to the union of the
///   free squares), the bound on how far the circle reaches into free space.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "hppm/common/map.hpp"
#include "hppm/common/occupancy_grid.hpp"

namespace hppm::test {

struct CoverProof {
  bool covered = true;
  std::string first_failure;  ///< "cell (3, 4) not covered" when !covered
  std::size_t cells_checked = 0;
};

namespace detail {

inline bool blockedCell(const common::OccupancyGrid& g, long long i, long long j,
                        common::UnknownPolicy policy) {
  if (i < 0 || j < 0 || i >= g.width || j >= g.height) return true;
  return g.blocked(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), policy);
}

// Squares in cell units; circles converted to cell units once.
struct CellCircle {
  double x, y, r;
};

inline bool diskContainsSquare(const CellCircle& c, double x0, double y0, double s, double margin) {
  const double dx = std::max(std::abs(c.x - x0), std::abs(c.x - (x0 + s)));
  const double dy = std::max(std::abs(c.y - y0), std::abs(c.y - (y0 + s)));
  const double r = c.r - margin;
  return r > 0 && dx * dx + dy * dy <= r * r;
}

inline bool diskMeetsSquare(const CellCircle& c, double x0, double y0, double s) {
  const double dx = std::max({x0 - c.x, 0.0, c.x - (x0 + s)});
  const double dy = std::max({y0 - c.y, 0.0, c.y - (y0 + s)});
  return dx * dx + dy * dy <= c.r * c.r;
}

inline bool proveSquare(const std::vector<const CellCircle*>& cand, double x0, double y0, double s,
                        int depth, double margin) {
  std::vector<const CellCircle*> meeting;
  for (const CellCircle* c : cand) {
    if (diskContainsSquare(*c, x0, y0, s, margin)) return true;
    if (diskMeetsSquare(*c, x0, y0, s)) meeting.push_back(c);
  }
  if (meeting.empty() || depth == 0) return false;
  const double h = s / 2;
  return proveSquare(meeting, x0, y0, h, depth - 1, margin) &&
         proveSquare(meeting, x0 + h, y0, h, depth - 1, margin) &&
         proveSquare(meeting, x0, y0 + h, h, depth - 1, margin) &&
         proveSquare(meeting, x0 + h, y0 + h, h, depth - 1, margin);
}

}  // namespace detail

/// Proves that the circles of `map` cover every blocked cell square of `grid`.
inline CoverProof proveCovered(const common::OccupancyGrid& grid, const common::Map& map,
                               common::UnknownPolicy policy, int max_depth = 10) {
  using detail::CellCircle;
  CoverProof out;
  const double res = grid.resolution;
  std::vector<CellCircle> circles;
  circles.reserve(map.circles.size());
  for (const auto& c : map.circles) {
    circles.push_back({(c.x - grid.origin.x) / res, (c.y - grid.origin.y) / res, c.r / res});
  }
  // Bucket circles by the cells their bounding boxes touch.
  std::unordered_map<std::uint64_t, std::vector<const CellCircle*>> buckets;
  auto key = [](long long i, long long j) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(j)) << 32) |
           static_cast<std::uint32_t>(i);
  };
  for (const CellCircle& c : circles) {
    const long long i0 = std::max(0LL, static_cast<long long>(std::floor(c.x - c.r)));
    const long long i1 =
        std::min<long long>(grid.width - 1, static_cast<long long>(std::floor(c.x + c.r)));
    const long long j0 = std::max(0LL, static_cast<long long>(std::floor(c.y - c.r)));
    const long long j1 =
        std::min<long long>(grid.height - 1, static_cast<long long>(std::floor(c.y + c.r)));
    for (long long j = j0; j <= j1; ++j) {
      for (long long i = i0; i <= i1; ++i) {
        if (detail::blockedCell(grid, i, j, policy) &&
            detail::diskMeetsSquare(c, static_cast<double>(i), static_cast<double>(j), 1.0)) {
          buckets[key(i, j)].push_back(&c);
        }
      }
    }
  }
  // Margin: far above the rounding of the cell-unit conversion (~1e-12 cells for the grids
  // tested), far below the converter's own margin (1e-6 cells).
  const double margin = 1e-9;
  for (std::uint32_t j = 0; j < grid.height; ++j) {
    for (std::uint32_t i = 0; i < grid.width; ++i) {
      if (!grid.blocked(i, j, policy)) continue;
      ++out.cells_checked;
      auto it = buckets.find(key(i, j));
      static const std::vector<const CellCircle*> kNone;
      const auto& cand = it == buckets.end() ? kNone : it->second;
      if (!detail::proveSquare(cand, i, j, 1.0, max_depth, margin)) {
        out.covered = false;
        out.first_failure =
            "cell (" + std::to_string(i) + ", " + std::to_string(j) + ") not covered";
        return out;
      }
    }
  }
  return out;
}

/// The largest r - D(centre) over the circles, map units (0 when none exceeds its distance),
/// with D the exact distance from the centre to the union of the free cell squares (brute
/// force over the free cells within reach).
inline double maxIntrusion(const common::OccupancyGrid& grid, const common::Map& map,
                           common::UnknownPolicy policy) {
  const double res = grid.resolution;
  double worst = 0.0;
  for (const auto& c : map.circles) {
    const double cx = (c.x - grid.origin.x) / res, cy = (c.y - grid.origin.y) / res, r = c.r / res;
    // Only free squares within r of the centre matter for r - D > 0.
    double best2 = r * r;
    const long long i0 = std::max(0LL, static_cast<long long>(std::floor(cx - r)) - 1);
    const long long i1 =
        std::min<long long>(grid.width - 1, static_cast<long long>(std::floor(cx + r)) + 1);
    const long long j0 = std::max(0LL, static_cast<long long>(std::floor(cy - r)) - 1);
    const long long j1 =
        std::min<long long>(grid.height - 1, static_cast<long long>(std::floor(cy + r)) + 1);
    for (long long j = j0; j <= j1; ++j) {
      for (long long i = i0; i <= i1; ++i) {
        if (detail::blockedCell(grid, i, j, policy)) continue;
        const double dx = std::max({static_cast<double>(i) - cx, 0.0, cx - (i + 1.0)});
        const double dy = std::max({static_cast<double>(j) - cy, 0.0, cy - (j + 1.0)});
        best2 = std::min(best2, dx * dx + dy * dy);
      }
    }
    worst = std::max(worst, (r - std::sqrt(best2)) * res);
  }
  return worst;
}

}  // namespace hppm::test
