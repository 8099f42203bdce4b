#include "hppm/server/config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hppm/common/grid_sidecar.hpp"
#include "hppm/common/limits.hpp"
#include "ros2/ros2_config_json.hpp"

namespace hppm::server {
namespace {

using common::Status;
using common::StatusCode;
using nlohmann::json;

/// Thrown inside this file only, caught in parseConfig(): carries the "path: message" text.
struct ConfigError {
  std::string text;
};

[[noreturn]] void fail(const std::string& path, const std::string& what, const json& got) {
  throw ConfigError{path + ": " + what + " (got " + got.dump() + ")"};
}

std::uint32_t readUint(const json& v, const std::string& path, std::uint32_t lo, std::uint32_t hi) {
  const std::string want =
      "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer()) fail(path, want, v);
  // Compare as signed 64-bit so negative values are reported as given, not wrapped.
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u < lo || u > hi) fail(path, want, v);
    return static_cast<std::uint32_t>(u);
  }
  const auto s = v.get<std::int64_t>();
  if (s < static_cast<std::int64_t>(lo) || s > static_cast<std::int64_t>(hi)) fail(path, want, v);
  return static_cast<std::uint32_t>(s);
}

std::uint64_t readUint64(const json& v, const std::string& path, std::uint64_t lo,
                         std::uint64_t hi) {
  const std::string want =
      "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_unsigned()) fail(path, want, v);
  const auto u = v.get<std::uint64_t>();
  if (u < lo || u > hi) fail(path, want, v);
  return u;
}

double readDouble(const json& v, const std::string& path, double lo, double hi,
                  bool lo_open = false) {
  std::ostringstream want;
  want << "must be a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  if (!v.is_number()) fail(path, want.str(), v);
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi || (lo_open && d == lo)) fail(path, want.str(), v);
  return d;
}

std::string readString(const json& v, const std::string& path) {
  if (!v.is_string()) fail(path, "must be a string", v);
  return v.get<std::string>();
}

bool readBool(const json& v, const std::string& path) {
  if (!v.is_boolean()) fail(path, "must be true or false", v);
  return v.get<bool>();
}

const std::vector<std::string>& logLevels() {
  static const std::vector<std::string> levels = {"trace", "debug",    "info", "warn",
                                                  "error", "critical", "off"};
  return levels;
}

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || base_dir.empty()) return p;
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

void parseLimits(const json& j, RequestLimits& l) {
  if (!j.is_object()) fail("limits", "must be an object", j);
  for (const auto& [key, v] : j.items()) {
    const std::string path = "limits." + key;
    if (key == "max_circles") {
      l.max_circles = readUint(v, path, 1, common::kMaxWireCircles);
    } else if (key == "max_path_points") {
      l.max_path_points = readUint(v, path, 2, common::kMaxWirePathPoints);
    } else if (key == "max_string_length") {
      l.max_string_length = readUint(v, path, 1, common::kMaxWireMapIdLength);
    } else if (key == "max_deadline_ms") {
      l.max_deadline_ms = readDouble(v, path, 0.0, kMaxConfigDeadlineMs, true);
    } else {
      fail(path, "unknown key", v);
    }
  }
}

void parsePlanner(const json& j, common::PlannerOptions& o) {
  if (!j.is_object()) fail("planner", "must be an object", j);
  for (const auto& [key, v] : j.items()) {
    const std::string path = "planner." + key;
    // No "strategy": every request carries its own (the wire has no "unset" value).
    if (key == "deadline_ms") {
      o.deadline_ms = readDouble(v, path, 0.0, kMaxConfigDeadlineMs, true);
    } else if (key == "max_steps") {
      o.max_steps = readUint(v, path, 0, common::kMaxStepsLimit);
    } else if (key == "obstacle_repulsion") {
      o.obstacle_repulsion = readDouble(v, path, 0.0, 1e12);
    } else if (key == "wall_repulsion") {
      o.wall_repulsion = readDouble(v, path, 0.0, 1e12);
    } else if (key == "initial_step") {
      o.initial_step = readDouble(v, path, 0.0, 0.5);
    } else {
      fail(path, "unknown key", v);
    }
  }
}

