// Planning on an imported occupancy grid (grid_map.hpp): cover + prepared circles, the exact
// grid check as the final judge, a separation proof on the grid, start/goal escapes from the
// cover's tolerance band and grid-side shortening.
#include "hppm/common/grid_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>
#include <optional>

#include "core/number_text.hpp"
#include "grid/distance_transform.hpp"

namespace hppm::common {

using detail::numberText;

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string pointText(Vec2 p) {
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "(" + std::string.
  std::string s(1, '(');
  s += numberText(p.x);
  s += ", ";
  s += numberText(p.y);
  s += ')';
  return s;
}

/// The nearest circle-free point around p (rings of growing radius, up to `reach`) that a
/// grid-checked segment joins to p. nullopt when there is none.
std::optional<Vec2> escapeFromBand(const GridMap& map, Vec2 p, double reach, double step) {
  const double r = map.robotRadius();
  for (double rho = step; rho <= reach + 1e-12; rho += step) {
    const int n = std::max(16, static_cast<int>(std::ceil(2.0 * std::numbers::pi * rho / step)));
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * std::numbers::pi * k / n;
      const Vec2 q{p.x + rho * std::cos(a), p.y + rho * std::sin(a)};
      if (map.prepared().isFree(q) && map.checker().segmentFree(p, q, r)) return q;
    }
  }
  return std::nullopt;
}

/// Greedy shortcut with the grid check: from each kept vertex, jump to the farthest later
/// vertex a grid-free segment reaches.
Polyline shortenOnGrid(const GridChecker& checker, const Polyline& path, double r,
                       const StopCondition& stop) {
  constexpr std::size_t kMaxVertices = 400;  // O(n^2) checks at worst
  if (path.size() <= 2 || path.size() > kMaxVertices) return path;
  Polyline out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = path.size() - 1;
    if (stop.check() != StatusCode::Ok) j = i + 1;
    while (j > i + 1 && !checker.segmentFree(path[i], path[j], r)) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

/// Pulls a grid-free path tighter on the grid itself (the circles reach up to the tolerance
/// into free space, so a path planned on them keeps that much further from corners than the
/// robot radius needs). Two sweeps over the interior vertices: each vertex slides towards one
/// of four targets (the nearest point of the chord of its neighbours, the chord's midpoint,
/// either neighbour) as far as the exact grid check allows (8 bisection steps), keeping the
/// move that shortens the path most; then vertices whose neighbours see each other are
/// dropped. The sum of the two segment lengths is convex along each of those lines and no
/// larger at the target than at the vertex, so every accepted move shortens the path, and
/// every segment it keeps passed the grid check. Deterministic. bench_real_maps: the median
/// length over bent queries drops from 1.009-1.018 to 1.001-1.003 x the taut grid reference,
/// for 0.1-0.5 ms.
Polyline tautenOnGrid(const GridChecker& checker, Polyline p, double r, const StopCondition& stop) {
  constexpr std::size_t kMaxVertices = 400;
  constexpr int kSweeps = 2, kBisections = 8;
  if (p.size() <= 2 || p.size() > kMaxVertices) return p;
  auto free = [&](Vec2 a, Vec2 b) { return checker.segmentFree(a, b, r); };
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      if (stop.check() != StatusCode::Ok) return p;
      const Vec2 a = p[i - 1], b = p[i + 1], v = p[i];
      const Vec2 ab = b - a;
      const double l2 = dot(ab, ab);
      const double t = l2 > 0.0 ? std::clamp(dot(v - a, ab) / l2, 0.0, 1.0) : 0.0;
      const Vec2 targets[4] = {a + t * ab, a + 0.5 * ab, a, b};
      auto cost = [&](Vec2 q) { return distance(a, q) + distance(q, b); };
      double best_cost = cost(v);
      Vec2 best = v;
      for (const Vec2 target : targets) {
        double lo = 0.0, hi = 1.0;
        for (int k = 0; k < kBisections; ++k) {
          const double mid = 0.5 * (lo + hi);
          const Vec2 q = v + mid * (target - v);
          if (free(a, q) && free(q, b)) {
            lo = mid;
          } else {
            hi = mid;
          }
        }
        const Vec2 q = v + lo * (target - v);
        if (lo > 0.0 && cost(q) < best_cost) {
          best_cost = cost(q);
          best = q;
        }
      }
      p[i] = best;
    }
  }
  Polyline out{p.front()};
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    if (!free(out.back(), p[i + 1])) out.push_back(p[i]);
  }
  out.push_back(p.back());
  return out;
}

}  // namespace

