#include "hppm/server/map_registry.hpp"

#include <algorithm>
#include <filesystem>

#include "hppm/common/map_id.hpp"
#include "hppm/common/map_io.hpp"

namespace hppm::server {

using common::Status;
using common::StatusCode;

MapRegistry::MapRegistry(std::size_t versions_kept, std::size_t max_maps, std::uint32_t max_circles)
    : versions_kept_(std::max<std::size_t>(1, versions_kept)),
      max_maps_(std::max<std::size_t>(1, max_maps)),
      max_circles_(max_circles) {}

common::Result<MapVersion> MapRegistry::add(common::Map map, std::uint32_t version,
                                            std::shared_ptr<const common::GridChecker> grid) {
  // The map's name is its id: the one map-id rule, for uploads, preloaded files and ROS maps.
  if (Status s = common::validateMapId(map.name, "name", StatusCode::InvalidMap); !s) return s;
  if (map.circles.size() > max_circles_) {
    return Status{StatusCode::RequestTooLarge, "circles: at most " + std::to_string(max_circles_) +
                                                   " allowed (got " +
                                                   std::to_string(map.circles.size()) + ")"};
  }
  std::string id = map.name;
  auto prepared = common::PreparedMap::build(std::move(map));
  if (!prepared) return prepared.status();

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
  versions.emplace(version, Held{prepared.value(), grid});
  while (versions.size() > versions_kept_) versions.erase(versions.begin());
  return MapVersion{id, version, prepared.value(), std::move(grid)};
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
    return MapVersion{id, newest.first, newest.second.map, newest.second.grid};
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
  return MapVersion{id, v->first, v->second.map, v->second.grid};
}

std::vector<MapVersion> MapRegistry::list() const {
  std::lock_guard lock(mutex_);
  std::vector<MapVersion> out;
  out.reserve(maps_.size());
  for (const auto& [id, versions] : maps_) {
    if (versions.empty()) continue;
    const auto& newest = *versions.rbegin();
    out.push_back({id, newest.first, newest.second.map, newest.second.grid});
  }
  return out;
}

std::size_t MapRegistry::size() const {
  std::lock_guard lock(mutex_);
  return maps_.size();
}

std::vector<PreloadOutcome> preloadMaps(MapRegistry& registry, const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<PreloadOutcome> out;
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const auto name = it->path().filename().string();
    const std::string suffix = ".map.json";
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      files.push_back(it->path());
    }
  }
  if (ec) {
    out.push_back({dir, Status{StatusCode::InvalidRequest, "cannot list: " + ec.message()}, {}});
    return out;
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    PreloadOutcome o;
    o.file = f.string();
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
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace hppm::server
