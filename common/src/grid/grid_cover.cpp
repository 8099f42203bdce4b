// Occupancy grid -> circles (see grid_cover.hpp for the guarantees).
//
// Everything runs in cell units: cell (i, j) is the square [i, i+1] x [j, j+1]. Symbols:
//   D(p)   exact distance from p to the union of free cell squares (distance_transform.hpp)
//   tol    the tolerance, cells
//   eps    the coverage margin, tuning::kCoverMarginCells
// A disk centred at p with radius R <= D(p) + tol reaches at most tol into free space: a
// point q of the disk inside a free square lies beyond distance D(p) from p along [p, q],
// and every point of [p, q] nearer to p than D(p) is blocked, so q is within R - D(p) <= tol
// of a blocked point.
//
// Coverage is tracked per blocked cell as 4 x 4 sub-squares (a 16-bit mask); a sub-square
// counts as covered only when one disk contains all four of its corners with margin eps, so
// the union of the disks provably contains every blocked square. The greedy scan takes the
// first uncovered sub-square s in row-major order (rows from the smallest y) and places the
// disk that covers s and the most uncovered sub-squares among a few candidates on the
// half-cell lattice: from the best lattice point of s's cell, an ascent along increasing D
// while the disk still contains s (bigger disks), and from points of that ascent a push in
// the scan's forward directions while the disk still contains s (a disk with s on its rim
// reaches furthest into what is still uncovered). Finally the radius shrinks to what the
// sub-squares it covered need (+ eps), which keeps the intrusion below the tolerance where
// the geometry allows.
#include "hppm/common/grid_cover.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "core/number_text.hpp"
#include "grid/distance_transform.hpp"
#include "hppm/common/tuning.hpp"

namespace hppm::common {

namespace {

using detail::HalfLatticeDistance;

constexpr std::uint16_t kFull = 0xFFFF;
/// Disks up to this radius (cells) are cheap to score: all feasible lattice points of the
/// cell are tried as candidates then.
constexpr double kSmallDisk = 3.0;

struct Sub {
  double x0, y0, x1, y1;
  Vec2 centre() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
};

double farCorner2(Vec2 p, const Sub& s) {
  const double dx = std::max(std::abs(p.x - s.x0), std::abs(p.x - s.x1));
  const double dy = std::max(std::abs(p.y - s.y0), std::abs(p.y - s.y1));
  return dx * dx + dy * dy;
}

struct Placed {
  Vec2 p;
  double r = 0.0;
  double d = 0.0;  // D(p)
  bool alive = true;
};

/// The tolerance a disk may use where it reaches into free space: `tol` everywhere except in
/// free cells the passage repair lowered (see repairPassages). at() is the largest value t
/// such that every free cell a disk (p, d + t) reaches into allows t; the fast path uses the
/// distance from each cell centre to the nearest lowered cell.
class ToleranceField {
 public:
  ToleranceField(int width, int height, double tol) : W_(width), H_(height), tol_(tol) {}

  double tol() const { return tol_; }
  bool anyLowered() const { return !allowed_.empty(); }
  /// The lowered tolerance of a free cell, or +inf when it was not lowered (tol applies).
  float lowered(std::size_t cell) const {
    return allowed_.empty() ? std::numeric_limits<float>::infinity() : allowed_[cell];
  }

  /// Lowers the tolerance of free cell `cell` to at most `a` (< tol).
  void lower(std::size_t cell, double a) {
    if (allowed_.empty()) {
      allowed_.assign(static_cast<std::size_t>(W_) * H_, std::numeric_limits<float>::infinity());
    }
    allowed_[cell] = std::min(allowed_[cell], static_cast<float>(a));
  }
  /// Recomputes the fast-path distances after lower().
  void finish() {
    if (allowed_.empty()) return;
    std::vector<std::uint8_t> lowered(allowed_.size());
    for (std::size_t k = 0; k < allowed_.size(); ++k) lowered[k] = std::isfinite(allowed_[k]);
    near_ = detail::centreDistanceToCells(static_cast<std::uint32_t>(W_),
                                          static_cast<std::uint32_t>(H_), lowered);
  }

