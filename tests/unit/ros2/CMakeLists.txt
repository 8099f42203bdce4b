# tests/unit/ros2: ROS 2 names and golden wire tests of hppm::ros2. DDS on the loopback profile
# (ENVIRONMENT, as tests/unit/dds). Domain ids 200-209 are this directory's.
hppm_add_test(NAME test_ros2_wire LABEL unit DDS
  SOURCES test_ros2_wire.cpp test_ros2_names.cpp
  LIBS hppm::ros2 hppm::ros2_idl)

# The DDS-free parts of the ROS 2 face in hppmd (server/src/ros2).
hppm_add_test(NAME test_ros2_face_logic LABEL unit
  SOURCES test_ros2_face_logic.cpp
  LIBS hppm::server hppm::ros2 hppm::common)
target_include_directories(test_ros2_face_logic PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_compile_definitions(test_ros2_face_logic PRIVATE HPPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