void parseGridMaps(const json& j, GridMapDefaults& g) {
  if (!j.is_object()) fail("grid_maps", "must be an object", j);
  for (const auto& [key, v] : j.items()) {
    const std::string path = "grid_maps." + key;
    if (key == "robot_radius") {
      g.robot_radius = readDouble(v, path, 0.0, 1e9);
    } else if (key == "tolerance") {
      g.tolerance = readDouble(v, path, 0.0, 1e9);
    } else if (key == "unknown") {
      const auto p = common::parseUnknownPolicy(readString(v, path));
      if (!p) fail(path, "must be \"obstacle\" or \"free\"", v);
      g.unknown = *p;
    } else {
      fail(path, "unknown key", v);
    }
  }
}

Status invalid(std::string text) {
  return {StatusCode::InvalidRequest, std::move(text)};
}

}  // namespace

common::Status validateConfig(const ServerConfig& c) {
  // Re-validates values that may come from flags; the JSON reader checks the same ranges.
  if (c.domain_id > 232) {
    return invalid("domain_id: must be an integer in [0, 232] (got " + std::to_string(c.domain_id) +
                   ")");
  }
  if (c.workers < 1 || c.workers > 256) {
    return invalid("workers: must be an integer in [1, 256] (got " + std::to_string(c.workers) +
                   ")");
  }
  if (c.queue_capacity < 1 || c.queue_capacity > 100000) {
    return invalid("queue_capacity: must be an integer in [1, 100000] (got " +
                   std::to_string(c.queue_capacity) + ")");
  }
  bool level_ok = false;
  for (const auto& l : logLevels()) level_ok = level_ok || l == c.log_level;
  if (!level_ok) {
    return invalid(
        "log_level: must be one of trace, debug, info, warn, error, critical, off "
        "(got \"" +
        c.log_level + "\")");
  }
  if (!(c.planner.deadline_ms > 0.0) || c.planner.deadline_ms > c.limits.max_deadline_ms) {
    std::ostringstream s;
    s << "planner.deadline_ms: must be in (0, limits.max_deadline_ms = " << c.limits.max_deadline_ms
      << "] (got " << c.planner.deadline_ms << ")";
    return invalid(s.str());
  }
  if (c.server_id.size() > 128) {
    return invalid("server_id: must be at most 128 bytes (got " +
                   std::to_string(c.server_id.size()) + ")");
  }
  if (!c.map_dir.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(c.map_dir, ec)) {
      return invalid("map_dir: not a readable directory (got \"" + c.map_dir + "\")");
    }
  }
  if (!c.dds_profile.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(c.dds_profile, ec)) {
      return invalid("dds_profile: not a readable file (got \"" + c.dds_profile + "\")");
    }
  }
  return validateRos2Config(c.ros2, c.limits.max_string_length);
}

