// The planning façade: request validation, options, prepared map, validator, the direct
// strategy on the shipped paper maps, determinism.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "hppm/common/map_io.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/planner.hpp"
#include "numerics/spatial_grid.hpp"
#include "planner/prepared_map_data.hpp"
#include "validation/disk_index.hpp"

namespace hppm::common {
namespace {

std::string dataPath(const std::string& name) {
  return std::string(HPPM_TEST_DATA_DIR) + "/maps/" + name;
}

std::shared_ptr<const PreparedMap> prepare(Map m) {
  auto r = PreparedMap::build(std::move(m));
  EXPECT_TRUE(r.isOk()) << r.status().toString();
  return r.value();
}

std::shared_ptr<const PreparedMap> loadPrepared(const std::string& name) {
  auto m = loadMapFile(dataPath(name + ".map.json"));
  EXPECT_TRUE(m.isOk()) << m.status().toString();
  return prepare(m.value());
}

Map simpleMap() {
  Map m;
  m.name = "simple";
  m.bounds = {{0.0, 0.0}, {1.0, 1.0}};
  m.circles = {{0.5, 0.5, 0.1}, {0.2, 0.8, 0.05}};
  return m;
}

PlanRequest direct(Vec2 a, Vec2 b) {
  PlanRequest r{a, b, {}};
  r.options.strategy = Strategy::Direct;
  return r;
}

TEST(PlannerOptions, NamesRoundTrip) {
  for (Strategy s : {Strategy::Direct, Strategy::Paper, Strategy::Robust}) {
    EXPECT_EQ(parseStrategy(strategyName(s)), s);
  }
  EXPECT_FALSE(parseStrategy("fast").has_value());
  EXPECT_EQ(strategyName(Strategy::Paper), "paper");
}

TEST(PlannerOptions, ValidateRanges) {
  EXPECT_TRUE(validateOptions({}).isOk());
  auto expectBad = [](PlannerOptions o, const std::string& field) {
    const Status s = validateOptions(o);
    EXPECT_EQ(s.code(), StatusCode::InvalidOption) << field;
    EXPECT_EQ(s.message().rfind(field, 0), 0u) << s.message();
  };
  PlannerOptions o;
  o.deadline_ms = -1;
  expectBad(o, "deadline_ms");
  o = {};
  o.deadline_ms = NAN;
  expectBad(o, "deadline_ms");
  o = {};
  o.obstacle_repulsion = INFINITY;
  expectBad(o, "obstacle_repulsion");
  o = {};
  o.wall_repulsion = -0.1;
  expectBad(o, "wall_repulsion");
  o = {};
  o.initial_step = 0.6;
  expectBad(o, "initial_step");
  o = {};
  o.max_steps = kMaxStepsLimit + 1;
  expectBad(o, "max_steps");
  o.max_steps = kMaxStepsLimit;
  EXPECT_TRUE(validateOptions(o).isOk());
}

TEST(StopCondition, DeadlineAfterABudget) {
  using Clock = StopCondition::Clock;
  const Clock::time_point t0(std::chrono::seconds(100));
  EXPECT_EQ(StopCondition::deadlineAfter(t0, 250.0), t0 + std::chrono::milliseconds(250));
  EXPECT_EQ(StopCondition::deadlineAfter(t0, 0.5), t0 + std::chrono::microseconds(500));
  // No budget, a meaningless one, or one beyond any clock: no deadline.
  for (double none : {0.0, -5.0, static_cast<double>(NAN), 1e300, static_cast<double>(INFINITY)}) {
    EXPECT_EQ(StopCondition::deadlineAfter(t0, none), Clock::time_point::max()) << none;
  }
  const StopCondition past(
      StopCondition::deadlineAfter(Clock::now() - std::chrono::seconds(1), 1.0), {});
  EXPECT_EQ(past.check(), StatusCode::Timeout);
  EXPECT_EQ(StopCondition(StopCondition::deadlineAfter(Clock::now(), 0.0), {}).check(),
            StatusCode::Ok);
}

TEST(Planner, ValidateRequestNamesTheProblem) {
  auto pm = prepare(simpleMap());
  Status s = validateRequest(*pm, direct({NAN, 0.1}, {0.9, 0.9}));
  EXPECT_EQ(s.code(), StatusCode::InvalidRequest);
  EXPECT_NE(s.message().find("start.x"), std::string::npos);
  s = validateRequest(*pm, direct({0.1, 0.1}, {0.9, INFINITY}));
  EXPECT_EQ(s.code(), StatusCode::InvalidRequest);
  EXPECT_NE(s.message().find("goal.y"), std::string::npos);
  s = validateRequest(*pm, direct({-0.1, 0.1}, {0.9, 0.9}));
  EXPECT_EQ(s.code(), StatusCode::StartNotFree);
  EXPECT_NE(s.message().find("outside"), std::string::npos);
  s = validateRequest(*pm, direct({0.1, 0.1}, {0.52, 0.5}));
  EXPECT_EQ(s.code(), StatusCode::GoalNotFree);
  EXPECT_NE(s.message().find("circles[0]"), std::string::npos);
  PlanRequest bad = direct({0.1, 0.1}, {0.9, 0.9});
  bad.options.initial_step = 2.0;
  EXPECT_EQ(validateRequest(*pm, bad).code(), StatusCode::InvalidOption);
  EXPECT_TRUE(validateRequest(*pm, direct({0.1, 0.1}, {0.9, 0.9})).isOk());
  // plan() returns the same status, never a path.
  InlineExecutor ex;
  const PlanResult r = plan(*pm, direct({0.1, 0.1}, {0.52, 0.5}), {}, ex);
  EXPECT_EQ(r.status, StatusCode::GoalNotFree);
  EXPECT_TRUE(r.path.empty());
  EXPECT_FALSE(r.message.empty());
}

TEST(Planner, RobotRadiusGrowsCircles) {
  Map m = simpleMap();
  m.robot_radius = 0.05;
  auto pm = prepare(m);
  EXPECT_FALSE(pm->isFree({0.5, 0.64}));  // within 0.1 + 0.05
  EXPECT_TRUE(pm->isFree({0.5, 0.66}));
  EXPECT_FALSE(pm->isFree({0.02, 0.5}));  // bounds shrunk by 0.05
  EXPECT_EQ(pm->isFree({0.3, 0.3}), isFree(pm->space(), {0.3, 0.3}));
  EXPECT_EQ(PreparedMap::build(Map{}).status().code(), StatusCode::InvalidMap);
}

TEST(Planner, PreparedIsFreeMatchesBruteForce) {
  auto pm = loadPrepared("paper-200-s1");
  for (int i = 0; i <= 120; ++i) {
    for (int j = 0; j <= 120; ++j) {
      const Vec2 p{-0.05 + 1.1 * i / 120.0, -0.05 + 1.1 * j / 120.0};
      ASSERT_EQ(pm->isFree(p), isFree(pm->space(), p)) << p.x << ", " << p.y;
    }
  }
}

TEST(Validator, Cases) {
  auto pm = prepare(simpleMap());
  const Vec2 a{0.1, 0.1}, b{0.9, 0.1};
  EXPECT_TRUE(validatePath(*pm, {a, b}, a, b).isOk());
  // Segment tangent to circle 0 (distance exactly r = 0.1 from its centre): not free.
  const Vec2 c{0.1, 0.4}, d{0.9, 0.4};
  Status s = validatePath(*pm, {c, d}, c, d);
  EXPECT_EQ(s.code(), StatusCode::InvalidPath);
  EXPECT_NE(s.message().find("segment 0"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("circle 0"), std::string::npos) << s.message();
  // Same with the brute-force overload.
  EXPECT_EQ(validatePath(pm->space(), {c, d}, c, d).code(), StatusCode::InvalidPath);
  // Just clear of it: free.
  const Vec2 e{0.1, 0.399999}, f{0.9, 0.399999};
  EXPECT_TRUE(validatePath(*pm, {e, f}, e, f).isOk());
  // A segment through a circle, second segment of three.
  s = validatePath(*pm, {a, {0.3, 0.5}, {0.7, 0.5}, {0.9, 0.9}}, a, {0.9, 0.9});
  EXPECT_NE(s.message().find("segment 1"), std::string::npos) << s.message();
  // Vertex outside the bounds.
  s = validatePath(*pm, {a, {1.01, 0.2}, b}, a, b);
  EXPECT_EQ(s.code(), StatusCode::InvalidPath);
  EXPECT_NE(s.message().find("vertex 1"), std::string::npos) << s.message();
  // Wrong endpoints / too short.
  EXPECT_EQ(validatePath(*pm, {a, {0.9, 0.1000001}}, a, b).code(), StatusCode::InvalidPath);
  EXPECT_EQ(validatePath(*pm, {a}, a, a).code(), StatusCode::InvalidPath);
}

TEST(Validator, DiskTestEdgeCases) {
  using detail::segmentMeetsDisk;
  const Vec2 c{0.0, 0.0};
  EXPECT_TRUE(segmentMeetsDisk({-2, 1}, {2, 1}, c, 1.0));  // tangent: closed disk
  EXPECT_FALSE(segmentMeetsDisk({-2, 1.000001}, {2, 1.000001}, c, 1.0));
  EXPECT_TRUE(segmentMeetsDisk({1, 0}, {3, 0}, c, 1.0));  // end point on the circle
  EXPECT_FALSE(segmentMeetsDisk({1.000001, 0}, {3, 0}, c, 1.0));
  EXPECT_TRUE(segmentMeetsDisk({-3, 0}, {3, 0}, c, 1.0));         // through, ends outside
  EXPECT_TRUE(segmentMeetsDisk({-0.1, 0}, {0.1, 0}, c, 1.0));     // inside
  EXPECT_TRUE(segmentMeetsDisk({0.5, 0.5}, {0.5, 0.5}, c, 1.0));  // a point
  EXPECT_FALSE(segmentMeetsDisk({1, 1}, {1, 1}, c, 1.0));
  // The line passes through the disk but the segment stops short of it.
  EXPECT_FALSE(segmentMeetsDisk({1.5, 0}, {3, 0}, c, 1.0));
  EXPECT_FALSE(segmentMeetsDisk({-3, 0}, {-1.5, 0}, c, 1.0));
  // The foot of the perpendicular inside the segment, the line just clear of the disk.
  // The foot of the perpendicular inside the segment, both end points outside the disk.
  EXPECT_TRUE(segmentMeetsDisk({-2, 0.95}, {2, 0.95}, c, 1.0));
  EXPECT_FALSE(segmentMeetsDisk({-2, 1.05}, {2, 1.05}, c, 1.0));
}

// The final check's own index and disk test answer like a brute-force scan written here
// (growing the circles by the robot radius in the test), and like the tracker's distance
// code wherever the two are not within rounding of the boundary.
TEST(Validator, OwnIndexAgreesWithBruteForceAndWithTheTrackersDistanceCode) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Map m;
  m.name = "random";
  m.bounds = {{-1.0, 2.0}, {3.0, 4.5}};
  m.robot_radius = 0.01;
  for (int i = 0; i < 400; ++i) {
    m.circles.push_back({-1.2 + 4.4 * u(rng), 1.8 + 2.9 * u(rng), 0.005 + 0.06 * u(rng)});
  }
  auto pm = prepare(m);
  const detail::DiskIndex& disks = detail::PreparedMapAccess::data(*pm).validation;
  auto bruteSegment = [&](Vec2 a, Vec2 b) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < m.circles.size(); ++i) {
      const Circle& c = m.circles[i];
      if (detail::segmentMeetsDisk(a, b, {c.x, c.y}, c.r + m.robot_radius)) {
        return static_cast<std::ptrdiff_t>(i);
      }
    }
    return -1;
  };
  int hits = 0, compared = 0;
  for (int k = 0; k < 6000; ++k) {
    const Vec2 a{-1.0 + 4.0 * u(rng), 2.0 + 2.5 * u(rng)};
    Vec2 b;
    switch (k % 3) {
      case 0:  // short, like tracker chords
        b = {a.x + 0.01 * (u(rng) - 0.5), a.y + 0.01 * (u(rng) - 0.5)};
        break;
      case 1:  // anywhere, up to the whole diagonal
        b = {-1.0 + 4.0 * u(rng), 2.0 + 2.5 * u(rng)};
        break;
      default:  // a point
        b = a;
    }
    const std::ptrdiff_t first = bruteSegment(a, b);
    ASSERT_EQ(disks.firstDiskMeeting(a, b), first) << k;
    if (a == b) {
      ASSERT_EQ(disks.firstDiskContaining(a), first) << k;
    }
    hits += first >= 0;
    // The tracker's and strategies' distance code (numerics/spatial_grid.hpp), an
    // independent formulation: the same verdict away from the boundary.
    for (std::size_t i = 0; i < m.circles.size(); i += 7) {
      const Circle& c = m.circles[i];
      const double r = c.r + m.robot_radius;
      const double d = std::sqrt(detail::segmentDistanceSquared(a, b, {c.x, c.y}));
      if (std::abs(d - r) < 1e-12) continue;
      ASSERT_EQ(detail::segmentMeetsDisk(a, b, {c.x, c.y}, r), d <= r) << k << " " << i;
      ++compared;
    }
  }
  EXPECT_GT(hits, 1000);  // both outcomes exercised
  EXPECT_LT(hits, 5000);
  EXPECT_GT(compared, 100000);
  // A whole path: the same first failing segment and circle as the brute-force overload
  // on the configuration space grown here.
  ConfigSpace grown{{{m.bounds.min.x + 0.01, m.bounds.min.y + 0.01},
                     {m.bounds.max.x - 0.01, m.bounds.max.y - 0.01}},
                    {}};
  for (const Circle& c : m.circles) grown.circles.push_back({c.x, c.y, c.r + m.robot_radius});
  for (int k = 0; k < 200; ++k) {
    Polyline path;
    for (int v = 0; v < 6; ++v) path.push_back({-0.9 + 3.8 * u(rng), 2.1 + 2.3 * u(rng)});
    const Status a = validatePath(*pm, path, path.front(), path.back());
    const Status b = validatePath(grown, path, path.front(), path.back());
    ASSERT_EQ(a.code(), b.code()) << k;
    ASSERT_EQ(a.message(), b.message()) << k;
  }
}

