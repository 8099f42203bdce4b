# Tests (GoogleTest via CTest; labels unit|integration|system) and benchmarks.
find_package(GTest REQUIRED)
include(GoogleTest)

set(HPPM_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(HPPM_LOOPBACK_PROFILE ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml)

# hppm_add_test(NAME name LABEL unit|integration|system SOURCES ... [LIBS ...])
function(hppm_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main hppm_warnings)
  target_compile_definitions(${T_NAME} PRIVATE HPPM_TEST_DATA_DIR="${HPPM_TEST_DATA_DIR}")
  gtest_discover_tests(${T_NAME} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

if(HPPM_BUILD_TESTS)
  add_subdirectory(unit)
  add_subdirectory(integration)
  add_subdirectory(system)
endif()
if(HPPM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
