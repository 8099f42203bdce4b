#pragma once
/// @file limits.hpp
/// Hard size limits, each defined once here. The wire bounds are also IDL constants in
/// idl/hppm.idl (the IDL cannot include C++); idl/src/convert.cpp static_asserts that both
/// spell the same numbers, so changing one without the other does not compile. The server's
/// configurable limits (server/config.hpp RequestLimits) are at most these.

#include <cstdint>

namespace hppm::common {

/// Circles of one map on the wire (IDL MAX_CIRCLES): uploads, registry entries.
inline constexpr std::uint32_t kMaxWireCircles = 200'000;
/// Points of one reply path on the wire (IDL MAX_PATH_POINTS).
inline constexpr std::uint32_t kMaxWirePathPoints = 1'000'000;
/// Submap statistics of one reply on the wire (IDL MAX_SUBMAPS).
inline constexpr std::uint32_t kMaxWireSubmaps = 4096;
/// Bytes of a map id on the wire (IDL `string<128> map_id`).
inline constexpr std::uint32_t kMaxWireMapIdLength = 128;

}  // namespace hppm::common
