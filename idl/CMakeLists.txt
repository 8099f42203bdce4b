# hppm::idl: the generated C types (idlc), compiled once into a static library.
# hppm::dds: the only C++ that includes dds/dds.h (RAII entities, QoS, wire<->domain).

# idlc emits hppm.c / hppm.h into this binary dir. The project enables C (top CMakeLists),
# otherwise the .c would be skipped silently (../shared/notes/cyclonedds.md).
idlc_generate(TARGET hppm_idl_gen FILES hppm.idl DEFAULT_EXTENSIBILITY final)

# Compiled once; every consumer links this instead of recompiling the generated sources.
add_library(hppm_idl STATIC ${CMAKE_CURRENT_BINARY_DIR}/hppm.c)
add_library(hppm::idl ALIAS hppm_idl)
add_dependencies(hppm_idl hppm_idl_gen)
set_target_properties(hppm_idl PROPERTIES EXPORT_NAME idl OUTPUT_NAME hppm_idl)
target_include_directories(hppm_idl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(hppm_idl PUBLIC CycloneDDS::ddsc)

add_library(hppm_dds STATIC
  src/convert.cpp
  src/entities.cpp
  src/qos.cpp
  src/raw.cpp
  src/messages.cpp)
add_library(hppm::dds ALIAS hppm_dds)
set_target_properties(hppm_dds PROPERTIES EXPORT_NAME dds OUTPUT_NAME hppm_dds)
target_include_directories(hppm_dds
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# hppm::idl is PUBLIC only for hppm/dds/convert.hpp (wire structs); entities.hpp and
# messages.hpp do not include generated or DDS headers.
target_link_libraries(hppm_dds
  PUBLIC hppm::common hppm::idl Threads::Threads
  PRIVATE hppm_warnings)

# ROS 2 wire types and endpoints (hppm::ros2_idl, hppm::ros2).
add_subdirectory(ros2)
