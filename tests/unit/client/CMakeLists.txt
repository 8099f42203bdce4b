# tests/unit/client: hppm::client against an in-process fake server made of hppm::dds
# entities (no planner, no hppmd): routing by seq, timeouts, server loss, uploads, registry.
# CYCLONEDDS_URI is the loopback profile (ENVIRONMENT); domain ids 50-59 are this
# directory's.
hppm_add_test(NAME test_client LABEL unit DDS SOURCES test_client.cpp
  LIBS hppm::client hppm::dds)
