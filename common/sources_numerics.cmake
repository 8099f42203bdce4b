# owned by the numerics work; list .cpp files relative to common/
list(APPEND HPPM_COMMON_SOURCES
  src/field.cpp
  src/spatial_grid.cpp
  src/tracker.cpp
  src/repulsion.cpp
  src/prepared_map.cpp
  src/path_validator.cpp
  src/strategy_direct.cpp
  src/planner.cpp
  src/planner_options.cpp
)
