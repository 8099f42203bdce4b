// The spherical tracking algorithm (eqs. 10-14) on the Newton homotopy (eqs. 2-6,
// numerics/homotopy.hpp).
//
// Symbols: A = (x0, y0) start, B = (a, b) goal, lambda homotopy parameter, L = |AB|,
// mu = lambda * L (the tracker's third coordinate, see tracker.hpp), c = sphere centre,
// r = sphere radius, t = unit tangent, z = (x, y, mu).
//   H1 = L1(x, y) - (1 - lambda) f1(A)                                        (eq. 6)
//   H2 = L2(x, y) + W(x, y) - Q - (1 - lambda) f2(A)                          (eqs. 4, 6)
//   S  = |z - c|^2 - r^2                                                      (eq. 11)
// Predictor z_p = c + r t (eq. 12), corrector Newton-Raphson on (H1, H2, S) (eq. 13) until
// every residual, as a first-order distance, is below tuning::kNewtonTolerance (eq. 14).
//
// Three parts, one per concern:
//  - Stepper: one attempt of one step (predictor, corrector, acceptance tests, landing on B);
//  - StepController: the sphere radius, what follows a failed attempt (rotate the predictor,
//    shrink, give up) and the radius adaptation after an accepted step;
//  - ProgressMonitor: the escape box ("lambda diverged") and stagnation.
// trace() runs them; its `Faults` parameter is a test hook (tracker_faults.hpp) that the
// production instantiation (NoFaults) compiles away.
#include "hppm/common/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "hppm/common/tuning.hpp"
#include "numerics/homotopy.hpp"
#include "numerics/spatial_grid.hpp"
#include "numerics/tracker_faults.hpp"

namespace hppm::common {
namespace {

using detail::dot3;
using detail::Homotopy;
using detail::norm3;
using detail::V3;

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

// A point of the traced curve with its field sample.
struct CurvePoint {
  V3 z;
  FieldSample s;
};

// What one attempt of a step produced.
struct Attempt {
  Failure failure = Failure::None;
  CurvePoint next{};    // the corrected point (valid when the corrector converged)
  int iterations = 0;   // Newton iterations the corrector took
  V3 tangent{};         // unit tangent at `next`, oriented like the previous one (when accepted)
  bool landed = false;  // the step reaches B: the curve ends there
};

// One attempt of one step of the spherical algorithm (eqs. 10-14).
class Stepper {
 public:
  Stepper(const ObstacleField& field, const Homotopy& hm, const TrackOptions& options)
      : field_(field), hm_(hm), options_(options) {}

  std::uint64_t evaluations = 0;

  // Predictor on the sphere of radius r around `cur` along `t` (eq. 12), rotated by
  // `turn_angle` in the x-y plane, then the corrector (eq. 13).
  Attempt predictAndCorrect(const CurvePoint& cur, const V3& t, double r,
                            double turn_angle) noexcept {
    V3 dir = t;
    if (turn_angle != 0.0) {
      const double cs = std::cos(turn_angle), sn = std::sin(turn_angle);
      dir = {cs * t[0] - sn * t[1], sn * t[0] + cs * t[1], t[2]};
    }
    const V3 zp{cur.z[0] + r * dir[0], cur.z[1] + r * dir[1], cur.z[2] + r * dir[2]};
    Attempt a;
    a.failure = correct(cur.z, r, zp, a.next, a.iterations);
    return a;
  }

