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
