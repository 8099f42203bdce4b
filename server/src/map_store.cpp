#include "hppm/server/map_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hppm/common/map_io.hpp"

namespace hppm::server {

using common::Status;
using common::StatusCode;
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMagic = "hppm-map-store/1";
constexpr std::string_view kSuffix = ".hppm-map";
constexpr std::string_view kTmpMarker = ".tmp-";
// Longest escaped id kept in a file name: with ".v4294967295.hppm-map" and the "~" + 16 hex
// digits of a cut name it stays far below the 255-byte NAME_MAX of common file systems.
constexpr std::size_t kMaxEscapedId = 160;
// The header line is short; a longer first line is not ours.
constexpr std::size_t kMaxHeader = 256;

constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
  return h;
}

std::uint64_t fnvDouble(std::uint64_t h, double v) noexcept {
  std::uint64_t bits = 0;
  static_assert(sizeof bits == sizeof v);
  std::memcpy(&bits, &v, sizeof bits);
  unsigned char le[8];
  for (int i = 0; i < 8; ++i) le[i] = static_cast<unsigned char>(bits >> (8 * i));
  return fnv1a(h, le, sizeof le);
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

std::string errnoText(int e) {
  return std::strerror(e);
}

Status ioError(const std::string& what, const std::string& file, int e) {
  return {StatusCode::Internal, "map store: " + what + " " + file + ": " + errnoText(e)};
}

// Writes all of `data` to `fd`. @return 0 or the errno.
int writeAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

// fsync of a directory: makes a rename or unlink in it durable.
int syncDir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return rc;
}

std::string headerLine(std::uint32_t version, std::uint64_t digest, std::size_t bytes,
                       std::uint64_t checksum) {
  return std::string(kMagic) + " version=" + std::to_string(version) + " digest=" + hex64(digest) +
         " bytes=" + std::to_string(bytes) + " fnv1a64=" + hex64(checksum) + "\n";
}

struct Header {
  std::uint32_t version = 0;
  std::uint64_t digest = 0;
  std::uint64_t bytes = 0;
  std::uint64_t checksum = 0;
};

bool parseHeader(const std::string& line, Header& h) {
  char magic[32] = {};
  unsigned long long version = 0, bytes = 0;
  std::uint64_t digest = 0, checksum = 0;
  char tail = 0;
  const int n = std::sscanf(
      line.c_str(), "%31s version=%llu digest=%16" SCNx64 " bytes=%llu fnv1a64=%16" SCNx64 "%c",
      magic, &version, &digest, &bytes, &checksum, &tail);
  if (n != 5 || kMagic != magic || version == 0 || version > UINT32_MAX) return false;
  h.version = static_cast<std::uint32_t>(version);
  h.digest = digest;
  h.bytes = bytes;
  h.checksum = checksum;
  return true;
}

bool isTemporary(const std::string& name) {
  return !name.empty() && name[0] == '.' && name.find(kTmpMarker) != std::string::npos;
}

