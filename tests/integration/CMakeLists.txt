# tests/integration: the built `hppm` CLI run as a process (owned by the model work).
hppm_add_test(NAME test_cli LABEL integration
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.cpp
  LIBS hppm::common nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE HPPM_CLI_PATH="$<TARGET_FILE:hppm_cli>")
add_dependencies(test_cli hppm_cli)
include(${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)  # install/export consumer test (client work)
# The shared real maps (tests/data/maps/real/): conversion proofs and grid-checked plans
# against the grid reference planner (tests/bench/grid_reference.cpp, shared with the bench).
hppm_add_test(NAME test_real_maps LABEL integration
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_real_maps.cpp
          ${PROJECT_SOURCE_DIR}/tests/bench/grid_reference.cpp
  LIBS hppm::common)
target_include_directories(test_real_maps PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench)
hppm_add_test(NAME test_cli_grid LABEL integration
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_grid.cpp
  LIBS hppm::common nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_grid PRIVATE HPPM_CLI_PATH="$<TARGET_FILE:hppm_cli>")
add_dependencies(test_cli_grid hppm_cli)
