// The map-v1 file formats (../shared/formats/map-v1.md) on top of nlohmann::json.
//
// Parsing walks the document with a field path ("circles[3].r") so that every error names
// exactly what is wrong. Internally a ParseError exception unwinds the walk; it never leaves
// this file: the public functions return Status/Result values.
#include "hppm/common/map_io.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/number_text.hpp"

namespace hppm::common {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;
using detail::numberText;

struct ParseError {
  std::string message;  // "field: what is wrong"
};

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw ParseError{field + ": " + what};
}

std::string typeText(const Json& j) {
  return j.type_name();
}

/// Builds the DOM through nlohmann's SAX interface while tracking the field path of the
/// value being read. nlohmann rejects a number literal that overflows a double (1e400) during
/// parsing, before any DOM exists; only here do we still know which field it was, so the
/// error can name it like every other non-finite number.
class DocumentBuilder {
 public:
  Json root;

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(Json::number_integer_t v) { return put(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return put(v); }
  bool number_float(Json::number_float_t v, const std::string&) { return put(v); }
  bool string(Json::string_t& v) { return put(std::move(v)); }
  bool binary(Json::binary_t& v) { return put(Json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(Json::string_t& k) {
    keys_.back() = k;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const Json::exception& ex) {
    if (ex.id == 406) {  // out_of_range.406: number overflow
      const bool negative = !last_token.empty() && last_token.front() == '-';
      fail(pendingPath(), std::string("must be finite (got ") + (negative ? "-inf" : "inf") + ")");
    }
    throw ParseError{"JSON syntax error at byte " + std::to_string(position) + ": " + ex.what()};
  }

 private:
  std::vector<Json*> stack_;        // open containers, outermost first
  std::vector<std::string> keys_;   // per open container: current key (objects)
  std::vector<std::string> parts_;  // per open container: its own path component

  std::string component() const {
    if (stack_.empty()) return "";
    const Json& top = *stack_.back();
    if (top.is_array()) return "[" + std::to_string(top.size()) + "]";
    return (stack_.size() == 1 ? "" : ".") + keys_.back();
  }
  std::string pendingPath() const {
    std::string path;
    for (const auto& p : parts_) path += p;
    path += component();
    return path.empty() ? "(document)" : path;
  }
  Json* insert(Json value) {
    if (stack_.empty()) {
      root = std::move(value);
      return &root;
    }
    Json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(value));
      return &top.back();
    }
    Json& slot = top[keys_.back()];  // a repeated key keeps the last value, as nlohmann does
    slot = std::move(value);
    return &slot;
  }
  template <typename T>
  bool put(T&& v) {
    insert(Json(std::forward<T>(v)));
    return true;
  }
  bool open(Json container) {
    std::string part = component();
    stack_.push_back(insert(std::move(container)));
    keys_.emplace_back();
    parts_.push_back(std::move(part));
    return true;
  }
  bool close() {
    stack_.pop_back();
    keys_.pop_back();
    parts_.pop_back();
    return true;
  }
};

/// Parses text into a document; syntax errors name the byte offset.
Json parseDocument(std::string_view text) {
  DocumentBuilder builder;
  Json::sax_parse(text.begin(), text.end(), &builder);
  return std::move(builder.root);
}

const Json& member(const Json& obj, const char* key, const std::string& field) {
  const auto it = obj.find(key);
  if (it == obj.end()) fail(field, "missing");
  return *it;
}

const Json& objectAt(const Json& j, const std::string& field) {
  if (!j.is_object()) fail(field, "expected an object (got " + typeText(j) + ")");
  return j;
}

double numberAt(const Json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "expected a number (got " + typeText(j) + ")");
  const double v = j.get<double>();
  // JSON text cannot hold NaN or Inf, but a literal such as 1e400 overflows to inf.
  if (!std::isfinite(v)) fail(field, "must be finite (got " + numberText(v) + ")");
  return v;
}

double numberMember(const Json& obj, const char* key, const std::string& base) {
  const std::string field = base.empty() ? std::string(key) : base + "." + key;
  return numberAt(member(obj, key, field), field);
}

Vec2 pointAt(const Json& j, const std::string& field) {
  if (!j.is_array()) fail(field, "expected [x, y] (got " + typeText(j) + ")");
  if (j.size() != 2) fail(field, "expected [x, y] (got " + std::to_string(j.size()) + " elements)");
  return {numberAt(j[0], field + "[0]"), numberAt(j[1], field + "[1]")};
}

