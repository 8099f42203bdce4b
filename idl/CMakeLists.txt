# hppm::idl: the generated C types (idlc), compiled once into a static library.
# hppm::dds: the only C++ that includes dds/dds.h (RAII entities, QoS, wire<->domain).
# (filled in by the DDS work)
