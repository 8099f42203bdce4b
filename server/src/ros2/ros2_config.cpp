#include <cmath>

#include "hppm/common/map_id.hpp"
#include "hppm/ros2/names.hpp"
#include "hppm/server/config.hpp"
#include "ros2_config_json.hpp"
#include "text.hpp"

namespace hppm::server {

namespace {

using common::Status;
using nlohmann::json;

Status bad(const std::string& path, const std::string& what, const std::string& got) {
  return {common::StatusCode::InvalidRequest, path + ": " + what + " (got " + got + ")"};
}

// JSON type checks only; ranges are validateRos2Config()'s, so the flag path and programmatic
// configs get the same messages.
Status read(const json& v, const std::string& path, bool& out) {
  if (!v.is_boolean()) return bad(path, "must be true or false", v.dump());
  out = v.get<bool>();
  return {};
}
Status read(const json& v, const std::string& path, std::string& out) {
  if (!v.is_string()) return bad(path, "must be a string", v.dump());
  out = v.get<std::string>();
  return {};
}
Status read(const json& v, const std::string& path, double& out) {
  if (!v.is_number()) return bad(path, "must be a number", v.dump());
  out = v.get<double>();
  return {};
}
Status read(const json& v, const std::string& path, std::uint32_t& out) {
  if (!v.is_number_integer() ||
      (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 0)) {
    return bad(path, "must be a non-negative integer", v.dump());
  }
  const auto u = v.get<std::uint64_t>();
  if (u > 0xFFFFFFFFULL) return bad(path, "must be at most 4294967295", v.dump());
  out = static_cast<std::uint32_t>(u);
  return {};
}
Status read(const json& v, const std::string& path, common::Strategy& out) {
  const auto s = v.is_string() ? common::parseStrategy(v.get<std::string>()) : std::nullopt;
  if (!s) return bad(path, "must be \"direct\", \"paper\" or \"robust\"", v.dump());
  out = *s;
  return {};
}

Status range(double v, double lo, double hi, const std::string& path, bool lo_open = false) {
  if (std::isfinite(v) && v <= hi && (lo_open ? v > lo : v >= lo)) return {};
  return bad(path,
             "must be a number in " + std::string(lo_open ? "(" : "[") + ros2face::numberText(lo) +
                 ", " + ros2face::numberText(hi) + "]",
             ros2face::numberText(v));
}

Status rangeU(std::uint32_t v, std::uint32_t lo, std::uint32_t hi, const std::string& path) {
  if (v >= lo && v <= hi) return {};
  return bad(path, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
             std::to_string(v));
}

Status rosName(const std::string& name, const std::string& path, bool may_be_empty) {
  if (name.empty() && may_be_empty) return {};
  auto fq = ros2::fullyQualifiedName(name, path);
  return fq ? Status{} : fq.status();
}

}  // namespace

Status parseRos2Config(const json& j, Ros2Config& c) {
  if (!j.is_object()) return bad("ros2", "must be an object", j.dump());
  for (const auto& [key, v] : j.items()) {
    const std::string path = "ros2." + key;
    Status st;
    if (key == "enabled") {
      st = read(v, path, c.enabled);
    } else if (key == "map_topic") {
      st = read(v, path, c.map_topic);
    } else if (key == "map_id") {
      st = read(v, path, c.map_id);
    } else if (key == "frame_id") {
      st = read(v, path, c.frame_id);
    } else if (key == "robot_radius_m") {
      st = read(v, path, c.robot_radius_m);
    } else if (key == "occupied_threshold") {
      st = read(v, path, c.occupied_threshold);
    } else if (key == "free_threshold") {
      st = read(v, path, c.free_threshold);
    } else if (key == "unknown") {
      st = read(v, path, c.unknown);
    } else if (key == "cover_tolerance_m") {
      st = read(v, path, c.cover_tolerance_m);
    } else if (key == "max_cells") {
      st = read(v, path, c.max_cells);
    } else if (key == "plan_service") {
      st = read(v, path, c.plan_service);
    } else if (key == "strategy") {
      st = read(v, path, c.strategy);
    } else if (key == "deadline_ms") {
      st = read(v, path, c.deadline_ms);
    } else if (key == "reply_wait_ms") {
      st = read(v, path, c.reply_wait_ms);
    } else if (key == "plan_topic") {
      st = read(v, path, c.plan_topic);
    } else if (key == "publish_all_plans") {
      st = read(v, path, c.publish_all_plans);
    } else if (key == "path_spacing_m") {
      st = read(v, path, c.path_spacing_m);
    } else if (key == "goal_topic") {
      st = read(v, path, c.goal_topic);
    } else if (key == "start_topic") {
      st = read(v, path, c.start_topic);
    } else if (key == "goal_tolerance_m") {
      st = read(v, path, c.goal_tolerance_m);
    } else if (!key.empty() && key[0] == '_') {
      // "_comment": documentation inside the file.
    } else {
      st = bad(path, "unknown key", v.dump());
    }
    if (!st) return st;
  }
  return {};
}

Status validateRos2Config(const Ros2Config& c, std::uint32_t max_map_id_bytes) {
  // Checked even when disabled: a typo must not wait until the face is switched on.
  if (Status s = rosName(c.map_topic, "ros2.map_topic", false); !s) return s;
  if (Status s = rosName(c.plan_service, "ros2.plan_service", true); !s) return s;
  if (Status s = rosName(c.plan_topic, "ros2.plan_topic", true); !s) return s;
  if (Status s = rosName(c.goal_topic, "ros2.goal_topic", true); !s) return s;
  if (Status s = rosName(c.start_topic, "ros2.start_topic", c.goal_topic.empty()); !s) return s;
  // The one map-id rule (hppm/common/map_id.hpp), within limits.max_string_length.
  if (Status s = common::validateMapId(c.map_id, "ros2.map_id", common::StatusCode::InvalidRequest,
                                       max_map_id_bytes);
      !s) {
    return {common::StatusCode::InvalidRequest, s.message()};
  }
  // A tf frame id: no leading '/' (tf2 strips it, we compare without it), no whitespace.
  if (c.frame_id.empty() || c.frame_id.front() == '/' ||
      c.frame_id.find_first_of(" \t\n\r") != std::string::npos) {
    return bad("ros2.frame_id", "must be a tf frame id without a leading '/' (e.g. \"map\")",
               "\"" + c.frame_id + "\"");
  }
  if (Status s = range(c.robot_radius_m, 0.0, 100.0, "ros2.robot_radius_m"); !s) return s;
  if (Status s = rangeU(c.occupied_threshold, 1, 100, "ros2.occupied_threshold"); !s) return s;
  if (Status s = rangeU(c.free_threshold, 0, c.occupied_threshold - 1, "ros2.free_threshold"); !s) {
    return s;
  }
  if (c.unknown != "obstacle" && c.unknown != "free") {
    return bad("ros2.unknown", "must be \"obstacle\" or \"free\"", "\"" + c.unknown + "\"");
  }
  if (Status s = range(c.cover_tolerance_m, 0.0, 100.0, "ros2.cover_tolerance_m"); !s) return s;
  if (Status s = rangeU(c.max_cells, 1, 1u << 26, "ros2.max_cells"); !s) return s;
  if (Status s = range(c.deadline_ms, 0.0, kMaxConfigDeadlineMs, "ros2.deadline_ms"); !s) return s;
  if (Status s = rangeU(c.reply_wait_ms, 0, 60000, "ros2.reply_wait_ms"); !s) return s;
  if (Status s = range(c.path_spacing_m, 0.0, 1000.0, "ros2.path_spacing_m"); !s) return s;
  if (Status s = range(c.goal_tolerance_m, 0.0, 1000.0, "ros2.goal_tolerance_m"); !s) return s;
  return {};
}

}  // namespace hppm::server