  double at(Vec2 p, double d) const {
    if (allowed_.empty()) return tol_;
    constexpr double kHalfDiagonal = 0.70710678118654757;
    const int ci = std::clamp(static_cast<int>(std::floor(p.x)), 0, W_ - 1);
    const int cj = std::clamp(static_cast<int>(std::floor(p.y)), 0, H_ - 1);
    if (near_[static_cast<std::size_t>(cj) * W_ + ci] - kHalfDiagonal > d + tol_) return tol_;
    // The allowed values only decrease: iterate to the fixed point.
    double t = tol_;
    for (;;) {
      const double reach = d + t;
      const int i0 = std::max(0, static_cast<int>(std::floor(p.x - reach)));
      const int i1 = std::min(W_ - 1, static_cast<int>(std::floor(p.x + reach)));
      const int j0 = std::max(0, static_cast<int>(std::floor(p.y - reach)));
      const int j1 = std::min(H_ - 1, static_cast<int>(std::floor(p.y + reach)));
      double next = t;
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          const float a = allowed_[static_cast<std::size_t>(j) * W_ + i];
          if (a >= next) continue;
          const double dx = std::max({i - p.x, 0.0, p.x - (i + 1.0)});
          const double dy = std::max({j - p.y, 0.0, p.y - (j + 1.0)});
          if (dx * dx + dy * dy < reach * reach) next = a;
        }
      }
      if (next >= t) return t;
      t = next;
    }
  }

 private:
  int W_, H_;
  double tol_;
  std::vector<float> allowed_;  // per cell, +inf = not lowered; empty = tol everywhere
  std::vector<float> near_;
};

class Coverer {
 public:
  Coverer(const OccupancyGrid& grid, const std::vector<std::uint8_t>& blocked,
          const HalfLatticeDistance& dist, const ToleranceField& field)
      : W_(static_cast<int>(grid.width)),
        H_(static_cast<int>(grid.height)),
        blocked_(blocked),
        dist_(dist),
        field_(field),
        tol_(field.tol()),
        eps_(tuning::kCoverMarginCells) {
    mask_.resize(blocked.size());
    for (std::size_t k = 0; k < blocked.size(); ++k) mask_[k] = blocked[k] ? 0 : kFull;
  }

  void run(const std::function<void(double)>& progress) {
    const int report_every = std::max(1, H_ / 100);
    for (int j = 0; j < H_; ++j) {
      for (int i = 0; i < W_; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * W_ + i;
        while (mask_[c] != kFull) {
          const int bit = std::countr_zero(static_cast<std::uint16_t>(~mask_[c]));
          const int sx = bit & 3, sy = bit >> 2;
          const Sub s{i + sx * 0.25, j + sy * 0.25, i + (sx + 1) * 0.25, j + (sy + 1) * 0.25};
          placeFor(s, i, j);
        }
      }
      if (progress && (j % report_every == 0 || j + 1 == H_)) {
        progress(static_cast<double>(j + 1) / H_);
      }
    }
  }

  const std::vector<Placed>& placed() const { return placed_; }

  /// Removes every disk that reaches into a free cell whose (lowered) tolerance it exceeds,
  /// and covers again what they covered, with the field's tolerance.
  /// @return the number of disks removed.
  std::size_t recover() {
    std::vector<std::size_t> removed;
    for (std::size_t k = 0; k < placed_.size(); ++k) {
      Placed& c = placed_[k];
      if (!c.alive) continue;
      const double intrusion = c.r - c.d;
      bool exceeds = false;
      forAllCells(c.p, c.r, [&](std::size_t cell, int i, int j) {
        if (exceeds || blocked_[cell] || field_.lowered(cell) >= intrusion) return;
        const double dx = std::max({i - c.p.x, 0.0, c.p.x - (i + 1.0)});
        const double dy = std::max({j - c.p.y, 0.0, c.p.y - (j + 1.0)});
        exceeds = dx * dx + dy * dy < c.r * c.r;
      });
      if (exceeds) {
        c.alive = false;
        removed.push_back(k);
      }
    }
    if (removed.empty()) return 0;
    // The blocked cells the removed disks touched lose their coverage; the live disks give
    // back what they cover of them.
    std::vector<std::size_t> dirty;
    for (std::size_t k : removed) {
      const Placed& c = placed_[k];
      forAllCells(c.p, c.r, [&](std::size_t cell, int, int) {
        if (blocked_[cell] && mask_[cell] != 0) {
          mask_[cell] = 0;
          dirty.push_back(cell);
        }
      });
    }
    std::sort(dirty.begin(), dirty.end());
    dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
    std::vector<std::uint8_t> is_dirty(mask_.size(), 0);
    for (std::size_t cell : dirty) is_dirty[cell] = 1;
    for (const Placed& c : placed_) {
      if (!c.alive) continue;
      const double rin = c.r - eps_;
      if (rin <= 0.0) continue;
      double unused = 0.0;
      forAllCells(c.p, rin, [&](std::size_t cell, int i, int j) {
        if (!is_dirty[cell] || mask_[cell] == kFull) return;
        const auto wanted = static_cast<std::uint16_t>(~mask_[cell]);
        mask_[cell] = static_cast<std::uint16_t>(mask_[cell] |
                                                 contained(c.p, rin * rin, i, j, wanted, unused));
      });
    }
    for (std::size_t cell : dirty) {
      const int i = static_cast<int>(cell % static_cast<std::size_t>(W_));
      const int j = static_cast<int>(cell / static_cast<std::size_t>(W_));
      while (mask_[cell] != kFull) {
        const int bit = std::countr_zero(static_cast<std::uint16_t>(~mask_[cell]));
        const int sx = bit & 3, sy = bit >> 2;
        const Sub s{i + sx * 0.25, j + sy * 0.25, i + (sx + 1) * 0.25, j + (sy + 1) * 0.25};
        placeFor(s, i, j);
      }
    }
    return removed.size();
  }

