#include "goal_tolerance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hppm::server::ros2face {

namespace {

using common::Bounds;
using common::Circle;
using common::Vec2;

// Relative nudge off a circle boundary, and the absolute floor of it (map units).
constexpr double kNudgeRelative = 1e-9;
constexpr double kNudgeAbsolute = 1e-12;

Vec2 clampTo(const Bounds& b, Vec2 p) {
  return {std::clamp(p.x, b.min.x, b.max.x), std::clamp(p.y, b.min.y, b.max.y)};
}

double distanceToRect(const Bounds& b, Vec2 p) {
  return common::distance(p, clampTo(b, p));
}

// Intersections of circle (c, r) with the line x = v (vertical) or y = v (horizontal), each
// already moved off the circle along the line (moving it radially could leave the line, which
// is a bounds edge: the free side of such a vertex is along the edge).
void circleLine(const Circle& c, bool vertical, double v, std::vector<Vec2>& out) {
  const double d = vertical ? v - c.x : v - c.y;
  const double h2 = c.r * c.r - d * d;
  if (h2 < 0.0) return;
  const double h = std::sqrt(h2) + c.r * kNudgeRelative + kNudgeAbsolute;
  if (vertical) {
    out.push_back({v, c.y - h});
    out.push_back({v, c.y + h});
  } else {
    out.push_back({c.x - h, v});
    out.push_back({c.x + h, v});
  }
}

// Intersections of two circles.
void circleCircle(const Circle& a, const Circle& b, std::vector<Vec2>& out) {
  const Vec2 d{b.x - a.x, b.y - a.y};
  const double dist = common::norm(d);
  if (dist == 0.0 || dist > a.r + b.r || dist < std::abs(a.r - b.r)) return;
  const double along = (dist * dist + a.r * a.r - b.r * b.r) / (2.0 * dist);
  const double h = std::sqrt(std::max(0.0, a.r * a.r - along * along));
  const Vec2 u{d.x / dist, d.y / dist};
  const Vec2 m{a.x + along * u.x, a.y + along * u.y};
  out.push_back({m.x - h * u.y, m.y + h * u.x});
  out.push_back({m.x + h * u.y, m.y - h * u.x});
}

// Moves p off the circles whose rim it lies on or inside of, to 1e-9 of their radius
// outside. One circle: radially. Several (a vertex where rims cross): along the sum of their
// outward normals, far enough to clear each one, which is the free wedge's direction;
// pushing radially off one circle at a time could step back into the other when the
// circles overlap much. `always`: also a point a hair outside a rim (rounding) is moved;
// otherwise only points not strictly outside (isFree's test), so a candidate already moved
// off its circle along a bounds edge stays on that edge.
Vec2 nudgeOff(Vec2 p, const std::vector<Circle>& circles, bool always) {
  for (int round = 0; round < 8; ++round) {
    bool blocked = false;
    Vec2 dir{0.0, 0.0};
    for (const Circle& c : circles) {
      const Vec2 d{p.x - c.x, p.y - c.y};
      const double n = common::norm(d);
      if (n >= c.r * (1.0 + kNudgeRelative) + kNudgeAbsolute || n == 0.0) continue;
      blocked = blocked || always || !(common::dot(d, d) > c.r * c.r);
      dir = dir + (1.0 / n) * d;
    }
    const double len = common::norm(dir);
    if (!blocked || len == 0.0) break;
    dir = (1.0 / len) * dir;
    double step = 0.0;
    for (const Circle& c : circles) {
      const Vec2 d{p.x - c.x, p.y - c.y};
      const double n = common::norm(d);
      const double want = c.r * (1.0 + 2.0 * kNudgeRelative) + kNudgeAbsolute;
      if (n >= want || n == 0.0) continue;
      // Moving by t along dir changes the distance to c by about t * cos(angle).
      const double cosine = common::dot(dir, (1.0 / n) * d);
      step = std::max(step, (want - n) / std::max(cosine, 1e-3));
    }
    p = p + step * dir;
  }
  return p;
}

}  // namespace

