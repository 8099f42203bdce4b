# tests/unit/ros2: ROS 2 names and golden wire tests of hppm::ros2. DDS on the loopback profile
# (ENVIRONMENT, as tests/unit/dds). Domain ids 200-209 are this directory's.
add_executable(test_ros2_wire test_ros2_wire.cpp test_ros2_names.cpp)
target_link_libraries(test_ros2_wire PRIVATE hppm::ros2 hppm::ros2_idl GTest::gtest
                                             GTest::gtest_main hppm_warnings)
gtest_discover_tests(test_ros2_wire
  PROPERTIES LABELS unit ENVIRONMENT "CYCLONEDDS_URI=file://${HPPM_LOOPBACK_PROFILE}"
  DISCOVERY_TIMEOUT 60)
