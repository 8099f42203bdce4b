# Client-driven system tests (CLIENT): hppm::client against the real hppmd.
# Domain ids 140-149 (test_client_system.cpp), 150-159 (test_cli_remote.cpp).
hppm_add_system_test(NAME test_client_system
  SOURCES test_client_system.cpp
  LIBS hppm::client hppm::dds hppm::common)

# The `hppm` CLI's remote subcommands against the real hppmd.
hppm_add_system_test(NAME test_cli_remote
  SOURCES test_cli_remote.cpp
  LIBS hppm::common)
target_compile_definitions(test_cli_remote PRIVATE HPPM_CLI_PATH="$<TARGET_FILE:hppm_cli>")
add_dependencies(test_cli_remote hppm_cli)

# Deployable service (issue 10, dist): persistence, several servers, client defences,
# DDS Security. Domain ids 60-79 (50-59: tests/unit/client).
hppm_add_system_test(NAME test_system_dist
  SOURCES test_dist_persistence.cpp test_dist_servers.cpp test_dist_security.cpp
  LIBS hppm::client hppm::server hppm::dds hppm::common nlohmann_json::nlohmann_json)
target_compile_definitions(test_system_dist PRIVATE HPPM_CLI_PATH="$<TARGET_FILE:hppm_cli>")
add_dependencies(test_system_dist hppm_cli)
