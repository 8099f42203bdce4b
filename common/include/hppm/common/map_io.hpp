#pragma once
/// @file map_io.hpp
/// The map-v1 file formats (../shared/formats/map-v1.md): map files, query files and path
/// results. Parsing validates completely; every error names the field and index, e.g.
/// `circles[3].r: must be > 0 (got 0)` or `queries[2].start: expected [x, y]`.
///
/// Reading is bounded (DocumentLimits) before anything is stored: a file is refused by its
/// size before it is read, nesting depth is checked on every opening bracket, and the one
/// large array of each document (`circles`, `queries`, `path`) is converted element by
/// element instead of being held as a DOM, so a document costs about its own size plus the
/// result. Unknown top-level keys are skipped unstored (map-v1 ignores them). A key that
/// appears twice in an object is an error naming it (`bounds.min: duplicate key`); inside the
/// value of an ignored key only syntax and depth are checked.

#include <cstddef>
#include <string>
#include <string_view>

#include "hppm/common/map.hpp"
#include "hppm/common/plan_result.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

inline constexpr std::string_view kMapFormat = "hppm-map/1";
inline constexpr std::string_view kQueriesFormat = "hppm-queries/1";

/// Bounds on one JSON document. Hitting one is RequestTooLarge; the message names the field
/// where it happened (or `(document)` / the file for the size).
struct DocumentLimits {
  /// Largest document, bytes. 64 MiB holds a 200,000-circle map (the wire bound,
  /// MAX_CIRCLES) written with full 17-digit numbers and indentation about 4 times over.
  std::size_t max_bytes = std::size_t{64} << 20;
  /// Deepest nesting of arrays and objects. map-v1 documents need 3 (circles[i].x); 16
  /// leaves room for extensions under ignored keys.
  std::size_t max_depth = 16;
  /// Most JSON values held at once outside the document's large array (its current
  /// element included; every ignored top-level key counts as one). A map-v1 document holds
  /// about 10.
  std::size_t max_held_values = 4096;
};

/// Parses and validates a map document. @return the map or InvalidMap (message names the
/// field/index; JSON syntax errors give the byte offset).
/// RequestTooLarge when a DocumentLimits bound is hit.
Result<Map> parseMap(std::string_view json_text, const DocumentLimits& limits = {});
/// Reads a file and parses it as a map. @return InvalidMap, RequestTooLarge (the file is
/// over limits.max_bytes: refused before reading it), or InvalidRequest when the file cannot
/// be read (message names the path).
Result<Map> loadMapFile(const std::string& path, const DocumentLimits& limits = {});
/// Serialises a map as a map-v1 document (round-trips exactly: doubles in shortest form).
std::string serializeMap(const Map& map);

/// Parses a query file. Coordinates must be finite. @return InvalidRequest naming the field,
/// or RequestTooLarge when a DocumentLimits bound is hit.
Result<QuerySet> parseQueries(std::string_view json_text, const DocumentLimits& limits = {});
/// Reads a file and parses it as queries (errors as loadMapFile's, InvalidRequest for
/// content errors).
Result<QuerySet> loadQueriesFile(const std::string& path, const DocumentLimits& limits = {});

/// One map-v1 path result as a single-line JSON object with exactly the keys status, path,
/// length, steps, time_ms, message. status is mapV1StatusString(result.status); when the code
/// is not exactly representable (e.g. timeout) the message starts with statusName(code).
std::string pathResultJson(const PlanResult& result);

/// Parses a map-v1 path result line (used by tests and tools). Only the map-v1 fields are
/// filled; `status` maps "ok"->Ok, "no_path"->NoPath, "failed"->Failed,
/// "invalid_request"->InvalidRequest.
Result<PlanResult> parsePathResult(std::string_view json_text, const DocumentLimits& limits = {});

}  // namespace hppm::common
