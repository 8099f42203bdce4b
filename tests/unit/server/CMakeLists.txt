# tests/unit/server: the DDS-free parts of hppm::server (config, registry, queue, scheduler,
# dedupe, rate limiter, backends, job runner, admission). No DDS entity is created here.
hppm_add_test(NAME test_server LABEL unit
  SOURCES test_admission.cpp test_config.cpp test_map_registry.cpp test_queue_and_dedupe.cpp
          test_rate_limiter.cpp test_job_runner.cpp test_job_scheduler.cpp
          test_grid_output_check.cpp test_map_store.cpp test_log_format.cpp test_grid_maps.cpp
  LIBS hppm::server hppm::common)
target_compile_definitions(test_server PRIVATE HPPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
