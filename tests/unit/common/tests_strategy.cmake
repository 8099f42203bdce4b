# owned by the strategy work: paper / robust strategies, grids, no_path proof, aux points,
# local confined maps, shortening. Reaches into common/src for the private strategy headers.
hppm_add_test(NAME test_strategy LABEL unit
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_strategy.cpp
  LIBS hppm::common nlohmann_json::nlohmann_json)
target_include_directories(test_strategy PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
