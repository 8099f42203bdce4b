// The map-v1 file formats (../shared/formats/map-v1.md) on top of nlohmann::json.
//
// Parsing walks the document with a field path ("circles[3].r") so that every error names
// exactly what is wrong, within DocumentLimits checked before anything is stored (a hostile
// file costs about its own size, not a DOM many times larger). Internally a ParseError
// exception unwinds the walk; it never leaves this file: the public functions return
// Status/Result values.
#include "hppm/common/map_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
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
  std::string message;     // "field: what is wrong"
  bool too_large = false;  // a DocumentLimits bound was hit (RequestTooLarge)
};

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw ParseError{field + ": " + what};
}

[[noreturn]] void failTooLarge(const std::string& field, const std::string& what) {
  throw ParseError{field + ": " + what, true};
}

std::string typeText(const Json& j) {
  return j.type_name();
}

/// The shape of one document kind for BoundedReader: the top-level keys it reads (others are
/// skipped unstored, as map-v1 ignores unknown top-level keys) and the one top-level array
/// that may be large, whose elements are handed to a converter one at a time.
struct Schema {
  std::vector<std::string_view> kept;  ///< small top-level values stored in the DOM
  std::string_view streamed;           ///< the large array's key
};

/// Reads a document through nlohmann's SAX interface within DocumentLimits, tracking the
/// field path of the value being read so every error names it.
///  - Depth: an array/object nested deeper than max_depth is refused on its opening bracket.
///  - Held values: at most max_held_values values live in the DOM at once (the streamed
///    array's current element included, skipped top-level keys counted once each), so the
///    memory spent on the document stays proportional to what is used.
///  - The streamed array (circles, queries, path) never exists as a DOM: each element is
///    built, converted by `convert` and dropped. The first element error is kept and raised
///    by the document's check at the streamed key's turn, so errors come in the same order
///    as a walk over the whole DOM would give.
///  - Duplicate keys are errors naming the key (the value of a duplicate unknown key's
///    content is not inspected, but the key itself is).
/// nlohmann rejects a number literal that overflows a double (1e400) during parsing; only
/// here do we still know which field it was, so the error names it like every other
/// non-finite number.
class BoundedReader {
 public:
  using Convert =
      std::function<void(std::size_t index, const std::string& field, const Json& element)>;

  BoundedReader(const DocumentLimits& limits, Schema schema, Convert convert)
      : limits_(limits), schema_(std::move(schema)), convert_(std::move(convert)) {}

