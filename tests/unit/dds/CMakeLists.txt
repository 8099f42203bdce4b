# tests/unit/dds: wire conversion, IDL constants, loopback pub/sub of hppm::dds.
# DDS on the loopback profile (hppm_add_test's DDS). Domain ids 41-49 are this directory's.
hppm_add_test(NAME test_dds LABEL unit DDS
  SOURCES test_convert.cpp test_constants.cpp test_loopback.cpp
  LIBS hppm::dds)
target_compile_definitions(test_dds PRIVATE HPPM_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/hppm.idl")