std::optional<Vec2> nearestFreeWithin(const common::PreparedMap& map, Vec2 goal, double tolerance,
                                      double clearance) {
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y)) return std::nullopt;
  if (map.isFree(goal)) return goal;
  if (!std::isfinite(tolerance) || !(tolerance > 0.0)) return std::nullopt;
  if (!std::isfinite(clearance) || clearance < 0.0) return std::nullopt;

  const common::ConfigSpace& space = map.space();
  const Bounds window{{goal.x - tolerance, goal.y - tolerance},
                      {goal.x + tolerance, goal.y + tolerance}};
  const Bounds r{{std::max(window.min.x, space.bounds.min.x + clearance),
                  std::max(window.min.y, space.bounds.min.y + clearance)},
                 {std::min(window.max.x, space.bounds.max.x - clearance),
                  std::min(window.max.y, space.bounds.max.y - clearance)}};
  if (r.min.x > r.max.x || r.min.y > r.max.y) return std::nullopt;

  // The circles, widened by the clearance, that meet the search rectangle: every circle that
  // decides whether a point of the rectangle keeps the clearance.
  std::vector<Circle> near;
  for (const Circle& c : space.circles) {
    const Circle wide{c.x, c.y, c.r + clearance};
    if (distanceToRect(r, {wide.x, wide.y}) < wide.r) near.push_back(wide);
  }
  // Free and clear: free on the map, inside the rectangle (up to the nudge: a candidate on
  // its edge may be pushed a hair across), outside every widened circle.
  const double slack = kNudgeRelative * std::max({1.0, std::abs(goal.x), std::abs(goal.y)});
  auto clear = [&](Vec2 p) {
    if (!map.isFree(p) || p.x < r.min.x - slack || p.x > r.max.x + slack || p.y < r.min.y - slack ||
        p.y > r.max.y + slack) {
      return false;
    }
    for (const Circle& c : near) {
      const double dx = p.x - c.x, dy = p.y - c.y;
      if (!(dx * dx + dy * dy > c.r * c.r)) return false;
    }
    return true;
  };

  double best_d = std::numeric_limits<double>::infinity();
  std::optional<Vec2> best;
  // Each candidate moved off the rims it touches; when that leaves the rectangle (a vertex
  // on its edge), moved only as far as it must be to be free.
  auto consider = [&](Vec2 p) {
    p = clampTo(r, p);
    for (bool always : {true, false}) {
      const Vec2 q = nudgeOff(p, near, always);
      const double d = common::distance(q, goal);
      if (!clear(q)) continue;
      if (d < best_d) {
        best_d = d;
        best = q;
      }
      return;
    }
  };

  std::vector<Vec2> cand;
  cand.push_back(clampTo(r, goal));
  for (Vec2 c : {r.min, r.max, Vec2{r.min.x, r.max.y}, Vec2{r.max.x, r.min.y}}) cand.push_back(c);
  cand.push_back({r.min.x, std::clamp(goal.y, r.min.y, r.max.y)});
  cand.push_back({r.max.x, std::clamp(goal.y, r.min.y, r.max.y)});
  cand.push_back({std::clamp(goal.x, r.min.x, r.max.x), r.min.y});
  cand.push_back({std::clamp(goal.x, r.min.x, r.max.x), r.max.y});
  for (const Circle& c : near) {
    const Vec2 d{goal.x - c.x, goal.y - c.y};
    const double n = common::norm(d);
    if (n > 0.0) {
      cand.push_back({c.x + c.r * d.x / n, c.y + c.r * d.y / n});
    } else {
      for (Vec2 u : {Vec2{1, 0}, Vec2{-1, 0}, Vec2{0, 1}, Vec2{0, -1}}) {
        cand.push_back({c.x + c.r * u.x, c.y + c.r * u.y});
      }
    }
    circleLine(c, true, r.min.x, cand);
    circleLine(c, true, r.max.x, cand);
    circleLine(c, false, r.min.y, cand);
    circleLine(c, false, r.max.y, cand);
  }
  for (Vec2 p : cand) consider(p);

  // Circle-circle vertices: a vertex lies on both rims, so it is at least as far from the
  // goal as either rim is; skip pairs that cannot beat the best so far.
  std::vector<double> rim(near.size());
  for (std::size_t i = 0; i < near.size(); ++i) {
    rim[i] = std::abs(common::distance(goal, {near[i].x, near[i].y}) - near[i].r);
  }
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < near.size(); ++i) {
    if (rim[i] >= best_d) continue;
    for (std::size_t j = i + 1; j < near.size(); ++j) {
      if (rim[j] >= best_d) continue;
      pts.clear();
      circleCircle(near[i], near[j], pts);
      for (Vec2 p : pts) consider(p);
    }
  }
  return best;
}

}  // namespace hppm::server::ros2face
