# Core unit tests (label unit), one executable per area. test_numerics and test_strategy
# reach into common/src for the private headers they test.
hppm_add_test(NAME test_model LABEL unit
  SOURCES
    test_status.cpp
    test_map.cpp
    test_map_io.cpp
    test_map_id.cpp
    test_worker_pool.cpp
    test_svg.cpp
  LIBS hppm::common nlohmann_json::nlohmann_json)
hppm_add_test(NAME test_numerics LABEL unit
  SOURCES
    test_field.cpp
    test_tracker.cpp
    test_planner.cpp
    test_property.cpp
  LIBS hppm::common)
target_include_directories(test_numerics PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
hppm_add_test(NAME test_strategy LABEL unit
  SOURCES test_strategy.cpp test_lattice_rounds.cpp
  LIBS hppm::common nlohmann_json::nlohmann_json)
target_include_directories(test_strategy PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
# Occupancy grids: importers, the grid -> circles cover (exact proofs), the grid-side check.
hppm_add_test(NAME test_grid LABEL unit
  SOURCES
    test_grid_import.cpp
    test_grid_cover.cpp
    test_grid_check.cpp
    test_grid_map.cpp
  LIBS hppm::common PNG::PNG)