Result<std::shared_ptr<const GridMap>> GridMap::build(OccupancyGrid grid,
                                                      const GridMapOptions& options) {
  if (Status s = validateGrid(grid); !s) return s;
  if (!std::isfinite(options.robot_radius) || options.robot_radius < 0.0) {
    return Status{StatusCode::InvalidOption, "robot_radius: must be finite and >= 0 (got " +
                                                 numberText(options.robot_radius) + ")"};
  }
  GridCoverOptions co;
  co.unknown = options.unknown;
  co.tolerance = options.tolerance;
  co.robot_radius = options.robot_radius;
  co.name = options.name;
  co.progress = options.progress;
  auto cover = coverGrid(grid, co);
  if (!cover) return cover.status();
  auto prepared = PreparedMap::build(cover.value().map);
  if (!prepared) return prepared.status();

  std::shared_ptr<GridMap> m(new GridMap());
  m->stats_ = cover.value().stats;
  m->prepared_ = std::move(prepared).value();
  m->checker_ = GridChecker(grid, options.unknown);
  m->robot_radius_ = options.robot_radius;
  m->unknown_ = options.unknown;

  // Free-space components at the robot radius (over-approximation, see the header).
  const int W = static_cast<int>(grid.width), H = static_cast<int>(grid.height);
  std::vector<std::uint8_t> is_free(grid.cells.size());
  for (std::size_t k = 0; k < grid.cells.size(); ++k) {
    const CellState s = grid.cells[k];
    is_free[k] = !(s == CellState::Occupied ||
                   (s == CellState::Unknown && options.unknown == UnknownPolicy::Obstacle));
  }
  // Exact distance from every cell centre to the blocked squares.
  std::vector<std::uint8_t> blocked(is_free.size());
  for (std::size_t k = 0; k < is_free.size(); ++k) blocked[k] = !is_free[k];
  const std::vector<float> to_blocked =
      detail::centreDistanceToCells(grid.width, grid.height, blocked);
  const double rc = options.robot_radius / grid.resolution;
  // A point of the cell is at most half a diagonal from the centre (1-Lipschitz); float
  // rounding of the distance is far below the 1e-6 slack.
  const double half_diagonal = std::sqrt(0.5) + 1e-6;
  std::vector<std::uint8_t> possible(is_free.size(), 0);
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * W + i;
      if (!is_free[k]) continue;
      const double db = to_blocked[k];
      const double de = std::min({i + 0.5, W - i - 0.5, j + 0.5, H - j - 0.5});
      possible[k] = std::min(db + half_diagonal, de + 0.5 + 1e-6) >= rc;
    }
  }
  m->component_.assign(is_free.size(), 0);
  std::uint32_t label = 0;
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < possible.size(); ++seed) {
    if (!possible[seed] || m->component_[seed] != 0) continue;
    ++label;
    m->component_[seed] = label;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      const int ci = static_cast<int>(c % W), cj = static_cast<int>(c / W);
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int ni = ci + di, nj = cj + dj;
          if (ni < 0 || nj < 0 || ni >= W || nj >= H) continue;
          const std::size_t n = static_cast<std::size_t>(nj) * W + ni;
          if (possible[n] && m->component_[n] == 0) {
            m->component_[n] = label;
            stack.push_back(n);
          }
        }
      }
    }
  }
  m->grid_ = std::move(grid);
  return std::shared_ptr<const GridMap>(std::move(m));
}

int GridMap::componentsAt(Vec2 p, std::uint32_t out[4]) const noexcept {
  const double u = (p.x - grid_.origin.x) / grid_.resolution;
  const double v = (p.y - grid_.origin.y) / grid_.resolution;
  int n = 0;
  const long long i0 = static_cast<long long>(std::floor(u)),
                  j0 = static_cast<long long>(std::floor(v));
  // A point on a cell edge or corner lies in every cell sharing it.
  for (long long j = j0 - (v == static_cast<double>(j0) ? 1 : 0); j <= j0; ++j) {
    for (long long i = i0 - (u == static_cast<double>(i0) ? 1 : 0); i <= i0; ++i) {
      if (i < 0 || j < 0 || i >= grid_.width || j >= grid_.height) continue;
      out[n++] =
          component_[static_cast<std::size_t>(j) * grid_.width + static_cast<std::size_t>(i)];
    }
  }
  return n;
}

bool GridMap::provablySeparated(Vec2 a, Vec2 b) const noexcept {
  std::uint32_t la[4], lb[4];
  const int na = componentsAt(a, la), nb = componentsAt(b, lb);
  for (int x = 0; x < na; ++x) {
    if (la[x] == 0) continue;
    for (int y = 0; y < nb; ++y) {
      if (la[x] == lb[y]) return false;
    }
  }
  return true;
}

