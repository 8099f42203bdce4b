#pragma once
/// @file config.hpp
/// The daemon's configuration (`config/hppmd.json`) and its command-line overrides.
///
/// Every field is validated at start-up; an error names the JSON path of the offending value,
/// e.g. `workers: must be an integer in [1, 256] (got 0)`, and the daemon exits non-zero.
/// Unknown keys are errors too (a typo must not silently fall back to a default).

#include <cstdint>
#include <string>
#include <vector>

#include "hppm/common/limits.hpp"
#include "hppm/common/occupancy_grid.hpp"
#include "hppm/common/planner_options.hpp"
#include "hppm/common/status.hpp"
#include "hppm/server/ros2_config.hpp"

namespace hppm::server {

/// The longest deadline a config may set (one hour): limits.max_deadline_ms,
/// planner.deadline_ms and ros2.deadline_ms.
inline constexpr double kMaxConfigDeadlineMs = 3.6e6;

/// Size and time limits applied to every request on receipt (each at most its wire bound in
/// hppm/common/limits.hpp).
struct RequestLimits {
  /// Circles in a map (uploaded, preloaded, or converted from a grid). The wire bound: large
  /// robot maps convert to tens of thousands of circles.
  std::uint32_t max_circles = common::kMaxWireCircles;
  std::uint32_t max_path_points = 200000;  ///< points in a reply path (output check)
  std::uint32_t max_string_length = 128;   ///< map ids (bytes)
  double max_deadline_ms = 60000.0;        ///< a request's deadline is capped to this
};

/// How hppmd turns the occupancy-grid files of its map folder (`.yaml`/`.yml` map_server maps,
/// `.map` MovingAI maps) into maps; a sidecar `<file>.hppm.json` overrides them per map
/// (common/grid_sidecar.hpp, docs/formats/occupancy-grids.md).
struct GridMapDefaults {
  double robot_radius = 0.2;  ///< map units (metres for map_server maps, cells for MovingAI), >= 0
  common::UnknownPolicy unknown = common::UnknownPolicy::Obstacle;
  double tolerance = 0.0;  ///< cover tolerance, map units; 0 = half a cell
};

/// The whole daemon configuration. Defaults are the values of `config/hppmd.json`.
struct ServerConfig {
  std::uint32_t domain_id = 0;        ///< DDS domain id, [0, 232]
  std::string dds_profile;            ///< Cyclone XML file; empty = use CYCLONEDDS_URI as set
  std::string server_id;              ///< ServerStatus key; empty = "hppmd-<host>-<pid>"
  std::uint32_t workers = 2;          ///< worker threads, [1, 256]
  std::uint32_t queue_capacity = 64;  ///< accepted-but-not-started requests, [1, 100000]
  RequestLimits limits;
  /// Defaults for the option fields a request leaves 0 (the strategy always comes from the
  /// request). deadline_ms must be > 0: every job has a deadline.
  common::PlannerOptions planner{common::Strategy::Robust, 5000.0};
  std::string map_dir;        ///< maps preloaded at start (*.map.json, grid files); empty = none
  GridMapDefaults grid_maps;  ///< conversion of the grid files in map_dir
  std::uint32_t map_versions_kept = 2;  ///< newest versions kept per map id, [1, 100]
  /// Folder of the map store (server/map_store.hpp): every accepted upload is written there
  /// before its ack and reloaded at start; empty = uploads live in memory only. Its bounds
  /// are max_maps, map_versions_kept and map_store_max_bytes.
  std::string map_store;
  std::uint64_t map_store_max_bytes = 1ull << 30;  ///< total bytes of the store's files, >= 1
  std::uint32_t max_maps = 256;                    ///< distinct map ids held, [1, 100000]
  /// Budget for the memory of every held map version together (prepared data included;
  /// MapRegistry), MiB, [1, 1048576]. An upload over it is refused (MapMemoryFull, or
  /// RequestTooLarge when the map alone is over it).
  std::uint32_t max_map_memory_mib = 1024;
  std::string log_level = "info";          ///< trace|debug|info|warn|error|critical|off
  std::uint32_t status_period_ms = 500;    ///< ServerStatus publish period, [50, 60000]
  std::uint32_t shutdown_grace_ms = 2000;  ///< on SIGTERM, time before in-flight work is cancelled
  std::uint32_t dedupe_window = 1024;      ///< remembered (client id, seq) pairs per client
  std::uint32_t max_clients_tracked = 1024;  ///< clients whose dedupe windows are kept (LRU)
  bool fault_injection = false;  ///< serve "fault-<code>" map ids from the fault backend
  /// Rewritten (atomically) after every status publication: "<server_id> <uptime_s> <maps>
  /// <queue_depth>\n". A container HEALTHCHECK tests its age. Empty = none.
  std::string health_file;
  Ros2Config ros2;  ///< the ROS 2 face ("ros2" section; off by default)
};

/// Parses and validates a configuration document. Missing keys keep their defaults.
/// Relative `dds_profile` and `map_dir` are resolved against `base_dir` when it is non-empty.
/// @return the config or InvalidRequest whose message starts with the JSON path.
common::Result<ServerConfig> parseConfig(const std::string& json_text,
                                         const std::string& base_dir = {});

/// Reads and parses a file (relative paths inside resolve against the file's directory).
/// @return InvalidRequest naming the file when it cannot be read, else as parseConfig().
common::Result<ServerConfig> loadConfigFile(const std::string& path);

/// Checks every field of an already-built config (parseConfig() calls it; the command-line
/// overrides are checked again with it). @return Ok or InvalidRequest naming the JSON path.
common::Status validateConfig(const ServerConfig& config);

/// What the command line asked for.
struct CommandLine {
  bool help = false;
  bool version = false;
  std::string config_path;                     ///< --config FILE (empty = built-in defaults)
  std::vector<std::string> overrides_applied;  ///< names of flags given, for the start-up log
  // Overrides: applied on top of the config file (set only when the flag was given).
  bool has_domain = false;
  std::uint32_t domain_id = 0;
  bool has_maps = false;
  std::string map_dir;
  bool has_map_store = false;
  std::string map_store;  ///< --map-store DIR
  bool has_health_file = false;
  std::string health_file;  ///< --health-file FILE
  bool has_workers = false;
  std::uint32_t workers = 0;
  bool has_queue_capacity = false;
  std::uint32_t queue_capacity = 0;
  bool has_log_level = false;
  std::string log_level;
  bool fault_injection = false;
  bool ros2 = false;  ///< --ros2: enable the ROS 2 face
  std::string server_id;
};

/// Parses `hppmd [--config FILE] [--domain N] [--maps DIR] [--workers N] [--queue-capacity N]
/// [--log-level L] [--server-id ID] [--map-store DIR] [--fault-injection] [--ros2] [--help]
/// [--version]`.
/// @return InvalidRequest naming the flag on an unknown flag or bad value.
common::Result<CommandLine> parseCommandLine(const std::vector<std::string>& args);

/// Applies the flags of `cli` to `config` (flags win) and validates the result.
common::Status applyCommandLine(const CommandLine& cli, ServerConfig& config);

/// The usage text printed by --help.
std::string usageText();

}  // namespace hppm::server
