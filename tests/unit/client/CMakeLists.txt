# tests/unit/client: hppm::client against an in-process fake server made of hppm::dds
# entities (no planner, no hppmd): routing by seq, timeouts, server loss, uploads, registry.
# CYCLONEDDS_URI is the loopback profile (ENVIRONMENT); domain ids 50-59 are this
# directory's.
add_executable(test_client test_client.cpp)
target_link_libraries(test_client PRIVATE
  hppm::client hppm::dds GTest::gtest GTest::gtest_main hppm_warnings)
gtest_discover_tests(test_client
  PROPERTIES LABELS unit ENVIRONMENT "CYCLONEDDS_URI=file://${HPPM_LOOPBACK_PROFILE}"
  DISCOVERY_TIMEOUT 60)
