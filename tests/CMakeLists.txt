# Tests (GoogleTest via CTest; labels unit|integration|system) and benchmarks.
find_package(GTest REQUIRED)
include(GoogleTest)

set(HPPM_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(HPPM_LOOPBACK_PROFILE ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml)

# hppm_add_test(NAME name LABEL unit|integration|system [DDS] [TIMEOUT s] SOURCES ... [LIBS ...])
#   A GoogleTest program with tests/support on its include path and HPPM_TEST_DATA_DIR
#   defined. DDS: the program talks DDS, so its tests run with
#   CYCLONEDDS_URI=file://${HPPM_LOOPBACK_PROFILE} (loopback only). TIMEOUT: ctest's limit per
#   test case.
function(hppm_add_test)
  cmake_parse_arguments(T "DDS" "NAME;LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main hppm_warnings)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${T_NAME} PRIVATE HPPM_TEST_DATA_DIR="${HPPM_TEST_DATA_DIR}")
  set(props LABELS ${T_LABEL})
  if(T_DDS)
    list(APPEND props ENVIRONMENT "CYCLONEDDS_URI=file://${HPPM_LOOPBACK_PROFILE}")
  endif()
  if(T_TIMEOUT)
    list(APPEND props TIMEOUT ${T_TIMEOUT})
  endif()
  gtest_discover_tests(${T_NAME} PROPERTIES ${props} DISCOVERY_TIMEOUT 60)
endfunction()

if(HPPM_BUILD_TESTS)
  add_subdirectory(unit)
  add_subdirectory(integration)
  add_subdirectory(system)
endif()
if(HPPM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HPPM_BUILD_TESTS OR HPPM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
