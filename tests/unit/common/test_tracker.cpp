// Homotopy (eqs. 2-6) and the spherical tracker (eqs. 10-14): geometry of the traced curve,
// tangent orientation, landing on B, and every failure status.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "hppm/common/map.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/tracker.hpp"
#include "numerics/homotopy.hpp"
#include "numerics/repulsion.hpp"
#include "numerics/tracker_faults.hpp"

namespace hppm::common {
namespace {

using detail::Homotopy;

const Bounds kUnit{{0.0, 0.0}, {1.0, 1.0}};

ObstacleField legField(const std::vector<Circle>& circles, Vec2 a, Vec2 b,
                       const Bounds* confine = &kUnit) {
  return detail::makeLegField(circles, confine, a, b, {});
}

// Distance of p from the line through a and b.
double lineDistance(Vec2 a, Vec2 b, Vec2 p) {
  return std::abs(cross(b - a, p - a)) / distance(a, b);
}

TEST(Homotopy, SlopesByQuadrantKeepF1OfStartNonZero) {
  ObstacleField empty;
  const Vec2 a{0.5, 0.5};
  for (Vec2 b : {Vec2{0.9, 0.8}, Vec2{0.1, 0.2}, Vec2{0.9, 0.1}, Vec2{0.1, 0.9}, Vec2{0.9, 0.5},
                 Vec2{0.5, 0.9}}) {
    const Homotopy h = Homotopy::make(empty, a, b);
    const double dx = b.x - a.x, dy = b.y - a.y;
    if (dx * dy >= 0.0) {
      EXPECT_EQ(h.m1, -4.0);
      EXPECT_EQ(h.m2, -1.0);
    } else {
      EXPECT_EQ(h.m1, 4.0);
      EXPECT_EQ(h.m2, 1.0);
    }
    EXPECT_NEAR(std::abs(h.f1_start), std::abs(dy) + 4.0 * std::abs(dx), 1e-15);
    EXPECT_EQ(h.leg_length, distance(a, b));
    // B solves f1 = f2 = 0; A solves H(., lambda = 0) = 0 and B H(., lambda = 1) = 0 (eq. 6),
    // in the tracker's frame mu = lambda |AB|.
    EXPECT_EQ(h.l1(b.x, b.y), 0.0);
    EXPECT_DOUBLE_EQ(h.h1({a.x, a.y, 0.0}), 0.0);
    EXPECT_NEAR(h.h1({b.x, b.y, h.leg_length}), 0.0, 1e-14);
    EXPECT_NEAR(h.h2({b.x, b.y, h.leg_length}, empty.evaluate(b)), 0.0, 1e-14);
  }
}

TEST(Homotopy, TrackerGradientsMatchFiniteDifferencesAndTheTangentIsOrthogonal) {
  // The gradients and the tangent the tracker's corrector and predictor use, in (x, y, mu).
  const Vec2 a{0.1, 0.15}, b{0.85, 0.9};
  const ObstacleField f = legField({{0.5, 0.45, 0.05}, {0.3, 0.6, 0.04}}, a, b);
  const Homotopy h = Homotopy::make(f, a, b);
  const double x = 0.62, y = 0.41, mu = 0.3 * h.leg_length, e = 1e-6;
  const FieldSample s = f.evaluate(x, y);
  const detail::V3 g1 = h.gradH1();
  const detail::V3 g2 = h.gradH2(s);
  auto h2 = [&](double px, double py, double pmu) {
    return h.h2({px, py, pmu}, f.evaluate(px, py));
  };
  EXPECT_NEAR(g2[0], (h2(x + e, y, mu) - h2(x - e, y, mu)) / (2 * e), 1e-6);
  EXPECT_NEAR(g2[1], (h2(x, y + e, mu) - h2(x, y - e, mu)) / (2 * e), 1e-6);
  EXPECT_NEAR(g2[2], (h2(x, y, mu + e) - h2(x, y, mu - e)) / (2 * e), 1e-6);
  EXPECT_NEAR(g1[0], (h.h1({x + e, y, mu}) - h.h1({x - e, y, mu})) / (2 * e), 1e-8);
  EXPECT_NEAR(g1[1], (h.h1({x, y + e, mu}) - h.h1({x, y - e, mu})) / (2 * e), 1e-8);
  EXPECT_NEAR(g1[2], (h.h1({x, y, mu + e}) - h.h1({x, y, mu - e})) / (2 * e), 1e-8);
  detail::V3 t{};
  ASSERT_TRUE(h.unitTangent(s, t));
  EXPECT_NEAR(detail::norm3(t), 1.0, 1e-15);
  EXPECT_NEAR(detail::dot3(t, g1), 0.0, 1e-12);
  EXPECT_NEAR(detail::dot3(t, g2), 0.0, 1e-12);
  // Parallel gradients: no tangent (a singular point).
  FieldSample parallel = s;
  parallel.wx = h.m1 - h.m2;
  parallel.wy = 0.0;
  Homotopy flat = h;
  flat.dh2_dmu = flat.dh1_dmu;
  EXPECT_FALSE(flat.unitTangent(parallel, t));
}

TEST(Tracker, EmptyMapTracesTheStraightSegmentAndLandsOnB) {
  const Vec2 a{0.1, 0.2}, b{0.9, 0.7};
  ObstacleField empty;
  const TrackResult r = trackCurve(empty, a, b, {}, StopCondition{});
  ASSERT_EQ(r.status, StatusCode::Ok) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  ASSERT_GE(r.points.size(), 2u);
  EXPECT_TRUE(r.points.front() == a);
  EXPECT_TRUE(r.points.back() == b);  // bit-exact landing
  for (const Vec2& p : r.points) EXPECT_LT(lineDistance(a, b, p), 1e-9);
  // Orientation: lambda increases from the first step on (dlambda > 0), monotonically here.
  ASSERT_EQ(r.lambdas.size(), r.points.size());
  EXPECT_GT(r.lambdas[1], 0.0);
  for (std::size_t i = 1; i < r.lambdas.size(); ++i) EXPECT_GT(r.lambdas[i], r.lambdas[i - 1]);
  EXPECT_EQ(r.lambdas.back(), 1.0);
  EXPECT_NEAR(r.length, distance(a, b), 1e-9);
  EXPECT_EQ(r.steps, r.points.size() - 1);
}

TEST(Tracker, SecondAndFourthQuadrantGoals) {
  ObstacleField empty;
  for (auto [a, b] :
       {std::pair{Vec2{0.9, 0.1}, Vec2{0.1, 0.9}}, std::pair{Vec2{0.2, 0.8}, Vec2{0.7, 0.3}},
        std::pair{Vec2{0.2, 0.5}, Vec2{0.8, 0.5}},  // axis-aligned
        std::pair{Vec2{0.5, 0.9}, Vec2{0.5, 0.1}}}) {
    const TrackResult r = trackCurve(empty, a, b, {}, StopCondition{});
    ASSERT_EQ(r.status, StatusCode::Ok) << r.reason;
    EXPECT_TRUE(r.points.back() == b);
    for (const Vec2& p : r.points) EXPECT_LT(lineDistance(a, b, p), 1e-9);
  }
}

TEST(Tracker, GoesRoundAnObstacleOnTheLine) {
  const Vec2 a{0.1, 0.1}, b{0.9, 0.9};
  const std::vector<Circle> circles{{0.5, 0.5, 0.1}};
  const ObstacleField f = legField(circles, a, b);
  TrackOptions opt;
  opt.keep_inside = kUnit;
  const TrackResult r = trackCurve(f, a, b, opt, StopCondition{});
  ASSERT_EQ(r.status, StatusCode::Ok) << r.reason;
  EXPECT_TRUE(r.points.back() == b);
  ConfigSpace space{kUnit, circles};
  EXPECT_TRUE(validatePath(space, r.points, a, b).isOk())
      << validatePath(space, r.points, a, b).message();
  double max_dev = 0.0;
  for (const Vec2& p : r.points) max_dev = std::max(max_dev, lineDistance(a, b, p));
  EXPECT_GT(max_dev, 0.1);  // it had to go round
  EXPECT_LT(r.length, 2.0 * distance(a, b));
  // Continuity of the orientation: consecutive chords never reverse.
  for (std::size_t i = 2; i < r.points.size(); ++i) {
    EXPECT_GT(dot(r.points[i] - r.points[i - 1], r.points[i - 1] - r.points[i - 2]), 0.0) << i;
  }
  // Every vertex before the landing lies on the homotopy curve (eq. 6 residuals, the
  // tracker's own functions, within its eq. 14 tolerance as a distance).
  const Homotopy h = Homotopy::make(f, a, b);
  for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
    const Vec2 p = r.points[i];
    const FieldSample s = f.evaluate(p);
    const detail::V3 z{p.x, p.y, r.lambdas[i] * h.leg_length};
    EXPECT_LT(std::abs(h.h1(z)), 1e-6 * h.grad_h1_xy) << i;
    const detail::V3 g2 = h.gradH2(s);
    EXPECT_LT(std::abs(h.h2(z, s)), 1e-6 * std::hypot(g2[0], g2[1])) << i;
  }
}

TEST(Tracker, TangentOrientationTurnsLambdaBackAroundObstacles) {
  // A barrier of overlapping circles across AB: going round its end the curve moves against
  // grad lambda, so lambda has turning points. The orientation must stay continuous (fixed
  // once by dlambda > 0, never re-picked from lambda) for the curve to get round.
  const Vec2 a{0.1, 0.1}, b{0.9, 0.9};
  std::vector<Circle> circles;
  for (double u = -0.2; u <= 0.2 + 1e-9; u += 0.02) {
    circles.push_back({0.5 - u * std::sqrt(0.5), 0.5 + u * std::sqrt(0.5), 0.015});
  }
  const ObstacleField f = legField(circles, a, b);
  TrackOptions opt;
  opt.keep_inside = kUnit;
  const TrackResult r = trackCurve(f, a, b, opt, StopCondition{});
  ASSERT_EQ(r.status, StatusCode::Ok) << r.reason;
  EXPECT_GT(r.lambdas[1], 0.0);
  int decreasing = 0;
  for (std::size_t i = 1; i < r.lambdas.size(); ++i) decreasing += r.lambdas[i] < r.lambdas[i - 1];
  EXPECT_GT(decreasing, 5);
  for (std::size_t i = 2; i < r.points.size(); ++i) {
    EXPECT_GT(dot(r.points[i] - r.points[i - 1], r.points[i - 1] - r.points[i - 2]), 0.0) << i;
  }
  ConfigSpace space{kUnit, circles};
  EXPECT_TRUE(validatePath(space, r.points, a, b).isOk());
}

TEST(Tracker, InvalidInputs) {
  ObstacleField empty;
  EXPECT_EQ(trackCurve(empty, {0.5, 0.5}, {0.5, 0.5}, {}, {}).status, StatusCode::InvalidRequest);
  EXPECT_EQ(trackCurve(empty, {std::nan(""), 0.5}, {0.5, 0.5}, {}, {}).status,
            StatusCode::InvalidRequest);
  const std::vector<Circle> c{{0.5, 0.5, 0.1}};
  const ObstacleField f = legField(c, {0.1, 0.1}, {0.9, 0.9});
  const TrackResult r = trackCurve(f, {0.5, 0.52}, {0.9, 0.9}, {}, {});
  EXPECT_EQ(r.status, StatusCode::InvalidRequest);
  EXPECT_NE(r.reason.find("prohibited"), std::string::npos);
}

// --- failure modes --------------------------------------------------------------------

TEST(TrackerFailure, StepLimit) {
  ObstacleField empty;
  TrackOptions opt;
  opt.max_steps = 5;
  const TrackResult r = trackCurve(empty, {0.0, 0.0}, {1.0, 1.0}, opt, {});
  EXPECT_EQ(r.status, StatusCode::StepLimit);
  EXPECT_EQ(r.steps, 5u);
  EXPECT_EQ(r.points.size(), 6u);
  EXPECT_NE(r.reason.find("step limit"), std::string::npos);
}

TEST(TrackerFailure, DeadlineInThePastIsTimeout) {
  ObstacleField empty;
  const StopCondition stop(StopCondition::Clock::now() - std::chrono::seconds(1), CancelToken{});
  const TrackResult r = trackCurve(empty, {0.0, 0.0}, {1.0, 1.0}, {}, stop);
  EXPECT_EQ(r.status, StatusCode::Timeout);
  EXPECT_FALSE(r.reason.empty());
}

TEST(TrackerFailure, CancelledToken) {
  ObstacleField empty;
  CancelToken token;
  token.cancel();
  const TrackResult r = trackCurve(empty, {0.0, 0.0}, {1.0, 1.0}, {},
                                   StopCondition(StopCondition::Clock::time_point::max(), token));
  EXPECT_EQ(r.status, StatusCode::Cancelled);
  EXPECT_FALSE(r.reason.empty());
}

TEST(TrackerFailure, CuspBetweenOppositeSignsBlocksThePredictor) {
  // Two overlapping circles straddling the line, each signed by its own side (no cluster
  // rule): the zero set ends where the + and - prohibited areas meet. The tracker crawls
  // into that point and every predictor lands in a prohibited area.
  const Vec2 a{0.1, 0.5}, b{0.9, 0.5};
  const std::vector<Circle> c{{0.5, 0.46, 0.05}, {0.5, 0.54, 0.05}};
  std::vector<double> p;
  for (const Circle& ci : c) {
    p.push_back((detail::signedSide(a, b, {ci.x, ci.y}) > 0 ? 1.0 : -1.0) * 1e-4);
  }
  ObstacleField f(c, p);
  const TrackResult r = trackCurve(f, a, b, {}, {});
  EXPECT_EQ(r.status, StatusCode::PredictorBlocked) << statusName(r.status) << ": " << r.reason;
  EXPECT_FALSE(r.reason.empty());
}

// B enclosed by a ring of overlapping circles: the component of the zero set through A
// cannot reach B.
std::vector<Circle> ringAround(Vec2 centre, double radius, int n, double r) {
  std::vector<Circle> c;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    c.push_back({centre.x + radius * std::cos(t), centre.y + radius * std::sin(t), r});
  }
  return c;
}

