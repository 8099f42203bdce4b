# owned by the strategy work; list .cpp files relative to common/
list(APPEND HPPM_COMMON_SOURCES
  src/strategy_grid.cpp
  src/strategy_shorten.cpp
  src/strategy_aux.cpp
  src/strategy_legs.cpp
  src/strategy_paper.cpp
  src/strategy_robust.cpp
)
# plan() (planner.cpp) dispatches Paper / Robust to detail::planPaper / planRobust.
set_property(SOURCE src/planner.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             HPPM_HAVE_PAPER_STRATEGY HPPM_HAVE_ROBUST_STRATEGY)
