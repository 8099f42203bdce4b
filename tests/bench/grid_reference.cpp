// The grid planner reference (see grid_reference.hpp).
#include "grid_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace hppm::bench {

using common::dot;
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

// Entry and exit cells: traversable cells of the 3 x 3 neighbourhood in sight.
std::vector<std::pair<std::size_t, double>> GridReference::attach(Vec2 p) const {
  std::vector<std::pair<std::size_t, double>> out;
  const auto pi = static_cast<long long>(std::floor((p.x - origin_.x) / res_));
  const auto pj = static_cast<long long>(std::floor((p.y - origin_.y) / res_));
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
}

std::optional<Polyline> GridReference::plan(Vec2 start, Vec2 goal) const {
  if (!checker_.pointFree(start, r_) || !checker_.pointFree(goal, r_)) return std::nullopt;
  if (checker_.segmentFree(start, goal, r_)) return Polyline{start, goal};
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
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
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    const double f = open.top().first;
    const std::size_t c = open.top().second;
    open.pop();
    if (f >= best) break;
    if (f > g[c] + heuristic(c) + 1e-12) continue;  // stale
    if (exit_cost[c] >= 0.0 && g[c] + exit_cost[c] < best) {
      best = g[c] + exit_cost[c];
      best_cell = c;
    }
    forMoves(c, [&](std::size_t nc, bool diagonal) {
      const double ng = g[c] + (diagonal ? std::sqrt(2.0) : 1.0) * res_;
      if (ng < g[nc]) {
        g[nc] = ng;
        parent[nc] = static_cast<std::uint32_t>(c);
        open.push({ng + heuristic(nc), nc});
      }
    });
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

std::optional<Polyline> GridReference::thetaStar(Vec2 start, Vec2 goal) const {
  if (!checker_.pointFree(start, r_) || !checker_.pointFree(goal, r_)) return std::nullopt;
  if (checker_.segmentFree(start, goal, r_)) return Polyline{start, goal};
  const auto from = attach(start), to = attach(goal);
  if (from.empty() || to.empty()) return std::nullopt;
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  const std::size_t kStart = n;  // the start point as a parent
  constexpr std::size_t kNone = SIZE_MAX;
  std::vector<std::uint8_t> exits(n, 0);
  for (const auto& e : to) exits[e.first] = 1;
  auto pos = [&](std::size_t c) {
    return c == kStart
               ? start
               : centre(static_cast<std::uint32_t>(c % w_), static_cast<std::uint32_t>(c / w_));
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> g(n + 1, kInf);
  std::vector<std::size_t> parent(n + 1, kNone);
  std::vector<std::uint8_t> closed(n, 0);
  g[kStart] = 0.0;
  // Euclidean distance to the goal: a lower bound on any remaining path.
  auto h = [&](std::size_t c) { return common::distance(pos(c), goal); };
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const auto& [c, d] : from) {
    if (d < g[c]) {
      g[c] = d;
      parent[c] = kStart;
      open.push({d + h(c), c});
    }
  }
  double best = kInf;
  std::size_t best_parent = kNone;  // the vertex the goal is reached from
  while (!open.empty()) {
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    const double f = open.top().first;
    const std::size_t c = open.top().second;
    open.pop();
    if (f >= best) break;
    if (closed[c]) continue;
    closed[c] = 1;
    if (exits[c]) {
      // Path 2 of Theta*: straight from c's parent when in sight, else through c.
      const std::size_t p = parent[c];
      const double via_parent = g[p] + common::distance(pos(p), goal);
      if (via_parent < best && checker_.segmentFree(pos(p), goal, r_)) {
        best = via_parent;
        best_parent = p;
      }
      const double via_c = g[c] + common::distance(pos(c), goal);
      if (via_c < best) {
        best = via_c;
        best_parent = c;
      }
    }
    forMoves(c, [&](std::size_t nc, bool) {
      if (closed[nc]) return;
      const Vec2 np = pos(nc);
      const std::size_t p = parent[c];
      double ng = kInf;
      std::size_t npar = kNone;
      const double via_parent = g[p] + common::distance(pos(p), np);
      if (via_parent < g[nc] && checker_.segmentFree(pos(p), np, r_)) {
        ng = via_parent;
        npar = p;
      } else {
        ng = g[c] + common::distance(pos(c), np);
        npar = c;
      }
      if (ng < g[nc]) {
        g[nc] = ng;
        parent[nc] = npar;
        open.push({ng + h(nc), nc});
      }
    });
  }
  if (best_parent == kNone) return std::nullopt;
  Polyline path{goal};
  for (std::size_t c = best_parent; c != kNone; c = parent[c]) path.push_back(pos(c));
  std::reverse(path.begin(), path.end());
  return path;
}

Polyline GridReference::taut(Polyline path) const {
  if (path.size() <= 2) return path;
  auto free = [&](Vec2 a, Vec2 b) { return checker_.segmentFree(a, b, r_); };
  // Drops every vertex whose neighbours see each other (greedy, front to back).
  auto prune = [&](Polyline& p) {
    Polyline out{p.front()};
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      if (!free(out.back(), p[i + 1])) out.push_back(p[i]);
    }
    out.push_back(p.back());
    p = std::move(out);
  };
  // Slides vertex i towards a target as far as the grid check allows (bisection on the
  // fraction), trying four targets: the nearest point of the chord p[i-1] p[i+1], the chord's
  // midpoint and either neighbour. The sum of the two segment lengths is convex along each of
  // those lines and no larger at the target than at the vertex, so every accepted move
  // shortens the path; the move that shortens it most is kept. Sliding towards a neighbour lets
  // a vertex pressed against an obstacle move along its edge.
  auto slide = [&](Polyline& p, std::size_t i) {
    const Vec2 a = p[i - 1], b = p[i + 1], v = p[i];
    const Vec2 ab = b - a;
    const double l2 = dot(ab, ab);
    const double t = l2 > 0 ? std::clamp(dot(v - a, ab) / l2, 0.0, 1.0) : 0.0;
    const Vec2 targets[4] = {a + t * ab, a + 0.5 * ab, a, b};
    auto cost = [&](Vec2 q) { return common::distance(a, q) + common::distance(q, b); };
    double best_cost = cost(v);
    Vec2 best = v;
    for (const Vec2 target : targets) {
      auto at = [&](double s) { return v + s * (target - v); };
      double lo = 0.0;
      if (free(a, target) && free(target, b)) {
        lo = 1.0;
      } else {
        double hi = 1.0;
        for (int k = 0; k < 20; ++k) {
          const double mid = 0.5 * (lo + hi);
          const Vec2 q = at(mid);
          if (free(a, q) && free(q, b)) {
            lo = mid;
          } else {
            hi = mid;
          }
        }
      }
      if (lo > 0.0 && cost(at(lo)) < best_cost) {
        best_cost = cost(at(lo));
        best = at(lo);
      }
    }
    p[i] = best;
  };
  constexpr std::size_t kMaxVertices = 4096;
  double len = common::polylineLength(path);
  prune(path);
  for (int round = 0; round < 12; ++round) {
    // Split each segment longer than a cell at its midpoint so the path can bend round corners.
    if (path.size() < kMaxVertices) {
      Polyline split{path.front()};
      for (std::size_t i = 1; i < path.size(); ++i) {
        if (common::distance(path[i - 1], path[i]) > res_) {
          split.push_back(path[i - 1] + 0.5 * (path[i] - path[i - 1]));
        }
        split.push_back(path[i]);
      }
      path = std::move(split);
    }
    for (int sweep = 0; sweep < 8; ++sweep) {
      for (std::size_t i = 1; i + 1 < path.size(); ++i) slide(path, i);
    }
    prune(path);
    const double now = common::polylineLength(path);
    const bool settled = len - now <= 1e-7 * len;
    len = now;
    if (settled && round >= 3) break;
  }
  return path;
}

std::optional<Polyline> GridReference::shortest(Vec2 start, Vec2 goal) const {
  auto a = plan(start, goal);
  if (!a) return std::nullopt;
  Polyline best = taut(std::move(*a));
  if (auto b = thetaStar(start, goal)) {
    Polyline tb = taut(std::move(*b));
    if (common::polylineLength(tb) < common::polylineLength(best)) best = std::move(tb);
  }
  return best;
}

}  // namespace hppm::bench