bool endsWith(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Reads one map file completely. @return the map or the reason it is unusable.
common::Result<StoredMap> readMapFile(const fs::path& path, std::uint64_t max_bytes) {
  const std::string file = path.string();
  auto fail = [](std::string why) { return Status{StatusCode::InvalidMap, std::move(why)}; };
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return fail("cannot stat: " + ec.message());
  if (size > max_bytes + kMaxHeader) {
    return fail("file of " + std::to_string(size) + " bytes exceeds the store's byte bound");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open for reading");
  std::string line;
  if (!std::getline(in, line) || line.size() > kMaxHeader) return fail("no store header line");
  Header h;
  if (!parseHeader(line, h)) return fail("bad store header '" + line.substr(0, 80) + "'");
  std::string doc(static_cast<std::size_t>(std::min<std::uint64_t>(h.bytes, size)), '\0');
  in.read(doc.data(), static_cast<std::streamsize>(doc.size()));
  if (static_cast<std::uint64_t>(in.gcount()) != h.bytes) {
    return fail("partial file: header says " + std::to_string(h.bytes) + " document bytes, " +
                std::to_string(in.gcount()) + " present");
  }
  if (in.peek() != std::char_traits<char>::eof()) {
    return fail("trailing bytes after the " + std::to_string(h.bytes) + "-byte document");
  }
  if (fnv1a(kFnvOffset, doc.data(), doc.size()) != h.checksum) {
    return fail("checksum mismatch (corrupt file)");
  }
  auto map = common::parseMap(doc);
  if (!map) return fail("invalid map document: " + map.status().message());
  StoredMap out;
  out.file = file;
  out.version = h.version;
  out.map = std::move(map).value();
  out.digest = mapDigest(out.map);
  if (out.digest != h.digest) {
    return fail("map digest " + hex64(out.digest) + " differs from the header's " +
                hex64(h.digest));
  }
  if (path.filename().string() != MapStore::fileName(out.map.name, out.version)) {
    return fail("file name does not match its map id '" + out.map.name + "' version " +
                std::to_string(out.version) + " (expected " +
                MapStore::fileName(out.map.name, out.version) + ")");
  }
  return out;
}

}  // namespace

std::uint64_t mapDigest(const common::Map& map) noexcept {
  std::uint64_t h = kFnvOffset;
  h = fnvDouble(h, map.bounds.min.x);
  h = fnvDouble(h, map.bounds.min.y);
  h = fnvDouble(h, map.bounds.max.x);
  h = fnvDouble(h, map.bounds.max.y);
  h = fnvDouble(h, map.robot_radius);
  const std::uint64_t n = map.circles.size();
  h = fnvDouble(h, static_cast<double>(n));
  for (const auto& c : map.circles) {
    h = fnvDouble(h, c.x);
    h = fnvDouble(h, c.y);
    h = fnvDouble(h, c.r);
  }
  return h;
}

std::string digestHex(std::uint64_t digest) {
  return hex64(digest);
}

std::string MapStore::fileName(const std::string& id, std::uint32_t version) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string esc;
  for (std::size_t i = 0; i < id.size(); ++i) {
    const auto c = static_cast<unsigned char>(id[i]);
    const bool alnum = (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
    if (alnum || c == '-' || c == '_' || (c == '.' && i > 0)) {
      esc.push_back(static_cast<char>(c));
    } else {
      esc.push_back('%');
      esc.push_back(kHex[c >> 4]);
      esc.push_back(kHex[c & 0xF]);
    }
  }
  if (esc.size() > kMaxEscapedId) {
    esc.resize(kMaxEscapedId - 17);
    // Never cut inside a %XX escape.
    while (!esc.empty() && (esc.back() == '%' || (esc.size() >= 2 && esc[esc.size() - 2] == '%'))) {
      esc.pop_back();
    }
    esc += "~" + hex64(fnv1a(kFnvOffset, id.data(), id.size()));
  }
  return esc + ".v" + std::to_string(version) + std::string(kSuffix);
}

std::size_t MapStore::fileBytes(const common::Map& map, std::uint32_t version) {
  const std::string doc = common::serializeMap(map);
  return headerLine(version, 0, doc.size(), 0).size() + doc.size();
}

common::Result<MapStore> MapStore::open(const std::string& dir, MapStoreLimits limits) {
  if (dir.empty()) return Status{StatusCode::InvalidRequest, "map_store: empty folder name"};
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    return Status{StatusCode::InvalidRequest, "map_store: cannot create folder \"" + dir + "\"" +
                                                  (ec ? ": " + ec.message() : std::string())};
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    return Status{StatusCode::InvalidRequest,
                  "map_store: folder \"" + dir + "\" is not writable: " + errnoText(errno)};
  }
  limits.versions_kept = std::max<std::size_t>(1, limits.versions_kept);
  limits.max_maps = std::max<std::size_t>(1, limits.max_maps);
  return MapStore(dir, limits);
}