  Json root;
  /// The first error of a streamed element (converted elements after it are not converted).
  std::optional<ParseError> element_error;

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(Json::number_integer_t v) { return put(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return put(v); }
  bool number_float(Json::number_float_t v, const std::string&) { return put(v); }
  bool string(Json::string_t& v) { return put(std::move(v)); }
  bool binary(Json::binary_t& v) { return put(Json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(Json::string_t& k) {
    Frame& top = frames_.back();
    if (top.kind == Kind::Skipped) return true;
    const std::string field = (frames_.size() == 1 ? "" : top.part + ".") + k;
    if (frames_.size() == 1) {
      // The root object: kept, streamed and skipped keys all go through the seen-set, so a
      // duplicate is found whatever the key; each skipped key costs one held value.
      if (!root_keys_.insert(k).second) fail(field, "duplicate key");
      if (!isKept(k) && k != schema_.streamed) hold(field);
    } else if (top.container->contains(k)) {
      fail(field, "duplicate key");
    }
    top.key = std::move(k);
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
  /// Stored: a container in the DOM. Streamed: the large array (holds no elements).
  /// Skipped: content that is syntax-checked and depth-limited only.
  enum class Kind { Stored, Streamed, Skipped };
  struct Frame {
    Kind kind = Kind::Stored;
    bool is_array = false;
    Json* container = nullptr;  // null when skipped
    std::string part;           // this container's own path, e.g. "circles[3]"
    std::string key;            // objects: the current key
    std::size_t count = 0;      // arrays: elements so far
    std::size_t held_at_open = 0;
  };

  const DocumentLimits& limits_;
  Schema schema_;
  Convert convert_;
  std::vector<Frame> frames_;  // open containers, outermost first
  std::set<std::string> root_keys_;
  std::size_t held_ = 0;  // values stored in the DOM right now
  Json element_;          // the streamed array's current element

  bool isKept(const std::string& k) const {
    return std::find(schema_.kept.begin(), schema_.kept.end(), k) != schema_.kept.end();
  }

  /// Path of the value about to be read.
  std::string pendingPath() const {
    if (frames_.empty()) return "(document)";
    const Frame& top = frames_.back();
    if (top.is_array) return top.part + "[" + std::to_string(top.count) + "]";
    return frames_.size() == 1 ? top.key : top.part + "." + top.key;
  }

  void hold(const std::string& field) {
    if (++held_ > limits_.max_held_values) {
      failTooLarge(field, "more than " + std::to_string(limits_.max_held_values) +
                              " JSON values outside the " + std::string(schema_.streamed) +
                              " array");
    }
  }

  /// Where a value about to be read goes: its kind, and its slot when it is stored.
  Kind placeNext(Json*& slot) {
    slot = nullptr;
    if (frames_.empty()) {
      slot = &root;
      return Kind::Stored;
    }
    Frame& top = frames_.back();
    switch (top.kind) {
      case Kind::Skipped:
        return Kind::Skipped;
      case Kind::Streamed:
        element_ = Json();
        slot = &element_;
        top.held_at_open = held_;
        return Kind::Stored;
      case Kind::Stored:
        break;
    }
    if (top.is_array) {
      top.container->push_back(Json());
      slot = &top.container->back();
      return Kind::Stored;
    }
    if (frames_.size() == 1 && !isKept(top.key)) {
      if (top.key != schema_.streamed) return Kind::Skipped;
    }
    slot = &(*top.container)[top.key];
    return Kind::Stored;
  }

  void advance() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().count;
  }

  /// The streamed array's element just completed: convert it and drop it.
  void convertElement() {
    Frame& array = frames_.back();
    if (!element_error) {
      try {
        convert_(array.count, array.part + "[" + std::to_string(array.count) + "]", element_);
      } catch (ParseError& e) {
        element_error = std::move(e);
      }
    }
    element_ = Json();
    held_ = array.held_at_open;
  }

  template <typename T>
  bool put(T&& v) {
    const std::string field = pendingPath();
    Json* slot = nullptr;
    const Kind kind = placeNext(slot);
    if (kind == Kind::Stored) {
      hold(field);
      *slot = Json(std::forward<T>(v));
      if (!frames_.empty() && frames_.back().kind == Kind::Streamed) convertElement();
    }
    advance();
    return true;
  }

  bool open(bool is_array) {
    std::string field = pendingPath();
    if (frames_.size() >= limits_.max_depth) {
      failTooLarge(field, "nested deeper than " + std::to_string(limits_.max_depth) + " levels");
    }
    Json* slot = nullptr;
    Frame frame;
    frame.is_array = is_array;
    frame.kind = placeNext(slot);
    if (frame.kind == Kind::Stored) {
      hold(field);
      *slot = is_array ? Json::array() : Json::object();
      frame.container = slot;
      if (frames_.empty() && is_array) {
        frame.kind = Kind::Skipped;  // the root must be an object: keep the type, not the content
      } else if (frames_.size() == 1 && is_array && frames_.back().key == schema_.streamed) {
        frame.kind = Kind::Streamed;
      }
    }
    // The root object's members are named by their key alone; a root array's by index.
    frame.part = frames_.empty() && !is_array ? std::string() : std::move(field);
    frames_.push_back(std::move(frame));
    return true;
  }

  bool close() {
    frames_.pop_back();
    if (!frames_.empty() && frames_.back().kind == Kind::Streamed) convertElement();
    advance();
    return true;
  }
};

/// Reads `text` within `limits` (see BoundedReader). Syntax errors name the byte offset.
Json readDocument(std::string_view text, const DocumentLimits& limits, BoundedReader& reader) {
  if (text.size() > limits.max_bytes) {
    failTooLarge("(document)", std::to_string(text.size()) + " bytes exceed the limit of " +
                                   std::to_string(limits.max_bytes) + " bytes");
  }
  Json::sax_parse(text.begin(), text.end(), &reader);
  return std::move(reader.root);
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

/// Reads a whole file, refusing one larger than `max_bytes` before reading it (regular
/// files) or as soon as more was read (pipes and other streams).
Result<std::string> readFile(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{StatusCode::InvalidRequest, path + ": cannot open file"};
  const auto tooLarge = [&](const std::string& size) {
    return Status{StatusCode::RequestTooLarge, path + ": " + size + " bytes exceed the limit of " +
                                                   std::to_string(max_bytes) + " bytes"};
  };
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes) return tooLarge(std::to_string(size));
  }
  std::string text;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes) return tooLarge("more than " + std::to_string(max_bytes));
    text.append(chunk, got);
  }
  if (in.bad()) return Status{StatusCode::InvalidRequest, path + ": read error"};
  return text;
}