  // The acceptance tests of a converged attempt: forward along the tangent, no sharp turn,
  // a regular tangent at the new point, landing on B, inside the keep box, a free chord.
  // Sets a.failure, a.tangent and a.landed. Inlined into the step loop like after() below:
  // as calls they cost the tracker 0.3% more instructions (callgrind, paper-2000 direct).
  [[gnu::always_inline]] void accept(const CurvePoint& cur, const V3& t, double r,
                                     Attempt& a) noexcept {
    const CurvePoint& next = a.next;
    const V3 chord{next.z[0] - cur.z[0], next.z[1] - cur.z[1], next.z[2] - cur.z[2]};
    const double chord_len = norm3(chord);
    const double cos_chord = dot3(chord, t) / chord_len;
    V3& t_next = a.tangent;
    if (!(cos_chord > 0.0)) {
      a.failure = Failure::Backward;  // converged back onto the traced part of the curve
    } else if (cos_chord < tuning::kMinChordCos) {
      a.failure = Failure::Turn;
    } else if (!hm_.unitTangent(next.s, t_next)) {
      a.failure = Failure::Singular;
    } else {
      if (dot3(t_next, t) < 0.0) t_next = {-t_next[0], -t_next[1], -t_next[2]};
      if (dot3(t_next, t) < tuning::kMinTangentCos) a.failure = Failure::Turn;
    }
    // Reaching B: land exactly on it. Either the chord crosses lambda = 1, or it passes
    // close to B (the curve can touch lambda = 1 near B and cross it twice within one
    // step, which no sign test sees). Newton on (f1, f2) = 0 decides whether the root
    // there is B or another intersection of the curve with L1.
    if (a.failure == Failure::None) {
      const double len = hm_.leg_length;
      const Vec2 goal = hm_.goal;
      const double g0 = cur.z[2] - len;
      const double g1 = next.z[2] - len;
      const Vec2 c0{cur.z[0], cur.z[1]}, c1{next.z[0], next.z[1]};
      const bool crosses = (g0 < 0.0) != (g1 < 0.0) || g1 == 0.0;
      const double near2 = detail::segmentDistanceSquared(c0, c1, goal);
      const double chord2 = (c1.x - c0.x) * (c1.x - c0.x) + (c1.y - c0.y) * (c1.y - c0.y);
      if (crosses || near2 <= 0.25 * chord2) {
        bool at_goal;
        if (crosses) {
          const double u = g0 / (g0 - g1);
          at_goal = landsOnGoal(cur.z[0] + u * (next.z[0] - cur.z[0]),
                                cur.z[1] + u * (next.z[1] - cur.z[1]));
        } else {
          // Passing B within half a chord with lambda ~ 1: B is on this curve.
          at_goal = std::abs(g1) < 0.5 * r + std::sqrt(chord2);
        }
        if (at_goal) {
          if (field_.segmentFree(c0, goal)) {
            a.landed = true;
          } else {
            a.failure = Failure::ChordBlocked;
          }
        }
      }
    }
    if (a.failure == Failure::None && !a.landed && !inside(next.z[0], next.z[1])) {
      a.failure = Failure::Outside;
    }
    if (a.failure == Failure::None && !a.landed &&
        !field_.segmentFree({cur.z[0], cur.z[1]}, {next.z[0], next.z[1]})) {
      a.failure = Failure::ChordBlocked;
    }
  }

 private:
  bool inside(double x, double y) const noexcept {
    if (!options_.keep_inside) return true;
    return options_.keep_inside->contains({x, y});
  }

