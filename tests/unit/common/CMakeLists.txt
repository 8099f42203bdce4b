# Core unit tests, one executable per area (each area's list in its own file while the core
# is built in parallel).
include(${CMAKE_CURRENT_SOURCE_DIR}/tests_model.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/tests_numerics.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/tests_strategy.cmake OPTIONAL)
