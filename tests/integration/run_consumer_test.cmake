# cmake -P script: install -> configure consumer -> build -> run; any failure fails the test.
file(REMOVE_RECURSE ${HPPM_WORK_DIR})
set(prefix ${HPPM_WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

run(${CMAKE_COMMAND} --install ${HPPM_BUILD_DIR} --prefix ${prefix})
foreach(f bin/hppm bin/hppmd lib/cmake/hppm/hppmConfig.cmake include/hppm/client/client.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed tree lacks ${f}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${HPPM_CONSUMER_SRC} -B ${HPPM_WORK_DIR}/build -G ${HPPM_GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${HPPM_WORK_DIR}/build)
run(${HPPM_WORK_DIR}/build/consumer)
run(${prefix}/bin/hppm --version)
