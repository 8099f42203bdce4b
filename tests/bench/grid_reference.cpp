// The grid planner reference (see grid_reference.hpp).
#include "grid_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace hppm::bench {

using common::Polyline;
using common::Vec2;

GridReference::GridReference(const common::OccupancyGrid& grid, common::UnknownPolicy policy,
                             double robot_radius)
    : w_(grid.width),
      h_(grid.height),
      res_(grid.resolution),
      r_(robot_radius),
      origin_(grid.origin),
      checker_(grid, policy) {
  // Brute force: for each free cell, scan the blocked cells whose squares could lie within the
  // radius of its centre (in cells).
  const double rc = robot_radius / res_;
  const long long reach = static_cast<long long>(std::ceil(rc)) + 1;
  ok_.assign(static_cast<std::size_t>(w_) * h_, 0);
  for (std::uint32_t j = 0; j < h_; ++j) {
    for (std::uint32_t i = 0; i < w_; ++i) {
      if (grid.blocked(i, j, policy)) continue;
      const double cx = i + 0.5, cy = j + 0.5;
      if (std::min({cx, w_ - cx, cy, h_ - cy}) < rc) continue;
      bool free = true;
      for (long long b = static_cast<long long>(j) - reach;
           free && b <= static_cast<long long>(j) + reach; ++b) {
        for (long long a = static_cast<long long>(i) - reach;
             a <= static_cast<long long>(i) + reach; ++a) {
          if (a < 0 || b < 0 || a >= w_ || b >= h_) continue;
          if (!grid.blocked(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), policy))
            continue;
          const double dx = std::max({a - cx, 0.0, cx - (a + 1.0)});
          const double dy = std::max({b - cy, 0.0, cy - (b + 1.0)});
          if (dx * dx + dy * dy < rc * rc || (rc == 0.0 && dx == 0.0 && dy == 0.0)) {
            free = false;
            break;
          }
        }
      }
      ok_[static_cast<std::size_t>(j) * w_ + i] = free;
    }
  }
}

std::optional<Polyline> GridReference::plan(Vec2 start, Vec2 goal) const {
  if (!checker_.pointFree(start, r_) || !checker_.pointFree(goal, r_)) return std::nullopt;
  if (checker_.segmentFree(start, goal, r_)) return Polyline{start, goal};
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  auto cellOf = [&](Vec2 p, long long& i, long long& j) {
    i = static_cast<long long>(std::floor((p.x - origin_.x) / res_));
    j = static_cast<long long>(std::floor((p.y - origin_.y) / res_));
  };
  // Entry and exit cells: traversable cells of the 3 x 3 neighbourhood in sight.
  auto attach = [&](Vec2 p) {
    std::vector<std::pair<std::size_t, double>> out;
    long long pi, pj;
    cellOf(p, pi, pj);
    for (long long b = pj - 1; b <= pj + 1; ++b) {
      for (long long a = pi - 1; a <= pi + 1; ++a) {
        if (a < 0 || b < 0 || a >= w_ || b >= h_) continue;
        const auto i = static_cast<std::uint32_t>(a), j = static_cast<std::uint32_t>(b);
        if (!traversable(i, j)) continue;
        if (!checker_.segmentFree(p, centre(i, j), r_)) continue;
        out.push_back({static_cast<std::size_t>(j) * w_ + i, common::distance(p, centre(i, j))});
      }
    }
    return out;
  };
  const auto from = attach(start), to = attach(goal);
  if (from.empty() || to.empty()) return std::nullopt;
  std::vector<double> exit_cost(n, -1.0);
  for (const auto& [c, d] : to) exit_cost[c] = d;

  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> g(n, kInf);
  std::vector<std::uint32_t> parent(n, UINT32_MAX);
  const double gx = (goal.x - origin_.x) / res_, gy = (goal.y - origin_.y) / res_;
  auto heuristic = [&](std::size_t c) {
    const double dx = std::abs(static_cast<double>(c % w_) + 0.5 - gx);
    const double dy = std::abs(static_cast<double>(c / w_) + 0.5 - gy);
    // Octile distance to the goal point, minus the exit leg's slack: admissible.
    const double oct = std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
    return std::max(0.0, oct * res_ - 1.5 * std::sqrt(2.0) * res_);
  };
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const auto& [c, d] : from) {
    if (d < g[c]) {
      g[c] = d;
      parent[c] = UINT32_MAX;
      open.push({d + heuristic(c), c});
    }
  }
  double best = kInf;
  std::size_t best_cell = n;
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    if (f >= best) break;
    if (f > g[c] + heuristic(c) + 1e-12) continue;  // stale
    if (exit_cost[c] >= 0.0 && g[c] + exit_cost[c] < best) {
      best = g[c] + exit_cost[c];
      best_cell = c;
    }
    const long long ci = static_cast<long long>(c % w_), cj = static_cast<long long>(c / w_);
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const long long ni = ci + di, nj = cj + dj;
        if (ni < 0 || nj < 0 || ni >= w_ || nj >= h_) continue;
        if (!traversable(static_cast<std::uint32_t>(ni), static_cast<std::uint32_t>(nj))) continue;
        if (di != 0 && dj != 0 &&
            (!traversable(static_cast<std::uint32_t>(ci + di), static_cast<std::uint32_t>(cj)) ||
             !traversable(static_cast<std::uint32_t>(ci), static_cast<std::uint32_t>(cj + dj)))) {
          continue;
        }
        const std::size_t nc = static_cast<std::size_t>(nj) * w_ + static_cast<std::size_t>(ni);
        const double ng = g[c] + (di != 0 && dj != 0 ? std::sqrt(2.0) : 1.0) * res_;
        if (ng < g[nc]) {
          g[nc] = ng;
          parent[nc] = static_cast<std::uint32_t>(c);
          open.push({ng + heuristic(nc), nc});
        }
      }
    }
  }
  if (best_cell == n) return std::nullopt;
  Polyline cells;
  for (std::size_t c = best_cell; c != UINT32_MAX; c = parent[c]) {
    cells.push_back(centre(static_cast<std::uint32_t>(c % w_), static_cast<std::uint32_t>(c / w_)));
    if (parent[c] == UINT32_MAX) break;
  }
  std::reverse(cells.begin(), cells.end());
  Polyline path{start};
  path.insert(path.end(), cells.begin(), cells.end());
  path.push_back(goal);
  // Any-angle shortening with the exact grid check: forward greedy (extend each segment while
  // the next vertex stays in sight), then, once the polyline is short, the farthest vertex in
  // sight from each kept one, repeated to a fixed point.
  auto forward = [&](const Polyline& in) {
    Polyline out{in.front()};
    std::size_t i = 0;
    while (i + 1 < in.size()) {
      std::size_t j = i + 1;
      while (j + 1 < in.size() && checker_.segmentFree(in[i], in[j + 1], r_)) ++j;
      out.push_back(in[j]);
      i = j;
    }
    return out;
  };
  auto farthest = [&](const Polyline& in) {
    Polyline out{in.front()};
    std::size_t i = 0;
    while (i + 1 < in.size()) {
      std::size_t j = in.size() - 1;
      while (j > i + 1 && !checker_.segmentFree(in[i], in[j], r_)) --j;
      out.push_back(in[j]);
      i = j;
    }
    return out;
  };
  path = forward(path);
  for (int round = 0; round < 8 && path.size() <= 128; ++round) {
    Polyline out = farthest(path);
    if (out.size() == path.size()) break;
    path = std::move(out);
  }
  return path;
}

}  // namespace hppm::bench