void expectValidOk(const PreparedMap& pm, const PlanRequest& req, const PlanResult& r) {
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_TRUE(r.path.front() == req.start);
  EXPECT_TRUE(r.path.back() == req.goal);
  EXPECT_TRUE(validatePath(pm.space(), r.path, req.start, req.goal).isOk());
  EXPECT_DOUBLE_EQ(r.length, polylineLength(r.path));
  EXPECT_GT(r.steps, 0u);
  ASSERT_EQ(r.submaps.size(), 1u);
  EXPECT_EQ(r.submaps[0].status, StatusCode::Ok);
  EXPECT_TRUE(r.message.empty());
}

TEST(PlannerMaps, Paper200CornerToCorner) {
  auto pm = loadPrepared("paper-200-s1");
  InlineExecutor ex;
  const PlanRequest req = direct({0.0, 0.0}, {1.0, 1.0});
  const PlanResult r = plan(*pm, req, {}, ex);
  expectValidOk(*pm, req, r);
  EXPECT_GT(r.length, 1.4329131313826253);  // strictly longer than the exact optimum
  EXPECT_LT(r.length, 2.0);
}

TEST(PlannerMaps, Paper2000CornerToCorner) {
  auto pm = loadPrepared("paper-2000-s1");
  InlineExecutor ex;
  const PlanRequest req = direct({0.0, 0.0}, {1.0, 1.0});
  const PlanResult r = plan(*pm, req, {}, ex);
  expectValidOk(*pm, req, r);
  EXPECT_GT(r.length, 1.4287403242396977);
  EXPECT_LT(r.length, 2.0);
}

