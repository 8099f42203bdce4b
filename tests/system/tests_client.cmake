# Client-driven system tests (CLIENT): hppm::client against the real hppmd.
# Domain ids 140-149 (test_client_system.cpp), 150-159 (test_cli_remote.cpp).
hppm_add_system_test(NAME test_client_system
  SOURCES test_client_system.cpp
  LIBS hppm::client hppm::dds hppm::common)
