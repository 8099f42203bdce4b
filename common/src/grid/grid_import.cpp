// Occupancy-grid files: map_server YAML (through yaml-cpp), the pixel rule, MovingAI maps.
#include "hppm/common/grid_import.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/number_text.hpp"
#include "grid/map_image.hpp"

namespace hppm::common {

using detail::numberText;

namespace {

/// The largest map file read into memory: a P2 PGM of kMaxGridCells pixels at up to six
/// characters each, and far more than a PNG or MovingAI map of that size needs.
constexpr std::size_t kMaxGridFileBytes = 6 * kMaxGridCells + 4096;
constexpr std::size_t kMaxYamlBytes = 1 << 20;

Status bad(const std::string& file, const std::string& field, const std::string& what) {
  return Status{StatusCode::InvalidMap, file + ": " + field + ": " + what};
}

std::string scalarText(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  return "null";
}

/// A finite double, or an error naming the field.
Result<double> number(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsScalar()) return bad(file, field, "expected a number (got " + scalarText(n) + ")");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    return bad(file, field, "expected a number (got " + scalarText(n) + ")");
  }
  if (!std::isfinite(v)) return bad(file, field, "must be finite (got " + numberText(v) + ")");
  return v;
}

}  // namespace

const char* mapServerModeName(MapServerMode mode) noexcept {
  switch (mode) {
    case MapServerMode::Scale:
      return "scale";
    case MapServerMode::Raw:
      return "raw";
    default:
      return "trinary";
  }
}

namespace detail {

CellState PixelRule::classify(std::uint64_t sum, std::uint32_t channels, std::uint32_t maxval,
                              bool transparent) const noexcept {
  if (transparent) return CellState::Unknown;
  const std::uint64_t denom = std::uint64_t{channels} * maxval;
  double p = 0.0;
  if (mode == MapServerMode::Raw) {
    // The percentage in 8-bit terms, rounded half up: round(v * 255 / max), v = sum / channels.
    const std::uint64_t pct = (sum * 255 * 2 + denom) / (2 * denom);
    if (pct > 100) return CellState::Unknown;
    p = static_cast<double>(pct) / 100.0;
  } else {
    // p = (max - v) / max (v / max with negate) as one correctly rounded division, so that a
    // pixel exactly at a threshold compares equal to the YAML's decimal value.
    p = negate ? static_cast<double>(sum) / static_cast<double>(denom)
               : static_cast<double>(denom - sum) / static_cast<double>(denom);
  }
  if (p > occupied_thresh) return CellState::Occupied;
  if (p < free_thresh) return CellState::Free;
  return CellState::Unknown;
}

}  // namespace detail

