#pragma once
/// @file grid_import.hpp
/// Occupancy-grid files in: ROS map_server maps (YAML + PGM/PNG image) and MovingAI `.map`
/// benchmark maps. The exact semantics are in docs/formats/occupancy-grids.md. Every error
/// names the file and the field, e.g. `maps/depot.yaml: origin[2]: a rotated map is not
/// supported (got 0.5)` or `maps/depot.pgm: raster: truncated: expected 185428 bytes after the
/// header, got 1000`.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hppm/common/geometry.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

/// map_server's interpretation of pixel values (`mode:` in the YAML).
enum class MapServerMode : std::uint8_t {
  Trinary = 0,  ///< p > occupied_thresh: occupied; p < free_thresh: free; else unknown
  Scale = 1,    ///< the same three states here (in ROS the in-between cells carry 1..99)
  Raw = 2,      ///< the pixel value is the occupancy percentage; > 100 is unknown
};

/// "trinary" | "scale" | "raw".
const char* mapServerModeName(MapServerMode mode) noexcept;

/// The content of a map_server YAML file.
struct MapServerYaml {
  std::string image;        ///< image path, resolved against the YAML file's folder when relative
  double resolution = 0.0;  ///< metres per pixel, > 0
  Vec2 origin;              ///< world position of the image's lower-left pixel corner
  double yaw = 0.0;         ///< must be 0 (rotated maps are refused)
  bool negate = false;      ///< swaps black and white (trinary and scale)
  double occupied_thresh = 0.65;  ///< in [0, 1]; default when the key is absent
  double free_thresh = 0.25;      ///< in [0, occupied_thresh]; default when absent
  MapServerMode mode = MapServerMode::Trinary;
};

/// Parses map_server YAML text. `file` names the document in error messages and anchors a
/// relative `image` path. Required keys: image, resolution, origin ([x, y, yaw], yaw == 0).
/// Optional: negate (0/1 or false/true, default 0), occupied_thresh (0.65), free_thresh
/// (0.25), mode (trinary). Unknown keys are ignored.
/// @return the content, or InvalidMap: "FILE: line 3, column 7: YAML syntax error: ...",
/// "FILE: resolution: missing", "FILE: origin[2]: a rotated map is not supported (got 0.5)",
/// "FILE: free_thresh: must be in [0, occupied_thresh = 0.65] (got 0.9)", ...
Result<MapServerYaml> parseMapServerYaml(std::string_view text, const std::string& file);

/// Reads the image a YAML names and turns it into cells (issue 8 semantics): the image's top
/// row is the largest y (so the grid's row 0 is the image's bottom row); trinary and scale
/// use p = (max - v) / max, or v / max with negate (max = 255 for 8-bit images, 65535 for
/// 16-bit, maxval for a PGM), where v is the mean of the colour channels (grey, or R, G, B);
/// raw reads the percentage round(v * 255 / max); a fully transparent pixel (alpha 0) is
/// unknown in every mode. Images: PGM P2/P5 (maxval up to 65535) and PNG (grey, grey+alpha,
/// palette, RGB, RGBA; 1..16 bits) through libpng.
/// @return the grid, or InvalidMap naming the image file and field ("raster", "header",
/// "PNG") and InvalidRequest when a file cannot be read.
Result<OccupancyGrid> loadMapServerImage(const MapServerYaml& yaml);

/// parseMapServerYaml() on the file, then loadMapServerImage().
Result<OccupancyGrid> loadMapServerMap(const std::string& yaml_path);

/// Parses a MovingAI map: `type octile`, `height H`, `width W` (either order), `map`, then H
/// rows of W characters; LF or CRLF line ends. Passable `.` `G` `S`; blocked `@` `O` `T` `W`
/// (Occupied); resolution 1, origin (0, 0); the file's first row is the largest y, so the
/// scenario cell (x, y) (y counted from the top) is grid cell (x, H - 1 - y).
/// @return the grid or InvalidMap: "FILE: line 7, column 12: unknown terrain 'x' (passable
/// . G S, blocked @ O T W)", "FILE: map: expected 256 rows (got 255)", ...
Result<OccupancyGrid> parseMovingAiMap(std::string_view text, const std::string& file);
Result<OccupancyGrid> loadMovingAiMap(const std::string& path);

/// Which grid format a path names, by its extension: ".yaml"/".yml" -> map_server, ".map" ->
/// MovingAI (".map.json" is an hppm circle map, not a grid). nullopt otherwise.
enum class GridFileKind : std::uint8_t { MapServer = 0, MovingAi = 1 };
std::optional<GridFileKind> gridFileKind(std::string_view path) noexcept;

/// Loads a grid file of either kind (gridFileKind()). @return InvalidRequest for an
/// unrecognised extension or an unreadable file, else as the loaders above.
Result<OccupancyGrid> loadGridFile(const std::string& path);

}  // namespace hppm::common