Status validateGridRequest(const GridMap& map, const PlanRequest& request) {
  if (Status s = validateOptions(request.options); !s) return s;
  const double r = map.robotRadius();
  const struct {
    const char* name;
    Vec2 p;
    StatusCode code;
  } points[] = {{"start", request.start, StatusCode::StartNotFree},
                {"goal", request.goal, StatusCode::GoalNotFree}};
  for (const auto& pt : points) {
    if (!std::isfinite(pt.p.x) || !std::isfinite(pt.p.y)) {
      return {StatusCode::InvalidRequest,
              std::string(pt.name) + ": must be finite (got " + pointText(pt.p) + ")"};
    }
  }
  for (const auto& pt : points) {
    if (map.checker().pointFree(pt.p, r)) continue;
    const double c = map.checker().clearance(pt.p, 2.0 * r + map.grid().resolution);
    return {pt.code, std::string(pt.name) + " " + pointText(pt.p) +
                         " is not free on the grid: clearance " + numberText(c) +
                         " to the nearest blocked cell or the grid's edge, robot radius " +
                         numberText(r)};
  }
  return Status::ok();
}

PlanResult planOnGrid(const GridMap& map, const PlanRequest& request, const StopCondition& stop,
                      TaskExecutor& executor) {
  const auto t0 = Clock::now();
  PlanResult res;
  res.strategy = request.options.strategy;
  auto finish = [&]() -> PlanResult {
    res.time_ms = msSince(t0);
    if (res.status != StatusCode::Ok) {
      res.path.clear();
      res.length = 0.0;
    }
    return std::move(res);
  };
  try {
    if (Status s = validateGridRequest(map, request); !s) {
      res.status = s.code();
      res.message = s.message();
      return finish();
    }
    const double r = map.robotRadius();
    const Vec2 a = request.start, b = request.goal;
    if (map.checker().segmentFree(a, b, r)) {
      res.status = StatusCode::Ok;
      res.path = {a, b};
      res.length = distance(a, b);
      SubmapStats s;
      s.start = a;
      s.goal = b;
      s.length = res.length;
      res.submaps.push_back(s);
      return finish();
    }
    if (map.provablySeparated(a, b)) {
      res.status = StatusCode::NoPath;
      res.message = "start and goal lie in different free regions of the grid at robot radius " +
                    numberText(r) + " (proved on the grid)";
      return finish();
    }
    // Escapes from the tolerance band.
    const double tol = map.coverStats().tolerance;
    const double step = std::max(tol / 4.0, 1e-9);
    const double reach = 3.0 * tol + map.grid().resolution;
    // An end inside the cover moves to the nearest circle-free point; false when none is in reach.
    auto escaped = [&](Vec2 p, const char* which, Vec2& out) {
      out = p;
      if (map.prepared().isFree(p)) return true;
      const auto e = escapeFromBand(map, p, reach, step);
      if (!e) {
        res.status = StatusCode::Failed;
        res.message = std::string(which) + " " + pointText(p) +
                      " is free on the grid but inside the circle cover, and no circle-free "
                      "point within " +
                      numberText(reach) + " can be reached; a smaller tolerance may help";
        return false;
      }
      out = *e;
      return true;
    };
    Vec2 ea, eb;
    if (!escaped(a, "start", ea) || !escaped(b, "goal", eb)) return finish();
    PlanResult sub = plan(map.prepared(), {ea, eb, request.options}, stop, executor);
    res.steps = sub.steps;
    res.strategy = sub.strategy;
    res.submaps = std::move(sub.submaps);
    res.failed_tracks = std::move(sub.failed_tracks);
    if (sub.status == StatusCode::NoPath) {
      res.status = StatusCode::Failed;
      res.message = "the circle cover separates start and goal (" + sub.message +
                    "), but the grid does not prove it: a passage narrower than the cover's "
                    "tolerance " +
                    numberText(tol) + " may connect them; a smaller tolerance may help";
      return finish();
    }
    if (sub.status != StatusCode::Ok) {
      res.status = sub.status;
      res.message = std::move(sub.message);
      return finish();
    }
    Polyline path;
    path.reserve(sub.path.size() + 2);
    if (!(ea == a)) path.push_back(a);
    path.insert(path.end(), sub.path.begin(), sub.path.end());
    if (!(eb == b)) path.push_back(b);
    path = shortenOnGrid(map.checker(), path, r, stop);
    path = tautenOnGrid(map.checker(), std::move(path), r, stop);
    path.front() = a;
    path.back() = b;
    if (Status s = map.checker().checkPath(path, r); !s) {
      res.status = StatusCode::Internal;
      res.message =
          "a planned path failed the exact grid check (a bug; please report it): " + s.message();
      return finish();
    }
    res.status = StatusCode::Ok;
    res.path = std::move(path);
    res.length = polylineLength(res.path);
    return finish();
  } catch (const std::exception& e) {
    res.status = StatusCode::Internal;
    res.message = std::string("grid planning threw: ") + e.what();
  } catch (...) {
    res.status = StatusCode::Internal;
    res.message = "grid planning threw a non-standard exception";
  }
  return finish();
}

}  // namespace hppm::common
