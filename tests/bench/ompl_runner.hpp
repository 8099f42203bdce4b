#pragma once
/// @file ompl_runner.hpp
/// OMPL on the scenario maps: RealVectorStateSpace(2) over the configuration-space bounds,
/// exact point-vs-circle state validity and an exact segment-vs-circle motion validator (both
/// from ExactChecker, no discrete sampling along motions). Only this file's .cpp includes OMPL.

#include <cstdint>
#include <string>

#include "exact_checker.hpp"
#include "hppm/common/geometry.hpp"

namespace hppm::bench {

enum class OmplPlanner { RRTConnect, RRTstar, BITstar, PRMstar };

/// Display name, e.g. "RRT*".
const char* omplPlannerName(OmplPlanner p);

/// Outcome of one OMPL solve.
struct OmplOutcome {
  bool exact = false;           ///< an exact solution was found (approximate ones do not count)
  double solve_ms = 0.0;        ///< wall time of solve() (setup excluded)
  double solve_cpu_ms = 0.0;    ///< CPU time of the calling thread during solve()
  common::Polyline path;        ///< the solution as returned (empty when !exact)
  double simplify_ms = 0.0;     ///< wall time of PathSimplifier::simplifyMax (when requested)
  common::Polyline simplified;  ///< after simplifyMax (when requested and exact)
  std::string status;           ///< OMPL's PlannerStatus as text
};

/// Seeds OMPL's global RNG (call once, before any solve) and silences OMPL's info output.
void initOmpl(std::uint32_t seed);

/// OMPL library version string.
std::string omplVersion();

/// Plans start -> goal with a fresh planner for `budget_s` seconds. RRTConnect stops at its
/// first solution; RRT*, BIT* and PRM* use the path-length objective with no cost threshold,
/// so they refine until the budget ends. With `cpu_clock` the budget is CPU time of the
/// calling thread (the thread that samples and checks motions in all four planners), with a
/// wall-clock safety stop at 5 x budget + 1 s. Thread-safe (each call owns its planner).
OmplOutcome solveOmpl(const ExactChecker& checker, common::Vec2 start, common::Vec2 goal,
                      OmplPlanner planner, double budget_s, bool simplify, bool cpu_clock);

}  // namespace hppm::bench
