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
#include <memory>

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

OmplOutcome solveOmpl(const ExactChecker& checker, common::Vec2 start, common::Vec2 goal,
                      OmplPlanner planner, double budget_s, bool simplify, bool cpu_clock) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, checker.bounds().min.x);
  bounds.setHigh(0, checker.bounds().max.x);
  bounds.setLow(1, checker.bounds().min.y);
  bounds.setHigh(1, checker.bounds().max.y);
  space->setBounds(bounds);

  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ss.setStateValidityChecker(std::make_shared<ExactStateValidity>(si, checker));
  si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, checker));

  ob::ScopedState<> s(space);
  ob::ScopedState<> g(space);
  s[0] = start.x;
  s[1] = start.y;
  g[0] = goal.x;
  g[1] = goal.y;
  ss.setStartAndGoalStates(s, g);
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  switch (planner) {
    case OmplPlanner::RRTConnect:
      ss.setPlanner(std::make_shared<og::RRTConnect>(si));
      break;
    case OmplPlanner::RRTstar:
      ss.setPlanner(std::make_shared<og::RRTstar>(si));
      break;
    case OmplPlanner::BITstar:
      ss.setPlanner(std::make_shared<og::BITstar>(si));
      break;
    case OmplPlanner::PRMstar:
      ss.setPlanner(std::make_shared<og::PRMstar>(si));
      break;
  }
  ss.setup();

  OmplOutcome out;
  using Clock = std::chrono::steady_clock;
  // The calling thread's CPU clock, readable from PRM*'s solution-checking thread too.
  clockid_t cpu_id{};
  if (pthread_getcpuclockid(pthread_self(), &cpu_id) != 0) cpu_id = CLOCK_THREAD_CPUTIME_ID;
  const double cpu0 = clockSeconds(cpu_id);
  const auto t0 = Clock::now();
  ob::PlannerStatus status;
  if (cpu_clock) {
    const auto wall_stop = t0 + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(5.0 * budget_s + 1.0));
    status = ss.solve(ob::PlannerTerminationCondition(
        [=] { return clockSeconds(cpu_id) - cpu0 >= budget_s || Clock::now() >= wall_stop; }));
  } else {
    status = ss.solve(budget_s);
  }
  const auto t1 = Clock::now();
  out.solve_cpu_ms = 1000.0 * (clockSeconds(cpu_id) - cpu0);
  out.solve_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.status = status.asString();
  out.exact = (status == ob::PlannerStatus::EXACT_SOLUTION) && ss.haveExactSolutionPath();
  if (!out.exact) return out;

  og::PathGeometric path = ss.getSolutionPath();  // copy: simplification works in place
  out.path = toPolyline(path);
  if (simplify) {
    og::PathSimplifier simplifier(si);
    const auto t2 = Clock::now();
    simplifier.simplifyMax(path);
    const auto t3 = Clock::now();
    out.simplify_ms = std::chrono::duration<double, std::milli>(t3 - t2).count();
    out.simplified = toPolyline(path);
  }
  return out;
}

}  // namespace hppm::bench