std::string stringAt(const Json& j, const std::string& field) {
  if (!j.is_string()) fail(field, "expected a string (got " + typeText(j) + ")");
  return j.get<std::string>();
}

void checkFormat(const Json& doc, std::string_view expected) {
  const std::string tag = stringAt(member(doc, "format", "format"), "format");
  if (tag != expected) {
    fail("format", "expected \"" + std::string(expected) + "\" (got \"" + tag + "\")");
  }
}

std::string dumpNumber(double v) {
  return Json(v).dump();
}

std::string dumpString(const std::string& s) {
  return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
}

Result<std::string> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{StatusCode::InvalidRequest, path + ": cannot open file"};
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return Status{StatusCode::InvalidRequest, path + ": read error"};
  return buf.str();
}

Map parseMapDocument(const Json& doc) {
  objectAt(doc, "(document)");
  checkFormat(doc, kMapFormat);
  Map map;
  map.name = stringAt(member(doc, "name", "name"), "name");

  const Json& bounds = objectAt(member(doc, "bounds", "bounds"), "bounds");
  map.bounds.min = pointAt(member(bounds, "min", "bounds.min"), "bounds.min");
  map.bounds.max = pointAt(member(bounds, "max", "bounds.max"), "bounds.max");

  // robot_radius is optional (default 0) but must be a finite number when present.
  if (const auto it = doc.find("robot_radius"); it != doc.end()) {
    map.robot_radius = numberAt(*it, "robot_radius");
  }

  const Json& circles = member(doc, "circles", "circles");
  if (!circles.is_array()) fail("circles", "expected an array (got " + typeText(circles) + ")");
  map.circles.reserve(circles.size());
  for (std::size_t i = 0; i < circles.size(); ++i) {
    const std::string base = "circles[" + std::to_string(i) + "]";
    const Json& c = objectAt(circles[i], base);
    map.circles.push_back(
        {numberMember(c, "x", base), numberMember(c, "y", base), numberMember(c, "r", base)});
  }
  return map;
}

QuerySet parseQueriesDocument(const Json& doc) {
  objectAt(doc, "(document)");
  checkFormat(doc, kQueriesFormat);
  QuerySet set;
  // "map" names the map the queries were written for; optional (tools may omit it).
  if (const auto it = doc.find("map"); it != doc.end()) set.map = stringAt(*it, "map");
  const Json& queries = member(doc, "queries", "queries");
  if (!queries.is_array()) fail("queries", "expected an array (got " + typeText(queries) + ")");
  set.queries.reserve(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const std::string base = "queries[" + std::to_string(i) + "]";
    const Json& q = objectAt(queries[i], base);
    Query query;
    query.start = pointAt(member(q, "start", base + ".start"), base + ".start");
    query.goal = pointAt(member(q, "goal", base + ".goal"), base + ".goal");
    set.queries.push_back(query);
  }
  return set;
}

PlanResult parsePathResultDocument(const Json& doc) {
  objectAt(doc, "(document)");
  PlanResult r;
  const std::string status = stringAt(member(doc, "status", "status"), "status");
  if (status == "ok") {
    r.status = StatusCode::Ok;
  } else if (status == "no_path") {
    r.status = StatusCode::NoPath;
  } else if (status == "failed") {
    r.status = StatusCode::Failed;
  } else if (status == "invalid_request") {
    r.status = StatusCode::InvalidRequest;
  } else {
    fail("status", "expected one of ok, no_path, failed, invalid_request (got \"" + status + "\")");
  }
  const Json& path = member(doc, "path", "path");
  if (!path.is_array()) fail("path", "expected an array (got " + typeText(path) + ")");
  r.path.reserve(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    r.path.push_back(pointAt(path[i], "path[" + std::to_string(i) + "]"));
  }
  r.length = numberAt(member(doc, "length", "length"), "length");
  const Json& steps = member(doc, "steps", "steps");
  if (!steps.is_number_integer() ||
      (!steps.is_number_unsigned() && steps.get<std::int64_t>() < 0)) {
    fail("steps", "expected a non-negative integer (got " + steps.dump() + ")");
  }
  r.steps = steps.get<std::uint64_t>();
  r.time_ms = numberAt(member(doc, "time_ms", "time_ms"), "time_ms");
  r.message = stringAt(member(doc, "message", "message"), "message");
  return r;
}

}  // namespace