  // Corrector: Newton-Raphson on (H1, H2, S) from z (eq. 13) until eq. 14 holds.
  Failure correct(const V3& c, double r, V3 z, CurvePoint& out, int& iterations) noexcept {
    const double tol =
        options_.newton_tolerance > 0.0 ? options_.newton_tolerance : tuning::kNewtonTolerance;
    const V3 row1 = hm_.gradH1();
    for (int j = 0;; ++j) {
      const FieldSample s = field_.evaluate(z[0], z[1]);
      ++evaluations;
      if (s.blocked()) return j == 0 ? Failure::PredictorBlocked : Failure::CorrectorBlocked;
      const double h1 = hm_.h1(z);
      const double h2 = hm_.h2(z, s);
      const V3 d{z[0] - c[0], z[1] - c[1], z[2] - c[2]};
      const double sph = dot3(d, d) - r * r;  // eq. 11
      const V3 row2 = hm_.gradH2(s);
      const double n2 = std::hypot(row2[0], row2[1]);
      // Eq. 14, scale-aware: residuals as distances to the surfaces H1=0, H2=0, S=0.
      if (std::abs(h1) < tol * hm_.grad_h1_xy && std::abs(h2) < tol * n2 &&
          std::abs(sph) < tol * 2.0 * r) {
        out = {z, s};
        iterations = j;
        return Failure::None;
      }
      if (j >= tuning::kNewtonMaxIterations) return Failure::Diverged;
      // The 3x3 solve J delta = (H1, H2, S) in closed form (adjugate), J's rows being the
      // three gradients.
      const V3 row3{2.0 * d[0], 2.0 * d[1], 2.0 * d[2]};
      const V3 bc = detail::cross3(row2, row3);
      const double det = dot3(row1, bc);
      if (!(std::abs(det) >
            tuning::kSingularJacobianRcond * norm3(row1) * norm3(row2) * norm3(row3))) {
        return Failure::Singular;
      }
      const V3 ca = detail::cross3(row3, row1);
      const V3 ab = detail::cross3(row1, row2);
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
};

// The sphere radius r and the attempts of one step: after a failed attempt the predictor
// is first rotated (when it was blocked), else the radius shrinks, until the step is given
// up; after an accepted step the radius adapts to the tangent's turn.
class StepController {
 public:
  StepController(const TrackOptions& options, double leg_length) {
    max_step_ =
        options.max_step > 0.0 ? options.max_step : std::min(tuning::kMaxStep, 0.25 * leg_length);
    r_ = options.initial_step > 0.0 ? options.initial_step
                                    : std::min(tuning::kInitialStep, 0.25 * leg_length);
    r_ = std::min(r_, max_step_);
  }

  double radius() const noexcept { return r_; }

  void beginStep() noexcept {
    std::fill(std::begin(counts_), std::end(counts_), 0);
    last_ = Failure::None;
    attempt_ = 0;
    rotations_ = 0;
  }

  // Prepares the next attempt of the step: its predictor rotation in `turn_angle` (0 =
  // none). False when the step is given up (too many retries or the radius below
  // kMinStep).
  bool nextAttempt(double& turn_angle) noexcept {
    turn_angle = 0.0;
    if (attempt_ > 0 && last_ == Failure::PredictorBlocked &&
        rotations_ < tuning::kPredictorRotations) {
      // Predictor in a prohibited area: first try the same radius rotated by +-45 degrees
      // in the x-y plane (the curve hugs the obstacle and the tangent points into it).
      turn_angle = (rotations_ % 2 == 0 ? 1.0 : -1.0) * tuning::kPredictorRotationAngle;
      ++rotations_;
    } else if (attempt_ > 0) {
      r_ *= tuning::kStepShrink;
      if (attempt_ > tuning::kMaxStepRetries || r_ < tuning::kMinStep) return false;
    }
    return true;
  }

  void failed(Failure f) noexcept {
    ++counts_[static_cast<int>(f)];
    last_ = f;
    ++attempt_;
  }

  // Radius control after an accepted step whose tangent turned by `turn` (radians): aim at
  // kTargetTurn per step; never grow after a retry or a hard corrector.
  void accepted(double turn, int iterations) noexcept {
    double factor = tuning::kTargetTurn / std::max(turn, 1e-12);
    factor = std::clamp(factor, tuning::kStepShrink, tuning::kStepGrowth);
    if (attempt_ > 0 || iterations > tuning::kNewtonEasyIterations) factor = std::min(factor, 1.0);
    r_ = std::min(r_ * factor, max_step_);
  }

  Failure lastFailure() const noexcept { return last_; }

  // Why the step was given up, from `cur` (lambda = mu / len).
  std::string giveUpReason(const CurvePoint& cur, double len) const {
    std::string counts;
    for (int k = 1; k < static_cast<int>(Failure::kCount); ++k) {
      if (counts_[k] == 0) continue;
      if (!counts.empty()) counts += ", ";
      counts += std::string(kFailureNames[k]) + " x" + std::to_string(counts_[k]);
    }
    return std::string(kFailureNames[static_cast<int>(last_)]) + ": no acceptable step from " +
           fmtPoint(cur.z[0], cur.z[1]) + " (lambda " + fmt(cur.z[2] / len) + ") down to radius " +
           fmt(r_ / tuning::kStepShrink) + " [" + counts + "]";
  }

 private:
  double r_ = 0.0;
  double max_step_ = 0.0;
  int counts_[static_cast<int>(Failure::kCount)] = {};
  Failure last_ = Failure::None;
  int attempt_ = 0;    // attempts of this step so far (= failed ones once accepted)
  int rotations_ = 0;  // predictor rotations tried this step
};

// Whether the curve still heads for B, checked after every accepted step.
class ProgressMonitor {
 public:
  struct Verdict {
    StatusCode code;
    std::string reason;
  };

  ProgressMonitor(const ObstacleField& field, Vec2 start, Vec2 goal, double len,
                  const TrackOptions& options)
      : goal_(goal), len_(len), lambda_span_(options.lambda_span), best_dist_(len) {
    // Escape box ("lambda range"): lambda is affine in position, so bounding the position
    // bounds lambda.
    box_ = field.extent();
    auto grow = [&](Vec2 p) {
      box_.min = {std::min(box_.min.x, p.x), std::min(box_.min.y, p.y)};
      box_.max = {std::max(box_.max.x, p.x), std::max(box_.max.y, p.y)};
    };
    if (field.circleCount() == 0 && field.walls().empty()) box_ = {start, start};
    grow(start);
    grow(goal);
    const double margin = tuning::kEscapeMargin * std::max({box_.width(), box_.height(), len});
    box_.min = {box_.min.x - margin, box_.min.y - margin};
    box_.max = {box_.max.x + margin, box_.max.y + margin};
    stagnation_arc_ =
        tuning::kStagnationArcFactor * len + tuning::kStagnationArcSlack * std::max(len, 1e-3);
  }

  // After the step of planar length `step_len` that reached `cur`.
  [[gnu::always_inline]] std::optional<Verdict> after(const CurvePoint& cur, double step_len) {
    // Escape ("lambda diverged").
    const double lam = cur.z[2] / len_;
    const bool lambda_out = lambda_span_ > 0.0 && (lam < -lambda_span_ || lam > 1.0 + lambda_span_);
    if (lambda_out || !box_.contains({cur.z[0], cur.z[1]}) || !std::isfinite(cur.z[2])) {
      return Verdict{StatusCode::LambdaDiverged,
                     std::string(lambda_out ? "lambda left [-span, 1 + span]"
                                            : "curve left the region around the map") +
                         " at " + fmtPoint(cur.z[0], cur.z[1]) + " (lambda " +
                         fmt(cur.z[2] / len_) + ")"};
    }
    // Stagnation / cycling: no progress toward B over a window.
    const double dist = std::hypot(cur.z[0] - goal_.x, cur.z[1] - goal_.y);
    if (dist < best_dist_) {
      best_dist_ = dist;
      arc_since_best_ = 0.0;
      steps_since_best_ = 0;
      return std::nullopt;
    }
    arc_since_best_ += step_len;
    ++steps_since_best_;
    if (arc_since_best_ > stagnation_arc_ || steps_since_best_ > tuning::kStagnationSteps) {
      return Verdict{StatusCode::Stagnation,
                     "no progress toward the goal over " + std::to_string(steps_since_best_) +
                         " steps (arc " + fmt(arc_since_best_) + "), closest " + fmt(best_dist_) +
                         ", now at " + fmtPoint(cur.z[0], cur.z[1]) + " (lambda " +
                         fmt(cur.z[2] / len_) + ")"};
    }
    return std::nullopt;
  }

 private:
  Vec2 goal_;
  double len_;
  double lambda_span_;
  Bounds box_;
  double stagnation_arc_ = 0.0;
  double best_dist_;
  double arc_since_best_ = 0.0;
  std::uint32_t steps_since_best_ = 0;
};

TrackResult fail(TrackResult r, StatusCode code, std::string reason) {
  r.status = code;
  r.reason = std::move(reason);
  return r;
}

// The production hook: no fault, compiled away.
struct NoFaults {
  Failure operator()(std::uint32_t /*step*/, Failure f) const noexcept { return f; }
};

// The test hook of tracker_faults.hpp.
struct FaultsFrom {
  Failure failure;
  std::uint32_t from_step;
  Failure operator()(std::uint32_t step, Failure f) const noexcept {
    return step >= from_step ? failure : f;
  }
};

// An A -> B request the tracker refuses before any step, or nullopt.
std::optional<std::string> badInput(Vec2 start, Vec2 goal, const TrackOptions& options,
                                    const FieldSample& s0, const FieldSample& sg) {
  if (s0.blocked()) return "start " + fmtPoint(start.x, start.y) + " lies in a prohibited area";
  if (sg.blocked()) return "goal " + fmtPoint(goal.x, goal.y) + " lies in a prohibited area";
  if (options.keep_inside &&
      (!options.keep_inside->contains(start) || !options.keep_inside->contains(goal))) {
    return "start or goal outside keep_inside";
  }
  return std::nullopt;
}

template <typename Faults>
TrackResult trace(const ObstacleField& field, Vec2 start, Vec2 goal, const TrackOptions& options,
                  const StopCondition& stop, const Faults& faults) {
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
  if (auto why = badInput(start, goal, options, s0, sg)) {
    return fail(std::move(res), StatusCode::InvalidRequest, std::move(*why));
  }

  const Homotopy hm = Homotopy::make(field, start, goal);
  Stepper stepper(field, hm, options);
  stepper.evaluations = res.evaluations + 2;
  const double len = hm.leg_length;
  const std::uint32_t max_steps =
      options.max_steps > 0 ? options.max_steps : tuning::kDefaultMaxSteps;
  StepController control(options, len);
  ProgressMonitor progress(field, start, goal, len, options);

  auto finish = [&](StatusCode code, std::string reason) {
    res.evaluations = stepper.evaluations;
    res.length = polylineLength(res.points);
    res.status = code;
    res.reason = std::move(reason);
    return std::move(res);
  };

  res.points.push_back(start);
  res.lambdas.push_back(0.0);

  CurvePoint cur{{start.x, start.y, 0.0}, s0};
  V3 t;
  if (!hm.unitTangent(s0, t)) {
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

    control.beginStep();
    Attempt a;
    for (;;) {
      double turn_angle = 0.0;
      if (!control.nextAttempt(turn_angle)) {
        return finish(statusOf(control.lastFailure()), control.giveUpReason(cur, len));
      }
      a = stepper.predictAndCorrect(cur, t, control.radius(), turn_angle);
      a.failure = faults(res.steps, a.failure);
      if (a.failure == Failure::None) stepper.accept(cur, t, control.radius(), a);
      if (a.failure == Failure::None) break;
      control.failed(a.failure);
    }

    ++res.steps;
    if (a.landed) {
      res.points.push_back(goal);
      res.lambdas.push_back(1.0);
      return finish(StatusCode::Ok, "");
    }
    const CurvePoint& next = a.next;
    const double step_len = std::hypot(next.z[0] - cur.z[0], next.z[1] - cur.z[1]);
    res.points.push_back({next.z[0], next.z[1]});
    res.lambdas.push_back(next.z[2] / len);
    control.accepted(std::acos(std::clamp(dot3(a.tangent, t), -1.0, 1.0)), a.iterations);
    cur = next;
    t = a.tangent;
    if (auto verdict = progress.after(cur, step_len)) {
      return finish(verdict->code, std::move(verdict->reason));
    }
  }
}

Failure failureOf(detail::InjectedFault fault) {
  switch (fault) {
    case detail::InjectedFault::PredictorBlocked:
      return Failure::PredictorBlocked;
    case detail::InjectedFault::CorrectorDiverged:
      return Failure::Diverged;
    case detail::InjectedFault::SingularJacobian:
      return Failure::Singular;
    case detail::InjectedFault::Reversion:
      return Failure::Backward;
  }
  return Failure::Diverged;
}

}  // namespace

TrackResult trackCurve(const ObstacleField& field, Vec2 start, Vec2 goal,
                       const TrackOptions& options, const StopCondition& stop) {
  return trace(field, start, goal, options, stop, NoFaults{});
}

namespace detail {

TrackResult trackCurveWithFault(const ObstacleField& field, Vec2 start, Vec2 goal,
                                const TrackOptions& options, const StopCondition& stop,
                                InjectedFault fault, std::uint32_t from_step) {
  return trace(field, start, goal, options, stop, FaultsFrom{failureOf(fault), from_step});
}

}  // namespace detail
}  // namespace hppm::common