common::Result<ServerConfig> parseConfig(const std::string& json_text,
                                         const std::string& base_dir) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    return invalid(std::string("(document): not valid JSON: ") + e.what());
  }
  ServerConfig c;
  try {
    if (!doc.is_object()) fail("(document)", "must be a JSON object", doc);
    for (const auto& [key, v] : doc.items()) {
      if (key == "domain_id") {
        c.domain_id = readUint(v, key, 0, 232);
      } else if (key == "dds_profile") {
        c.dds_profile = resolve(base_dir, readString(v, key));
      } else if (key == "server_id") {
        c.server_id = readString(v, key);
      } else if (key == "workers") {
        c.workers = readUint(v, key, 1, 256);
      } else if (key == "queue_capacity") {
        c.queue_capacity = readUint(v, key, 1, 100000);
      } else if (key == "limits") {
        parseLimits(v, c.limits);
      } else if (key == "planner") {
        parsePlanner(v, c.planner);
      } else if (key == "map_dir") {
        c.map_dir = resolve(base_dir, readString(v, key));
      } else if (key == "grid_maps") {
        parseGridMaps(v, c.grid_maps);
      } else if (key == "map_store") {
        c.map_store = resolve(base_dir, readString(v, key));
      } else if (key == "health_file") {
        c.health_file = resolve(base_dir, readString(v, key));
      } else if (key == "map_store_max_bytes") {
        c.map_store_max_bytes = readUint64(v, key, 1, UINT64_MAX);
      } else if (key == "map_versions_kept") {
        c.map_versions_kept = readUint(v, key, 1, 100);
      } else if (key == "max_maps") {
        c.max_maps = readUint(v, key, 1, 100000);
      } else if (key == "max_map_memory_mib") {
        c.max_map_memory_mib = readUint(v, key, 1, 1048576);
      } else if (key == "log_level") {
        c.log_level = readString(v, key);
      } else if (key == "status_period_ms") {
        c.status_period_ms = readUint(v, key, 50, 60000);
      } else if (key == "shutdown_grace_ms") {
        c.shutdown_grace_ms = readUint(v, key, 0, 600000);
      } else if (key == "dedupe_window") {
        c.dedupe_window = readUint(v, key, 1, 1000000);
      } else if (key == "max_clients_tracked") {
        c.max_clients_tracked = readUint(v, key, 1, 1000000);
      } else if (key == "fault_injection") {
        c.fault_injection = readBool(v, key);
      } else if (key == "ros2") {
        if (Status st = parseRos2Config(v, c.ros2); !st) throw ConfigError{st.message()};
      } else if (!key.empty() && key[0] == '_') {
        // "_comment" and friends: documentation inside the file, ignored.
      } else {
        fail(key, "unknown key", v);
      }
    }
  } catch (const ConfigError& e) {
    return invalid(e.text);
  }
  if (auto st = validateConfig(c); !st) return st;
  return c;
}

common::Result<ServerConfig> loadConfigFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return invalid("--config: cannot read \"" + path + "\"");
  std::ostringstream text;
  text << in.rdbuf();
  const auto dir = std::filesystem::path(path).parent_path().string();
  auto r = parseConfig(text.str(), dir.empty() ? std::string(".") : dir);
  if (!r) return invalid(path + ": " + r.status().message());
  return r;
}

namespace {

common::Result<std::uint32_t> flagUint(const std::string& flag, const std::string& value,
                                       std::uint32_t lo, std::uint32_t hi) {
  std::size_t used = 0;
  unsigned long long v = 0;
  bool ok = !value.empty() && value[0] != '-' && value[0] != '+';
  if (ok) {
    try {
      v = std::stoull(value, &used, 10);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || used != value.size() || v < lo || v > hi) {
    return invalid(flag + ": must be an integer in [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "] (got \"" + value + "\")");
  }
  return static_cast<std::uint32_t>(v);
}

}  // namespace

common::Result<CommandLine> parseCommandLine(const std::vector<std::string>& args) {
  CommandLine cli;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const std::string& flag) -> common::Result<std::string> {
      if (i + 1 >= args.size()) return invalid(flag + ": missing value");
      return args[++i];
    };
    auto takeUint = [&](std::uint32_t lo, std::uint32_t hi) -> common::Result<std::uint32_t> {
      auto v = value(a);
      if (!v) return v.status();
      return flagUint(a, v.value(), lo, hi);
    };
    if (a == "--help" || a == "-h") {
      cli.help = true;
    } else if (a == "--version") {
      cli.version = true;
    } else if (a == "--config") {
      auto v = value(a);
      if (!v) return v.status();
      cli.config_path = v.value();
    } else if (a == "--domain") {
      auto v = takeUint(0, 232);
      if (!v) return v.status();
      cli.has_domain = true;
      cli.domain_id = v.value();
    } else if (a == "--maps") {
      auto v = value(a);
      if (!v) return v.status();
      cli.has_maps = true;
      cli.map_dir = v.value();
    } else if (a == "--map-store") {
      auto v = value(a);
      if (!v) return v.status();
      cli.has_map_store = true;
      cli.map_store = v.value();
    } else if (a == "--health-file") {
      auto v = value(a);
      if (!v) return v.status();
      cli.has_health_file = true;
      cli.health_file = v.value();
    } else if (a == "--workers") {
      auto v = takeUint(1, 256);
      if (!v) return v.status();
      cli.has_workers = true;
      cli.workers = v.value();
    } else if (a == "--queue-capacity") {
      auto v = takeUint(1, 100000);
      if (!v) return v.status();
      cli.has_queue_capacity = true;
      cli.queue_capacity = v.value();
    } else if (a == "--log-level") {
      auto v = value(a);
      if (!v) return v.status();
      cli.has_log_level = true;
      cli.log_level = v.value();
    } else if (a == "--server-id") {
      auto v = value(a);
      if (!v) return v.status();
      cli.server_id = v.value();
    } else if (a == "--fault-injection") {
      cli.fault_injection = true;
    } else if (a == "--ros2") {
      cli.ros2 = true;
    } else {
      return invalid(a + ": unknown argument (see --help)");
    }
    if (a.rfind("--", 0) == 0 && a != "--help" && a != "--version" && a != "--config") {
      cli.overrides_applied.push_back(a);
    }
  }
  return cli;
}

