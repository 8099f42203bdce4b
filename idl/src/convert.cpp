#include "hppm/dds/convert.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "hppm/common/limits.hpp"
#include "hppm/common/map_id.hpp"
#include "hppm/common/planner_options.hpp"

namespace hppm::dds {

// The wire bounds are defined twice by necessity (the IDL cannot include C++): here both
// spellings must agree.
static_assert(hppm_idl_MAX_CIRCLES == common::kMaxWireCircles);
static_assert(hppm_idl_MAX_PATH_POINTS == common::kMaxWirePathPoints);
static_assert(hppm_idl_MAX_SUBMAPS == common::kMaxWireSubmaps);
static_assert(hppm_idl_MAX_STATUS_MAPS == kMaxStatusMaps);
static_assert(sizeof(hppm_idl_PlanRequest::map_id) == common::kMaxWireMapIdLength + 1);
static_assert(sizeof(hppm_idl_MapUpload::map_id) == common::kMaxWireMapIdLength + 1);

using common::Status;
using common::StatusCode;

namespace {

Status invalid(std::string field, std::string what) {
  return {StatusCode::InvalidRequest, std::move(field) + ": " + std::move(what)};
}

Status tooLarge(const std::string& field, std::size_t size, std::size_t limit) {
  return {StatusCode::RequestTooLarge, field + ": " + std::to_string(size) +
                                           " elements exceed the limit of " +
                                           std::to_string(limit)};
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

Status finite(double v, const std::string& field) {
  if (std::isfinite(v)) return {};
  return invalid(field, "must be finite (got " + number(v) + ")");
}

// Copies an identifier-like string into a bounded char array; too long is an error.
template <std::size_t N>
Status putString(char (&dst)[N], const std::string& s, const char* field) {
  if (s.size() >= N) {
    return invalid(field, "longer than " + std::to_string(N - 1) + " bytes");
  }
  if (s.find('\0') != std::string::npos) return invalid(field, "contains a NUL byte");
  std::memcpy(dst, s.data(), s.size());
  dst[s.size()] = '\0';
  return {};
}

// Copies a free-text message, cutting it at a UTF-8 boundary when it is too long.
template <std::size_t N>
void putText(char (&dst)[N], const std::string& s) {
  std::size_t n = std::min(s.size(), N - 1);
  if (n < s.size()) {
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  }
  std::memcpy(dst, s.data(), n);
  dst[n] = '\0';
  // Embedded NULs would just end the string early; harmless.
}

template <std::size_t N>
Status getString(const char (&src)[N], const char* field, std::string& out) {
  const std::size_t n = strnlen(src, N);
  if (n == N) return invalid(field, "not terminated within " + std::to_string(N - 1) + " bytes");
  out.assign(src, n);
  return {};
}

// A map id: terminated within its bound, then the one map-id rule (common/map_id.hpp),
// with the receiver's configured length limit. `code` for a refused id: InvalidRequest in a
// plan request, InvalidMap for a map's own id (as the map registry answers).
Status getMapId(const char (&src)[129], const Limits& limits, const char* field, std::string& out,
                StatusCode code = StatusCode::InvalidRequest) {
  if (Status s = getString(src, field, out); !s) return s;
  return common::validateMapId(out, field, code, limits.max_map_id_length);
}

ClientId getId(const hppm_idl_ClientId& in) {
  ClientId id{};
  std::memcpy(id.data(), in, id.size());
  return id;
}

void putId(hppm_idl_ClientId& out, const ClientId& id) {
  std::memcpy(out, id.data(), id.size());
}

Status getStatusCode(std::uint16_t raw, const char* field, StatusCode& out) {
  if (!isKnownStatusCode(raw)) return invalid(field, "unknown status code " + std::to_string(raw));
  out = static_cast<StatusCode>(raw);
  return {};
}

Status getStrategy(std::uint8_t raw, const char* field, common::Strategy& out) {
  switch (raw) {
    case hppm_idl_STRATEGY_DIRECT:
      out = common::Strategy::Direct;
      return {};
    case hppm_idl_STRATEGY_PAPER:
      out = common::Strategy::Paper;
      return {};
    case hppm_idl_STRATEGY_ROBUST:
      out = common::Strategy::Robust;
      return {};
    default:
      return {StatusCode::InvalidOption,
              std::string(field) + ": unknown strategy code " + std::to_string(raw)};
  }
}

// Map geometry shared by MapUpload and MapEntry.
template <typename W>
Status putMap(const common::Map& map, WireHolder<W>& out) {
  if (Status s = putString(out.sample.map_id, map.name, "map_id"); !s) return s;
  if (map.circles.size() > hppm_idl_MAX_CIRCLES) {
    return tooLarge("circles", map.circles.size(), hppm_idl_MAX_CIRCLES);
  }
  out.sample.bounds_min = {map.bounds.min.x, map.bounds.min.y};
  out.sample.bounds_max = {map.bounds.max.x, map.bounds.max.y};
  out.sample.robot_radius = map.robot_radius;
  out.circles.resize(map.circles.size());
  for (std::size_t i = 0; i < map.circles.size(); ++i) {
    out.circles[i] = {map.circles[i].x, map.circles[i].y, map.circles[i].r};
  }
  const auto n = static_cast<std::uint32_t>(out.circles.size());
  out.sample.circles = {n, n, out.circles.data(), false};
  return {};
}

template <typename W>
Status getMap(const W& in, const Limits& limits, common::Map& map) {
  if (Status s = getMapId(in.map_id, limits, "map_id", map.name, StatusCode::InvalidMap); !s) {
    return s;
  }
  if (in.circles._length > limits.max_circles) {
    return tooLarge("circles", in.circles._length, limits.max_circles);
  }
  map.bounds.min = {in.bounds_min.x, in.bounds_min.y};
  map.bounds.max = {in.bounds_max.x, in.bounds_max.y};
  map.robot_radius = in.robot_radius;
  map.circles.resize(in.circles._length);
  for (std::uint32_t i = 0; i < in.circles._length; ++i) {
    const hppm_idl_Circle& c = in.circles._buffer[i];
    map.circles[i] = {c.x, c.y, c.r};
  }
  // Finiteness, r > 0, min < max, robot radius: the map-v1 rules, one place.
  return common::validateMap(map);
}

Status finitePoint(const hppm_idl_Point2& p, const std::string& field) {
  if (Status s = finite(p.x, field + ".x"); !s) return s;
  return finite(p.y, field + ".y");
}

}  // namespace

bool isKnownStatusCode(std::uint16_t code) noexcept {
  for (StatusCode c : common::kAllStatusCodes) {
    if (static_cast<std::uint16_t>(c) == code) return true;
  }
  return false;
}

// ---- MapUpload --------------------------------------------------------------------------

Status toWire(const MapUploadMsg& msg, WireHolder<hppm_idl_MapUpload>& out) {
  putId(out.sample.client_id, msg.client_id);
  out.sample.seq = msg.seq;
  out.sample.version = msg.version;
  return putMap(msg.map, out);
}

Status fromWire(const hppm_idl_MapUpload& in, const Limits& limits, MapUploadMsg& out) {
  out.client_id = getId(in.client_id);
  out.seq = in.seq;
  out.version = in.version;
  return getMap(in, limits, out.map);
}

// ---- MapUploadAck -----------------------------------------------------------------------

Status toWire(const MapUploadAckMsg& msg, WireHolder<hppm_idl_MapUploadAck>& out) {
  putId(out.sample.client_id, msg.client_id);
  out.sample.seq = msg.seq;
  if (Status s = putString(out.sample.map_id, msg.map_id, "map_id"); !s) return s;
  out.sample.version = msg.version;
  out.sample.status = static_cast<std::uint16_t>(msg.status.code());
  putText(out.sample.message, msg.status.message());
  return putString(out.sample.server_id, msg.server_id, "server_id");
}

Status fromWire(const hppm_idl_MapUploadAck& in, const Limits& /*limits*/, MapUploadAckMsg& out) {
  out.client_id = getId(in.client_id);
  out.seq = in.seq;
  out.version = in.version;
  if (Status s = getString(in.map_id, "map_id", out.map_id); !s) return s;
  StatusCode code{};
  if (Status s = getStatusCode(in.status, "status", code); !s) return s;
  std::string message;
  if (Status s = getString(in.message, "message", message); !s) return s;
  out.status = Status(code, std::move(message));
  return getString(in.server_id, "server_id", out.server_id);
}

// ---- MapEntry ---------------------------------------------------------------------------

Status toWire(const MapEntryMsg& msg, WireHolder<hppm_idl_MapEntry>& out) {
  out.sample.version = msg.version;
  out.sample.grid_cover = msg.grid_cover;
  return putMap(msg.map, out);
}

Status fromWire(const hppm_idl_MapEntry& in, const Limits& limits, MapEntryMsg& out) {
  out.version = in.version;
  out.grid_cover = in.grid_cover;
  return getMap(in, limits, out.map);
}

// ---- PlanRequest ------------------------------------------------------------------------

Status toWire(const PlanRequestMsg& msg, WireHolder<hppm_idl_PlanRequest>& out) {
  putId(out.sample.client_id, msg.client_id);
  out.sample.seq = msg.seq;
  if (Status s = putString(out.sample.map_id, msg.map_id, "map_id"); !s) return s;
  out.sample.map_version = msg.map_version;
  out.sample.start = {msg.request.start.x, msg.request.start.y};
  out.sample.goal = {msg.request.goal.x, msg.request.goal.y};
  const common::PlannerOptions& o = msg.request.options;
  out.sample.options.strategy = static_cast<std::uint8_t>(o.strategy);
  out.sample.options.deadline_ms = o.deadline_ms;
  out.sample.options.max_steps = o.max_steps;
  out.sample.options.obstacle_repulsion = o.obstacle_repulsion;
  out.sample.options.wall_repulsion = o.wall_repulsion;
  out.sample.options.initial_step = o.initial_step;
  return putString(out.sample.target_server, msg.target_server, "target_server");
}

Status fromWire(const hppm_idl_PlanRequest& in, const Limits& limits, PlanRequestMsg& out) {
  out.client_id = getId(in.client_id);
  out.seq = in.seq;
  out.map_version = in.map_version;
  // Read first: a server must know whether a malformed request is addressed to it.
  if (Status s = getString(in.target_server, "target_server", out.target_server); !s) return s;
  if (Status s = getMapId(in.map_id, limits, "map_id", out.map_id); !s) return s;
  if (Status s = finitePoint(in.start, "start"); !s) return s;
  if (Status s = finitePoint(in.goal, "goal"); !s) return s;
  out.request.start = {in.start.x, in.start.y};
  out.request.goal = {in.goal.x, in.goal.y};
  const hppm_idl_PlanOptions& o = in.options;
  common::PlannerOptions& opt = out.request.options;
  if (Status s = getStrategy(o.strategy, "options.strategy", opt.strategy); !s) return s;
  if (Status s = finite(o.deadline_ms, "options.deadline_ms"); !s) return s;
  if (Status s = finite(o.obstacle_repulsion, "options.obstacle_repulsion"); !s) return s;
  if (Status s = finite(o.wall_repulsion, "options.wall_repulsion"); !s) return s;
  if (Status s = finite(o.initial_step, "options.initial_step"); !s) return s;
  opt.deadline_ms = o.deadline_ms;
  opt.max_steps = o.max_steps;
  opt.obstacle_repulsion = o.obstacle_repulsion;
  opt.wall_repulsion = o.wall_repulsion;
  opt.initial_step = o.initial_step;
  return {};
}

// ---- PlanReply --------------------------------------------------------------------------

Status toWire(const PlanReplyMsg& msg, WireHolder<hppm_idl_PlanReply>& out) {
  const common::PlanResult& r = msg.result;
  putId(out.sample.client_id, msg.client_id);
  out.sample.seq = msg.seq;
  out.sample.status = static_cast<std::uint16_t>(r.status);
  putText(out.sample.message, r.message);
  if (Status s = putString(out.sample.map_id, msg.map_id, "map_id"); !s) return s;
  out.sample.map_version = msg.map_version;
  out.sample.strategy = static_cast<std::uint8_t>(r.strategy);
  if (r.path.size() > hppm_idl_MAX_PATH_POINTS) {
    return tooLarge("path", r.path.size(), hppm_idl_MAX_PATH_POINTS);
  }
  if (r.submaps.size() > hppm_idl_MAX_SUBMAPS) {
    return tooLarge("submaps", r.submaps.size(), hppm_idl_MAX_SUBMAPS);
  }
  out.path.resize(r.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) out.path[i] = {r.path[i].x, r.path[i].y};
  const auto np = static_cast<std::uint32_t>(out.path.size());
  out.sample.path = {np, np, out.path.data(), false};
  out.sample.length = r.length;
  out.sample.steps = r.steps;
  out.sample.planning_time_ms = r.time_ms;
  out.sample.total_time_ms = msg.total_time_ms;
  out.submaps.resize(r.submaps.size());
  for (std::size_t i = 0; i < r.submaps.size(); ++i) {
    const common::SubmapStats& s = r.submaps[i];
    hppm_idl_SubmapStat& w = out.submaps[i];
    w.id = s.id;
    w.start = {s.start.x, s.start.y};
    w.goal = {s.goal.x, s.goal.y};
    w.obstacles = s.obstacles;
    w.steps = s.steps;
    w.time_ms = s.time_ms;
    w.status = static_cast<std::uint16_t>(s.status);
    w.length = s.length;
  }
  const auto ns = static_cast<std::uint32_t>(out.submaps.size());
  out.sample.submaps = {ns, ns, out.submaps.data(), false};
  return {};
}

Status fromWire(const hppm_idl_PlanReply& in, const Limits& limits, PlanReplyMsg& out) {
  out.client_id = getId(in.client_id);
  out.seq = in.seq;
  out.map_version = in.map_version;
  common::PlanResult& r = out.result;
  if (Status s = getString(in.map_id, "map_id", out.map_id); !s) return s;
  if (Status s = getStatusCode(in.status, "status", r.status); !s) return s;
  if (Status s = getString(in.message, "message", r.message); !s) return s;
  if (Status s = getStrategy(in.strategy, "strategy", r.strategy); !s) return s;
  if (in.path._length > limits.max_path_points) {
    return tooLarge("path", in.path._length, limits.max_path_points);
  }
  if (in.submaps._length > limits.max_submaps) {
    return tooLarge("submaps", in.submaps._length, limits.max_submaps);
  }
  r.path.resize(in.path._length);
  for (std::uint32_t i = 0; i < in.path._length; ++i) {
    const hppm_idl_Point2& p = in.path._buffer[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      return finitePoint(p, "path[" + std::to_string(i) + "]");
    }
    r.path[i] = {p.x, p.y};
  }
  if (Status s = finite(in.length, "length"); !s) return s;
  if (Status s = finite(in.planning_time_ms, "planning_time_ms"); !s) return s;
  if (Status s = finite(in.total_time_ms, "total_time_ms"); !s) return s;
  r.length = in.length;
  r.steps = in.steps;
  r.time_ms = in.planning_time_ms;
  out.total_time_ms = in.total_time_ms;
  r.submaps.resize(in.submaps._length);
  for (std::uint32_t i = 0; i < in.submaps._length; ++i) {
    const hppm_idl_SubmapStat& w = in.submaps._buffer[i];
    common::SubmapStats& s = r.submaps[i];
    const std::string field = "submaps[" + std::to_string(i) + "]";
    if (Status st = finitePoint(w.start, field + ".start"); !st) return st;
    if (Status st = finitePoint(w.goal, field + ".goal"); !st) return st;
    if (Status st = finite(w.time_ms, field + ".time_ms"); !st) return st;
    if (Status st = finite(w.length, field + ".length"); !st) return st;
    if (Status st = getStatusCode(w.status, (field + ".status").c_str(), s.status); !st) {
      return st;
    }
    s.id = w.id;
    s.start = {w.start.x, w.start.y};
    s.goal = {w.goal.x, w.goal.y};
    s.obstacles = w.obstacles;
    s.steps = w.steps;
    s.time_ms = w.time_ms;
    s.length = w.length;
  }
  r.failed_tracks.clear();
  return {};
}

// ---- ServerStatus -----------------------------------------------------------------------

Status toWire(const ServerStatusMsg& msg, WireHolder<hppm_idl_ServerStatus>& out) {
  hppm_idl_ServerStatus& w = out.sample;
  if (Status s = putString(w.server_id, msg.server_id, "server_id"); !s) return s;
  if (Status s = putString(w.version, msg.version, "version"); !s) return s;
  w.uptime_s = msg.uptime_s;
  w.maps_held = msg.maps_held;
  w.workers = msg.workers;
  w.queue_depth = msg.queue_depth;
  w.queue_capacity = msg.queue_capacity;
  w.requests_served = msg.requests_served;
  w.requests_failed = msg.requests_failed;
  w.requests_rejected = msg.requests_rejected;
  w.samples_dropped = msg.samples_dropped;
  w.latency_p50_ms = msg.latency_p50_ms;
  w.latency_p90_ms = msg.latency_p90_ms;
  w.latency_p99_ms = msg.latency_p99_ms;
  w.shutting_down = msg.shutting_down;
  putText(w.last_failure, msg.last_failure);
  w.in_flight = msg.in_flight;
  if (msg.maps.size() > hppm_idl_MAX_STATUS_MAPS) {
    return tooLarge("maps", msg.maps.size(), hppm_idl_MAX_STATUS_MAPS);
  }
  out.held_maps.resize(msg.maps.size());
  for (std::size_t i = 0; i < msg.maps.size(); ++i) {
    if (Status s = putString(out.held_maps[i].map_id, msg.maps[i].map_id, "maps[].map_id"); !s) {
      return s;
    }
    out.held_maps[i].version = msg.maps[i].version;
    out.held_maps[i].digest = msg.maps[i].digest;
  }
  const auto n = static_cast<std::uint32_t>(out.held_maps.size());
  w.maps = {n, n, out.held_maps.data(), false};
  w.maps_listed_all = msg.maps_listed_all;
  return {};
}

Status fromWire(const hppm_idl_ServerStatus& in, const Limits& /*limits*/, ServerStatusMsg& out) {
  if (Status s = getString(in.server_id, "server_id", out.server_id); !s) return s;
  if (Status s = getString(in.version, "version", out.version); !s) return s;
  if (Status s = finite(in.uptime_s, "uptime_s"); !s) return s;
  if (Status s = finite(in.latency_p50_ms, "latency_p50_ms"); !s) return s;
  if (Status s = finite(in.latency_p90_ms, "latency_p90_ms"); !s) return s;
  if (Status s = finite(in.latency_p99_ms, "latency_p99_ms"); !s) return s;
  out.uptime_s = in.uptime_s;
  out.maps_held = in.maps_held;
  out.workers = in.workers;
  out.queue_depth = in.queue_depth;
  out.queue_capacity = in.queue_capacity;
  out.requests_served = in.requests_served;
  out.requests_failed = in.requests_failed;
  out.requests_rejected = in.requests_rejected;
  out.samples_dropped = in.samples_dropped;
  out.latency_p50_ms = in.latency_p50_ms;
  out.latency_p90_ms = in.latency_p90_ms;
  out.latency_p99_ms = in.latency_p99_ms;
  out.shutting_down = in.shutting_down;
  if (Status s = getString(in.last_failure, "last_failure", out.last_failure); !s) return s;
  out.in_flight = in.in_flight;
  out.maps.resize(in.maps._length);
  for (std::uint32_t i = 0; i < in.maps._length; ++i) {
    const hppm_idl_HeldMap& h = in.maps._buffer[i];
    if (Status s = getString(h.map_id, "maps[].map_id", out.maps[i].map_id); !s) return s;
    out.maps[i].version = h.version;
    out.maps[i].digest = h.digest;
  }
  out.maps_listed_all = in.maps_listed_all;
  return {};
}

}  // namespace hppm::dds
