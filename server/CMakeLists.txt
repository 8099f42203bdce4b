# hppm::server (hppm_server_core): config, map registry, intake, job scheduler on the
# worker pool, planner backends, lifecycle. hppmd: main.cpp only (Nav2's <exe>_core pattern).
add_library(hppm_server_core STATIC
  src/admission.cpp
  src/config.cpp
  src/daemon.cpp
  src/dedupe_window.cpp
  src/job_runner.cpp
  src/job_scheduler.cpp
  src/latency_stats.cpp
  src/log_format.cpp
  src/map_registry.cpp
  src/map_store.cpp
  src/memory_meter.cpp
  src/planner_backend.cpp
  src/rate_limiter.cpp
  src/request_id.cpp
  src/server.cpp
  src/ros2/goal_tolerance.cpp
  src/ros2/map_intake.cpp
  src/ros2/ros2_face.cpp
  src/ros2/request_check.cpp
  src/ros2/ros2_config.cpp
  src/ros2/ros_path.cpp)
add_library(hppm::server ALIAS hppm_server_core)
set_target_properties(hppm_server_core PROPERTIES EXPORT_NAME server OUTPUT_NAME hppm_server_core)
target_include_directories(hppm_server_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(hppm_server_core PRIVATE HPPM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hppm_server_core
  PUBLIC hppm::common Threads::Threads
  PRIVATE hppm::dds hppm::ros2 spdlog::spdlog nlohmann_json::nlohmann_json hppm_warnings)

add_executable(hppmd src/main.cpp)
target_link_libraries(hppmd PRIVATE hppm::server hppm_warnings)

install(TARGETS hppmd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Default config, Cyclone profiles and the sample maps: what the container and a packaged
# install run with (share/hppm/{hppmd.json,cyclonedds-*.xml,maps/}).
install(FILES ${PROJECT_SOURCE_DIR}/config/hppmd.json
              ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml
              ${PROJECT_SOURCE_DIR}/config/cyclonedds-host.xml
              ${PROJECT_SOURCE_DIR}/config/cyclonedds-container.xml
              ${PROJECT_SOURCE_DIR}/config/cyclonedds-fleet.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hppm)
# DDS Security: the secure profile fragment, governance and role grants (public documents;
# the PKI itself is made per deployment with make-pki.sh and mounted, never installed).
install(FILES ${PROJECT_SOURCE_DIR}/config/security/cyclonedds-secure.xml
              ${PROJECT_SOURCE_DIR}/config/security/governance.xml
              ${PROJECT_SOURCE_DIR}/config/security/role-server.xml
              ${PROJECT_SOURCE_DIR}/config/security/role-planner-client.xml
              ${PROJECT_SOURCE_DIR}/config/security/role-map-operator.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hppm/security)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/config/security/make-pki.sh
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hppm/security)
file(GLOB HPPM_SAMPLE_MAPS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/maps/*.map.json
                                             ${PROJECT_SOURCE_DIR}/tests/data/maps/*.queries.json)
install(FILES ${HPPM_SAMPLE_MAPS} DESTINATION ${CMAKE_INSTALL_DATADIR}/hppm/maps)
