# owned by the model work: status, geometry, map model, map-v1 files, worker pool, SVG
hppm_add_test(NAME test_model LABEL unit
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_status.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_map.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_map_io.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_worker_pool.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_svg.cpp
  LIBS hppm::common nlohmann_json::nlohmann_json)