TEST(PlannerMaps, EveryPaperQueryDirect) {
  for (const char* name : {"paper-200-s1", "paper-2000-s1"}) {
    auto pm = loadPrepared(name);
    auto qs = loadQueriesFile(dataPath(std::string(name) + ".queries.json"));
    ASSERT_TRUE(qs.isOk());
    InlineExecutor ex;
    for (std::size_t i = 0; i < qs.value().queries.size(); ++i) {
      const Query& q = qs.value().queries[i];
      const PlanRequest req = direct(q.start, q.goal);
      SCOPED_TRACE(std::string(name) + " query " + std::to_string(i));
      expectValidOk(*pm, req, plan(*pm, req, {}, ex));
    }
  }
}

TEST(PlannerMaps, DeterministicBitIdentical) {
  auto pm = loadPrepared("paper-2000-s1");
  InlineExecutor ex;
  const PlanRequest req = direct({0.0, 0.0}, {1.0, 1.0});
  const PlanResult r1 = plan(*pm, req, {}, ex);
  const PlanResult r2 = plan(*pm, req, {}, ex);
  ASSERT_EQ(r1.path.size(), r2.path.size());
  for (std::size_t i = 0; i < r1.path.size(); ++i) {
    ASSERT_TRUE(r1.path[i] == r2.path[i]) << i;
  }
  EXPECT_EQ(r1.steps, r2.steps);
}

