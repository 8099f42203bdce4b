#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "hppm/common/map_io.hpp"

namespace hppm::common {
namespace {

using Json = nlohmann::json;

Json baseMap() {
  return Json::parse(R"({
    "format": "hppm-map/1", "name": "t",
    "bounds": {"min": [0.0, 0.0], "max": [1.0, 1.0]},
    "robot_radius": 0.0,
    "circles": [{"x": 0.1, "y": 0.2, "r": 0.05}, {"x": 0.5, "y": 0.5, "r": 0.1},
                {"x": 0.9, "y": 0.1, "r": 0.02}, {"x": 0.3, "y": 0.7, "r": 0.04}]
  })");
}

Json baseQueries() {
  return Json::parse(R"({"format": "hppm-queries/1", "map": "t",
    "queries": [{"start": [0, 0], "goal": [1, 1]}, {"start": [0.2, 0.3], "goal": [0.8, 0.4]},
                {"start": [0.1, 0.9], "goal": [0.9, 0.1]}]})");
}

struct ErrorCase {
  const char* name;
  std::function<void(Json&)> mutate;
  const char* message;
};

// Every map-file error case of map-v1.md, with the exact message (field + index first).
const ErrorCase kMapErrors[] = {
    {"missing_format", [](Json& j) { j.erase("format"); }, "format: missing"},
    {"format_not_string", [](Json& j) { j["format"] = 1; },
     "format: expected a string (got number)"},
    {"wrong_format_tag", [](Json& j) { j["format"] = "hppm-map/2"; },
     "format: expected \"hppm-map/1\" (got \"hppm-map/2\")"},
    {"queries_tag_on_map", [](Json& j) { j["format"] = "hppm-queries/1"; },
     "format: expected \"hppm-map/1\" (got \"hppm-queries/1\")"},
    {"missing_name", [](Json& j) { j.erase("name"); }, "name: missing"},
    {"name_null", [](Json& j) { j["name"] = nullptr; }, "name: expected a string (got null)"},
    {"missing_bounds", [](Json& j) { j.erase("bounds"); }, "bounds: missing"},
    {"bounds_not_object",
     [](Json& j) {
       j["bounds"] = Json::array({0, 1});
     },
     "bounds: expected an object (got array)"},
    {"missing_bounds_min", [](Json& j) { j["bounds"].erase("min"); }, "bounds.min: missing"},
    {"missing_bounds_max", [](Json& j) { j["bounds"].erase("max"); }, "bounds.max: missing"},
    {"bounds_min_short", [](Json& j) { j["bounds"]["min"] = Json::array({0.0}); },
     "bounds.min: expected [x, y] (got 1 elements)"},
    {"bounds_max_object",
     [](Json& j) {
       j["bounds"]["max"] = Json::object({{"x", 1}});
     },
     "bounds.max: expected [x, y] (got object)"},
    {"bounds_max_string", [](Json& j) { j["bounds"]["max"][1] = "1"; },
     "bounds.max[1]: expected a number (got string)"},
    {"bounds_min_null", [](Json& j) { j["bounds"]["min"][0] = nullptr; },
     "bounds.min[0]: expected a number (got null)"},
    {"bounds_min_eq_max", [](Json& j) { j["bounds"]["min"][0] = 1.0; },
     "bounds.min[0]: must be < bounds.max[0] (got 1 >= 1)"},
    {"bounds_min_gt_max", [](Json& j) { j["bounds"]["min"][1] = 3.5; },
     "bounds.min[1]: must be < bounds.max[1] (got 3.5 >= 1)"},
    {"robot_radius_negative", [](Json& j) { j["robot_radius"] = -0.5; },
     "robot_radius: must be >= 0 (got -0.5)"},
    {"robot_radius_string", [](Json& j) { j["robot_radius"] = "0"; },
     "robot_radius: expected a number (got string)"},
    {"robot_radius_bool", [](Json& j) { j["robot_radius"] = false; },
     "robot_radius: expected a number (got boolean)"},
    {"missing_circles", [](Json& j) { j.erase("circles"); }, "circles: missing"},
    {"circles_not_array", [](Json& j) { j["circles"] = Json::object(); },
     "circles: expected an array (got object)"},
    {"circle_not_object",
     [](Json& j) {
       j["circles"][2] = Json::array({1, 2, 3});
     },
     "circles[2]: expected an object (got array)"},
    {"circle_missing_x", [](Json& j) { j["circles"][1].erase("x"); }, "circles[1].x: missing"},
    {"circle_missing_y", [](Json& j) { j["circles"][0].erase("y"); }, "circles[0].y: missing"},
    {"circle_missing_r", [](Json& j) { j["circles"][3].erase("r"); }, "circles[3].r: missing"},
    {"circle_r_zero", [](Json& j) { j["circles"][3]["r"] = 0; },
     "circles[3].r: must be > 0 (got 0)"},
    {"circle_r_negative", [](Json& j) { j["circles"][2]["r"] = -0.25; },
     "circles[2].r: must be > 0 (got -0.25)"},
    {"circle_x_string", [](Json& j) { j["circles"][1]["x"] = "0.5"; },
     "circles[1].x: expected a number (got string)"},
    {"circle_y_null", [](Json& j) { j["circles"][3]["y"] = nullptr; },
     "circles[3].y: expected a number (got null)"},
};

