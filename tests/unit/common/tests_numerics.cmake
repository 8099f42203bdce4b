# Numerics unit tests: field, tracker, planner, property test.
hppm_add_test(NAME test_numerics LABEL unit
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_field.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_tracker.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_planner.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_property.cpp
  LIBS hppm::common)
target_include_directories(test_numerics PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