 private:
  Vec2 point(int X, int Y) const { return {X * 0.5, Y * 0.5}; }
  double D(int X, int Y) const { return dist_.distance(X, Y); }
  /// The largest radius a disk at (X, Y) may have: D + the field's tolerance there.
  double Rmax(int X, int Y) const { return D(X, Y) + field_.at(point(X, Y), D(X, Y)); }

  bool feasible(int X, int Y, const Sub& s) const {
    const double r = Rmax(X, Y) - eps_;
    return r > 0.0 && farCorner2(point(X, Y), s) <= r * r;
  }

  /// Exact D at an arbitrary point by scanning the free cells around it (used only for the
  /// fallback disk at a sub-square's centre). `bound` is an upper bound of D(p).
  double exactD(Vec2 p, double bound) const {
    const int i0 = std::max(0, static_cast<int>(std::floor(p.x - bound)) - 1);
    const int i1 = std::min(W_ - 1, static_cast<int>(std::floor(p.x + bound)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::floor(p.y - bound)) - 1);
    const int j1 = std::min(H_ - 1, static_cast<int>(std::floor(p.y + bound)) + 1);
    double best2 = bound * bound;
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        if (blocked_[static_cast<std::size_t>(j) * W_ + i]) continue;
        const double dx = std::max({i - p.x, 0.0, p.x - (i + 1.0)});
        const double dy = std::max({j - p.y, 0.0, p.y - (j + 1.0)});
        best2 = std::min(best2, dx * dx + dy * dy);
      }
    }
    return std::sqrt(best2);
  }

  /// Visits the grid cells the closed disk (p, r) may touch that still need covering:
  /// fn(cell index, i, j).
  template <typename Fn>
  void forCells(Vec2 p, double r, Fn&& fn) const {
    forAllCells(p, r, [&](std::size_t c, int i, int j) {
      if (mask_[c] != kFull) fn(c, i, j);
    });
  }

  /// Visits every grid cell the closed disk (p, r) may touch: fn(cell index, i, j).
  template <typename Fn>
  void forAllCells(Vec2 p, double r, Fn&& fn) const {
    const int j0 = std::max(0, static_cast<int>(std::floor(p.y - r)));
    const int j1 = std::min(H_ - 1, static_cast<int>(std::floor(p.y + r)));
    for (int j = j0; j <= j1; ++j) {
      const double dy = p.y < j ? j - p.y : (p.y > j + 1.0 ? p.y - (j + 1.0) : 0.0);
      const double hw2 = r * r - dy * dy;
      if (hw2 < 0.0) continue;
      const double hw = std::sqrt(hw2);
      const int i0 = std::max(0, static_cast<int>(std::floor(p.x - hw)));
      const int i1 = std::min(W_ - 1, static_cast<int>(std::floor(p.x + hw)));
      for (int i = i0; i <= i1; ++i) fn(static_cast<std::size_t>(j) * W_ + i, i, j);
    }
  }

  /// The sub-squares of cell (i, j) the disk (p, rin2 = (R - eps)^2) contains, as a mask, and
  /// the largest squared corner distance among those of them in `wanted`.
  std::uint16_t contained(Vec2 p, double rin2, int i, int j, std::uint16_t wanted,
                          double& max2) const {
    double dx2[5], dy2[5];
    for (int a = 0; a < 5; ++a) {
      const double dx = i + a * 0.25 - p.x, dy = j + a * 0.25 - p.y;
      dx2[a] = dx * dx;
      dy2[a] = dy * dy;
    }
    // Whole cell first: the four outer corners.
    const double cmax = std::max(dx2[0], dx2[4]) + std::max(dy2[0], dy2[4]);
    if (cmax <= rin2 && wanted == kFull) {
      max2 = std::max(max2, cmax);
      return kFull;
    }
    std::uint16_t in = 0;
    for (int sy = 0; sy < 4; ++sy) {
      for (int sx = 0; sx < 4; ++sx) {
        const int bit = sy * 4 + sx;
        if (!(wanted >> bit & 1u)) continue;
        const double m = std::max(dx2[sx], dx2[sx + 1]) + std::max(dy2[sy], dy2[sy + 1]);
        if (m <= rin2) {
          in |= static_cast<std::uint16_t>(1u << bit);
          max2 = std::max(max2, m);
        }
      }
    }
    return in;
  }

  /// Still uncovered sub-squares the disk would cover: those of cell `own` count first
  /// (a cell left partly covered costs another disk later), then all of them.
  long long score(Vec2 p, double r, std::size_t own) const {
    const double rin = r - eps_;
    if (rin <= 0.0) return 0;
    const double rin2 = rin * rin;
    long long n = 0;
    forCells(p, rin, [&](std::size_t c, int i, int j) {
      double m = 0.0;
      const std::uint16_t wanted = static_cast<std::uint16_t>(~mask_[c]);
      const int k = std::popcount(static_cast<std::uint16_t>(contained(p, rin2, i, j, wanted, m)));
      n += c == own ? k * (1LL << 40) + k : k;
    });
    return n;
  }

  /// Marks what the disk covers and records it with its radius shrunk to that need.
  void place(Vec2 p, double r, double d) {
    const double rin = r - eps_;
    const double rin2 = rin * rin;
    double max2 = 0.0;
    forCells(p, rin, [&](std::size_t c, int i, int j) {
      const std::uint16_t wanted = static_cast<std::uint16_t>(~mask_[c]);
      const std::uint16_t in = contained(p, rin2, i, j, wanted, max2);
      mask_[c] = static_cast<std::uint16_t>(mask_[c] | in);
    });
    placed_.push_back({p, std::min(r, std::sqrt(max2) + eps_), d});
  }

  void placeFor(const Sub& s, int i, int j) {
    const Vec2 sc = s.centre();
    auto away2 = [&](int X, int Y) {
      const Vec2 q = point(X, Y);
      return (q.x - sc.x) * (q.x - sc.x) + (q.y - sc.y) * (q.y - sc.y);
    };
    // Start: the best feasible lattice point of the cell (largest D, then farthest from s).
    int bx = -1, by = -1;
    for (int Y = 2 * j; Y <= 2 * j + 2; ++Y) {
      for (int X = 2 * i; X <= 2 * i + 2; ++X) {
        if (!feasible(X, Y, s)) continue;
        if (bx < 0 || D(X, Y) > D(bx, by) ||
            (D(X, Y) == D(bx, by) && away2(X, Y) > away2(bx, by))) {
          bx = X;
          by = Y;
        }
      }
    }
    if (bx < 0) {
      // Small tolerances: a disk at the sub-square's own centre (D >= 1/8 there, so with
      // tol >= kMinCoverToleranceCells it contains the sub-square's half-diagonal of 0.177).
      const double bound = D(2 * i + 1, 2 * j + 1) + 0.5;
      const double d = exactD(sc, bound);
      place(sc, d + field_.at(sc, d), d);
      return;
    }
    // Ascent along increasing D while the disk still contains s.
    path_.clear();
    path_.push_back({bx, by});
    for (;;) {
      const auto [X, Y] = path_.back();
      int nxb = -1, nyb = -1;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int qx = X + dx, qy = Y + dy;
          if (qx < 0 || qy < 0 || qx >= dist_.nx() || qy >= dist_.ny()) continue;
          if (D(qx, qy) <= D(X, Y) || !feasible(qx, qy, s)) continue;
          if (nxb < 0 || D(qx, qy) > D(nxb, nyb) ||
              (D(qx, qy) == D(nxb, nyb) && away2(qx, qy) > away2(nxb, nyb))) {
            nxb = qx;
            nyb = qy;
          }
        }
      }
      if (nxb < 0) break;
      path_.push_back({nxb, nyb});
    }
    // Candidates: the ascent's end, the pushes of points along it, and the cell's own feasible
    // lattice points (the centre often finishes a partly covered cell in one disk).
    cand_.clear();
    cand_.push_back(path_.back());
    for (int Y = 2 * j; Y <= 2 * j + 2; ++Y) {
      for (int X = 2 * i; X <= 2 * i + 2; ++X) {
        if ((X == 2 * i + 1 && Y == 2 * j + 1) || D(X, Y) + tol_ <= kSmallDisk) {
          if (feasible(X, Y, s)) cand_.push_back({X, Y});
        }
      }
    }
    for (std::size_t k = path_.size() - 1;; k /= 2) {
      cand_.push_back(push(path_[k], s, sc));
      if (k == 0) break;
    }
    std::sort(cand_.begin(), cand_.end());
    cand_.erase(std::unique(cand_.begin(), cand_.end()), cand_.end());
    long long best = -1;
    double best_r = 0.0;
    std::pair<int, int> best_p{};
    const std::size_t own = static_cast<std::size_t>(j) * W_ + i;
    for (const auto& [X, Y] : cand_) {
      const double r = Rmax(X, Y);
      const long long n = score(point(X, Y), r, own);
      if (n > best || (n == best && r > best_r)) {
        best = n;
        best_r = r;
        best_p = {X, Y};
      }
    }
    place(point(best_p.first, best_p.second), best_r, D(best_p.first, best_p.second));
  }

  /// Moves the centre forward in scan order (up, or right within the row) while the disk
  /// still contains s and the centre gets farther from s.
  std::pair<int, int> push(std::pair<int, int> start, const Sub& s, Vec2 sc) const {
    auto away2 = [&](int X, int Y) {
      const Vec2 q = point(X, Y);
      return (q.x - sc.x) * (q.x - sc.x) + (q.y - sc.y) * (q.y - sc.y);
    };
    auto [X, Y] = start;
    static constexpr int kSteps[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (;;) {
      int bx = -1, by = -1;
      double bd = away2(X, Y);
      for (int k = 0; k < 4; ++k) {
        const int qx = X + kSteps[k][0], qy = Y + kSteps[k][1];
        if (qx < 0 || qy < 0 || qx >= dist_.nx() || qy >= dist_.ny()) continue;
        const double a = away2(qx, qy);
        if (a <= bd || !feasible(qx, qy, s)) continue;
        bd = a;
        bx = qx;
        by = qy;
      }
      if (bx < 0) return {X, Y};
      X = bx;
      Y = by;
    }
  }

  int W_, H_;
  const std::vector<std::uint8_t>& blocked_;
  const HalfLatticeDistance& dist_;
  const ToleranceField& field_;
  double tol_, eps_;
  std::vector<std::uint16_t> mask_;
  std::vector<Placed> placed_;
  std::vector<std::pair<int, int>> path_, cand_;
};

