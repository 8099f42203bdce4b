# hppm::client and the hppm CLI

# ---- hppm::client (client work) -------------------------------------------------------
# Public headers expose plain hppm types only; DDS (hppm::dds) is a PRIVATE dependency.
add_library(hppm_client STATIC src/client.cpp)
add_library(hppm::client ALIAS hppm_client)
set_target_properties(hppm_client PROPERTIES EXPORT_NAME client OUTPUT_NAME hppm_client)
target_include_directories(hppm_client
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hppm_client
  PUBLIC hppm::common Threads::Threads
  PRIVATE hppm::dds hppm_warnings)
# ---- end hppm::client ------------------------------------------------------------------

# ---- hppm CLI (model work): client/cli/CMakeLists.txt -----------------------------------
add_subdirectory(cli)
# ---- end hppm CLI ------------------------------------------------------------------------

# ---- install / export (client work) ----------------------------------------------------
# find_package(hppm) + target_link_libraries(app hppm::client) against an installed tree.
# Static libraries carry their private dependencies as link-only entries, so the whole
# chain (common, idl, dds, the warnings interface) is exported; headers installed are the
# public ones of hppm::common and hppm::client.
include(CMakePackageConfigHelpers)
install(TARGETS hppm_client hppm_common hppm_dds hppm_idl hppm_warnings
  EXPORT hppmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/common/include/hppm/common
                  ${CMAKE_CURRENT_SOURCE_DIR}/include/hppm/client
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hppm
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT hppmTargets NAMESPACE hppm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hppm)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hppmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hppmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hppm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hppmConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hppmConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hppmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hppm)
# ---- end install / export --------------------------------------------------------------