class MapFileError : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(MapFileError, NamesFieldAndIndex) {
  Json doc = baseMap();
  GetParam().mutate(doc);
  const Result<Map> r = parseMap(doc.dump());
  ASSERT_FALSE(r) << GetParam().name;
  EXPECT_EQ(r.status().code(), StatusCode::InvalidMap);
  EXPECT_EQ(r.status().message(), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(AllCases, MapFileError, ::testing::ValuesIn(kMapErrors),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// Replaces the first occurrence of `from` in the dumped base map (numbers JSON cannot express
// as values: overflowing literals).
std::string baseMapTextWith(const std::string& from, const std::string& to) {
  std::string text = baseMap().dump();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(MapFile, OverflowingNumbersAreNonFinite) {
  Result<Map> r = parseMap(baseMapTextWith("\"r\":0.02", "\"r\":1e400"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "circles[2].r: must be finite (got inf)");
  r = parseMap(baseMapTextWith("\"x\":0.5", "\"x\":-1.5e999"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "circles[1].x: must be finite (got -inf)");
  r = parseMap(
      baseMapTextWith("\"max\":[1.0,1.0]", "\"max\":[1.0,1" + std::string(400, '0') + "]"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "bounds.max[1]: must be finite (got inf)");
  r = parseMap(baseMapTextWith("\"robot_radius\":0.0", "\"robot_radius\":2e308"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "robot_radius: must be finite (got inf)");
}

TEST(MapFile, NanAndInfLiteralsAreSyntaxErrors) {
  for (const char* lit : {"NaN", "Infinity", "-Infinity", "nan", "inf"}) {
    const Result<Map> r = parseMap(baseMapTextWith("0.05", lit));
    ASSERT_FALSE(r) << lit;
    EXPECT_EQ(r.status().code(), StatusCode::InvalidMap);
    EXPECT_EQ(r.status().message().rfind("JSON syntax error at byte ", 0), 0u)
        << r.status().message();
  }
}

TEST(MapFile, SyntaxErrorsAndNonObjects) {
  // nlohmann counts the bytes read, end of input included.
  Result<Map> r = parseMap("{\"format\": ");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message().rfind("JSON syntax error at byte 12", 0), 0u)
      << r.status().message();
  r = parseMap("");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::InvalidMap);
  r = parseMap("[1, 2]");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "(document): expected an object (got array)");
}

TEST(MapFile, OptionalAndUnknownKeys) {
  Json doc = baseMap();
  doc.erase("robot_radius");
  doc["comment"] = "ignored";
  doc["generator"] = {{"seed", 1}};
  doc["circles"][0]["label"] = "ignored too";
  const Result<Map> r = parseMap(doc.dump());
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_EQ(r.value().robot_radius, 0.0);
  EXPECT_EQ(r.value().circles.size(), 4u);
  EXPECT_EQ(r.value().name, "t");
  EXPECT_EQ(r.value().circles[3].r, 0.04);
}

TEST(MapFile, IntegersAreNumbers) {
  Json doc = baseMap();
  doc["bounds"]["min"] = Json::array({-2, -3});
  doc["bounds"]["max"] = Json::array({4u, 5u});
  const Result<Map> r = parseMap(doc.dump());
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_EQ(r.value().bounds.min.y, -3.0);
  EXPECT_EQ(r.value().bounds.max.x, 4.0);
}

TEST(MapFile, RoundTripIsExact) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  Map m;
  m.name = "round \"trip\" \\ ünïcode";
  m.bounds = {{-1000.0, -1e-300}, {1000.0 + 1e-9, 1000.0}};
  m.robot_radius = 0.1 + 0.2;  // 0.30000000000000004
  for (int i = 0; i < 500; ++i) m.circles.push_back({u(rng), u(rng), std::abs(u(rng)) + 1e-12});
  m.circles.push_back({5e-324, 1.7976931348623157e308 / 2, 2.2250738585072014e-308});
  m.circles.push_back({std::nextafter(1.0, 2.0), -0.0, 1.0 / 3.0});
  const std::string text = serializeMap(m);
  const Result<Map> back = parseMap(text);
  ASSERT_TRUE(back) << back.status().toString();
  const Map& b = back.value();
  EXPECT_EQ(b.name, m.name);
  EXPECT_EQ(std::memcmp(&b.bounds, &m.bounds, sizeof(Bounds)), 0);
  EXPECT_EQ(b.robot_radius, m.robot_radius);
  ASSERT_EQ(b.circles.size(), m.circles.size());
  for (std::size_t i = 0; i < m.circles.size(); ++i) {
    EXPECT_EQ(b.circles[i].x, m.circles[i].x) << i;
    EXPECT_EQ(b.circles[i].y, m.circles[i].y) << i;
    EXPECT_EQ(b.circles[i].r, m.circles[i].r) << i;
  }
  EXPECT_EQ(serializeMap(b), text);  // and the text is stable
}

TEST(MapFile, ShippedMapsLoadAndRoundTrip) {
  for (const char* name : {"paper-200-s1", "paper-2000-s1", "narrow-s1", "enclosed-s1"}) {
    const std::string path = std::string(HPPM_TEST_DATA_DIR) + "/maps/" + name + ".map.json";
    const Result<Map> m = loadMapFile(path);
    ASSERT_TRUE(m) << m.status().toString();
    EXPECT_EQ(m.value().name, name);
    EXPECT_FALSE(m.value().circles.empty());
    const Result<Map> back = parseMap(serializeMap(m.value()));
    ASSERT_TRUE(back);
    ASSERT_EQ(back.value().circles.size(), m.value().circles.size());
    for (std::size_t i = 0; i < m.value().circles.size(); ++i) {
      ASSERT_EQ(back.value().circles[i].r, m.value().circles[i].r);
      ASSERT_EQ(back.value().circles[i].x, m.value().circles[i].x);
    }
  }
}

TEST(MapFile, LoadErrorsNameThePath) {
  const Result<Map> r = loadMapFile("/nonexistent/dir/x.map.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::InvalidRequest);
  EXPECT_EQ(r.status().message(), "/nonexistent/dir/x.map.json: cannot open file");

  const std::string path = ::testing::TempDir() + "bad.map.json";
  {
    Json doc = baseMap();
    doc["circles"][1]["r"] = 0;
    std::ofstream(path) << doc.dump();
  }
  const Result<Map> bad = loadMapFile(path);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), StatusCode::InvalidMap);
  EXPECT_EQ(bad.status().message(), path + ": circles[1].r: must be > 0 (got 0)");
}

// ---- DocumentLimits: bounded before anything is stored --------------------------------

TEST(DocumentLimits, DeepNestingIsRefusedAtTheLimit) {
  // 5 MB of '[' took 708 MB and 5.7 s when the whole DOM was built first.
  const std::string deep(5u << 20, '[');
  const Result<Map> r = parseMap(deep);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::RequestTooLarge);
  EXPECT_EQ(r.status().message(),
            "(document)[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]: nested deeper than "
            "16 levels");
  // Under a known key the message names the field path.
  std::string text = baseMap().dump();
  text.replace(text.find("\"robot_radius\":0.0"), 18,
               "\"robot_radius\":" + std::string(20, '[') + std::string(20, ']'));
  const Result<Map> under = parseMap(text);
  ASSERT_FALSE(under);
  EXPECT_EQ(under.status().code(), StatusCode::RequestTooLarge);
  EXPECT_EQ(under.status().message().rfind("robot_radius[0][0]", 0), 0u)
      << under.status().message();
  // Exactly the limit is fine (an ignored key may hold nested extension data).
  DocumentLimits limits;
  limits.max_depth = 3;
  EXPECT_TRUE(parseMap(baseMap().dump(), limits));
  limits.max_depth = 2;
  const Result<Map> shallow = parseMap(baseMap().dump(), limits);
  ASSERT_FALSE(shallow);
  // (nlohmann::json dumps keys sorted: max before min)
  EXPECT_EQ(shallow.status().message(), "bounds.max: nested deeper than 2 levels");
}

TEST(DocumentLimits, SizeIsCheckedFirst) {
  DocumentLimits limits;
  const std::string text = baseMap().dump();
  limits.max_bytes = text.size();
  EXPECT_TRUE(parseMap(text, limits));
  limits.max_bytes = text.size() - 1;
  const Result<Map> r = parseMap(text, limits);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::RequestTooLarge);
  EXPECT_EQ(r.status().message(), "(document): " + std::to_string(text.size()) +
                                      " bytes exceed the limit of " +
                                      std::to_string(text.size() - 1) + " bytes");
}

TEST(DocumentLimits, FilesOverTheLimitAreNotRead) {
  const std::string path = ::testing::TempDir() + "big-" + std::to_string(::getpid()) + ".map.json";
  const std::string text = baseMap().dump();
  std::ofstream(path) << text;
  DocumentLimits limits;
  limits.max_bytes = 100;
  const Result<Map> r = loadMapFile(path, limits);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::RequestTooLarge);
  EXPECT_EQ(r.status().message(),
            path + ": " + std::to_string(text.size()) + " bytes exceed the limit of 100 bytes");
  const Result<QuerySet> q = loadQueriesFile(path, limits);
  ASSERT_FALSE(q);
  EXPECT_EQ(q.status().code(), StatusCode::RequestTooLarge);
  limits.max_bytes = text.size();
  EXPECT_TRUE(loadMapFile(path, limits));
  std::remove(path.c_str());
}

