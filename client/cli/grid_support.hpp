#pragma once
/// @file grid_support.hpp
/// Occupancy-grid maps on the command line (`hppm plan --map FILE.yaml|FILE.map`,
/// `hppm maps import`, `hppm maps upload FILE.yaml`): the shared flags, and loading +
/// converting a grid file with a progress line on stderr when it is a terminal.

#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "args.hpp"
#include "hppm/common/grid_map.hpp"
#include "hppm/common/occupancy_grid.hpp"

namespace hppm::cli {

/// The grid flags.
struct GridFlags {
  std::optional<double> robot_radius;  ///< --robot-radius R (map units: metres, cells for .map)
  common::UnknownPolicy unknown = common::UnknownPolicy::Obstacle;  ///< --unknown obstacle|free
  double tolerance = 0.0;  ///< --tolerance T (map units; 0 = half a cell)
  std::string name;        ///< --name ID (default: the file name without its extension)
};

/// The flags' help lines.
inline constexpr const char* kGridFlagsHelp =
    "  --robot-radius R        robot radius in the map's units (metres; cells for .map)\n"
    "  --unknown obstacle|free unknown cells are obstacles (default) or free\n"
    "  --tolerance T           how far circles may reach into free space, map units\n"
    "                          (default half a cell, at least 0.1 cell)\n"
    "  --name ID               map name/id (default: the file name without extension)\n";

/// Consumes the current argument when it is a grid flag. @return whether it was one. Throws
/// UsageError for a malformed value.
bool readGridFlag(ArgReader& in, GridFlags& flags);

/// True when `path` names an occupancy-grid file (.yaml/.yml map_server, .map MovingAI).
bool isGridFile(const std::string& path);

/// Loads and converts a grid file. Prints the error (prefixed by `who`) to `err` and sets
/// `exit_code` (kExitBadInput, or kExitUsage for a bad option) on failure.
/// @return the map, or null.
std::shared_ptr<const common::GridMap> loadGridMap(const std::string& path, const GridFlags& flags,
                                                   const char* who, std::ostream& err,
                                                   int& exit_code);

}  // namespace hppm::cli
