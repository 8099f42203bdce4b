#include "hppm/server/map_registry.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "hppm/common/grid_import.hpp"
#include "hppm/common/grid_sidecar.hpp"
#include "hppm/common/map_id.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/server/memory_meter.hpp"

namespace hppm::server {

using common::Status;
using common::StatusCode;

MapRegistry::MapRegistry(std::size_t versions_kept, std::size_t max_maps, std::uint32_t max_circles,
                         std::uint64_t max_bytes)
    : versions_kept_(std::max<std::size_t>(1, versions_kept)),
      max_maps_(std::max<std::size_t>(1, max_maps)),
      max_circles_(max_circles),
      max_bytes_(max_bytes) {}

namespace {

std::string mib(std::uint64_t bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return std::to_string(bytes) + " bytes (" + buf + ")";
}

}  // namespace

common::Status MapRegistry::admissible(const common::Map& map, const std::string& origin) const {
  // The map's name is its id: the one map-id rule, for uploads, preloaded files and ROS maps.
  if (Status s = common::validateMapId(map.name, "name", StatusCode::InvalidMap); !s) return s;
  if (map.circles.size() > max_circles_) {
    return Status{StatusCode::RequestTooLarge,
                  "circles: " + origin + " " + std::to_string(map.circles.size()) +
                      " circles, at most " + std::to_string(max_circles_) +
                      " allowed (limits.max_circles)"};
  }
  return {};
}

common::Result<MapRegistry::Held> MapRegistry::prepare(common::Map map) const {
  if (Status s = admissible(map, "the map has"); !s) return s;
  // The version's bytes: the circles and name it arrived with (moved into the PreparedMap),
  // everything preparing it allocated and kept, and the cap on what its planning caches can
  // still grow to (PreparedMap::lazyHeapBound: the robust strategy's finer roadmap grids
  // and reach memo, filled by the first queries that need them).
  const std::size_t given = map.circles.capacity() * sizeof(common::Circle) + map.name.capacity();
  const AllocationMeter meter;
  auto prepared = common::PreparedMap::build(std::move(map));
  if (!prepared) return prepared.status();
  return Held{prepared.value(), nullptr,
              given + meter.retained() + prepared.value()->lazyHeapBound()};
}

common::Result<MapVersion> MapRegistry::add(common::Map map, std::uint32_t version) {
  std::string id = map.name;
  auto held = prepare(std::move(map));
  if (!held) return held.status();
  return store(std::move(id), std::move(held).value(), version);
}

common::Result<MapVersion> MapRegistry::addGrid(std::shared_ptr<const common::GridMap> grid,
                                                std::uint32_t version, std::size_t bytes) {
  if (!grid) return Status{StatusCode::InvalidMap, "grid: no grid map given"};
  const common::Map& map = grid->prepared().map();
  if (Status s = admissible(map, "the grid converts to"); !s) return s;
  if (bytes == 0) {
    // Not measured by the caller: the cells, and for each circle the circle itself, its grown
    // copy, its normalised copy and the index cells (~4 circles' worth).
    bytes = grid->grid().cells.size() + map.circles.size() * 4 * sizeof(common::Circle) +
            map.circles.size() * 64;
  }
  bytes += grid->prepared().lazyHeapBound();  // as prepare() counts it
  std::string id = map.name;
  auto prepared = grid->preparedPtr();
  return store(std::move(id), Held{std::move(prepared), std::move(grid), bytes}, version);
}

common::Result<MapVersion> MapRegistry::store(std::string id, Held held, std::uint32_t version) {
  std::lock_guard lock(mutex_);
  auto it = maps_.find(id);
  if (it == maps_.end()) {
    if (maps_.size() >= max_maps_) {
      return Status{StatusCode::RequestTooLarge,
                    "map registry full: " + std::to_string(max_maps_) + " map ids held"};
    }
    it = maps_.emplace(id, decltype(maps_)::mapped_type{}).first;
  }
  auto& versions = it->second;
  const std::uint32_t newest = versions.empty() ? 0 : versions.rbegin()->first;
  if (version == 0) {
    if (newest == UINT32_MAX) {
      return Status{StatusCode::MapVersionMismatch, "version: no newer version possible"};
    }
    version = newest + 1;
  } else if (version <= newest) {
    if (versions.empty()) maps_.erase(it);
    return Status{StatusCode::MapVersionMismatch, "version: must be newer than the held version " +
                                                      std::to_string(newest) + " (got " +
                                                      std::to_string(version) + "; 0 = next)"};
  }
  if (max_bytes_ > 0) {
    // What the held versions use once this one is in and the oldest evicted.
    std::uint64_t evicted = 0;
    if (versions.size() + 1 > versions_kept_) {
      auto v = versions.begin();
      for (std::size_t k = versions.size() + 1; k > versions_kept_; --k, ++v)
        evicted += v->second.bytes;
    }
    const std::uint64_t after = held_bytes_ - evicted + held.bytes;
    if (held.bytes > max_bytes_ || after > max_bytes_) {
      if (versions.empty()) maps_.erase(it);
      if (held.bytes > max_bytes_) {
        return Status{StatusCode::RequestTooLarge, "map memory: this map needs " + mib(held.bytes) +
                                                       " prepared, over the whole budget of " +
                                                       mib(max_bytes_) + " (max_map_memory_mib)"};
      }
      return Status{StatusCode::MapMemoryFull,
                    "map memory: this map needs " + mib(held.bytes) + " prepared; the " +
                        std::to_string(maps_.size()) + " map ids held use " +
                        mib(held_bytes_ - evicted) + " of the budget of " + mib(max_bytes_) +
                        " (max_map_memory_mib)"};
    }
  }
  held_bytes_ += held.bytes;
  versions.emplace(version, held);
  while (versions.size() > versions_kept_) {
    held_bytes_ -= versions.begin()->second.bytes;
    versions.erase(versions.begin());
  }
  return MapVersion{id, version, std::move(held.map), std::move(held.grid), held.bytes};
}

common::Result<MapVersion> MapRegistry::replace(common::Map map, std::uint32_t version) {
  std::string id = map.name;
  auto prepared = prepare(std::move(map));
  if (!prepared) return prepared.status();
  const std::size_t bytes = prepared.value().bytes;
  std::lock_guard lock(mutex_);
  auto it = maps_.find(id);
  if (it == maps_.end() || it->second.count(version) == 0) {
    return Status{StatusCode::MapVersionMismatch,
                  "version: " + std::to_string(version) + " of \"" + id + "\" is not held"};
  }
  Held& old = it->second.at(version);
  const std::uint64_t after = held_bytes_ - old.bytes + bytes;
  if (max_bytes_ > 0 && after > max_bytes_) {
    return Status{StatusCode::MapMemoryFull, "map memory: the replacing content needs " +
                                                 mib(bytes) + " prepared, over the budget of " +
                                                 mib(max_bytes_) + " (max_map_memory_mib)"};
  }
  held_bytes_ = after;
  old = std::move(prepared).value();
  return MapVersion{id, version, old.map, nullptr, bytes};
}

common::Result<MapVersion> MapRegistry::find(const std::string& id, std::uint32_t version) const {
  std::lock_guard lock(mutex_);
  auto it = maps_.find(id);
  if (it == maps_.end() || it->second.empty()) {
    return Status{StatusCode::UnknownMap, "map \"" + id + "\" is not held by this server"};
  }
  const auto& versions = it->second;
  if (version == 0) {
    const auto& newest = *versions.rbegin();
    return MapVersion{id, newest.first, newest.second.map, newest.second.grid, newest.second.bytes};
  }
  auto v = versions.find(version);
  if (v == versions.end()) {
    std::string held;
    for (const auto& [num, ptr] : versions) {
      (void)ptr;
      held += (held.empty() ? "" : ", ") + std::to_string(num);
    }
    return Status{
        StatusCode::MapVersionMismatch,
        "map \"" + id + "\" version " + std::to_string(version) + " not held (held: " + held + ")"};
  }
  return MapVersion{id, v->first, v->second.map, v->second.grid, v->second.bytes};
}

std::vector<MapVersion> MapRegistry::list() const {
  std::lock_guard lock(mutex_);
  std::vector<MapVersion> out;
  out.reserve(maps_.size());
  for (const auto& [id, versions] : maps_) {
    if (versions.empty()) continue;
    const auto& newest = *versions.rbegin();
    out.push_back({id, newest.first, newest.second.map, newest.second.grid, newest.second.bytes});
  }
  return out;
}

std::vector<MapVersion> MapRegistry::versions(const std::string& id) const {
  std::lock_guard lock(mutex_);
  std::vector<MapVersion> out;
  auto it = maps_.find(id);
  if (it == maps_.end()) return out;
  for (const auto& [version, held] : it->second) {
    out.push_back({id, version, held.map, held.grid, held.bytes});
  }
  return out;
}

std::size_t MapRegistry::size() const {
  std::lock_guard lock(mutex_);
  return maps_.size();
}

std::uint64_t MapRegistry::heldBytes() const {
  std::lock_guard lock(mutex_);
  return held_bytes_;
}

namespace {

bool endsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The images the map_server YAML files of the folder name, by absolute path, and which YAML.
std::map<std::string, std::string> imagesNamed(const std::vector<std::filesystem::path>& yamls) {
  std::map<std::string, std::string> out;
  for (const auto& y : yamls) {
    std::ifstream in(y, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    auto parsed = common::parseMapServerYaml(text.str(), y.string());
    if (!parsed) continue;
    std::error_code ec;
    const auto img = std::filesystem::weakly_canonical(parsed.value().image, ec);
    if (!ec) out.emplace(img.string(), y.filename().string());
  }
  return out;
}

PreloadOutcome loadGrid(MapRegistry& registry, const std::filesystem::path& file,
                        const GridMapDefaults& defaults) {
  PreloadOutcome o;
  o.file = file.string();
  common::GridMapOptions options;
  options.robot_radius = defaults.robot_radius;
  options.unknown = defaults.unknown;
  options.tolerance = defaults.tolerance;
  // The id: the file name without its extension (depot.yaml -> depot, arena.map -> arena).
  options.name = file.stem().string();
  const std::string sidecar = o.file + std::string(common::kGridSidecarSuffix);
  std::error_code ec;
  if (std::filesystem::exists(sidecar, ec)) {
    std::ifstream in(sidecar, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    auto side = common::parseGridSidecar(text.str(), sidecar);
    if (!side) {
      o.status = side.status();
      return o;
    }
    const common::GridSidecar& sc = side.value();
    if (sc.name) options.name = *sc.name;
    if (sc.robot_radius) options.robot_radius = *sc.robot_radius;
    if (sc.unknown) options.unknown = *sc.unknown;
    if (sc.tolerance) options.tolerance = *sc.tolerance;
  }
  auto grid = common::loadGridFile(o.file);
  if (!grid) {
    o.status = grid.status();
    return o;
  }
  const std::size_t cells = grid.value().cells.capacity();
  const AllocationMeter meter;
  auto map = common::GridMap::build(std::move(grid).value(), options);
  if (!map) {
    o.status = Status{map.status().code(), o.file + ": " + map.status().message()};
    return o;
  }
  auto added = registry.addGrid(std::move(map).value(), 0, cells + meter.retained());
  if (added) {
    o.map = added.value();
  } else {
    o.status = added.status();
  }
  return o;
}

}  // namespace

std::vector<PreloadOutcome> preloadMaps(MapRegistry& registry, const std::string& dir,
                                        const GridMapDefaults& grid_defaults) {
  namespace fs = std::filesystem;
  std::vector<PreloadOutcome> out;
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec)) files.push_back(it->path());
  }
  if (ec) {
    out.push_back(
        {dir, Status{StatusCode::InvalidRequest, "cannot list: " + ec.message()}, {}, {}});
    return out;
  }
  std::sort(files.begin(), files.end());
  std::vector<fs::path> yamls;
  for (const auto& f : files) {
    if (common::gridFileKind(f.string()) == common::GridFileKind::MapServer) yamls.push_back(f);
  }
  const auto images = imagesNamed(yamls);
  for (const auto& f : files) {
    const std::string name = f.filename().string();
    PreloadOutcome o;
    o.file = f.string();
    if (endsWith(name, ".map.json")) {
      auto map = common::loadMapFile(o.file);
      if (!map) {
        o.status = map.status();
      } else {
        auto added = registry.add(std::move(map).value());
        if (added) {
          o.map = added.value();
        } else {
          o.status = added.status();
        }
      }
    } else if (endsWith(name, std::string(common::kGridSidecarSuffix))) {
      const std::string grid_file =
          o.file.substr(0, o.file.size() - common::kGridSidecarSuffix.size());
      std::error_code e2;
      o.ignored = fs::exists(grid_file, e2)
                      ? "options sidecar of " + fs::path(grid_file).filename().string()
                      : "options sidecar of " + fs::path(grid_file).filename().string() +
                            ", which is not in the folder";
    } else if (common::gridFileKind(name)) {
      o = loadGrid(registry, f, grid_defaults);
    } else {
      std::error_code e2;
      const auto canon = fs::weakly_canonical(f, e2).string();
      if (auto img = images.find(canon); !e2 && img != images.end()) {
        o.ignored = "image of " + img->second;
      } else if (endsWith(name, ".map.scen")) {
        o.ignored = "a MovingAI scenario file, not a map";
      } else {
        o.ignored = "not a map file (maps: *.map.json, map_server *.yaml/*.yml, MovingAI *.map)";
      }
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace hppm::server