/// Passage repair. The reference notion of "the robot fits" is a free cell whose centre's
/// exact clearance is at least the robot radius rc (the traversable cells T; 8-connected, no
/// corner cutting). A traversable cell whose centre lies within r + rc of a disk is *lost*
/// to the circles. A connected region of lost cells that touches two or more components of
/// the kept traversable cells is a passage the circles closed although the robot fits: the
/// free cells around it get a lower tolerance and the disks reaching into them beyond it are
/// replaced (Coverer::recover). Repeated with tol/2, tol/4, ... down to the minimum.
struct RepairOutcome {
  std::size_t passages_closed = 0;        ///< found in the first check
  std::size_t passages_still_closed = 0;  ///< left after the last pass
};

RepairOutcome repairPassages(Coverer& cov, ToleranceField& field,
                             const std::vector<std::uint8_t>& blocked, int W, int H, double rc) {
  RepairOutcome out;
  const std::size_t n = blocked.size();
  const double tol = field.tol();
  // Clearance of every cell centre: the blocked squares and the grid's edge.
  std::vector<float> clearance = detail::centreDistanceToCells(
      static_cast<std::uint32_t>(W), static_cast<std::uint32_t>(H), blocked);
  std::vector<std::uint8_t> traversable(n, 0);
  bool any = false;
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * W + i;
      if (blocked[k]) continue;
      const double edge = std::min({i + 0.5, W - i - 0.5, j + 0.5, H - j - 0.5});
      const double c = std::min<double>(clearance[k], edge);
      clearance[k] = static_cast<float>(c);
      traversable[k] = c + 1e-6 >= rc;
      any |= traversable[k] != 0;
    }
  }
  if (!any) return out;
  std::vector<std::uint8_t> lost(n);
  std::vector<std::uint32_t> label(n);
  std::vector<std::size_t> stack, region;
  auto inSet = [&](const std::vector<std::uint8_t>& set, int i, int j) {
    return i >= 0 && j >= 0 && i < W && j < H && set[static_cast<std::size_t>(j) * W + i];
  };
  constexpr int kMaxPasses = 4;
  for (int pass = 0;; ++pass) {
    // Lost cells: centres within r + rc of a live disk.
    std::fill(lost.begin(), lost.end(), 0);
    for (const Placed& c : cov.placed()) {
      if (!c.alive) continue;
      const double reach = c.r + rc;
      const int j0 = std::max(0, static_cast<int>(std::floor(c.p.y - reach - 0.5)));
      const int j1 = std::min(H - 1, static_cast<int>(std::floor(c.p.y + reach - 0.5)) + 1);
      for (int j = j0; j <= j1; ++j) {
        const double dy = j + 0.5 - c.p.y;
        const double hw2 = reach * reach - dy * dy;
        if (hw2 < 0.0) continue;
        const double hw = std::sqrt(hw2);
        const int i0 = std::max(0, static_cast<int>(std::ceil(c.p.x - hw - 0.5)));
        const int i1 = std::min(W - 1, static_cast<int>(std::floor(c.p.x + hw - 0.5)));
        for (int i = i0; i <= i1; ++i) {
          const std::size_t k = static_cast<std::size_t>(j) * W + i;
          if (traversable[k]) lost[k] = 1;
        }
      }
    }
    // Components of the kept traversable cells (8-connected, no corner cutting).
    std::vector<std::uint8_t> kept(n);
    for (std::size_t k = 0; k < n; ++k) kept[k] = traversable[k] && !lost[k];
    std::fill(label.begin(), label.end(), 0);
    std::uint32_t labels = 0;
    auto neighbours = [&](const std::vector<std::uint8_t>& within, int i, int j, auto&& fn) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0) continue;
          if (!inSet(within, i + di, j + dj)) continue;
          if (di != 0 && dj != 0 && (!inSet(within, i + di, j) || !inSet(within, i, j + dj)))
            continue;
          fn(static_cast<std::size_t>(j + dj) * W + (i + di));
        }
      }
    };
    for (std::size_t seed = 0; seed < n; ++seed) {
      if (!kept[seed] || label[seed] != 0) continue;
      label[seed] = ++labels;
      stack.assign(1, seed);
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        neighbours(kept, static_cast<int>(c % W), static_cast<int>(c / W), [&](std::size_t m) {
          if (label[m] == 0) {
            label[m] = labels;
            stack.push_back(m);
          }
        });
      }
    }
    // Lost regions touching two or more kept components.
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<std::size_t> bridges;
    std::size_t closed = 0;
    for (std::size_t seed = 0; seed < n; ++seed) {
      if (!lost[seed] || seen[seed]) continue;
      seen[seed] = 1;
      stack.assign(1, seed);
      region.clear();
      std::uint32_t first = 0;
      bool two = false;
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        region.push_back(c);
        neighbours(traversable, static_cast<int>(c % W), static_cast<int>(c / W),
                   [&](std::size_t m) {
                     if (lost[m]) {
                       if (!seen[m]) {
                         seen[m] = 1;
                         stack.push_back(m);
                       }
                     } else if (label[m] != 0) {
                       if (first == 0) {
                         first = label[m];
                       } else if (label[m] != first) {
                         two = true;
                       }
                     }
                   });
      }
      if (two) {
        ++closed;
        bridges.insert(bridges.end(), region.begin(), region.end());
      }
    }
    if (pass == 0) out.passages_closed = closed;
    out.passages_still_closed = closed;
    if (closed == 0 || pass == kMaxPasses) break;
    // Lower the tolerance around the closed passages: halve it per pass, down to the minimum.
    const double level = std::max(kMinCoverToleranceCells, tol / static_cast<double>(2 << pass));
    const double zone = rc + tol + 1.5;
    const int z = static_cast<int>(std::ceil(zone));
    for (std::size_t b : bridges) {
      const int bi = static_cast<int>(b % W), bj = static_cast<int>(b / W);
      for (int j = std::max(0, bj - z); j <= std::min(H - 1, bj + z); ++j) {
        for (int i = std::max(0, bi - z); i <= std::min(W - 1, bi + z); ++i) {
          const std::size_t k = static_cast<std::size_t>(j) * W + i;
          if (blocked[k]) continue;
          const double dx = i - bi, dy = j - bj;
          if (dx * dx + dy * dy <= zone * zone) field.lower(k, level);
        }
      }
    }
    field.finish();
    if (cov.recover() == 0 && level <= kMinCoverToleranceCells) break;
  }
  return out;
}

}  // namespace

