# hppm::common: the planning core. No DDS, no logging. Eigen stays PRIVATE.
# Source lists are split by area while the core is being built in parallel:
#   sources_model.cmake     status, geometry, map model, map-v1 files, SVG, worker pool
#   sources_numerics.cmake  field (eqs. 8-9, 15-16), homotopy (eqs. 2-6), tracker (10-14),
#                           prepared map / spatial index, validator, direct strategy, façade
#   sources_strategy.cmake  complex-map strategies (section V and beyond)
set(HPPM_COMMON_SOURCES "")
include(${CMAKE_CURRENT_SOURCE_DIR}/sources_model.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sources_numerics.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sources_strategy.cmake)

add_library(hppm_common STATIC ${HPPM_COMMON_SOURCES})
add_library(hppm::common ALIAS hppm_common)
set_target_properties(hppm_common PROPERTIES EXPORT_NAME common OUTPUT_NAME hppm_common)
target_include_directories(hppm_common
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hppm_common
  PUBLIC Threads::Threads
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json hppm_warnings)
