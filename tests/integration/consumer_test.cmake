# Consumer test (client work): install this build into a temporary prefix, then configure,
# build and run tests/integration/consumer against it (OMPL does the same in CI).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DHPPM_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DHPPM_CONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DHPPM_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DHPPM_GENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES
  LABELS integration TIMEOUT 300
  ENVIRONMENT "CYCLONEDDS_URI=file://${HPPM_LOOPBACK_PROFILE}")