MapStore::MapStore(MapStore&& other) noexcept
    : dir_(std::move(other.dir_)),
      limits_(other.limits_),
      held_(std::move(other.held_)),
      bytes_(other.bytes_) {}

StoreContents MapStore::load() {
  std::lock_guard lock(mutex_);
  held_.clear();
  bytes_ = 0;
  StoreContents out;
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (isTemporary(name)) {
      std::error_code rm;
      fs::remove(it->path(), rm);
      out.skipped.push_back({it->path().string(),
                             "temporary file of an interrupted write" +
                                 (rm ? " (cannot delete: " + rm.message() + ")" : std::string()),
                             !rm});
      continue;
    }
    if (!endsWith(name, kSuffix)) {
      out.skipped.push_back({it->path().string(), "not a map store file (ignored)", false});
      continue;
    }
    files.push_back(it->path());
  }
  if (ec) out.skipped.push_back({dir_, "cannot list the folder: " + ec.message(), false});
  std::sort(files.begin(), files.end());
  std::vector<StoredMap> good;
  for (const auto& f : files) {
    auto m = readMapFile(f, limits_.max_bytes);
    if (!m) {
      out.skipped.push_back({f.string(), m.status().message(), false});
      continue;
    }
    good.push_back(std::move(m).value());
  }
  // Makes the deletion of temporary files durable; a failure only means they may reappear.
  if (!out.skipped.empty()) (void)syncDir(dir_);
  // Within the bounds: ids in name order (nothing records which id came first), versions
  // newest first.
  std::sort(good.begin(), good.end(), [](const StoredMap& a, const StoredMap& b) {
    return a.map.name != b.map.name ? a.map.name < b.map.name : a.version > b.version;
  });
  for (auto& m : good) {
    const std::uint64_t size = fs::file_size(m.file, ec);
    auto it = held_.find(m.map.name);
    std::string why;
    if (it == held_.end() && held_.size() >= limits_.max_maps) {
      why = "over the store's bound of " + std::to_string(limits_.max_maps) + " map ids";
    } else if (it != held_.end() && it->second.size() >= limits_.versions_kept) {
      why = "older than the " + std::to_string(limits_.versions_kept) + " newest versions kept";
    } else if (bytes_ + size > limits_.max_bytes) {
      why = "over the store's bound of " + std::to_string(limits_.max_bytes) + " bytes";
    }
    if (!why.empty()) {
      // A version beyond versions_kept is superseded (a crash between storing its successor
      // and evicting it leaves it behind): delete it, as put() would have.
      bool removed = false;
      if (it != held_.end() && it->second.size() >= limits_.versions_kept) {
        std::error_code rm;
        removed = fs::remove(m.file, rm) && !rm;
        if (removed) (void)syncDir(dir_);
      }
      out.skipped.push_back({m.file, why, removed});
      continue;
    }
    held_[m.map.name][m.version] = size;
    bytes_ += size;
    out.maps.push_back(std::move(m));
  }
  std::sort(out.maps.begin(), out.maps.end(), [](const StoredMap& a, const StoredMap& b) {
    return a.map.name != b.map.name ? a.map.name < b.map.name : a.version < b.version;
  });
  return out;
}

Status MapStore::checkLocked(const std::string& id, std::uint32_t version,
                             std::size_t bytes) const {
  auto it = held_.find(id);
  if (it == held_.end() && held_.size() >= limits_.max_maps) {
    return {StatusCode::RequestTooLarge, "map store full: " + std::to_string(held_.size()) +
                                             " map ids held (bound " +
                                             std::to_string(limits_.max_maps) + ")"};
  }
  // Bytes after the put: the replaced file (same version) or the evicted oldest version goes.
  std::uint64_t freed = 0;
  if (it != held_.end()) {
    auto same = it->second.find(version);
    if (same != it->second.end()) {
      freed = same->second;
    } else if (it->second.size() >= limits_.versions_kept && version > it->second.begin()->first) {
      freed = it->second.begin()->second;
    }
  }
  const std::uint64_t after = bytes_ - freed + bytes;
  if (after > limits_.max_bytes) {
    return {StatusCode::RequestTooLarge, "map store full: storing " + std::to_string(bytes) +
                                             " bytes would hold " + std::to_string(after) +
                                             " bytes (bound " + std::to_string(limits_.max_bytes) +
                                             ", held " + std::to_string(bytes_) + ")"};
  }
  return {};
}

