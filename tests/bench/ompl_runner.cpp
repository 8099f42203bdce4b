#include "ompl_runner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "bench_clock.hpp"

namespace hppm::bench {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

common::Vec2 toVec(const ob::State* s) {
  const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
  return {rv->values[0], rv->values[1]};
}

/// Exact point-vs-circle test (and bounds) through the uniform grid.
class ExactStateValidity final : public ob::StateValidityChecker {
 public:
  ExactStateValidity(const ob::SpaceInformationPtr& si, const ExactChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* state) const override { return checker_.pointFree(toVec(state)); }

 private:
  const ExactChecker& checker_;
};

/// Exact segment-vs-circle motion validation: the segment's distance to every nearby centre,
/// not samples along it.
class ExactMotionValidator final : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const ExactChecker& checker)
      : ob::MotionValidator(si), checker_(checker) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checker_.segmentFree(toVec(s1), toVec(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const common::Vec2 a = toVec(s1);
    const common::Vec2 b = toVec(s2);
    if (checker_.segmentFree(a, b)) {
      ++valid_;
      return true;
    }
    ++invalid_;
    // [a, contact) is free by construction; step back from the exact first contact until the
    // interpolated point itself is free.
    double t = checker_.firstContact(a, b);
    double back = 1e-9;
    while (t > 0.0 && !checker_.pointFree(a + t * (b - a))) {
      t = std::max(0.0, t - back);
      back *= 4.0;
    }
    last_valid.second = t;
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
    return false;
  }

 private:
  const ExactChecker& checker_;
};

common::Polyline toPolyline(const og::PathGeometric& path) {
  common::Polyline out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(toVec(path.getState(i)));
  return out;
}

}  // namespace

const char* omplPlannerName(OmplPlanner p) {
  switch (p) {
    case OmplPlanner::RRTConnect:
      return "RRTConnect";
    case OmplPlanner::RRTstar:
      return "RRT*";
    case OmplPlanner::BITstar:
      return "BIT*";
    case OmplPlanner::PRMstar:
      return "PRM*";
  }
  return "?";
}

void initOmpl(std::uint32_t seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(seed);
}

// Debian's config.h leaves OMPL_VERSION empty; the numeric parts are set.
std::string omplVersion() {
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

double omplDefaultRange(const common::Bounds& bounds) {
  // RealVectorStateSpace::getMaximumExtent() is the bounds' diagonal; RRT's default range is
  // 0.2 x that (ompl/tools/config/MagicConstants.h, MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION).
  return 0.2 * std::hypot(bounds.width(), bounds.height());
}

struct OmplSession::Impl {
  std::shared_ptr<const ExactChecker> checker;
  OmplPlanner kind;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  std::unique_ptr<og::SimpleSetup> ss;
  ob::PlannerPtr planner;
  std::shared_ptr<ExactMotionValidator> motion;
  std::unique_ptr<og::PathSimplifier> simplifier;
  double range = 0.0;
};

OmplSession::OmplSession(std::shared_ptr<const ExactChecker> checker, OmplPlanner planner,
                         double range)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.checker = std::move(checker);
  m.kind = planner;
  m.space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, m.checker->bounds().min.x);
  bounds.setHigh(0, m.checker->bounds().max.x);
  bounds.setLow(1, m.checker->bounds().min.y);
  bounds.setHigh(1, m.checker->bounds().max.y);
  m.space->setBounds(bounds);

  m.ss = std::make_unique<og::SimpleSetup>(m.space);
  const ob::SpaceInformationPtr& si = m.ss->getSpaceInformation();
  m.ss->setStateValidityChecker(std::make_shared<ExactStateValidity>(si, *m.checker));
  m.motion = std::make_shared<ExactMotionValidator>(si, *m.checker);
  si->setMotionValidator(m.motion);
  m.ss->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  switch (planner) {
    case OmplPlanner::RRTConnect: {
      auto p = std::make_shared<og::RRTConnect>(si);
      if (range > 0.0) p->setRange(range);
      m.planner = p;
      break;
    }
    case OmplPlanner::RRTstar: {
      auto p = std::make_shared<og::RRTstar>(si);
      if (range > 0.0) p->setRange(range);
      m.planner = p;
      break;
    }
    case OmplPlanner::BITstar:
      m.planner = std::make_shared<og::BITstar>(si);
      break;
    case OmplPlanner::PRMstar:
      m.planner = std::make_shared<og::PRMstar>(si);
      break;
  }
  m.ss->setPlanner(m.planner);
  // A placeholder query so that setup() configures everything now, not in the first solve().
  ob::ScopedState<> s(m.space);
  s[0] = m.checker->bounds().min.x;
  s[1] = m.checker->bounds().min.y;
  m.ss->setStartAndGoalStates(s, s);
  m.ss->setup();
  if (planner == OmplPlanner::RRTConnect || planner == OmplPlanner::RRTstar) {
    m.range = range > 0.0 ? range : omplDefaultRange(m.checker->bounds());
  }
  m.simplifier = std::make_unique<og::PathSimplifier>(si);
}

