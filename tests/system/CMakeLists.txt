# tests/system: the real hppmd as a child process (server_process.hpp), one DDS domain id
# per test, loopback profile only. Label "system".
#
# hppm_add_system_test(NAME n SOURCES ... [LIBS ...])
#   hppm_add_test with LABEL system, DDS and a 120 s limit per test, plus HPPMD_PATH /
#   HPPM_LOOPBACK_PROFILE / HPPM_SYSTEST_LOG_DIR / HPPM_SOURCE_DIR compile definitions and a
#   build dependency on hppmd.
#   Domain ids: server-driven tests 100-139, client-driven 140-199 (see server_process.hpp).
function(hppm_add_system_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  hppm_add_test(NAME ${T_NAME} LABEL system DDS TIMEOUT 120 SOURCES ${T_SOURCES}
                LIBS ${T_LIBS} Threads::Threads)
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${T_NAME} PRIVATE
    HPPMD_PATH="$<TARGET_FILE:hppmd>"
    HPPM_LOOPBACK_PROFILE="${HPPM_LOOPBACK_PROFILE}"
    HPPM_SYSTEST_LOG_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    HPPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${T_NAME} hppmd)
endfunction()

# Server-driven tests (SERVICE).
hppm_add_system_test(NAME test_system_server
  SOURCES test_server_status_codes.cpp test_server_load.cpp test_server_lifecycle.cpp
          test_server_maps.cpp test_server_robustness.cpp
  LIBS hppm::dds hppm::common)

# Client-driven tests (CLIENT) live in their own list file.
include(${CMAKE_CURRENT_SOURCE_DIR}/tests_client.cmake OPTIONAL)

# Hardening (issue 11): hostile input and faults end to end. Domain ids 80-99.
hppm_add_system_test(NAME test_system_hardening
  SOURCES test_hardening.cpp test_cli_faults.cpp
  LIBS hppm::client hppm::dds hppm::common)
target_compile_definitions(test_system_hardening PRIVATE HPPM_CLI_PATH="$<TARGET_FILE:hppm_cli>")
add_dependencies(test_system_hardening hppm_cli)

# Soak regression (issue 11): the heap a server keeps per short-lived client (domain 86).
# The clients are processes of dds_churn_client (hppm::dds only, no hppmd needed).
add_executable(dds_churn_client dds_churn_client.cpp)
target_link_libraries(dds_churn_client PRIVATE hppm::dds hppm::common hppm_warnings)
hppm_add_system_test(NAME test_instance_growth
  SOURCES test_instance_growth.cpp
  LIBS hppm::dds hppm::common)
target_compile_definitions(test_instance_growth PRIVATE
  HPPM_CHURN_CLIENT_PATH="$<TARGET_FILE:dds_churn_client>")
add_dependencies(test_instance_growth dds_churn_client)

# The ROS 2 face: hppmd --ros2 against a stand-in ROS 2 node in plain Cyclone C
# (ros2_node.hpp). Domain ids 210-219.
hppm_add_system_test(NAME test_ros2_system
  SOURCES test_ros2_system.cpp
  LIBS hppm::ros2_idl hppm::dds hppm::common)

# Occupancy-grid maps in hppmd (grid work, domain ids 20-29).
hppm_add_system_test(NAME test_grid_server
  SOURCES test_grid_server.cpp
  LIBS hppm::client hppm::common)
target_compile_definitions(test_grid_server PRIVATE HPPM_CLI_PATH="$<TARGET_FILE:hppm_cli>")
add_dependencies(test_grid_server hppm_cli)