Status MapStore::check(const std::string& id, std::uint32_t version, std::size_t bytes) const {
  std::lock_guard lock(mutex_);
  return checkLocked(id, version, bytes);
}

Status MapStore::put(const common::Map& map, std::uint32_t version) {
  if (map.name.empty()) return {StatusCode::InvalidMap, "name: must not be empty"};
  if (version == 0) return {StatusCode::InvalidRequest, "map store: version must be >= 1"};
  const std::string doc = common::serializeMap(map);
  const std::string header =
      headerLine(version, mapDigest(map), doc.size(), fnv1a(kFnvOffset, doc.data(), doc.size()));
  const std::size_t total = header.size() + doc.size();

  std::lock_guard lock(mutex_);
  if (Status s = checkLocked(map.name, version, total); !s) return s;
  static std::atomic<std::uint64_t> counter{0};
  const std::string name = fileName(map.name, version);
  const std::string final_path = (fs::path(dir_) / name).string();
  const std::string tmp_path =
      (fs::path(dir_) / ("." + name + std::string(kTmpMarker) + std::to_string(::getpid()) + "-" +
                         std::to_string(counter++)))
          .string();
  const int fd = ::open(tmp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return ioError("create", tmp_path, errno);
  int e = writeAll(fd, header.data(), header.size());
  if (e == 0) e = writeAll(fd, doc.data(), doc.size());
  if (e == 0 && ::fsync(fd) != 0) e = errno;
  if (::close(fd) != 0 && e == 0) e = errno;
  if (e != 0) {
    ::unlink(tmp_path.c_str());
    return ioError("write", tmp_path, e);
  }
  if (::rename(tmp_path.c_str(), final_path.c_str()) != 0) {
    e = errno;
    ::unlink(tmp_path.c_str());
    return ioError("rename to", final_path, e);
  }
  if ((e = syncDir(dir_)) != 0) return ioError("fsync folder", dir_, e);
  auto& versions = held_[map.name];
  if (auto same = versions.find(version); same != versions.end()) bytes_ -= same->second;
  versions[version] = total;
  bytes_ += total;
  evictLocked(map.name);
  return {};
}

void MapStore::evictLocked(const std::string& id) {
  auto it = held_.find(id);
  if (it == held_.end()) return;
  bool removed = false;
  while (it->second.size() > limits_.versions_kept) {
    const auto oldest = it->second.begin();
    const std::string path = (fs::path(dir_) / fileName(id, oldest->first)).string();
    // A failed unlink leaves an extra file that load() will skip as an old version.
    removed = (::unlink(path.c_str()) == 0) || removed;
    bytes_ -= oldest->second;
    it->second.erase(oldest);
  }
  if (removed) syncDir(dir_);
}

Status MapStore::remove(const std::string& id, std::uint32_t version) {
  std::lock_guard lock(mutex_);
  auto it = held_.find(id);
  if (it == held_.end()) return {};
  auto v = it->second.find(version);
  if (v == it->second.end()) return {};
  const std::string path = (fs::path(dir_) / fileName(id, version)).string();
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) return ioError("delete", path, errno);
  syncDir(dir_);
  bytes_ -= v->second;
  it->second.erase(v);
  if (it->second.empty()) held_.erase(it);
  return {};
}

std::uint64_t MapStore::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

std::size_t MapStore::mapCount() const {
  std::lock_guard lock(mutex_);
  return held_.size();
}

std::size_t MapStore::versionCount() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, versions] : held_) n += versions.size();
  return n;
}

}  // namespace hppm::server
