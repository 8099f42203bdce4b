cmake_minimum_required(VERSION 3.22)
# C is enabled because idlc emits C sources (see ../shared/notes/cyclonedds.md).
project(hppm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HPPM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HPPM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HPPM_BUILD_OMPL_BENCH "Build the OMPL comparison benchmark (needs libompl-dev)" ON)
option(HPPM_SANITIZE "Sanitizer set: '', 'address' (ASan+UBSan) or 'thread'" "")
option(HPPM_BUILD_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; ASan+UBSan)" OFF)

include(GNUInstallDirs)

# Warnings live in one interface target that every project target links PRIVATE.
# -Werror=unused-result: dropping a [[nodiscard]] Status, Result or PlanResult is a build
# error (a deliberate drop is written `(void)call(); // why`).
add_library(hppm_warnings INTERFACE)
target_compile_options(hppm_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Werror=unused-result>)

# Sanitizer lanes (.ci/sanitizers.sh): every UBSan finding is fatal, like every ASan one.
if(HPPM_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(HPPM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(HPPM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()

find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CycloneDDS REQUIRED)
# Occupancy-grid maps: map_server YAML and PNG images (Debian libyaml-cpp-dev, libpng-dev).
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(server)
add_subdirectory(client)

if(HPPM_BUILD_TESTS OR HPPM_BUILD_BENCH OR HPPM_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
