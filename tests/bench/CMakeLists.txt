# tests/bench

# --- bench_scenarios (BENCH): every scenario family through hppm and, when
# HPPM_BUILD_OMPL_BENCH is ON and OMPL is found, through OMPL side by side.
find_package(benchmark REQUIRED)
add_executable(bench_scenarios
  bench_scenarios.cpp
  bench_report.cpp
  exact_checker.cpp
  scenario_set.cpp)
target_link_libraries(bench_scenarios PRIVATE
  hppm::common benchmark::benchmark nlohmann_json::nlohmann_json Threads::Threads hppm_warnings)
target_compile_definitions(bench_scenarios PRIVATE
  HPPM_BENCH_MAPS_DIR="${HPPM_TEST_DATA_DIR}/maps"
  HPPM_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
if(HPPM_BUILD_OMPL_BENCH)
  find_package(ompl QUIET)
  if(ompl_FOUND OR OMPL_FOUND)
    target_sources(bench_scenarios PRIVATE ompl_runner.cpp)
    # OMPL's headers are third-party: include them as system headers (no warnings from them).
    target_include_directories(bench_scenarios SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
    # OMPL's config lists its own dependencies (boost serialization/filesystem/system, ode)
    # by .so dev-symlink; libompl.so already records them, and Debian ships the symlinks only
    # with the -dev packages, so link the absolute paths that exist and let ld resolve the rest.
    set(_hppm_ompl_libs "")
    foreach(_lib IN LISTS OMPL_LIBRARIES)
      if(IS_ABSOLUTE "${_lib}" AND EXISTS "${_lib}")
        list(APPEND _hppm_ompl_libs "${_lib}")
      endif()
    endforeach()
    target_link_libraries(bench_scenarios PRIVATE ${_hppm_ompl_libs})
    target_compile_definitions(bench_scenarios PRIVATE HPPM_BENCH_WITH_OMPL=1)
  else()
    message(WARNING "HPPM_BUILD_OMPL_BENCH is ON but OMPL was not found (apt-get install "
                    "libompl-dev): bench_scenarios is built without the OMPL rows")
  endif()
endif()
# Smoke run: proves the program works end to end (one query per family, tiny OMPL budgets).
# No timing assertion; it fails when the program fails or any returned path is invalid.
add_test(NAME bench_scenarios_smoke
  COMMAND bench_scenarios --benchmark_min_time=0.01)
set_tests_properties(bench_scenarios_smoke PROPERTIES
  LABELS integration
  TIMEOUT 300
  ENVIRONMENT "HPPM_BENCH_QUERIES=1;HPPM_BENCH_BUDGETS=0.01;HPPM_BENCH_ROUNDS=1;HPPM_BENCH_RRTCONNECT_TIMEOUT=0.2;HPPM_BENCH_TENX_CAP=0.05;HPPM_BENCH_DEADLINE_MS=3000")
# The benchmark's exact collision checker decides path validity: unit-test it.
if(HPPM_BUILD_TESTS)
  hppm_add_test(NAME test_bench_exact_checker LABEL unit
    SOURCES test_exact_checker.cpp exact_checker.cpp
    LIBS hppm::common)
  target_include_directories(test_bench_exact_checker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# --- bench_core (MODEL): one HPPM path per iteration on paper-200 / paper-2000, Direct and
# default strategy; median/max time, steps, length / optimum, success (see bench_core.cpp).
find_package(benchmark REQUIRED)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE
  hppm::common benchmark::benchmark nlohmann_json::nlohmann_json hppm_warnings)
target_compile_definitions(bench_core PRIVATE
  HPPM_TEST_DATA_DIR="${HPPM_TEST_DATA_DIR}" HPPM_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# Smoke run (no timing assertion): the program runs end to end on one query per family.
add_test(NAME bench_core_smoke
  COMMAND bench_core --benchmark_filter=q00 --benchmark_min_time=0.001)
set_tests_properties(bench_core_smoke PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "HPPM_BENCH_REPETITIONS=1;HPPM_BENCH_MIN_TIME=0.001;HPPM_BENCH_DEADLINE_MS=2000")

# --- bench_service (CLIENT): plan round trip through hppmd vs in-process, and throughput
# with 1 vs 2 workers (see bench_service.cpp). Spawns hppmd itself (tests/system's
# server_process.hpp), loopback profile, domains 196-198.
find_package(benchmark REQUIRED)
add_executable(bench_service bench_service.cpp)
target_include_directories(bench_service PRIVATE ${PROJECT_SOURCE_DIR}/tests/system
                                                 ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_service PRIVATE
  hppm::client hppm::common benchmark::benchmark Threads::Threads hppm_warnings)
target_compile_definitions(bench_service PRIVATE
  HPPM_TEST_DATA_DIR="${HPPM_TEST_DATA_DIR}"
  HPPM_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HPPMD_PATH="$<TARGET_FILE:hppmd>"
  HPPM_LOOPBACK_PROFILE="${HPPM_LOOPBACK_PROFILE}"
  HPPM_SYSTEST_LOG_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(bench_service hppmd)
# Smoke run (no timing assertion): the service benchmark runs end to end.
add_test(NAME bench_service_smoke
  COMMAND bench_service --benchmark_min_time=0.001)
set_tests_properties(bench_service_smoke PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "CYCLONEDDS_URI=file://${HPPM_LOOPBACK_PROFILE};HPPM_BENCH_BATCH=8")

# --- bench_speed (SPEED, issue 9): hppm's default strategy with 1 and 2 threads against OMPL
# RRTConnect (+ simplifyMax) on generated families (5 seeds each, incl. scale-200000), wall
# and CPU time, exact optima from the benchmark's own tangent-graph solver (cached in
# HPPM_BENCH_CACHE, default <build>/tests/bench/families). See README.md.
add_executable(bench_speed
  bench_speed.cpp
  bench_report.cpp
  exact_checker.cpp
  family_gen.cpp
  shortest_path.cpp)
target_link_libraries(bench_speed PRIVATE
  hppm::common benchmark::benchmark nlohmann_json::nlohmann_json Threads::Threads hppm_warnings)
target_compile_definitions(bench_speed PRIVATE
  HPPM_BENCH_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/families"
  HPPM_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
if(HPPM_BUILD_OMPL_BENCH AND (ompl_FOUND OR OMPL_FOUND))
  target_sources(bench_speed PRIVATE ompl_runner.cpp)
  target_include_directories(bench_speed SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(bench_speed PRIVATE ${_hppm_ompl_libs})
  target_compile_definitions(bench_speed PRIVATE HPPM_BENCH_WITH_OMPL=1)
endif()
# Smoke run: one seed, one query per family except the 200,000-circle one, one OMPL run; its
# optima are computed into a private cache. No timing assertion: it fails when the program
# fails, a path is invalid, a no_path is wrong or a path depends on the thread count.
add_test(NAME bench_speed_smoke COMMAND bench_speed --benchmark_min_time=0.001)
set_tests_properties(bench_speed_smoke PROPERTIES
  LABELS integration
  TIMEOUT 300
  ENVIRONMENT "HPPM_SPEED_SEEDS=1;HPPM_SPEED_SOLVABLE=1;HPPM_SPEED_ROUNDS=1;HPPM_SPEED_OMPL_RUNS=1;HPPM_SPEED_RRTC_TIMEOUT=1;HPPM_SPEED_FAMILIES=paper-200,paper-2000,narrow,enclosed;HPPM_BENCH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/families-smoke")
if(HPPM_BUILD_TESTS)
  hppm_add_test(NAME test_bench_shortest_path LABEL unit
    SOURCES test_shortest_path.cpp shortest_path.cpp exact_checker.cpp scenario_set.cpp
    LIBS hppm::common nlohmann_json::nlohmann_json)
  target_include_directories(test_bench_shortest_path PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_bench_shortest_path PRIVATE
    HPPM_TEST_MAPS_DIR="${HPPM_TEST_DATA_DIR}/maps")
  # The grid reference of bench_real_maps against closed-form optima (grid).
  hppm_add_test(NAME test_grid_reference LABEL unit
    SOURCES test_grid_reference.cpp grid_reference.cpp LIBS hppm::common)
  target_include_directories(test_grid_reference PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

# --- bench_real_maps (GRID): the shared real maps end to end (conversion: circles, circles /
# blocked cells, intrusion, time; planning: success, median / p95 time, length / reference)
# side by side with the grid reference planner (grid_reference.cpp), plus a synthetic
# 4096 x 4096 conversion (see bench_real_maps.cpp).
add_executable(bench_real_maps bench_real_maps.cpp grid_reference.cpp)
target_link_libraries(bench_real_maps PRIVATE hppm::common benchmark::benchmark hppm_warnings)
target_compile_definitions(bench_real_maps PRIVATE
  HPPM_BENCH_REAL_DIR="${HPPM_TEST_DATA_DIR}/maps/real"
  HPPM_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# Smoke run (no timing assertion): every real map converts and plans a few queries; the run
# fails when an ok path fails the grid check.
add_test(NAME bench_real_maps_smoke COMMAND bench_real_maps)
set_tests_properties(bench_real_maps_smoke PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "HPPM_BENCH_REAL_QUERIES=3;HPPM_BENCH_CONVERT_ROUNDS=1;HPPM_BENCH_SYNTHETIC_SIDE=256")