OmplSession::~OmplSession() = default;

OmplPlanner OmplSession::planner() const {
  return impl_->kind;
}

double OmplSession::range() const {
  return impl_->range;
}

OmplOutcome OmplSession::solve(common::Vec2 start, common::Vec2 goal, double budget_s,
                               bool simplify, bool cpu_clock) {
  Impl& m = *impl_;
  // --- untimed: the query and a clean planner
  ob::ScopedState<> s(m.space);
  ob::ScopedState<> g(m.space);
  s[0] = start.x;
  s[1] = start.y;
  g[0] = goal.x;
  g[1] = goal.y;
  m.ss->setStartAndGoalStates(s, g);
  m.ss->clear();  // the planner's trees/roadmap and the previous solution
  m.motion->resetMotionCounter();

  OmplOutcome out;
  using Clock = std::chrono::steady_clock;
  // The calling thread's CPU clock, readable from PRM*'s roadmap thread too.
  clockid_t cpu_id{};
  if (pthread_getcpuclockid(pthread_self(), &cpu_id) != 0) cpu_id = CLOCK_THREAD_CPUTIME_ID;
  const auto budget =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget_s));
  // Termination conditions evaluated in the planning loop itself. (SimpleSetup::solve(double)
  // with a budget >= 1 s starts a helper thread that re-evaluates the condition every
  // budget/100 in 1 ms sleeps; joining it when a fast solve returns costs up to one sleep,
  // ~1 ms, which the old runner measured as RRTConnect's time on sparse maps.)
  std::optional<ob::PlannerTerminationCondition> ptc;
  // --- timed: solve() only
  const double cpu0 = clockSeconds(cpu_id);
  const auto t0 = Clock::now();
  if (cpu_clock) {
    const auto wall_stop = t0 + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(5.0 * budget_s + 1.0));
    // Reading a thread's CPU clock is a system call (~1 us here), far more than one planner
    // iteration on a sparse map: read it at most every kCpuPollWall of wall time (the budget
    // overruns by at most that), the cheap steady clock in between.
    constexpr auto kCpuPollWall = std::chrono::microseconds(100);
    auto next_poll = std::make_shared<Clock::time_point>(t0 + kCpuPollWall);
    ptc.emplace([=] {
      const auto now = Clock::now();
      if (now >= wall_stop) return true;
      if (now < *next_poll) return false;
      *next_poll = now + kCpuPollWall;
      return clockSeconds(cpu_id) - cpu0 >= budget_s;
    });
  } else {
    const auto stop = t0 + budget;
    ptc.emplace([=] { return Clock::now() >= stop; });
  }
  const ob::PlannerStatus status = m.ss->solve(*ptc);
  const auto t1 = Clock::now();
  const double cpu1 = clockSeconds(cpu_id);
  // --- untimed: read the result
  out.solve_cpu_ms = 1000.0 * (cpu1 - cpu0);
  out.solve_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.motion_checks = m.motion->getValidMotionCount() + m.motion->getInvalidMotionCount();
  out.status = status.asString();
  out.exact = (status == ob::PlannerStatus::EXACT_SOLUTION) && m.ss->haveExactSolutionPath();
  if (!out.exact) return out;

  og::PathGeometric path = m.ss->getSolutionPath();  // copy: simplification works in place
  out.path = toPolyline(path);
  if (simplify) {
    const double c2 = clockSeconds(cpu_id);
    const auto t2 = Clock::now();
    m.simplifier->simplifyMax(path);
    const auto t3 = Clock::now();
    out.simplify_cpu_ms = 1000.0 * (clockSeconds(cpu_id) - c2);
    out.simplify_ms = std::chrono::duration<double, std::milli>(t3 - t2).count();
    out.simplified = toPolyline(path);
  }
  return out;
}

}  // namespace hppm::bench