TEST(DocumentLimits, LargeArraysAreStreamedNotHeld) {
  // 10,000 circles with 16 held values at most: the circles never exist as a DOM.
  Json doc = baseMap();
  doc["circles"] = Json::array();
  for (int i = 0; i < 10000; ++i) {
    doc["circles"].push_back({{"x", 0.5}, {"y", 0.5}, {"r", 1e-4 * (i + 1)}, {"tag", i}});
  }
  DocumentLimits limits;
  limits.max_held_values = 16;
  const Result<Map> r = parseMap(doc.dump(), limits);
  ASSERT_TRUE(r) << r.status().toString();
  ASSERT_EQ(r.value().circles.size(), 10000u);
  EXPECT_EQ(r.value().circles[9999].r, 1e-4 * 10000);

  // Unknown top-level keys are skipped unstored, whatever their size.
  doc["extension"] = Json::array();
  for (int i = 0; i < 20000; ++i) doc["extension"].push_back({{"k", i}});
  EXPECT_TRUE(parseMap(doc.dump(), limits));

  // A known key holding far more than it should is refused, naming where.
  Json fat = baseMap();
  fat["bounds"]["min"] = Json::array();
  for (int i = 0; i < 100; ++i) fat["bounds"]["min"].push_back(i);
  const Result<Map> refused = parseMap(fat.dump(), limits);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.status().code(), StatusCode::RequestTooLarge);
  EXPECT_EQ(refused.status().message().rfind("bounds.min[", 0), 0u) << refused.status().message();
  EXPECT_NE(refused.status().message().find("more than 16 JSON values outside the circles array"),
            std::string::npos);

  // A document whose root is a huge array still reports its type, not its size.
  const Result<Map> root = parseMap(Json(std::vector<int>(100000, 1)).dump(), limits);
  ASSERT_FALSE(root);
  EXPECT_EQ(root.status().message(), "(document): expected an object (got array)");
}

