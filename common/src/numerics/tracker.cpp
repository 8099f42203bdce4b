// Newton homotopy (eqs. 2-6) and the spherical tracking algorithm (eqs. 10-14).
//
// Symbols: A = (x0, y0) start, B = (a, b) goal, lambda homotopy parameter, L = |AB|,
// mu = lambda * L (the tracker's third coordinate, see tracker.hpp), c = sphere centre,
// r = sphere radius, t = unit tangent, z = (x, y, mu).
//   H1 = L1(x, y) - (1 - lambda) f1(A)                                        (eq. 6)
//   H2 = L2(x, y) + W(x, y) - Q - (1 - lambda) f2(A)                          (eqs. 4, 6)
//   S  = |z - c|^2 - r^2                                                      (eq. 11)
// Predictor z_p = c + r t (eq. 12), corrector Newton-Raphson on (H1, H2, S) (eq. 13) until
// every residual, as a first-order distance, is below tuning::kNewtonTolerance (eq. 14).
#include "hppm/common/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "hppm/common/path_validator.hpp"
#include "hppm/common/tuning.hpp"

namespace hppm::common {
namespace {

using V3 = std::array<double, 3>;

inline V3 cross3(const V3& a, const V3& b) noexcept {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot3(const V3& a, const V3& b) noexcept {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm3(const V3& a) noexcept {
  return std::sqrt(dot3(a, a));
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string fmtPoint(double x, double y) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", x, y);
  return buf;
}

// Why one attempt of a step failed.
enum class Failure {
  None,
  PredictorBlocked,  // predictor in a prohibited area (eq. 8 division by zero)
  CorrectorBlocked,  // a Newton iterate entered a prohibited area
  Outside,           // left the keep_inside box
  Diverged,          // no convergence within j_max or a Newton step larger than the sphere
  Singular,          // near-singular augmented Jacobian
  Backward,          // converged behind the centre: reversion onto the traced curve
  Turn,              // tangent or chord turned too sharply: jumped or near a singular point
  ChordBlocked,      // the straight chord to the new point cuts a circle
  kCount
};

constexpr const char* kFailureNames[] = {"none",
                                         "predictor in prohibited area",
                                         "corrector in prohibited area",
                                         "left bounds",
                                         "corrector diverged",
                                         "singular Jacobian",
                                         "reversion",
                                         "sharp turn",
                                         "chord cuts an obstacle"};

StatusCode statusOf(Failure f) {
  switch (f) {
    case Failure::PredictorBlocked:
    case Failure::CorrectorBlocked:
    case Failure::Outside:
    case Failure::ChordBlocked:
      return StatusCode::PredictorBlocked;
    case Failure::Diverged:
      return StatusCode::CorrectorDiverged;
    case Failure::Singular:
    case Failure::Turn:
      return StatusCode::SingularJacobian;
    case Failure::Backward:
      return StatusCode::Reversion;
    default:
      return StatusCode::Failed;
  }
}

class Tracer {
 public:
  Tracer(const ObstacleField& field, const Homotopy& hm, const TrackOptions& options)
      : field_(field), hm_(hm), options_(options) {
    len_ = hm.leg_length;
    a1_ = hm.f1_start / len_;  // dH1/dmu
    a2_ = hm.f2_start / len_;  // dH2/dmu
    n1_ = std::hypot(hm.m1, 1.0);
  }

  std::uint64_t evaluations = 0;

  struct Point {
    V3 z;
    FieldSample s;
  };

  bool inside(double x, double y) const noexcept {
    if (!options_.keep_inside) return true;
    return options_.keep_inside->contains({x, y});
  }

  // Unit tangent at a point from its field sample (grad H1 x grad H2 in (x, y, mu)).
  bool unitTangent(const FieldSample& s, V3& t) const noexcept {
    const V3 g1{hm_.m1, -1.0, a1_};
    const V3 g2{hm_.m2 + s.wx, -1.0 + s.wy, a2_};
    t = cross3(g1, g2);
    const double n = norm3(t);
    if (!(n > tuning::kSingularJacobianRcond * norm3(g1) * norm3(g2))) return false;
    t = {t[0] / n, t[1] / n, t[2] / n};
    return true;
  }

  // Corrector: Newton-Raphson on (H1, H2, S) from z (eq. 13).
  Failure correct(const V3& c, double r, V3 z, Point& out, int& iterations) noexcept {
    const double tol =
        options_.newton_tolerance > 0.0 ? options_.newton_tolerance : tuning::kNewtonTolerance;
    const V3 row1{hm_.m1, -1.0, a1_};
    for (int j = 0;; ++j) {
      const FieldSample s = field_.evaluate(z[0], z[1]);
      ++evaluations;
      if (s.blocked()) return j == 0 ? Failure::PredictorBlocked : Failure::CorrectorBlocked;
      const double h1 = hm_.l1(z[0], z[1]) - hm_.f1_start + a1_ * z[2];
      const double h2 = hm_.l2(z[0], z[1]) + s.w - hm_.q - hm_.f2_start + a2_ * z[2];
      const V3 d{z[0] - c[0], z[1] - c[1], z[2] - c[2]};
      const double sph = dot3(d, d) - r * r;
      const V3 row2{hm_.m2 + s.wx, -1.0 + s.wy, a2_};
      const double n2 = std::hypot(row2[0], row2[1]);
      // Eq. 14, scale-aware: residuals as distances to the surfaces H1=0, H2=0, S=0.
      if (std::abs(h1) < tol * n1_ && std::abs(h2) < tol * n2 && std::abs(sph) < tol * 2.0 * r) {
        out = {z, s};
        iterations = j;
        return Failure::None;
      }
      if (j >= tuning::kNewtonMaxIterations) return Failure::Diverged;
      const V3 row3{2.0 * d[0], 2.0 * d[1], 2.0 * d[2]};
      const V3 bc = cross3(row2, row3);
      const double det = dot3(row1, bc);
      if (!(std::abs(det) >
            tuning::kSingularJacobianRcond * norm3(row1) * norm3(row2) * norm3(row3))) {
        return Failure::Singular;
      }
      const V3 ca = cross3(row3, row1);
      const V3 ab = cross3(row1, row2);
      const double inv = 1.0 / det;
      const V3 delta{(h1 * bc[0] + h2 * ca[0] + sph * ab[0]) * inv,
                     (h1 * bc[1] + h2 * ca[1] + sph * ab[1]) * inv,
                     (h1 * bc[2] + h2 * ca[2] + sph * ab[2]) * inv};
      if (!(norm3(delta) <= r)) return Failure::Diverged;  // left the basin (or NaN)
      z = {z[0] - delta[0], z[1] - delta[1], z[2] - delta[2]};
    }
  }

  // Newton on (f1, f2) = 0 in the plane (lambda = 1) from (x, y): is it B?
  bool landsOnGoal(double x, double y) noexcept {
    for (int j = 0; j <= tuning::kNewtonMaxIterations; ++j) {
      const FieldSample s = field_.evaluate(x, y);
      ++evaluations;
      if (s.blocked()) return false;
      const double f1 = hm_.l1(x, y);
      const double f2 = hm_.f2(x, y, s);
      const double a = hm_.m1, b = -1.0, c = hm_.m2 + s.wx, d = -1.0 + s.wy;
      const double det = a * d - b * c;
      if (!(std::abs(det) > 1e-300)) return false;
      const double dx = (d * f1 - b * f2) / det;
      const double dy = (a * f2 - c * f1) / det;
      x -= dx;
      y -= dy;
      if (!std::isfinite(x) || !std::isfinite(y)) return false;
      if (std::hypot(dx, dy) < 1e-12) break;
    }
    return std::hypot(x - hm_.goal.x, y - hm_.goal.y) < tuning::kGoalCaptureDistance;
  }

  const ObstacleField& field_;
  const Homotopy& hm_;
  const TrackOptions& options_;
  double len_ = 1.0, a1_ = 0.0, a2_ = 0.0, n1_ = 1.0;
};

TrackResult fail(TrackResult r, StatusCode code, std::string reason) {
  r.status = code;
  r.reason = std::move(reason);
  return r;
}

}  // namespace

Homotopy Homotopy::make(const ObstacleField& field, Vec2 start, Vec2 goal) {
  Homotopy h;
  h.start = start;
  h.goal = goal;
  const double dx = goal.x - start.x;
  const double dy = goal.y - start.y;
  // Quadrant rule: with (-4, -1) for dx*dy >= 0 and (4, 1) otherwise,
  // f1(A) = dy - m1 dx has |f1(A)| = |dy| + 4|dx| > 0 whenever A != B.
  if (dx * dy >= 0.0) {
    h.m1 = -4.0;
    h.m2 = -1.0;
  } else {
    h.m1 = 4.0;
    h.m2 = 1.0;
  }
  h.q = field.evaluate(goal).w;  // Q = W(a, b) (eq. 4)
  h.f1_start = h.l1(start.x, start.y);
  h.f2_start = h.f2(start.x, start.y, field.evaluate(start));
  h.leg_length = std::hypot(dx, dy);
  return h;
}

std::array<double, 3> Homotopy::tangent(const FieldSample& s) const noexcept {
  return cross3(gradH1(), gradH2(s));
}

TrackResult trackCurve(const ObstacleField& field, Vec2 start, Vec2 goal,
                       const TrackOptions& options, const StopCondition& stop) {
  TrackResult res;
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(goal.x) ||
      !std::isfinite(goal.y)) {
    return fail(std::move(res), StatusCode::InvalidRequest, "start or goal is not finite");
  }
  if (start == goal) {
    return fail(std::move(res), StatusCode::InvalidRequest, "start equals goal");
  }
  const FieldSample s0 = field.evaluate(start);
  const FieldSample sg = field.evaluate(goal);
  res.evaluations = 2;
  if (s0.blocked()) {
    return fail(std::move(res), StatusCode::InvalidRequest,
                "start " + fmtPoint(start.x, start.y) + " lies in a prohibited area");
  }
  if (sg.blocked()) {
    return fail(std::move(res), StatusCode::InvalidRequest,
                "goal " + fmtPoint(goal.x, goal.y) + " lies in a prohibited area");
  }
  if (options.keep_inside &&
      (!options.keep_inside->contains(start) || !options.keep_inside->contains(goal))) {
    return fail(std::move(res), StatusCode::InvalidRequest, "start or goal outside keep_inside");
  }

  const Homotopy hm = Homotopy::make(field, start, goal);
  Tracer tr(field, hm, options);
  tr.evaluations = res.evaluations + 2;
  const double len = hm.leg_length;
  const std::uint32_t max_steps =
      options.max_steps > 0 ? options.max_steps : tuning::kDefaultMaxSteps;
  const double max_step =
      options.max_step > 0.0 ? options.max_step : std::min(tuning::kMaxStep, 0.25 * len);
  double r = options.initial_step > 0.0 ? options.initial_step
                                        : std::min(tuning::kInitialStep, 0.25 * len);
  r = std::min(r, max_step);

  // Escape box ("lambda range"): lambda is affine in position, so bounding the position
  // bounds lambda.
  Bounds box = field.extent();
  auto grow = [&](Vec2 p) {
    box.min = {std::min(box.min.x, p.x), std::min(box.min.y, p.y)};
    box.max = {std::max(box.max.x, p.x), std::max(box.max.y, p.y)};
  };
  if (field.circleCount() == 0 && field.walls().empty()) box = {start, start};
  grow(start);
  grow(goal);
  const double margin = tuning::kEscapeMargin * std::max({box.width(), box.height(), len});
  box.min = {box.min.x - margin, box.min.y - margin};
  box.max = {box.max.x + margin, box.max.y + margin};

  auto finish = [&](StatusCode code, std::string reason) {
    res.evaluations = tr.evaluations;
    res.length = polylineLength(res.points);
    res.status = code;
    res.reason = std::move(reason);
    return std::move(res);
  };

  res.points.push_back(start);
  res.lambdas.push_back(0.0);

  Tracer::Point cur{{start.x, start.y, 0.0}, s0};
  V3 t;
  if (!tr.unitTangent(s0, t)) {
    return finish(StatusCode::SingularJacobian,
                  "tangent vanishes at the start (grad H1 parallel to grad H2)");
  }
  // Orientation fixed once: d(lambda) > 0 on the first step (fallback: toward B when the
  // start is a turning point), then kept continuous by dot(t_k, t_{k-1}) > 0.
  {
    const double toward = t[0] * (goal.x - start.x) + t[1] * (goal.y - start.y);
    const bool flip = std::abs(t[2]) > 1e-12 ? t[2] < 0.0 : toward < 0.0;
    if (flip) t = {-t[0], -t[1], -t[2]};
  }

  double best_dist = len;
  double arc_since_best = 0.0;
  std::uint32_t steps_since_best = 0;
  const double stagnation_arc =
      tuning::kStagnationArcFactor * len + tuning::kStagnationArcSlack * std::max(len, 1e-3);

  for (;;) {
    if (res.steps % tuning::kStopPollInterval == 0) {
      const StatusCode sc = stop.check();
      if (sc != StatusCode::Ok) {
        return finish(sc, std::string(sc == StatusCode::Timeout ? "deadline passed" : "cancelled") +
                              " after " + std::to_string(res.steps) + " steps at " +
                              fmtPoint(cur.z[0], cur.z[1]));
      }
    }
    if (res.steps >= max_steps) {
      return finish(StatusCode::StepLimit, "step limit " + std::to_string(max_steps) +
                                               " reached at " + fmtPoint(cur.z[0], cur.z[1]) +
                                               ", lambda " + fmt(cur.z[2] / len));
    }

    int fail_counts[static_cast<int>(Failure::kCount)] = {};
    Failure last = Failure::None;
    Tracer::Point next{};
    V3 t_next{};
    int iterations = 0;
    bool landed = false;
    int attempt = 0;
    int rotations = 0;  // predictor rotations tried this step
    double turn_angle = 0.0;
    for (;; ++attempt) {
      turn_angle = 0.0;
      if (attempt > 0 && last == Failure::PredictorBlocked &&
          rotations < tuning::kPredictorRotations) {
        // Predictor in a prohibited area: first try the same radius rotated by +-45 degrees
        // in the x-y plane (the curve hugs the obstacle and the tangent points into it).
        turn_angle = (rotations % 2 == 0 ? 1.0 : -1.0) * tuning::kPredictorRotationAngle;
        ++rotations;
      } else if (attempt > 0) {
        r *= tuning::kStepShrink;
        if (attempt > tuning::kMaxStepRetries || r < tuning::kMinStep) {
          std::string counts;
          for (int k = 1; k < static_cast<int>(Failure::kCount); ++k) {
            if (fail_counts[k] == 0) continue;
            if (!counts.empty()) counts += ", ";
            counts += std::string(kFailureNames[k]) + " x" + std::to_string(fail_counts[k]);
          }
          return finish(statusOf(last), std::string(kFailureNames[static_cast<int>(last)]) +
                                            ": no acceptable step from " +
                                            fmtPoint(cur.z[0], cur.z[1]) + " (lambda " +
                                            fmt(cur.z[2] / len) + ") down to radius " +
                                            fmt(r / tuning::kStepShrink) + " [" + counts + "]");
        }
      }
      // Predictor (eq. 12), optionally rotated in the x-y plane.
      V3 dir = t;
      if (turn_angle != 0.0) {
        const double cs = std::cos(turn_angle), sn = std::sin(turn_angle);
        dir = {cs * t[0] - sn * t[1], sn * t[0] + cs * t[1], t[2]};
      }
      const V3 zp{cur.z[0] + r * dir[0], cur.z[1] + r * dir[1], cur.z[2] + r * dir[2]};
      Failure f = tr.correct(cur.z, r, zp, next, iterations);
      if (options.fault != TrackOptions::Fault::None && res.steps >= options.fault_step) {
        switch (options.fault) {
          case TrackOptions::Fault::PredictorBlocked:
            f = Failure::PredictorBlocked;
            break;
          case TrackOptions::Fault::CorrectorDiverged:
            f = Failure::Diverged;
            break;
          case TrackOptions::Fault::SingularJacobian:
            f = Failure::Singular;
            break;
          case TrackOptions::Fault::Reversion:
            f = Failure::Backward;
            break;
          case TrackOptions::Fault::None:
            break;
        }
      }
      if (f == Failure::None) {
        const V3 chord{next.z[0] - cur.z[0], next.z[1] - cur.z[1], next.z[2] - cur.z[2]};
        const double chord_len = norm3(chord);
        const double cos_chord = dot3(chord, t) / chord_len;
        if (!(cos_chord > 0.0)) {
          f = Failure::Backward;  // converged back onto the traced part of the curve
        } else if (cos_chord < tuning::kMinChordCos) {
          f = Failure::Turn;
        } else if (!tr.unitTangent(next.s, t_next)) {
          f = Failure::Singular;
        } else {
          if (dot3(t_next, t) < 0.0) t_next = {-t_next[0], -t_next[1], -t_next[2]};
          if (dot3(t_next, t) < tuning::kMinTangentCos) f = Failure::Turn;
        }
        // Reaching B: land exactly on it. Either the chord crosses lambda = 1, or it passes
        // close to B (the curve can touch lambda = 1 near B and cross it twice within one
        // step, which no sign test sees). Newton on (f1, f2) = 0 decides whether the root
        // there is B or another intersection of the curve with L1.
        if (f == Failure::None) {
          const double g0 = cur.z[2] - len;
          const double g1 = next.z[2] - len;
          const Vec2 c0{cur.z[0], cur.z[1]}, c1{next.z[0], next.z[1]};
          const bool crosses = (g0 < 0.0) != (g1 < 0.0) || g1 == 0.0;
          const double near2 = segmentPointDistanceSquared(c0, c1, goal);
          const double chord2 = (c1.x - c0.x) * (c1.x - c0.x) + (c1.y - c0.y) * (c1.y - c0.y);
          if (crosses || near2 <= 0.25 * chord2) {
            bool at_goal;
            if (crosses) {
              const double u = g0 / (g0 - g1);
              at_goal = tr.landsOnGoal(cur.z[0] + u * (next.z[0] - cur.z[0]),
                                       cur.z[1] + u * (next.z[1] - cur.z[1]));
            } else {
              // Passing B within half a chord with lambda ~ 1: B is on this curve.
              at_goal = std::abs(g1) < 0.5 * r + std::sqrt(chord2);
            }
            if (at_goal) {
              if (field.segmentFree(c0, goal)) {
                landed = true;
              } else {
                f = Failure::ChordBlocked;
              }
            }
          }
        }
        if (f == Failure::None && !landed && !tr.inside(next.z[0], next.z[1])) {
          f = Failure::Outside;
        }
        if (f == Failure::None && !landed &&
            !field.segmentFree({cur.z[0], cur.z[1]}, {next.z[0], next.z[1]})) {
          f = Failure::ChordBlocked;
        }
      }
      if (f == Failure::None) break;
      ++fail_counts[static_cast<int>(f)];
      last = f;
    }

    ++res.steps;
    if (landed) {
      res.points.push_back(goal);
      res.lambdas.push_back(1.0);
      return finish(StatusCode::Ok, "");
    }
    const double step_len = std::hypot(next.z[0] - cur.z[0], next.z[1] - cur.z[1]);
    res.points.push_back({next.z[0], next.z[1]});
    res.lambdas.push_back(next.z[2] / len);

    // Radius control: aim at a tangent turn of kTargetTurn per step.
    const double turn = std::acos(std::clamp(dot3(t_next, t), -1.0, 1.0));
    double factor = tuning::kTargetTurn / std::max(turn, 1e-12);
    factor = std::clamp(factor, tuning::kStepShrink, tuning::kStepGrowth);
    if (attempt > 0 || iterations > tuning::kNewtonEasyIterations) factor = std::min(factor, 1.0);
    r = std::min(r * factor, max_step);

    cur = next;
    t = t_next;

    // Escape ("lambda diverged").
    const double lam = cur.z[2] / len;
    const bool lambda_out = options.lambda_span > 0.0 &&
                            (lam < -options.lambda_span || lam > 1.0 + options.lambda_span);
    if (lambda_out || !box.contains({cur.z[0], cur.z[1]}) || !std::isfinite(cur.z[2])) {
      return finish(StatusCode::LambdaDiverged,
                    std::string(lambda_out ? "lambda left [-span, 1 + span]"
                                           : "curve left the region around the map") +
                        " at " + fmtPoint(cur.z[0], cur.z[1]) + " (lambda " + fmt(cur.z[2] / len) +
                        ")");
    }
    // Stagnation / cycling: no progress toward B over a window.
    const double dist = std::hypot(cur.z[0] - goal.x, cur.z[1] - goal.y);
    if (dist < best_dist) {
      best_dist = dist;
      arc_since_best = 0.0;
      steps_since_best = 0;
    } else {
      arc_since_best += step_len;
      ++steps_since_best;
      if (arc_since_best > stagnation_arc || steps_since_best > tuning::kStagnationSteps) {
        return finish(StatusCode::Stagnation,
                      "no progress toward the goal over " + std::to_string(steps_since_best) +
                          " steps (arc " + fmt(arc_since_best) + "), closest " + fmt(best_dist) +
                          ", now at " + fmtPoint(cur.z[0], cur.z[1]) + " (lambda " +
                          fmt(cur.z[2] / len) + ")");
      }
    }
  }
}

}  // namespace hppm::common
