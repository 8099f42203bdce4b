// The grid sidecar file (grid_sidecar.hpp), read with nlohmann::json.
#include "hppm/common/grid_sidecar.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace hppm::common {

std::optional<UnknownPolicy> parseUnknownPolicy(std::string_view text) noexcept {
  if (text == "obstacle") return UnknownPolicy::Obstacle;
  if (text == "free") return UnknownPolicy::Free;
  return std::nullopt;
}

Result<GridSidecar> parseGridSidecar(std::string_view json_text, const std::string& file) {
  auto bad = [&](const std::string& field, const std::string& what) {
    return Status{StatusCode::InvalidMap, file + ": " + field + ": " + what};
  };
  nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  if (doc.is_discarded()) return Status{StatusCode::InvalidMap, file + ": not valid JSON"};
  if (!doc.is_object()) return Status{StatusCode::InvalidMap, file + ": expected a JSON object"};
  GridSidecar out;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    if (key == "format") {
      if (!v.is_string() || v.get<std::string>() != kGridSidecarFormat) {
        return bad(key, "expected \"" + std::string(kGridSidecarFormat) + "\"");
      }
    } else if (key == "name") {
      if (!v.is_string() || v.get<std::string>().empty()) return bad(key, "expected a map id");
      out.name = v.get<std::string>();
    } else if (key == "robot_radius" || key == "tolerance") {
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0) {
        return bad(key, "must be a finite number >= 0 (got " + v.dump() + ")");
      }
      (key == "robot_radius" ? out.robot_radius : out.tolerance) = v.get<double>();
    } else if (key == "unknown") {
      const auto p = v.is_string() ? parseUnknownPolicy(v.get<std::string>()) : std::nullopt;
      if (!p) return bad(key, "expected \"obstacle\" or \"free\" (got " + v.dump() + ")");
      out.unknown = *p;
    } else {
      return bad(key, "unknown key (expected format, name, robot_radius, unknown, tolerance)");
    }
  }
  return out;
}

}  // namespace hppm::common
