# owned by the strategy work; list .cpp files relative to common/
list(APPEND HPPM_COMMON_SOURCES
  src/strategy_circle_index.cpp
  src/strategy_grid.cpp
  src/strategy_shorten.cpp
)
