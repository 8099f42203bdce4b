#pragma once
/// @file field.hpp
/// The obstacle function W of the paper and its analytic gradient.
///
/// Symbols (paper eqs. 8-9, 15-16):
///   C_i(x, y) = (x - x_i)^2 + (y - y_i)^2 - rc_i^2                       (eq. 9)
///   W(x, y)   = sum_i p_i / (|C_i| + C_i)  -> p_i / (2 C_i) outside circle i   (eq. 8)
///   R_j(x, y) = ((x - x_j)/alpha_j)^(2 eta) + ((y - y_j)/beta_j)^(2 eta) - 1   (eq. 16)
///   W        += sum_j p_j / (|R_j| + R_j)  -> p_j / (2 R_j) outside wall j     (eq. 15)
/// Inside a circle (C_i <= 0) or a wall (R_j <= 0) W is undefined: a prohibited area. An
/// evaluation there is reported through FieldSample::blocked(), never as a silent inf/NaN.
///
/// Layout: structure of arrays (x_i, y_i, rc_i^2, p_i) padded to tuning::kFieldLanes with
/// inert entries, evaluated by a branch-free loop with independent accumulators. An
/// ObstacleField is immutable after construction and thread-safe to share.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "hppm/common/geometry.hpp"

namespace hppm::common {

namespace detail {
class CircleGrid;  // uniform grid over circles (spatial_grid.hpp, private)
}

/// One superellipse wall (eq. 16) with its repulsion parameter (eq. 15).
struct SuperellipseWall {
  Vec2 centre;         ///< (x_j, y_j)
  double alpha = 1.0;  ///< half-width along x
  double beta = 1.0;   ///< half-height along y
  int eta = 4;         ///< corner exponent; R uses the power 2*eta (eta >= 1)
  double p = 0.0;      ///< repulsion parameter p_j
};

/// One evaluation of the field at a point.
struct FieldSample {
  double w = 0.0;   ///< W (eqs. 8, 15)
  double wx = 0.0;  ///< dW/dx
  double wy = 0.0;  ///< dW/dy
  /// min over circles of C_i and over walls of R_j (each term's "distance" function);
  /// <= 0 (or NaN) means the point is in a prohibited area and w, wx, wy are meaningless.
  double min_c = 0.0;
  /// True when the point lies in a prohibited area (or on its boundary).
  bool blocked() const noexcept { return !(min_c > 0.0); }
};

/// The obstacle function W of one (sub)map: any set of circles and optional walls, each
/// with its own repulsion parameter. Coordinates are in whatever frame the caller uses
/// (the planner uses the normalised frame, see tuning.hpp).
class ObstacleField {
 public:
  /// An empty field (W = 0 everywhere).
  ObstacleField();
  /// `circles[i]` gets repulsion `repulsion[i]` (sizes must match; circles with r > 0).
  ObstacleField(std::span<const Circle> circles, std::span<const double> repulsion,
                std::span<const SuperellipseWall> walls = {});
  /// As above, with segmentFree() answered by `circle_grid`, a grid built over exactly
  /// `circles` (same order; e.g. the prepared map's, shared by every query) instead of a
  /// grid of its own. nullptr: builds its own.
  ObstacleField(std::span<const Circle> circles, std::span<const double> repulsion,
                std::span<const SuperellipseWall> walls,
                std::shared_ptr<const detail::CircleGrid> circle_grid);
  ~ObstacleField();
  ObstacleField(const ObstacleField&);
  ObstacleField& operator=(const ObstacleField&);
  ObstacleField(ObstacleField&&) noexcept;
  ObstacleField& operator=(ObstacleField&&) noexcept;

  /// W, grad W and the prohibited-area indicator at (x, y). O(circles + walls), no
  /// allocation, thread-safe. This is the per-step cost of the whole planner.
  FieldSample evaluate(double x, double y) const noexcept;
  FieldSample evaluate(Vec2 p) const noexcept { return evaluate(p.x, p.y); }

  /// True when the closed segment [a, b] stays strictly outside every circle of this field
  /// (closed-disk segment distance through a uniform grid, double precision; walls are not
  /// considered).
  bool segmentFree(Vec2 a, Vec2 b) const noexcept;
  /// True when p is strictly outside every circle and every wall's prohibited area.
  bool pointFree(Vec2 p) const noexcept { return !evaluate(p).blocked(); }

  std::size_t circleCount() const noexcept { return circles_.size(); }
  const std::vector<Circle>& circles() const noexcept { return circles_; }
  /// p_i of circle i.
  double repulsion(std::size_t i) const noexcept { return p_[i]; }
  const std::vector<SuperellipseWall>& walls() const noexcept { return walls_; }
  /// Axis-aligned box containing every circle and every wall centre (empty field: a
  /// degenerate box at the origin).
  const Bounds& extent() const noexcept { return extent_; }

 private:
  void build(std::shared_ptr<const detail::CircleGrid> circle_grid = nullptr);

  std::vector<Circle> circles_;
  std::vector<SuperellipseWall> walls_;
  // SoA, padded to a multiple of tuning::kFieldLanes with inert entries (p = 0, far away).
  std::vector<double> cx_, cy_, r2_, p_;
  // Walls with precomputed reciprocals (one division per wall and evaluation).
  struct WallTerm {
    double cx, cy, inv_alpha, inv_beta, half_p;
    int eta;
  };
  std::vector<WallTerm> wall_terms_;
  // The same walls in SoA, padded to a multiple of 4 (inert entries: centre at the origin,
  // reciprocals 0, so R = -1 and p = 0; never summed), when every wall has the same eta
  // (wall_eta_ > 0); evaluated four at a time, summed in wall order (the same doubles).
  std::vector<double> wall_soa_;  // five rows of wall_stride_: cx, cy, 1/alpha, 1/beta, p/2
  std::size_t wall_stride_ = 0;
  int wall_eta_ = 0;
  Bounds extent_;
  std::shared_ptr<const detail::CircleGrid> grid_;
};

}  // namespace hppm::common