Result<Map> parseMap(std::string_view json_text) {
  Map map;
  try {
    map = parseMapDocument(parseDocument(json_text));
  } catch (const ParseError& e) {
    return Status{StatusCode::InvalidMap, e.message};
  } catch (const Json::exception& e) {
    return Status{StatusCode::InvalidMap, std::string("malformed map: ") + e.what()};
  }
  if (Status s = validateMap(map); !s) return s;
  return map;
}

Result<Map> loadMapFile(const std::string& path) {
  Result<std::string> text = readFile(path);
  if (!text) return text.status();
  Result<Map> map = parseMap(text.value());
  if (!map) return Status{map.status().code(), path + ": " + map.status().message()};
  return map;
}

std::string serializeMap(const Map& map) {
  // Hand-laid like the shipped maps (one circle per line); numbers and strings through
  // nlohmann, whose number output is the shortest form that reads back bit-identically.
  std::string out;
  out.reserve(128 + map.circles.size() * 72);
  out += "{\n  \"format\": " + dumpString(std::string(kMapFormat)) + ",\n";
  out += "  \"name\": " + dumpString(map.name) + ",\n";
  out += "  \"bounds\": { \"min\": [" + dumpNumber(map.bounds.min.x) + ", " +
         dumpNumber(map.bounds.min.y) + "], \"max\": [" + dumpNumber(map.bounds.max.x) + ", " +
         dumpNumber(map.bounds.max.y) + "] },\n";
  out += "  \"robot_radius\": " + dumpNumber(map.robot_radius) + ",\n";
  out += "  \"circles\": [";
  for (std::size_t i = 0; i < map.circles.size(); ++i) {
    const Circle& c = map.circles[i];
    out += i == 0 ? "\n" : ",\n";
    out += "    { \"x\": " + dumpNumber(c.x) + ", \"y\": " + dumpNumber(c.y) +
           ", \"r\": " + dumpNumber(c.r) + " }";
  }
  out += map.circles.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

Result<QuerySet> parseQueries(std::string_view json_text) {
  try {
    return parseQueriesDocument(parseDocument(json_text));
  } catch (const ParseError& e) {
    return Status{StatusCode::InvalidRequest, e.message};
  } catch (const Json::exception& e) {
    return Status{StatusCode::InvalidRequest, std::string("malformed queries: ") + e.what()};
  }
}

Result<QuerySet> loadQueriesFile(const std::string& path) {
  Result<std::string> text = readFile(path);
  if (!text) return text.status();
  Result<QuerySet> set = parseQueries(text.value());
  if (!set) return Status{set.status().code(), path + ": " + set.status().message()};
  return set;
}

std::string pathResultJson(const PlanResult& result) {
  OrderedJson j;
  j["status"] = std::string(mapV1StatusString(result.status));
  OrderedJson path = OrderedJson::array();
  for (const Vec2& p : result.path) path.push_back(OrderedJson::array({p.x, p.y}));
  j["path"] = std::move(path);
  j["length"] = result.length;
  j["steps"] = result.steps;
  j["time_ms"] = result.time_ms;

  // A code map-v1 cannot spell (timeout, start_not_free, ...) is named at the front of the
  // message, so nothing is lost by the coarse status string.
  std::string message = result.message;
  const std::string_view v1 = mapV1StatusString(result.status);
  const std::string_view name = statusName(result.status);
  if (v1 != name) {
    const std::string prefix = std::string(name) + ":";
    if (message.rfind(prefix, 0) != 0 && message != name) {
      message = message.empty() ? std::string(name) : std::string(name) + ": " + message;
    }
  }
  j["message"] = std::move(message);
  return j.dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
}

Result<PlanResult> parsePathResult(std::string_view json_text) {
  try {
    return parsePathResultDocument(parseDocument(json_text));
  } catch (const ParseError& e) {
    return Status{StatusCode::InvalidRequest, e.message};
  } catch (const Json::exception& e) {
    // Only reachable through a number type nlohmann refuses to convert; still an input error.
    return Status{StatusCode::InvalidRequest, std::string("malformed path result: ") + e.what()};
  }
}

}  // namespace hppm::common