Result<MapServerYaml> parseMapServerYaml(std::string_view text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    return Status{StatusCode::InvalidMap, file + ": line " + std::to_string(e.mark.line + 1) +
                                              ", column " + std::to_string(e.mark.column + 1) +
                                              ": YAML syntax error: " + e.msg};
  } catch (const YAML::Exception& e) {
    return Status{StatusCode::InvalidMap, file + ": YAML error: " + e.msg};
  }
  if (!root.IsMap()) {
    return Status{StatusCode::InvalidMap,
                  file + ": expected a YAML mapping with image, resolution, origin (got " +
                      scalarText(root) + ")"};
  }
  MapServerYaml y;
  try {
    // image
    const YAML::Node image = root["image"];
    if (!image) return bad(file, "image", "missing");
    if (!image.IsScalar() || image.Scalar().empty()) {
      return bad(file, "image", "expected a file name (got " + scalarText(image) + ")");
    }
    std::filesystem::path img(image.Scalar());
    if (img.is_relative()) img = std::filesystem::path(file).parent_path() / img;
    y.image = img.string();

    // resolution
    const YAML::Node res = root["resolution"];
    if (!res) return bad(file, "resolution", "missing");
    auto r = number(res, file, "resolution");
    if (!r) return r.status();
    if (r.value() <= 0.0) {
      return bad(file, "resolution", "must be > 0 (got " + numberText(r.value()) + ")");
    }
    y.resolution = r.value();

    // origin: [x, y, yaw]
    const YAML::Node origin = root["origin"];
    if (!origin) return bad(file, "origin", "missing");
    if (!origin.IsSequence() || origin.size() != 3) {
      return bad(file, "origin",
                 "expected [x, y, yaw] (got " + scalarText(origin) +
                     (origin.IsSequence() ? " of " + std::to_string(origin.size()) + " values"
                                          : std::string()) +
                     ")");
    }
    double o[3];
    for (std::size_t k = 0; k < 3; ++k) {
      auto v = number(origin[k], file, "origin[" + std::to_string(k) + "]");
      if (!v) return v.status();
      o[k] = v.value();
    }
    if (o[2] != 0.0) {
      return bad(file, "origin[2]",
                 "a rotated map is not supported (yaw must be 0, got " + numberText(o[2]) +
                     "); rotate the image instead");
    }
    y.origin = {o[0], o[1]};
    y.yaw = 0.0;

    // negate: 0/1 or false/true
    if (const YAML::Node neg = root["negate"]) {
      if (!neg.IsScalar())
        return bad(file, "negate", "expected 0 or 1 (got " + scalarText(neg) + ")");
      const std::string s = neg.Scalar();
      if (s == "0" || s == "false" || s == "False" || s == "FALSE") {
        y.negate = false;
      } else if (s == "1" || s == "true" || s == "True" || s == "TRUE") {
        y.negate = true;
      } else {
        return bad(file, "negate", "expected 0 or 1 (got " + scalarText(neg) + ")");
      }
    }

    // thresholds
    if (const YAML::Node occ = root["occupied_thresh"]) {
      auto v = number(occ, file, "occupied_thresh");
      if (!v) return v.status();
      y.occupied_thresh = v.value();
    }
    if (y.occupied_thresh < 0.0 || y.occupied_thresh > 1.0) {
      return bad(file, "occupied_thresh",
                 "must be in [0, 1] (got " + numberText(y.occupied_thresh) + ")");
    }
    if (const YAML::Node fr = root["free_thresh"]) {
      auto v = number(fr, file, "free_thresh");
      if (!v) return v.status();
      y.free_thresh = v.value();
    }
    if (y.free_thresh < 0.0 || y.free_thresh > y.occupied_thresh) {
      return bad(file, "free_thresh",
                 "must be in [0, occupied_thresh = " + numberText(y.occupied_thresh) + "] (got " +
                     numberText(y.free_thresh) + ")");
    }

    // mode
    if (const YAML::Node mode = root["mode"]) {
      const std::string m = mode.IsScalar() ? mode.Scalar() : std::string();
      if (m == "trinary") {
        y.mode = MapServerMode::Trinary;
      } else if (m == "scale") {
        y.mode = MapServerMode::Scale;
      } else if (m == "raw") {
        y.mode = MapServerMode::Raw;
      } else {
        return bad(file, "mode", "expected trinary, scale or raw (got " + scalarText(mode) + ")");
      }
    }
  } catch (const YAML::Exception& e) {
    return Status{StatusCode::InvalidMap, file + ": YAML error: " + e.msg};
  }
  return y;
}

Result<OccupancyGrid> loadMapServerImage(const MapServerYaml& yaml) {
  detail::PixelRule rule;
  rule.mode = yaml.mode;
  rule.negate = yaml.negate;
  rule.occupied_thresh = yaml.occupied_thresh;
  rule.free_thresh = yaml.free_thresh;

  // Sniff the format from the first bytes, not the extension.
  char magic[8] = {0};
  std::size_t got = 0;
  {
    std::ifstream in(yaml.image, std::ios::binary);
    if (!in) {
      return Status{StatusCode::InvalidRequest,
                    yaml.image + ": cannot open for reading (the image named by image:)"};
    }
    in.read(magic, sizeof magic);
    got = static_cast<std::size_t>(in.gcount());
  }
  Result<OccupancyGrid> grid = Status{StatusCode::InvalidMap, ""};
  if (got == 8 && static_cast<unsigned char>(magic[0]) == 0x89 && magic[1] == 'P' &&
      magic[2] == 'N' && magic[3] == 'G') {
    grid = detail::decodePng(yaml.image, rule);
  } else if (got >= 2 && magic[0] == 'P' && (magic[1] == '2' || magic[1] == '5')) {
    auto bytes = detail::readWholeFile(yaml.image, kMaxGridFileBytes);
    if (!bytes) return bytes.status();
    grid = detail::decodePgm(bytes.value(), yaml.image, rule);
  } else {
    return bad(yaml.image, "header",
               got == 0 ? std::string("empty file")
                        : std::string("unsupported image format (supported: PGM P2/P5 and PNG; "
                                      "convert other images, e.g. `convert IN -colorspace gray "
                                      "OUT.pgm`)"));
  }
  if (!grid) return grid.status();
  OccupancyGrid g = std::move(grid).value();
  g.resolution = yaml.resolution;
  g.origin = yaml.origin;
  if (Status s = validateGrid(g); !s) return Status{s.code(), yaml.image + ": " + s.message()};
  return g;
}

Result<OccupancyGrid> loadMapServerMap(const std::string& yaml_path) {
  auto text = detail::readWholeFile(yaml_path, kMaxYamlBytes);
  if (!text) return text.status();
  auto yaml = parseMapServerYaml(text.value(), yaml_path);
  if (!yaml) return yaml.status();
  return loadMapServerImage(yaml.value());
}

