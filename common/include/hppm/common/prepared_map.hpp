#pragma once
/// @file prepared_map.hpp
/// A map prepared for planning: validated, in configuration space, with everything planning
/// computes once per map (normalised frame, circle index, the final check's own index, the
/// strategies' lazily filled caches). Build once per map version; share as
/// shared_ptr<const PreparedMap>: it is immutable (the caches fill thread-safely) and safe to
/// use from concurrent plan() calls.

#include <cstddef>
#include <memory>

#include "hppm/common/geometry.hpp"
#include "hppm/common/map.hpp"
#include "hppm/common/status.hpp"

namespace hppm::common {

namespace detail {
struct PreparedMapData;    // what build() computes (common/src/planner/prepared_map_data.hpp)
struct PreparedMapAccess;  // how the core's own code reads it
}  // namespace detail

class PreparedMap {
 public:
  /// Validates (validateMap) and prepares. @return the map, or InvalidMap naming the field.
  static Result<std::shared_ptr<const PreparedMap>> build(Map map);

  ~PreparedMap();
  PreparedMap(const PreparedMap&) = delete;
  PreparedMap& operator=(const PreparedMap&) = delete;

  const Map& map() const noexcept;            ///< as given (workspace)
  const ConfigSpace& space() const noexcept;  ///< grown circles, shrunk bounds
  /// Free-point test with the circle index (same answer as isFree(space(), p)).
  bool isFree(Vec2 p) const noexcept;
  /// Upper bound (bytes) on the heap the map's planning caches may still allocate after
  /// build(), whatever queries follow (the robust strategy's finer grids and its reach memo,
  /// RoadmapCache::lazyBytesBound): a fixed cap a registry can count at upload time, next to
  /// what build() itself allocated. A few MB (about 8 MiB on any map: grids up to 4096 cells
  /// per side, memo up to 1024).
  std::size_t lazyHeapBound() const;

 private:
  friend struct detail::PreparedMapAccess;
  explicit PreparedMap(std::unique_ptr<detail::PreparedMapData> data);
  std::unique_ptr<detail::PreparedMapData> data_;
};

}  // namespace hppm::common