TEST(TrackerFailure, EscapeWithoutWallsIsLambdaDiverged) {
  const Vec2 a{0.1, 0.5}, b{0.7, 0.5};
  const auto c = ringAround(b, 0.1, 24, 0.02);
  const ObstacleField f = legField(c, a, b, nullptr);
  const TrackResult r = trackCurve(f, a, b, {}, {});
  EXPECT_EQ(r.status, StatusCode::LambdaDiverged) << statusName(r.status) << ": " << r.reason;
}

TEST(TrackerFailure, LambdaSpan) {
  const Vec2 a{0.1, 0.5}, b{0.7, 0.5};
  const auto c = ringAround(b, 0.1, 24, 0.02);
  const ObstacleField f = legField(c, a, b, nullptr);
  TrackOptions opt;
  opt.lambda_span = 0.05;
  const TrackResult r = trackCurve(f, a, b, opt, {});
  EXPECT_EQ(r.status, StatusCode::LambdaDiverged) << statusName(r.status) << ": " << r.reason;
  EXPECT_NE(r.reason.find("lambda"), std::string::npos);
}

TEST(TrackerFailure, ClosedLoopStagnates) {
  // A starts so close to an obstacle that the zero set through A is a closed loop round it
  // (W dominates the linear part): the tracker cycles without approaching B.
  const std::vector<Circle> c{{0.5, 0.5, 0.05}};
  const std::vector<double> p{1e-3};
  ObstacleField f(c, p);
  const Vec2 a{0.5 + 0.052, 0.5}, b{0.9, 0.9};
  const TrackResult r = trackCurve(f, a, b, {}, {});
  EXPECT_EQ(r.status, StatusCode::Stagnation) << statusName(r.status) << ": " << r.reason;
  EXPECT_NE(r.reason.find("no progress"), std::string::npos);
}