TEST(PlannerMaps, ScaledAndShiftedMapGivesTheSameShape) {
  // The paper's ROS run uses a 40 m map: the normalised frame makes the planner scale-free.
  auto m = loadMapFile(dataPath("paper-200-s1.map.json")).value();
  auto pm1 = prepare(m);
  Map big = m;
  const double k = 40.0;
  const Vec2 off{-17.0, 3.5};
  big.bounds = {{off.x, off.y}, {off.x + k, off.y + k}};
  for (Circle& c : big.circles) c = {off.x + k * c.x, off.y + k * c.y, k * c.r};
  auto pm2 = prepare(big);
  InlineExecutor ex;
  const PlanRequest r1 = direct({0.0, 0.0}, {1.0, 1.0});
  const PlanRequest r2 = direct(off, {off.x + k, off.y + k});
  const PlanResult a = plan(*pm1, r1, {}, ex);
  const PlanResult b = plan(*pm2, r2, {}, ex);
  expectValidOk(*pm1, r1, a);
  expectValidOk(*pm2, r2, b);
  EXPECT_NEAR(b.length / k, a.length, 1e-6 * a.length);
}

TEST(PlannerMaps, RobotRadiusPathKeepsClearance) {
  auto m = loadMapFile(dataPath("paper-200-s1.map.json")).value();
  m.robot_radius = 0.004;
  auto pm = prepare(m);
  InlineExecutor ex;
  const PlanRequest req = direct({0.01, 0.01}, {0.99, 0.99});
  const PlanResult r = plan(*pm, req, {}, ex);
  expectValidOk(*pm, req, r);
}

