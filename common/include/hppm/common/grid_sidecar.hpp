#pragma once
/// @file grid_sidecar.hpp
/// Per-map options for a grid file that hppmd loads from its map folder: the sidecar file
/// `<grid file>.hppm.json` next to it (e.g. `depot.yaml.hppm.json`), documented in
/// docs/formats/occupancy-grids.md. Every key is optional; absent keys take hppmd's
/// configured defaults ("grid_maps" in hppmd.json).
///
///   { "format": "hppm-grid-options/1", "name": "depot", "robot_radius": 0.2,
///     "unknown": "obstacle", "tolerance": 0.025 }

#include <optional>
#include <string>
#include <string_view>

#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

inline constexpr std::string_view kGridSidecarFormat = "hppm-grid-options/1";
inline constexpr std::string_view kGridSidecarSuffix = ".hppm.json";

struct GridSidecar {
  std::optional<std::string> name;     ///< map id (default: the file name without extension)
  std::optional<double> robot_radius;  ///< map units, >= 0
  std::optional<UnknownPolicy> unknown;
  std::optional<double> tolerance;  ///< map units, >= 0 (0 = half a cell)
};

/// Parses a sidecar. Unknown keys are errors (a misspelt key must not be silently ignored).
/// @return the options or InvalidMap naming the file and field, e.g. "depot.yaml.hppm.json:
/// robot_radius: must be a finite number >= 0 (got -1)".
Result<GridSidecar> parseGridSidecar(std::string_view json_text, const std::string& file);

/// "unknown" values: "obstacle" | "free". nullopt otherwise.
std::optional<UnknownPolicy> parseUnknownPolicy(std::string_view text) noexcept;

}  // namespace hppm::common