/// The error's status: RequestTooLarge for a DocumentLimits bound, else `code`.
Status parseStatus(const ParseError& e, StatusCode code) {
  return {e.too_large ? StatusCode::RequestTooLarge : code, e.message};
}

/// The streamed array of `doc` at `key`: missing or not an array is an error; an element
/// error kept by the reader is raised here, at the array's turn.
void streamedArray(const Json& doc, const char* key, const BoundedReader& reader) {
  const Json& array = member(doc, key, key);
  if (!array.is_array()) fail(key, "expected an array (got " + typeText(array) + ")");
  if (reader.element_error) throw *reader.element_error;
}

Map parseMapText(std::string_view text, const DocumentLimits& limits) {
  std::vector<Circle> circles;
  BoundedReader reader(limits, {{"format", "name", "bounds", "robot_radius"}, "circles"},
                       [&](std::size_t, const std::string& base, const Json& element) {
                         const Json& c = objectAt(element, base);
                         circles.push_back({numberMember(c, "x", base), numberMember(c, "y", base),
                                            numberMember(c, "r", base)});
                       });
  const Json doc = readDocument(text, limits, reader);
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
  streamedArray(doc, "circles", reader);
  map.circles = std::move(circles);
  return map;
}

QuerySet parseQueriesText(std::string_view text, const DocumentLimits& limits) {
  std::vector<Query> queries;
  BoundedReader reader(limits, {{"format", "map"}, "queries"},
                       [&](std::size_t, const std::string& base, const Json& element) {
                         const Json& q = objectAt(element, base);
                         Query query;
                         query.start =
                             pointAt(member(q, "start", base + ".start"), base + ".start");
                         query.goal = pointAt(member(q, "goal", base + ".goal"), base + ".goal");
                         queries.push_back(query);
                       });
  const Json doc = readDocument(text, limits, reader);
  objectAt(doc, "(document)");
  checkFormat(doc, kQueriesFormat);
  QuerySet set;
  // "map" names the map the queries were written for; optional (tools may omit it).
  if (const auto it = doc.find("map"); it != doc.end()) set.map = stringAt(*it, "map");
  streamedArray(doc, "queries", reader);
  set.queries = std::move(queries);
  return set;
}

PlanResult parsePathResultText(std::string_view text, const DocumentLimits& limits) {
  std::vector<Vec2> path;
  BoundedReader reader(limits, {{"status", "length", "steps", "time_ms", "message"}, "path"},
                       [&](std::size_t, const std::string& field, const Json& element) {
                         path.push_back(pointAt(element, field));
                       });
  const Json doc = readDocument(text, limits, reader);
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
  streamedArray(doc, "path", reader);
  r.path = std::move(path);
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

Result<Map> parseMap(std::string_view json_text, const DocumentLimits& limits) {
  Map map;
  try {
    map = parseMapText(json_text, limits);
  } catch (const ParseError& e) {
    return parseStatus(e, StatusCode::InvalidMap);
  } catch (const Json::exception& e) {
    return Status{StatusCode::InvalidMap, std::string("malformed map: ") + e.what()};
  }
  if (Status s = validateMap(map); !s) return s;
  return map;
}

Result<Map> loadMapFile(const std::string& path, const DocumentLimits& limits) {
  Result<std::string> text = readFile(path, limits.max_bytes);
  if (!text) return text.status();
  Result<Map> map = parseMap(text.value(), limits);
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

Result<QuerySet> parseQueries(std::string_view json_text, const DocumentLimits& limits) {
  try {
    return parseQueriesText(json_text, limits);
  } catch (const ParseError& e) {
    return parseStatus(e, StatusCode::InvalidRequest);
  } catch (const Json::exception& e) {
    return Status{StatusCode::InvalidRequest, std::string("malformed queries: ") + e.what()};
  }
}

Result<QuerySet> loadQueriesFile(const std::string& path, const DocumentLimits& limits) {
  Result<std::string> text = readFile(path, limits.max_bytes);
  if (!text) return text.status();
  Result<QuerySet> set = parseQueries(text.value(), limits);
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

Result<PlanResult> parsePathResult(std::string_view json_text, const DocumentLimits& limits) {
  try {
    return parsePathResultText(json_text, limits);
  } catch (const ParseError& e) {
    return parseStatus(e, StatusCode::InvalidRequest);
  } catch (const Json::exception& e) {
    // Only reachable through a number type nlohmann refuses to convert; still an input error.
    return Status{StatusCode::InvalidRequest, std::string("malformed path result: ") + e.what()};
  }
}

}  // namespace hppm::common
