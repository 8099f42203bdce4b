#pragma once
/// @file map_io.hpp
/// The map-v1 file formats (../shared/formats/map-v1.md): map files, query files and path
/// results. Parsing validates completely; every error names the field and index, e.g.
/// `circles[3].r: must be > 0 (got 0)` or `queries[2].start: expected [x, y]`.

#include <string>
#include <string_view>

#include "hppm/common/map.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

inline constexpr std::string_view kMapFormat = "hppm-map/1";
inline constexpr std::string_view kQueriesFormat = "hppm-queries/1";

/// Parses and validates a map document. @return the map or InvalidMap (message names the
/// field/index; JSON syntax errors give the byte offset).
Result<Map> parseMap(std::string_view json_text);
/// Reads a file and parses it as a map. @return InvalidMap, or InvalidRequest when the file
/// cannot be read (message names the path).
Result<Map> loadMapFile(const std::string& path);
/// Serialises a map as a map-v1 document (round-trips exactly: doubles in shortest form).
std::string serializeMap(const Map& map);

/// Parses a query file. Coordinates must be finite. @return InvalidRequest naming the field.
Result<QuerySet> parseQueries(std::string_view json_text);
Result<QuerySet> loadQueriesFile(const std::string& path);

/// One map-v1 path result as a single-line JSON object with exactly the keys status, path,
/// length, steps, time_ms, message. status is mapV1StatusString(result.status); when the code
/// is not exactly representable (e.g. timeout) the message starts with statusName(code).
std::string pathResultJson(const PlanResult& result);

/// Parses a map-v1 path result line (used by tests and tools). Only the map-v1 fields are
/// filled; `status` maps "ok"->Ok, "no_path"->NoPath, "failed"->Failed,
/// "invalid_request"->InvalidRequest.
Result<PlanResult> parsePathResult(std::string_view json_text);

}  // namespace hppm::common