TEST(DocumentLimits, QueriesAndPathsAreStreamedToo) {
  Json doc = baseQueries();
  doc["queries"] = Json::array();
  for (int i = 0; i < 5000; ++i) doc["queries"].push_back({{"start", {0, i}}, {"goal", {1, 1}}});
  DocumentLimits limits;
  limits.max_held_values = 12;
  const Result<QuerySet> q = parseQueries(doc.dump(), limits);
  ASSERT_TRUE(q) << q.status().toString();
  ASSERT_EQ(q.value().queries.size(), 5000u);
  EXPECT_EQ(q.value().queries[4999].start, (Vec2{0.0, 4999.0}));

  PlanResult pr;
  pr.status = StatusCode::Ok;
  for (int i = 0; i < 5000; ++i) pr.path.push_back({0.5 * i, 1.0});
  const Result<PlanResult> back = parsePathResult(pathResultJson(pr), limits);
  ASSERT_TRUE(back) << back.status().toString();
  EXPECT_EQ(back.value().path, pr.path);
}

TEST(DocumentLimits, ElementErrorsKeepTheWalkOrder) {
  // A bad circle and a bad format: the format (checked first) is reported, as before the
  // circles were streamed; among circles the first bad one.
  Json doc = baseMap();
  doc["circles"][1]["r"] = "x";
  doc["circles"][3]["r"] = "y";
  Result<Map> r = parseMap(doc.dump());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "circles[1].r: expected a number (got string)");
  doc["format"] = "other";
  r = parseMap(doc.dump());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "format: expected \"hppm-map/1\" (got \"other\")");
}

