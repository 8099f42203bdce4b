#pragma once
/// @file map_registry.hpp
/// The maps a server holds: for each map id the newest N versions, each prepared once
/// (PreparedMap) and shared read-only with every request that plans on it. A request keeps
/// its version alive through its shared_ptr even if a newer upload evicts it meanwhile.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "hppm/common/grid_map.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/status.hpp"
#include "hppm/server/config.hpp"

namespace hppm::server {

/// One held version of a map.
struct MapVersion {
  std::string id;
  std::uint32_t version = 0;
  std::shared_ptr<const common::PreparedMap> map;
  /// Set when the version was imported from an occupancy grid (hppmd --maps with .yaml/.map
  /// files, the ROS 2 map topic): plans go through common::planOnGrid and every ok path is
  /// checked exactly on this grid before it is returned. Null for circle maps.
  std::shared_ptr<const common::GridMap> grid;
  /// Heap bytes this version holds (the map, its PreparedMap with every index built at
  /// preparation, the grid of a grid map), measured when it was prepared (AllocationMeter),
  /// plus the cap on what the robust strategy's roadmap cache, filled lazily by the first
  /// queries, can still allocate (PreparedMap::lazyHeapBound, ~8 MiB).
  std::size_t bytes = 0;
};

/// Thread-safe, versioned map store.
class MapRegistry {
 public:
  /// Keeps the newest `versions_kept` (>= 1) versions of at most `max_maps` ids; refuses maps
  /// with more than `max_circles` circles, and a version whose bytes do not fit the budget of
  /// `max_bytes` for all held versions together (0 = no budget).
  MapRegistry(std::size_t versions_kept, std::size_t max_maps, std::uint32_t max_circles,
              std::uint64_t max_bytes = 0);

  /// Validates, prepares and stores `map` under `map.name`. `version` 0 assigns the newest
  /// held + 1 (1 for a new id); an explicit version must be newer than every held one.
  /// Preparing runs outside the lock: concurrent lookups are not blocked by a big upload.
  /// @return the stored version, or InvalidMap (validation, or a name that is not a valid
  /// map id: common::validateMapId), RequestTooLarge (name over 128 bytes, circles over the
  /// limit, or a new id beyond max_maps), MapVersionMismatch (version not
  /// newer than the held ones), RequestTooLarge when the version alone is over the byte
  /// budget, MapMemoryFull when it is not but does not fit beside the versions held (counting
  /// the version it would evict). Nothing held changes on a refusal.
  common::Result<MapVersion> add(common::Map map, std::uint32_t version = 0);

  /// Stores a map imported from an occupancy grid under `grid->prepared().map().name`: its
  /// prepared circles are planned on and the grid is kept (MapVersion::grid). Versions,
  /// limits and status codes as add(); the circle limit applies to the converted circles.
  /// `bytes` is what building `grid` left allocated (AllocationMeter around
  /// GridMap::build); 0 = estimate it from the grid's cells and circles.
  common::Result<MapVersion> addGrid(std::shared_ptr<const common::GridMap> grid,
                                     std::uint32_t version = 0, std::size_t bytes = 0);

  /// Replaces the content of the held version (`map.name`, `version`) by `map` (several
  /// servers converging on one content per version, docs/multi-server.md). Validation,
  /// limits and the byte budget (counting the replaced content as freed) as add(); requests
  /// already running keep the old content through their shared_ptr.
  /// @return the new version, MapVersionMismatch when that version is not held, or add()'s
  /// refusals (nothing held changes then).
  common::Result<MapVersion> replace(common::Map map, std::uint32_t version);

  /// Looks a map up. `version` 0 = the newest held.
  /// @return UnknownMap when the id is not held, MapVersionMismatch when the id is held but
  /// not in that version (the message lists the held versions).
  common::Result<MapVersion> find(const std::string& id, std::uint32_t version = 0) const;

  /// The newest version of every id, ordered by id.
  std::vector<MapVersion> list() const;

  /// Every held version of `id`, oldest first (empty when the id is not held).
  std::vector<MapVersion> versions(const std::string& id) const;

  /// Number of distinct ids held.
  std::size_t size() const;

  std::uint32_t maxCircles() const noexcept { return max_circles_; }
  /// Bytes of every held version together (MapVersion::bytes), and the budget (0 = none).
  std::uint64_t heldBytes() const;
  std::uint64_t maxBytes() const noexcept { return max_bytes_; }

 private:
  const std::size_t versions_kept_;
  const std::size_t max_maps_;
  const std::uint32_t max_circles_;
  const std::uint64_t max_bytes_;
  struct Held {
    std::shared_ptr<const common::PreparedMap> map;
    std::shared_ptr<const common::GridMap> grid;
    std::size_t bytes = 0;
  };
  common::Result<MapVersion> store(std::string id, Held held, std::uint32_t version);
  /// The id rule and the circle limit; `what` names the circles' origin in the message.
  common::Status admissible(const common::Map& map, const std::string& origin) const;
  /// Validates and prepares `map`, measuring what the version holds.
  common::Result<Held> prepare(common::Map map) const;

  mutable std::mutex mutex_;
  // id -> version -> map (std::map keeps versions ordered: rbegin() is the newest).
  std::map<std::string, std::map<std::uint32_t, Held>> maps_;
  std::uint64_t held_bytes_ = 0;  // sum of Held::bytes
};

/// Result of preloading one file.
struct PreloadOutcome {
  std::string file;
  common::Status status;  ///< Ok, or why the file could not be loaded
  MapVersion map;         ///< set when loaded
  /// Set for a file that is not a map by itself (an image, a sidecar, a scenario, anything
  /// else): why it was left alone. status is Ok then and `map` empty.
  std::string ignored;
  bool loaded() const { return status.isOk() && ignored.empty(); }
};

/// Loads the maps of `dir` (sorted by file name) into `registry`: `*.map.json` circle maps,
/// and occupancy grids (map_server `*.yaml`/`*.yml`, MovingAI `*.map`) converted with
/// `grid_defaults` or the file's sidecar `<file>.hppm.json`; a grid map's id is the sidecar's
/// "name" or the file name without its extension. A bad file is reported and skipped, never
/// fatal; every other file gets an outcome saying why it was left alone. @return one outcome
/// per file in the folder.
std::vector<PreloadOutcome> preloadMaps(MapRegistry& registry, const std::string& dir,
                                        const GridMapDefaults& grid_defaults = {});

}  // namespace hppm::server