TEST(TrackerFailure, UnreachableToleranceIsCorrectorDiverged) {
  const Vec2 a{0.1, 0.1}, b{0.9, 0.9};
  const ObstacleField f = legField({{0.5, 0.5, 0.1}}, a, b);
  TrackOptions opt;
  opt.newton_tolerance = 1e-300;  // below rounding: Newton can never satisfy eq. 14
  const TrackResult r = trackCurve(f, a, b, opt, {});
  EXPECT_EQ(r.status, StatusCode::CorrectorDiverged) << r.reason;
}

TEST(TrackerFailure, InjectedFaultsMapToTheirStatus) {
  const Vec2 a{0.1, 0.1}, b{0.9, 0.9};
  const ObstacleField f = legField({{0.5, 0.5, 0.1}}, a, b);
  const std::pair<detail::InjectedFault, StatusCode> cases[] = {
      {detail::InjectedFault::PredictorBlocked, StatusCode::PredictorBlocked},
      {detail::InjectedFault::CorrectorDiverged, StatusCode::CorrectorDiverged},
      {detail::InjectedFault::SingularJacobian, StatusCode::SingularJacobian},
      {detail::InjectedFault::Reversion, StatusCode::Reversion},
  };
  const TrackResult clean = trackCurve(f, a, b, {}, {});
  ASSERT_EQ(clean.status, StatusCode::Ok);
  for (auto [fault, code] : cases) {
    const TrackResult r = detail::trackCurveWithFault(f, a, b, {}, {}, fault, 3);
    EXPECT_EQ(r.status, code) << r.reason;
    EXPECT_EQ(r.steps, 3u);
    EXPECT_FALSE(r.reason.empty());
    // The steps before the fault are the production tracker's, bit for bit.
    ASSERT_EQ(r.points.size(), 4u);
    for (std::size_t i = 0; i < r.points.size(); ++i) EXPECT_EQ(r.points[i], clean.points[i]);
  }
  // A fault that never comes into effect leaves the trace exactly as trackCurve's.
  const TrackResult late = detail::trackCurveWithFault(
      f, a, b, {}, {}, detail::InjectedFault::Reversion, clean.steps + 1);
  EXPECT_EQ(late.status, StatusCode::Ok);
  EXPECT_EQ(late.points, clean.points);
  EXPECT_EQ(late.evaluations, clean.evaluations);
}

TEST(Tracker, ChordsStayFreeOnACluttered_field) {
  // Many small circles close to the line: every accepted chord is checked free.
  std::vector<Circle> c;
  for (int i = 0; i < 20; ++i)
    c.push_back({0.1 + 0.04 * i, 0.5 + ((i % 2) ? 0.012 : -0.012), 0.01});
  const Vec2 a{0.02, 0.5}, b{0.98, 0.5};
  const ObstacleField f = legField(c, a, b);
  TrackOptions opt;
  opt.keep_inside = kUnit;
  const TrackResult r = trackCurve(f, a, b, opt, {});
  ASSERT_EQ(r.status, StatusCode::Ok) << r.reason;
  ConfigSpace space{kUnit, c};
  EXPECT_TRUE(validatePath(space, r.points, a, b).isOk())
      << validatePath(space, r.points, a, b).message();
}

}  // namespace
}  // namespace hppm::common
