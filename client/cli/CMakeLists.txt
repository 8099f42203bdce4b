# The `hppm` command-line client (owned by the model work; the client work adds the remote
# subcommands). One file per subcommand; the list of subcommands is commands.cpp.
add_executable(hppm_cli
  main.cpp
  args.cpp
  commands.cpp
  plan_command.cpp
  plan_local.cpp
  plan_report.cpp
  plan_remote.cpp
  remote_support.cpp
  status_command.cpp
  maps_command.cpp
  grid_support.cpp
  interrupt.cpp
)
set_target_properties(hppm_cli PROPERTIES OUTPUT_NAME hppm)
target_compile_definitions(hppm_cli PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
target_include_directories(hppm_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hppm_cli PRIVATE hppm::client hppm::common hppm_warnings)
install(TARGETS hppm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