Result<OccupancyGrid> parseMovingAiMap(std::string_view text, const std::string& file) {
  std::size_t pos = 0;
  std::size_t line_no = 0;
  // Next line without its terminator (LF or CRLF); false at the end of the text.
  auto nextLine = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    return true;
  };
  auto at = [&](const std::string& what) {
    return Status{StatusCode::InvalidMap, file + ": line " + std::to_string(line_no) + ": " + what};
  };
  auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  std::string_view line;
  bool have_type = false;
  long long width = -1, height = -1;
  for (;;) {
    if (!nextLine(line)) {
      return Status{StatusCode::InvalidMap,
                    file +
                        ": header: missing the `map` line (expected type octile, height H, "
                        "width W, map)"};
    }
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    if (t == "map") break;
    const std::size_t sp = t.find_first_of(" \t");
    const std::string_view key = t.substr(0, sp);
    const std::string_view val =
        sp == std::string_view::npos ? std::string_view() : trim(t.substr(sp));
    if (key == "type") {
      if (val != "octile") return at("type: expected octile (got '" + std::string(val) + "')");
      have_type = true;
    } else if (key == "height" || key == "width") {
      long long v = -1;
      const auto res = std::from_chars(val.data(), val.data() + val.size(), v);
      if (val.empty() || res.ec != std::errc() || res.ptr != val.data() + val.size() || v < 1 ||
          v > static_cast<long long>(kMaxGridSide)) {
        return at(std::string(key) + ": expected an integer in 1.." + std::to_string(kMaxGridSide) +
                  " (got '" + std::string(val) + "')");
      }
      (key == "height" ? height : width) = v;
    } else {
      return at("header: unknown line '" + std::string(t.substr(0, 40)) +
                "' (expected type, height, width or map)");
    }
  }
  if (!have_type) return at("header: missing `type octile`");
  if (height < 0) return at("header: missing `height`");
  if (width < 0) return at("header: missing `width`");
  const auto w = static_cast<std::uint32_t>(width);
  const auto h = static_cast<std::uint32_t>(height);
  if (static_cast<std::size_t>(w) * h > kMaxGridCells) {
    return at("header: " + std::to_string(w) + " x " + std::to_string(h) + ": at most " +
              std::to_string(kMaxGridCells) + " cells allowed");
  }
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = 1.0;
  g.origin = {0.0, 0.0};
  g.cells.resize(static_cast<std::size_t>(w) * h);
  for (std::uint32_t r = 0; r < h; ++r) {
    if (!nextLine(line)) {
      return Status{StatusCode::InvalidMap, file + ": map: expected " + std::to_string(h) +
                                                " rows (got " + std::to_string(r) + ")"};
    }
    if (line.size() != w) {
      return at("map row " + std::to_string(r) + ": expected " + std::to_string(w) +
                " characters (got " + std::to_string(line.size()) + ")");
    }
    const std::uint32_t grid_row = h - 1 - r;
    for (std::uint32_t c = 0; c < w; ++c) {
      CellState s;
      switch (line[c]) {
        case '.':
        case 'G':
        case 'S':
          s = CellState::Free;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          s = CellState::Occupied;
          break;
        default: {
          const unsigned char ch = static_cast<unsigned char>(line[c]);
          const std::string shown = ch >= 32 && ch < 127 ? std::string("'") + line[c] + "'"
                                                         : "byte " + std::to_string(ch);
          return Status{StatusCode::InvalidMap, file + ": line " + std::to_string(line_no) +
                                                    ", column " + std::to_string(c + 1) +
                                                    ": unknown terrain " + shown +
                                                    " (passable . G S, blocked @ O T W)"};
        }
      }
      g.cells[g.index(c, grid_row)] = s;
    }
  }
  while (nextLine(line)) {
    if (!trim(line).empty()) {
      return at("map: more than the " + std::to_string(h) + " rows the header announces");
    }
  }
  return g;
}

Result<OccupancyGrid> loadMovingAiMap(const std::string& path) {
  auto text = detail::readWholeFile(path, kMaxGridFileBytes);
  if (!text) return text.status();
  return parseMovingAiMap(text.value(), path);
}

std::optional<GridFileKind> gridFileKind(std::string_view path) noexcept {
  auto ends = [&](std::string_view suffix) {
    if (path.size() < suffix.size()) return false;
    for (std::size_t i = 0; i < suffix.size(); ++i) {
      char c = path[path.size() - suffix.size() + i];
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
      if (c != suffix[i]) return false;
    }
    return true;
  };
  if (ends(".yaml") || ends(".yml")) return GridFileKind::MapServer;
  if (ends(".map")) return GridFileKind::MovingAi;
  return std::nullopt;
}

Result<OccupancyGrid> loadGridFile(const std::string& path) {
  const auto kind = gridFileKind(path);
  if (!kind) {
    return Status{StatusCode::InvalidRequest,
                  path +
                      ": not a grid map (expected .yaml/.yml for a map_server map or .map for "
                      "a MovingAI map)"};
  }
  return *kind == GridFileKind::MapServer ? loadMapServerMap(path) : loadMovingAiMap(path);
}

}  // namespace hppm::common