Result<GridCover> coverGrid(const OccupancyGrid& grid, const GridCoverOptions& options) {
  using detail::numberText;
  const auto t0 = std::chrono::steady_clock::now();
  if (Status s = validateGrid(grid); !s) return s;
  const double res = grid.resolution;
  if (!std::isfinite(options.robot_radius) || options.robot_radius < 0.0) {
    return Status{StatusCode::InvalidOption, "robot_radius: must be finite and >= 0 (got " +
                                                 numberText(options.robot_radius) + ")"};
  }
  if (!std::isfinite(options.tolerance) || options.tolerance < 0.0) {
    return Status{StatusCode::InvalidOption,
                  "tolerance: must be finite and >= 0 (got " + numberText(options.tolerance) + ")"};
  }
  const double tol_cells = options.tolerance == 0.0 ? 0.5 : options.tolerance / res;
  if (tol_cells < kMinCoverToleranceCells) {
    return Status{StatusCode::InvalidOption,
                  "tolerance: must be at least " + numberText(kMinCoverToleranceCells) +
                      " cells = " + numberText(kMinCoverToleranceCells * res) + " (got " +
                      numberText(options.tolerance) + ")"};
  }

  GridCover out;
  out.map.name = options.name;
  out.map.bounds = grid.extent();
  out.map.robot_radius = options.robot_radius;
  GridCoverStats& st = out.stats;
  const GridCounts counts = countCells(grid);
  st.cells = grid.cells.size();
  st.occupied_cells = counts.occupied;
  st.unknown_cells = counts.unknown;
  st.blocked_cells = counts.blocked(options.unknown);
  st.free_cells = st.cells - st.blocked_cells;
  st.tolerance = tol_cells * res;

  std::vector<std::uint8_t> blocked(grid.cells.size());
  for (std::size_t k = 0; k < blocked.size(); ++k) {
    const CellState s = grid.cells[k];
    blocked[k] = s == CellState::Occupied ||
                 (s == CellState::Unknown && options.unknown == UnknownPolicy::Obstacle);
  }
  auto toWorld = [&](Vec2 p, double r) {
    return Circle{grid.origin.x + p.x * res, grid.origin.y + p.y * res, r * res};
  };
  if (st.blocked_cells == st.cells) {
    // No free cell: one disk around the whole grid (it cannot intrude into free space).
    const double w = grid.width, h = grid.height;
    out.map.circles.push_back(
        toWorld({w / 2, h / 2}, std::hypot(w, h) / 2 + tuning::kCoverMarginCells));
  } else if (st.blocked_cells > 0) {
    const detail::HalfLatticeDistance dist(grid.width, grid.height, blocked);
    ToleranceField field(static_cast<int>(grid.width), static_cast<int>(grid.height), tol_cells);
    Coverer cov(grid, blocked, dist, field);
    cov.run(options.progress);
    const RepairOutcome repair =
        repairPassages(cov, field, blocked, static_cast<int>(grid.width),
                       static_cast<int>(grid.height), options.robot_radius / res);
    st.passages_tightened = repair.passages_closed;
    st.passages_still_closed = repair.passages_still_closed;
    out.map.circles.reserve(cov.placed().size());
    double max_intrusion = 0.0;
    for (const Placed& c : cov.placed()) {
      if (!c.alive) continue;
      out.map.circles.push_back(toWorld(c.p, c.r));
      max_intrusion = std::max(max_intrusion, c.r - c.d);
    }
    st.max_intrusion = max_intrusion * res;
  }
  if (options.progress) options.progress(1.0);
  st.circles = out.map.circles.size();
  st.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace hppm::common
