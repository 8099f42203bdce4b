# Fuzz harnesses (issue 11): one LLVMFuzzerTestOneInput per parser, seed corpus in
# corpus/<harness>/, every crash input found (and fixed) kept in regressions/<harness>/.
#  - HPPM_BUILD_FUZZ=ON (clang; the top CMakeLists adds -fsanitize=fuzzer-no-link,address,
#    undefined everywhere): the libFuzzer programs <harness>; .ci/fuzz.sh runs them.
#  - HPPM_BUILD_TESTS=ON (any compiler): <harness>_replay, which runs the harness on its
#    corpus and regressions without libFuzzer, as ctest tests (label unit).
set(HPPM_FUZZERS fuzz_map_json fuzz_query_json fuzz_grid_yaml fuzz_grid_image fuzz_movingai
                 fuzz_dds_cdr)

function(hppm_fuzz_target target name)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/common/src
                                               ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE hppm::common hppm_warnings)
  if(name STREQUAL "fuzz_dds_cdr")
    target_link_libraries(${target} PRIVATE hppm::dds)
  endif()
endfunction()

foreach(name ${HPPM_FUZZERS})
  if(HPPM_BUILD_FUZZ)
    add_executable(${name} ${name}.cpp)
    hppm_fuzz_target(${name} ${name})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endif()
  if(HPPM_BUILD_TESTS)
    add_executable(${name}_replay ${name}.cpp replay_main.cpp)
    hppm_fuzz_target(${name}_replay ${name})
    add_test(NAME ${name}_replay
             COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(${name}_replay PROPERTIES LABELS unit TIMEOUT 120)
  endif()
endforeach()

if(HPPM_BUILD_FUZZ)
  add_custom_target(hppm_fuzzers DEPENDS ${HPPM_FUZZERS})
endif()
