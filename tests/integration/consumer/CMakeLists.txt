# A tiny robot project that uses an installed hppm (the consumer test builds it against a
# `cmake --install` prefix): find_package(hppm) + hppm::client, nothing else.
cmake_minimum_required(VERSION 3.22)
project(hppm_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(hppm 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hppm::client)
