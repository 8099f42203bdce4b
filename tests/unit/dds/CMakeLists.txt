# tests/unit/dds
