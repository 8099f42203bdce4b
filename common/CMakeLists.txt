# hppm::common: the planning core. No DDS, no logging. The only linear algebra is the
# corrector's 3x3 solve (eq. 13), done in closed form (adjugate) in tracker.cpp, so the core
# needs no Eigen.
add_library(hppm_common STATIC
  # model: status, geometry, map model, map-v1 files, SVG, worker pool
  src/status.cpp
  src/geometry.cpp
  src/map.cpp
  src/map_io.cpp
  src/svg.cpp
  src/worker_pool.cpp
  # numerics: obstacle field (eqs. 8-9, 15-16), homotopy + spherical tracker (eqs. 2-6,
  # 10-14), repulsion rule, prepared map + circle grid, validator, façade, direct strategy
  src/field.cpp
  src/spatial_grid.cpp
  src/tracker.cpp
  src/repulsion.cpp
  src/prepared_map.cpp
  src/path_validator.cpp
  src/planner.cpp
  src/planner_options.cpp
  src/strategy_direct.cpp
  # complex maps (section V and beyond): free-space grids, no_path proof, roadmap,
  # shortening, auxiliary points (eqs. 17-18), local confined maps, paper + robust
  src/strategy_grid.cpp
  src/strategy_shorten.cpp
  src/strategy_aux.cpp
  src/strategy_legs.cpp
  src/strategy_paper.cpp
  src/strategy_robust.cpp
)
add_library(hppm::common ALIAS hppm_common)
set_target_properties(hppm_common PROPERTIES EXPORT_NAME common OUTPUT_NAME hppm_common)
target_include_directories(hppm_common
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hppm_common
  PUBLIC Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json hppm_warnings)
