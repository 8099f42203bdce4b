# owned by the model work; list .cpp files relative to common/
list(APPEND HPPM_COMMON_SOURCES
  src/status.cpp
  src/geometry.cpp
  src/map.cpp
  src/map_io.cpp
  src/svg.cpp
  src/worker_pool.cpp
)