TEST(DuplicateKeys, AreErrorsNamingTheKey) {
  const std::string base = baseMap().dump();
  const auto withText = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return t.replace(pos, from.size(), to);
  };
  const struct {
    std::string text;
    const char* message;
  } cases[] = {
      {withText("\"name\":\"t\"", "\"name\":\"t\",\"name\":\"u\""), "name: duplicate key"},
      {withText("\"min\":[0.0,0.0]", "\"min\":[0.0,0.0],\"min\":[0.5,0.5]"),
       "bounds.min: duplicate key"},
      {withText("\"r\":0.1", "\"r\":0.1,\"r\":0.2"), "circles[1].r: duplicate key"},
      {withText("\"circles\":[", "\"circles\":[],\"circles\":["), "circles: duplicate key"},
      {withText("\"format\"", "\"zz\":1,\"zz\":2,\"format\""), "zz: duplicate key"},
  };
  for (const auto& c : cases) {
    const Result<Map> r = parseMap(c.text);
    ASSERT_FALSE(r) << c.text;
    EXPECT_EQ(r.status().code(), StatusCode::InvalidMap);
    EXPECT_EQ(r.status().message(), c.message);
  }
  std::string q = baseQueries().dump();
  q.replace(q.find("\"goal\":[1,1]"), 12, "\"goal\":[1,1],\"goal\":[0,0]");
  const Result<QuerySet> qr = parseQueries(q);
  ASSERT_FALSE(qr);
  EXPECT_EQ(qr.status().message(), "queries[0].goal: duplicate key");
}

