#pragma once
/// @file ompl_runner.hpp
/// OMPL on the scenario maps, set up as a skilled OMPL user would: RealVectorStateSpace(2)
/// over the configuration-space bounds, an exact point-vs-circle state validity checker and an
/// exact segment-vs-circle motion validator sharing one uniform-grid index (ExactChecker; no
/// discrete sampling along motions). A session builds the space, SimpleSetup, planner and
/// path simplifier once (setup() outside any timed region); each query only sets the start
/// and goal and clear()s the planner, and the timed region holds nothing but solve() (and
/// simplifyMax when asked). Only this file's .cpp includes OMPL.

#include <cstdint>
#include <memory>
#include <string>

#include "exact_checker.hpp"
#include "hppm/common/geometry.hpp"

namespace hppm::bench {

enum class OmplPlanner { RRTConnect, RRTstar, BITstar, PRMstar };

/// Display name, e.g. "RRT*".
const char* omplPlannerName(OmplPlanner p);

/// Outcome of one OMPL solve.
struct OmplOutcome {
  bool exact = false;               ///< an exact solution was found (approximate ones do not count)
  double solve_ms = 0.0;            ///< wall time of solve() alone
  double solve_cpu_ms = 0.0;        ///< CPU time of the calling thread during solve()
  common::Polyline path;            ///< the solution as returned (empty when !exact)
  double simplify_ms = 0.0;         ///< wall time of PathSimplifier::simplifyMax (when asked)
  double simplify_cpu_ms = 0.0;     ///< CPU time of the calling thread during simplifyMax
  common::Polyline simplified;      ///< after simplifyMax (when requested and exact)
  std::uint64_t motion_checks = 0;  ///< MotionValidator::checkMotion calls during solve()
  std::string status;               ///< OMPL's PlannerStatus as text
};

/// Seeds OMPL's global RNG (call once, before any session exists) and silences OMPL's info
/// output. Every planner and simplifier draws its own seed from this sequence, so a run is
/// reproducible when sessions and solves happen in the same order.
void initOmpl(std::uint32_t seed);

/// OMPL library version string.
std::string omplVersion();

/// OMPL's default RRT/RRTConnect range on these bounds: 0.2 x the space's maximum extent.
double omplDefaultRange(const common::Bounds& bounds);

/// One planner on one map, reused for many queries. Not thread-safe: one session per thread
/// (sessions on the same checker may run concurrently).
class OmplSession {
 public:
  /// Builds the space, validity checker, motion validator, SimpleSetup and planner, and calls
  /// setup(). `range` > 0 sets the planner's maximum motion length (RRTConnect, RRT*); 0
  /// keeps OMPL's default. RRT*, BIT* and PRM* use the path-length objective with no cost
  /// threshold (they refine until their budget ends).
  OmplSession(std::shared_ptr<const ExactChecker> checker, OmplPlanner planner, double range = 0.0);
  ~OmplSession();
  OmplSession(const OmplSession&) = delete;
  OmplSession& operator=(const OmplSession&) = delete;

  /// Plans start -> goal. Untimed: set the start and goal, clear() the planner's data and the
  /// previous solution. Timed: solve() with a termination condition evaluated in the planning
  /// loop (no helper thread); RRTConnect stops at its first solution. With `cpu_clock` the
  /// budget is CPU time of the calling thread (which samples and checks motions in all four
  /// planners), with a wall-clock safety stop at 5 x budget + 1 s. When `simplify`, the
  /// solution is copied (untimed) and PathSimplifier::simplifyMax runs on the copy (timed
  /// separately).
  OmplOutcome solve(common::Vec2 start, common::Vec2 goal, double budget_s, bool simplify,
                    bool cpu_clock);

  OmplPlanner planner() const;
  double range() const;  ///< the range in use (OMPL's default when 0 was given), 0 if none

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hppm::bench
