# tests/integration: the built `hppm` CLI run as a process (owned by the model work).
hppm_add_test(NAME test_cli LABEL integration
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.cpp
  LIBS hppm::common nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE HPPM_CLI_PATH="$<TARGET_FILE:hppm_cli>")
add_dependencies(test_cli hppm_cli)
include(${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)  # install/export consumer test (client work)
