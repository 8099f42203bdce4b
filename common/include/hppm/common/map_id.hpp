#pragma once
/// @file map_id.hpp
/// The one rule for map ids: every place a map id enters the system (map files preloaded
/// by hppmd, uploads, plan requests, ROS maps, the CLI before it sends one) calls
/// validateMapId(), so an id that one path accepts no other path refuses.
///
/// A map id is 1 to kMaxMapIdLength bytes from the safe set `[A-Za-z0-9._/-]`, read as
/// `/`-separated segments: it does not start with `/` or `-`, and no segment is empty
/// (`a//b`, a trailing `/`), `.` or `..`. So an id is always usable as a relative file path
/// under a maps directory, as a DDS string, on a command line and in one log line: it never
/// escapes a directory, never looks like a flag, and never holds control characters,
/// spaces, quotes or non-ASCII bytes. Examples: `paper-200-s1`, `warehouse/level_2`,
/// `site.a/floor-1.v3`.

#include <cstddef>
#include <string_view>

#include "hppm/common/limits.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// Longest map id, bytes (the IDL's `string<128>`, defined once in limits.hpp).
inline constexpr std::size_t kMaxMapIdLength = kMaxWireMapIdLength;

/// Checks `id` against the map-id rule above. `field` names it in the message (e.g.
/// "map_id", "name"); the offending byte is shown escaped, never raw.
/// @return Ok; RequestTooLarge when longer than `max_length` (at most kMaxMapIdLength is
/// meaningful); `invalid_code` (InvalidRequest by default, InvalidMap for a map's own name)
/// for an empty id, a byte outside the safe set, a leading `/` or `-`, or an empty, `.` or
/// `..` segment. Thread-safe.
Status validateMapId(std::string_view id, std::string_view field = "map_id",
                     StatusCode invalid_code = StatusCode::InvalidRequest,
                     std::size_t max_length = kMaxMapIdLength);

}  // namespace hppm::common