TEST(Planner, StartEqualsGoal) {
  auto pm = prepare(simpleMap());
  InlineExecutor ex;
  const PlanResult r = plan(*pm, direct({0.1, 0.1}, {0.1, 0.1}), {}, ex);
  EXPECT_EQ(r.status, StatusCode::Ok);
  EXPECT_EQ(r.path.size(), 2u);
  EXPECT_EQ(r.length, 0.0);
}

TEST(Planner, FailuresCarryReasonAndTrack) {
  auto pm = loadPrepared("paper-200-s1");
  InlineExecutor ex;
  PlanRequest req = direct({0.0, 0.0}, {1.0, 1.0});
  req.options.max_steps = 5;
  const PlanResult r = plan(*pm, req, {}, ex);
  EXPECT_EQ(r.status, StatusCode::StepLimit);
  EXPECT_TRUE(r.path.empty());
  EXPECT_NE(r.message.find("step limit"), std::string::npos) << r.message;
  ASSERT_EQ(r.failed_tracks.size(), 1u);
  EXPECT_EQ(r.failed_tracks[0].points.size(), 6u);
  EXPECT_TRUE(r.failed_tracks[0].points.front() == req.start);
  EXPECT_EQ(r.steps, 5u);

  CancelToken token;
  token.cancel();
  const PlanResult c = plan(*pm, direct({0.0, 0.0}, {1.0, 1.0}),
                            StopCondition(StopCondition::Clock::time_point::max(), token), ex);
  EXPECT_EQ(c.status, StatusCode::Cancelled);
  const PlanResult t = plan(*pm, direct({0.0, 0.0}, {1.0, 1.0}),
                            StopCondition::after(std::chrono::nanoseconds(-1)), ex);
  EXPECT_EQ(t.status, StatusCode::Timeout);
}

TEST(Planner, OtherStrategiesReturnValidResults) {
  auto pm = loadPrepared("paper-200-s1");
  InlineExecutor ex;
  for (Strategy s : {Strategy::Paper, Strategy::Robust}) {
    PlanRequest req{{0.0, 0.0}, {1.0, 1.0}, {}};
    req.options.strategy = s;
    const PlanResult r = plan(*pm, req, {}, ex);
    if (r.status == StatusCode::Ok) {
      EXPECT_TRUE(validatePath(pm->space(), r.path, req.start, req.goal).isOk());
    } else {
      EXPECT_FALSE(r.message.empty());
    }
  }
}

TEST(Planner, RepulsionOverridesAreUsed) {
  auto pm = loadPrepared("paper-200-s1");
  InlineExecutor ex;
  PlanRequest a = direct({0.0, 0.0}, {1.0, 1.0});
  PlanRequest b = a;
  b.options.obstacle_repulsion = 1e-4;
  const PlanResult ra = plan(*pm, a, {}, ex);
  const PlanResult rb = plan(*pm, b, {}, ex);
  ASSERT_EQ(ra.status, StatusCode::Ok);
  if (rb.status == StatusCode::Ok) {
    EXPECT_NE(ra.length, rb.length);
    EXPECT_TRUE(validatePath(pm->space(), rb.path, b.start, b.goal).isOk());
  } else {
    EXPECT_FALSE(rb.message.empty());
  }
}

}  // namespace
}  // namespace hppm::common
