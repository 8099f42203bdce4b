# owned by the numerics work; list .cpp files relative to common/
list(APPEND HPPM_COMMON_SOURCES
)