const ErrorCase kQueryErrors[] = {
    {"missing_format", [](Json& j) { j.erase("format"); }, "format: missing"},
    {"map_tag_on_queries", [](Json& j) { j["format"] = "hppm-map/1"; },
     "format: expected \"hppm-queries/1\" (got \"hppm-map/1\")"},
    {"map_not_string", [](Json& j) { j["map"] = 3; }, "map: expected a string (got number)"},
    {"missing_queries", [](Json& j) { j.erase("queries"); }, "queries: missing"},
    {"queries_not_array", [](Json& j) { j["queries"] = "x"; },
     "queries: expected an array (got string)"},
    {"query_not_object", [](Json& j) { j["queries"][1] = 5; },
     "queries[1]: expected an object (got number)"},
    {"missing_start", [](Json& j) { j["queries"][2].erase("start"); }, "queries[2].start: missing"},
    {"missing_goal", [](Json& j) { j["queries"][0].erase("goal"); }, "queries[0].goal: missing"},
    {"start_three_values",
     [](Json& j) {
       j["queries"][2]["start"] = Json::array({1, 2, 3});
     },
     "queries[2].start: expected [x, y] (got 3 elements)"},
    {"goal_object", [](Json& j) { j["queries"][1]["goal"] = Json::object(); },
     "queries[1].goal: expected [x, y] (got object)"},
    {"goal_string", [](Json& j) { j["queries"][1]["goal"][0] = "0.8"; },
     "queries[1].goal[0]: expected a number (got string)"},
    {"start_null", [](Json& j) { j["queries"][0]["start"][1] = nullptr; },
     "queries[0].start[1]: expected a number (got null)"},
};

class QueryFileError : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(QueryFileError, NamesFieldAndIndex) {
  Json doc = baseQueries();
  GetParam().mutate(doc);
  const Result<QuerySet> r = parseQueries(doc.dump());
  ASSERT_FALSE(r) << GetParam().name;
  EXPECT_EQ(r.status().code(), StatusCode::InvalidRequest);
  EXPECT_EQ(r.status().message(), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(AllCases, QueryFileError, ::testing::ValuesIn(kQueryErrors),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(QueryFile, ParsesInOrder) {
  const Result<QuerySet> r = parseQueries(baseQueries().dump());
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_EQ(r.value().map, "t");
  ASSERT_EQ(r.value().queries.size(), 3u);
  EXPECT_EQ(r.value().queries[1].start, (Vec2{0.2, 0.3}));
  EXPECT_EQ(r.value().queries[2].goal, (Vec2{0.9, 0.1}));
  Json no_map = baseQueries();
  no_map.erase("map");
  ASSERT_TRUE(parseQueries(no_map.dump()));
}

TEST(QueryFile, OverflowIsNonFinite) {
  std::string text = baseQueries().dump();
  text.replace(text.find("[0.8,0.4]"), 9, "[0.8,-4e999]");
  const Result<QuerySet> r = parseQueries(text);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().message(), "queries[1].goal[1]: must be finite (got -inf)");
}

TEST(QueryFile, ShippedQueriesLoad) {
  const std::string path = std::string(HPPM_TEST_DATA_DIR) + "/maps/paper-200-s1.queries.json";
  const Result<QuerySet> r = loadQueriesFile(path);
  ASSERT_TRUE(r) << r.status().toString();
  EXPECT_EQ(r.value().map, "paper-200-s1");
  ASSERT_FALSE(r.value().queries.empty());
  EXPECT_EQ(r.value().queries[0].start, (Vec2{0.0, 0.0}));
  EXPECT_EQ(r.value().queries[0].goal, (Vec2{1.0, 1.0}));
  const Result<QuerySet> missing = loadQueriesFile("/nonexistent.queries.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.status().message(), "/nonexistent.queries.json: cannot open file");
}

PlanResult sampleResult() {
  PlanResult r;
  r.status = StatusCode::Ok;
  r.path = {{0.0, 0.0}, {0.1 + 0.2, 1.0 / 3.0}, {1.0, 1.0}};
  r.length = polylineLength(r.path);
  r.steps = 6458;
  r.time_ms = 3.125;
  r.failed_tracks.push_back({{{0.5, 0.5}}, StatusCode::Stagnation, "x"});
  r.submaps.push_back({});
  return r;
}

TEST(PathResult, ExactlySixKeysInOrderOnOneLine) {
  const std::string line = pathResultJson(sampleResult());
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const auto j = nlohmann::ordered_json::parse(line);
  ASSERT_TRUE(j.is_object());
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"status", "path", "length", "steps", "time_ms", "message"}));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["steps"], 6458);
  EXPECT_TRUE(j["steps"].is_number_integer());
  EXPECT_EQ(j["message"], "");
  ASSERT_EQ(j["path"].size(), 3u);
  EXPECT_EQ(j["path"][1][0].get<double>(), 0.1 + 0.2);
}