common::Status applyCommandLine(const CommandLine& cli, ServerConfig& c) {
  if (cli.has_domain) c.domain_id = cli.domain_id;
  if (cli.has_maps) c.map_dir = cli.map_dir;
  if (cli.has_map_store) c.map_store = cli.map_store;
  if (cli.has_health_file) c.health_file = cli.health_file;
  if (cli.has_workers) c.workers = cli.workers;
  if (cli.has_queue_capacity) c.queue_capacity = cli.queue_capacity;
  if (cli.has_log_level) c.log_level = cli.log_level;
  if (!cli.server_id.empty()) c.server_id = cli.server_id;
  if (cli.fault_injection) c.fault_injection = true;
  if (cli.ros2) c.ros2.enabled = true;
  auto st = validateConfig(c);
  if (!st && cli.has_maps && st.message().rfind("map_dir:", 0) == 0) {
    return invalid("--maps: not a readable directory (got \"" + c.map_dir + "\")");
  }
  if (!st && cli.has_log_level && st.message().rfind("log_level:", 0) == 0) {
    return invalid("--log-level: " + st.message().substr(std::string("log_level: ").size()));
  }
  return st;
}

std::string usageText() {
  return "usage: hppmd [--config FILE] [--domain N] [--maps DIR] [--workers N]\n"
         "             [--queue-capacity N] [--log-level L] [--server-id ID]\n"
         "             [--map-store DIR] [--health-file FILE] [--fault-injection] [--ros2]\n"
         "             [--help] [--version]\n"
         "\n"
         "The HPPM path-planning daemon. Serves plan requests over DDS (Cyclone DDS; honours\n"
         "CYCLONEDDS_URI unless the config names dds_profile). Flags override the config file.\n"
         "  --config FILE      JSON configuration (see config/hppmd.json); default: built-in\n"
         "  --domain N         DDS domain id [0, 232]\n"
         "  --maps DIR         preload every map in DIR: *.map.json, map_server *.yaml,\n"
         "                     MovingAI *.map (grid_maps settings, sidecar FILE.hppm.json)\n"
         "  --map-store DIR    keep uploaded maps in DIR (written before the ack, reloaded\n"
         "                     at start; created when missing)\n"
         "  --health-file FILE rewritten after every status publication (HEALTHCHECK)\n"
         "  --workers N        worker threads [1, 256]\n"
         "  --queue-capacity N requests accepted but not started before replying busy\n"
         "  --log-level L      trace|debug|info|warn|error|critical|off\n"
         "  --server-id ID     key of the published ServerStatus\n"
         "  --fault-injection  map ids \"fault-<code>\" return that status (testing only)\n"
         "  --ros2             enable the ROS 2 face (config section \"ros2\": map topic,\n"
         "                     nav_msgs/srv/GetPlan service, nav_msgs/Path topic)\n"
         "Exit status: 0 after a clean SIGINT/SIGTERM shutdown, 2 bad config or arguments,\n"
         "1 start-up failure (DDS).\n";
}

}  // namespace hppm::server
