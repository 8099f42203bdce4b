#pragma once
/// @file map_store.hpp
/// The map store: the uploaded maps a server keeps on disk so they survive restarts and
/// crashes (hppmd.json `map_store`). One file per (map id, version) in one folder:
///
///   <dir>/<escaped id>.v<version>.hppm-map
///   line 1: "hppm-map-store/1 version=<v> digest=<16 hex> bytes=<n> fnv1a64=<16 hex>\n"
///   then exactly <n> bytes: the map as an hppm-map/1 document (common::serializeMap)
///
/// `digest` is mapDigest() of the map (the content identity the servers agree on, see
/// docs/multi-server.md); `fnv1a64` is the FNV-1a hash of the <n> document bytes, so a
/// truncated or altered file is recognised. The escaped id keeps [A-Za-z0-9._-] and writes
/// every other byte as %XX (a leading '.' too); ids whose escape exceeds 160 bytes are cut
/// and suffixed with "~<16 hex of the id's FNV-1a>". The file's own header and document are
/// authoritative; the name only makes (id, version) -> file unique.
///
/// Writes are atomic and durable before put() returns: a temporary file ".<name>.tmp-<pid>"
/// in the same folder, written, fsync'ed, renamed over the final name, then the folder
/// fsync'ed. A crash at any moment leaves either the old state or the new file complete; a
/// leftover temporary file is deleted (and reported) by load().
///
/// Bounds (MapStoreLimits): distinct map ids, versions kept per id (older versions' files
/// are deleted when a newer one is stored), and the total bytes of all files. A put() over a
/// bound is refused with RequestTooLarge and a message naming the bound ("map store full:
/// ..."); nothing is written.
///
/// Thread-safety: all members may be called from any thread (one internal mutex).

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "hppm/common/map.hpp"
#include "hppm/common/status.hpp"

namespace hppm::server {

/// FNV-1a (64 bit) of a map's content: bounds, robot radius and circles (in order), each
/// double as its IEEE-754 bit pattern, little-endian; the id is not part of it. Equal maps
/// have equal digests on every machine; it is an identity for agreement between servers,
/// not a security measure (DDS Security protects the content).
std::uint64_t mapDigest(const common::Map& map) noexcept;

/// 16 lower-case hex digits.
std::string digestHex(std::uint64_t digest);

/// The bounds of a store.
struct MapStoreLimits {
  std::size_t max_maps = 256;            ///< distinct map ids
  std::size_t versions_kept = 2;         ///< newest versions kept per id (>= 1)
  std::uint64_t max_bytes = 1ull << 30;  ///< total size of all map files
};

/// One map version read back from the store.
struct StoredMap {
  std::string file;  ///< path of its file
  std::uint32_t version = 0;
  std::uint64_t digest = 0;
  common::Map map;  ///< map.name is the id
};

/// A file load() did not use, and why.
struct SkippedFile {
  std::string file;
  std::string reason;
  bool removed = false;  ///< deleted (leftover temporary files only)
};

/// What load() found.
struct StoreContents {
  std::vector<StoredMap> maps;  ///< sorted by (id, version)
  std::vector<SkippedFile> skipped;
};

/// A folder of map files. Move-only.
class MapStore {
 public:
  /// Creates the folder when missing. @return the store, or InvalidRequest naming the folder
  /// when it cannot be created or is not a writable directory.
  static common::Result<MapStore> open(const std::string& dir, MapStoreLimits limits);

  MapStore(MapStore&& other) noexcept;
  MapStore& operator=(MapStore&&) = delete;
  MapStore(const MapStore&) = delete;
  MapStore& operator=(const MapStore&) = delete;

  /// Reads every map file, checks header, length, checksum, map-v1 validity and that the
  /// file name is the one its (id, version) gives; a file failing any check is skipped with
  /// the reason (never an error). Deletes leftover temporary files. Beyond the bounds (a
  /// store made with larger ones), the newest versions are kept and the rest skipped. What
  /// is returned is what the store then accounts as held (bytes, ids, versions).
  StoreContents load();

  /// Whether put(map id `id`, `version`, `bytes` of file) would fit the bounds now.
  /// @return Ok, or RequestTooLarge "map store full: ..." naming the bound.
  common::Status check(const std::string& id, std::uint32_t version, std::size_t bytes) const;

  /// Stores `map` as (map.name, version) durably (see the file comment), then deletes the
  /// files of versions beyond versions_kept for that id. Storing an (id, version) already
  /// held replaces its file. @return Ok; RequestTooLarge over a bound (nothing written);
  /// InvalidMap for an empty id; Internal naming the file and the OS error when writing
  /// fails (the previous state is kept).
  common::Status put(const common::Map& map, std::uint32_t version);

  /// Deletes the file of (id, version) if held. @return Ok, or Internal naming the file.
  common::Status remove(const std::string& id, std::uint32_t version);

  /// The file name (without folder) of (id, version).
  static std::string fileName(const std::string& id, std::uint32_t version);

  /// The bytes a put() of `map` would write (header + document).
  static std::size_t fileBytes(const common::Map& map, std::uint32_t version);

  const std::string& dir() const noexcept { return dir_; }
  std::uint64_t bytes() const;
  std::size_t mapCount() const;
  std::size_t versionCount() const;
  const MapStoreLimits& limits() const noexcept { return limits_; }

 private:
  MapStore(std::string dir, MapStoreLimits limits) : dir_(std::move(dir)), limits_(limits) {}
  common::Status checkLocked(const std::string& id, std::uint32_t version, std::size_t bytes) const;
  void evictLocked(const std::string& id);

  std::string dir_;
  MapStoreLimits limits_;
  mutable std::mutex mutex_;
  // id -> version -> file size in bytes (what is on disk and accounted).
  std::map<std::string, std::map<std::uint32_t, std::uint64_t>> held_;
  std::uint64_t bytes_ = 0;
};

}  // namespace hppm::server