TEST(PathResult, RoundTrip) {
  const PlanResult in = sampleResult();
  const Result<PlanResult> out = parsePathResult(pathResultJson(in));
  ASSERT_TRUE(out) << out.status().toString();
  EXPECT_EQ(out.value().status, StatusCode::Ok);
  EXPECT_EQ(out.value().path, in.path);
  EXPECT_EQ(out.value().length, in.length);
  EXPECT_EQ(out.value().steps, in.steps);
  EXPECT_EQ(out.value().time_ms, in.time_ms);
  EXPECT_EQ(out.value().message, "");
}

TEST(PathResult, StatusMappingAndMessagePrefix) {
  PlanResult r;
  r.status = StatusCode::Timeout;
  r.message = "deadline 5 ms passed after 120 steps";
  auto j = Json::parse(pathResultJson(r));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_EQ(j["message"], "timeout: deadline 5 ms passed after 120 steps");
  EXPECT_TRUE(j["path"].is_array());
  EXPECT_TRUE(j["path"].empty());

  r.message = "timeout: already prefixed";
  EXPECT_EQ(Json::parse(pathResultJson(r))["message"], "timeout: already prefixed");

  r.status = StatusCode::StartNotFree;
  r.message = "start (0.5, 0.5) is inside circles[3]";
  j = Json::parse(pathResultJson(r));
  EXPECT_EQ(j["status"], "invalid_request");
  EXPECT_EQ(j["message"], "start_not_free: start (0.5, 0.5) is inside circles[3]");

  r.status = StatusCode::NoPath;
  r.message = "proof";
  j = Json::parse(pathResultJson(r));
  EXPECT_EQ(j["status"], "no_path");
  EXPECT_EQ(j["message"], "proof");

  r.status = StatusCode::Failed;
  r.message = "";
  EXPECT_EQ(Json::parse(pathResultJson(r))["message"], "");
  r.status = StatusCode::Internal;
  EXPECT_EQ(Json::parse(pathResultJson(r))["message"], "internal");

  r.status = StatusCode::Failed;
  r.message = std::string("bad utf8 \xff\xfe here");  // never throws on odd bytes
  Json parsed;
  EXPECT_NO_THROW(parsed = Json::parse(pathResultJson(r)));
}

TEST(PathResult, ParseErrors) {
  Json good = Json::parse(pathResultJson(sampleResult()));
  auto check = [&](const std::function<void(Json&)>& mutate, const std::string& message) {
    Json j = good;
    mutate(j);
    const Result<PlanResult> r = parsePathResult(j.dump());
    ASSERT_FALSE(r) << message;
    EXPECT_EQ(r.status().message(), message);
  };
  check([](Json& j) { j.erase("steps"); }, "steps: missing");
  check([](Json& j) { j["status"] = "timeout"; },
        "status: expected one of ok, no_path, failed, invalid_request (got \"timeout\")");
  check([](Json& j) { j["path"][2] = Json::array({1}); },
        "path[2]: expected [x, y] (got 1 elements)");
  check([](Json& j) { j["steps"] = -1; }, "steps: expected a non-negative integer (got -1)");
  check([](Json& j) { j["steps"] = 1.5; }, "steps: expected a non-negative integer (got 1.5)");
  check([](Json& j) { j["message"] = nullptr; }, "message: expected a string (got null)");
  check([](Json& j) { j["time_ms"] = "3"; }, "time_ms: expected a number (got string)");
}

}  // namespace
}  // namespace hppm::common
