# tests/unit/dds: wire conversion, IDL constants, loopback pub/sub of hppm::dds.
# Registered directly (not hppm_add_test) to set CYCLONEDDS_URI through the ENVIRONMENT
# property: every DDS test stays on the loopback profile. Domain ids 41-49 are this
# directory's.
add_executable(test_dds test_convert.cpp test_constants.cpp test_loopback.cpp)
target_link_libraries(test_dds PRIVATE hppm::dds GTest::gtest GTest::gtest_main hppm_warnings)
target_compile_definitions(test_dds PRIVATE HPPM_TEST_DATA_DIR="${HPPM_TEST_DATA_DIR}")
gtest_discover_tests(test_dds
  PROPERTIES LABELS unit ENVIRONMENT "CYCLONEDDS_URI=file://${HPPM_LOOPBACK_PROFILE}"
  DISCOVERY_TIMEOUT 60)
target_compile_definitions(test_dds PRIVATE HPPM_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/hppm.idl")
