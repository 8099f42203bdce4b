# owned by the strategy work; list .cpp files relative to common/
list(APPEND HPPM_COMMON_SOURCES
)
