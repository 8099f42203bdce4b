# hppm::common: the planning core. No DDS, no logging. The only linear algebra is the
# corrector's 3x3 solve (eq. 13), done in closed form (adjugate) in tracker.cpp, so the core
# needs no Eigen.
add_library(hppm_common STATIC
  # core/: status, geometry, planner options, worker pool
  src/core/status.cpp
  src/core/geometry.cpp
  src/core/planner_options.cpp
  src/core/worker_pool.cpp
  src/core/text.cpp
  # map/: map model, map-v1 files, SVG
  src/map/map.cpp
  src/map/map_id.cpp
  src/map/map_io.cpp
  src/map/svg.cpp
  # numerics/: obstacle field (eqs. 8-9, 15-16), circle index, repulsion rule, homotopy +
  # spherical tracker (eqs. 2-6, 10-14)
  src/numerics/field.cpp
  src/numerics/spatial_grid.cpp
  src/numerics/repulsion.cpp
  src/numerics/homotopy.cpp
  src/numerics/tracker.cpp
  # planner/: prepared map, the façade plan()
  src/planner/prepared_map.cpp
  src/planner/planner.cpp
  # validation/: the final path check, with its own index (shares no code with numerics/
  # or strategies/)
  src/validation/disk_index.cpp
  src/validation/path_validator.cpp
  # grid/: occupancy grids (model, map_server YAML + PGM/PNG and MovingAI importers), the
  # grid -> circles cover, the exact grid-side path check
  src/grid/occupancy_grid.cpp
  src/grid/grid_import.cpp
  src/grid/map_image_pgm.cpp
  src/grid/map_image_png.cpp
  src/grid/distance_transform.cpp
  src/grid/grid_cover.cpp
  src/grid/grid_check.cpp
  src/grid/grid_map.cpp
  src/grid/grid_sidecar.cpp
  src/grid/grid_png.cpp
  # strategies/: the leg tracer every strategy uses; direct; complex maps (section V and beyond): free-space grids, no_path
  # proof, roadmap, shortening, auxiliary points (eqs. 17-18), local confined maps, paper +
  # robust
  src/strategies/leg_tracer.cpp
  src/strategies/strategy_direct.cpp
  src/strategies/strategy_grid.cpp
  src/strategies/strategy_shorten.cpp
  src/strategies/strategy_aux.cpp
  src/strategies/strategy_legs.cpp
  src/strategies/strategy_paper.cpp
  src/strategies/strategy_robust.cpp
)
add_library(hppm::common ALIAS hppm_common)
set_target_properties(hppm_common PROPERTIES EXPORT_NAME common OUTPUT_NAME hppm_common)
target_include_directories(hppm_common
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# yaml-cpp (map_server YAML) and libpng (map images): found in the top-level CMakeLists.
target_link_libraries(hppm_common
  PUBLIC Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp PNG::PNG hppm_warnings)
