// Occupancy grids in: the ROS message mapping, map_server YAML + PGM/PNG, MovingAI maps, and
// every malformed input with an error naming the file and the field.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "grid_test_files.hpp"
#include "hppm/common/grid_import.hpp"
#include "hppm/common/occupancy_grid.hpp"

namespace hppm::common {
namespace {

using test::TempDir;
using test::yamlText;
constexpr CellState F = CellState::Free, O = CellState::Occupied, U = CellState::Unknown;

/// The grid's states listed like the image: top row (largest y) first.
std::vector<CellState> imageOrder(const OccupancyGrid& g) {
  std::vector<CellState> out;
  for (std::uint32_t r = g.height; r-- > 0;) {
    for (std::uint32_t c = 0; c < g.width; ++c) out.push_back(g.at(c, r));
  }
  return out;
}

Result<OccupancyGrid> loadPgm(const TempDir& dir, const std::string& pgm_bytes,
                              const std::string& yaml_extra) {
  dir.write("m.pgm", pgm_bytes);
  return loadMapServerMap(dir.write("m.yaml", yamlText("m.pgm", 0.05, yaml_extra)));
}

void expectError(const Status& s, StatusCode code, const std::vector<std::string>& parts) {
  EXPECT_EQ(s.code(), code) << s.toString();
  for (const std::string& p : parts) {
    EXPECT_NE(s.message().find(p), std::string::npos)
        << "'" << p << "' missing in: " << s.message();
  }
}

// ---- the ROS message --------------------------------------------------------------------

TEST(OccupancyValues, RosOrderAndThresholds) {
  // 3 x 2, row 0 (smallest y) first: exactly the message's order, no flip.
  const std::vector<std::int8_t> data{0, 25, 26, 64, 65, 100};
  auto g = gridFromOccupancyValues(3, 2, 0.05, {1.0, -2.0}, data);
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(g.value().at(0, 0), F);
  EXPECT_EQ(g.value().at(1, 0), F);  // 25 <= free
  EXPECT_EQ(g.value().at(2, 0), U);
  EXPECT_EQ(g.value().at(0, 1), U);
  EXPECT_EQ(g.value().at(1, 1), O);  // 65 >= occupied
  EXPECT_EQ(g.value().at(2, 1), O);
  EXPECT_EQ(g.value().cellBounds(2, 1).min.x, 1.0 + 2 * 0.05);
  EXPECT_EQ(g.value().cellBounds(2, 1).min.y, -2.0 + 0.05);
  const std::vector<std::int8_t> unknown{-1, 0, 100, -1};
  auto g2 = gridFromOccupancyValues(2, 2, 1.0, {0, 0}, unknown);
  ASSERT_TRUE(g2);
  EXPECT_EQ(occupancyValues(g2.value()), unknown);
  auto g3 = gridFromOccupancyValues(3, 2, 0.05, {0, 0}, data, {50, 10});
  ASSERT_TRUE(g3);
  EXPECT_EQ(g3.value().at(1, 0), U);  // 25 > free = 10
  EXPECT_EQ(g3.value().at(0, 1), O);  // 64 >= 50
}

TEST(OccupancyValues, Errors) {
  const std::vector<std::int8_t> data{0, 1, 2};
  expectError(gridFromOccupancyValues(2, 2, 0.05, {0, 0}, data).status(), StatusCode::InvalidMap,
              {"data", "expected width * height = 4", "got 3"});
  const std::vector<std::int8_t> bad{0, -5, 0, 0};
  expectError(gridFromOccupancyValues(2, 2, 0.05, {0, 0}, bad).status(), StatusCode::InvalidMap,
              {"data[1]", "-5"});
  const std::vector<std::int8_t> big{0, 0, 101, 0};
  expectError(gridFromOccupancyValues(2, 2, 0.05, {0, 0}, big).status(), StatusCode::InvalidMap,
              {"data[2]", "101"});
  const std::vector<std::int8_t> ok{0, 0, 0, 0};
  expectError(gridFromOccupancyValues(2, 2, 0.0, {0, 0}, ok).status(), StatusCode::InvalidMap,
              {"resolution"});
  expectError(gridFromOccupancyValues(0, 2, 0.05, {0, 0}, ok).status(), StatusCode::InvalidMap,
              {"width"});
  expectError(gridFromOccupancyValues(2, 2, 0.05, {std::nan(""), 0}, ok).status(),
              StatusCode::InvalidMap, {"origin"});
  expectError(gridFromOccupancyValues(2, 2, 0.05, {0, 0}, ok, {101, 0}).status(),
              StatusCode::InvalidMap, {"thresholds.occupied"});
  expectError(gridFromOccupancyValues(2, 2, 0.05, {0, 0}, ok, {50, 50}).status(),
              StatusCode::InvalidMap, {"thresholds.free"});
}

// ---- map_server: pixel rule -------------------------------------------------------------

TEST(MapServer, TrinaryRowOrderAndMapServerGreys) {
  TempDir dir;
  // Image rows top first: [0 205 254] over [255 100 127]; thresholds 0.65 / 0.196.
  auto g = loadPgm(dir, test::pgmP5(3, 2, 255, {0, 205, 254, 255, 100, 127}),
                   "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(g.value().width, 3u);
  EXPECT_EQ(g.value().height, 2u);
  // 205 gives p = 50/255 = 0.19608 > 0.196: unknown (map_server's grey).
  EXPECT_EQ(imageOrder(g.value()), (std::vector<CellState>{O, U, F, F, U, U}));
  // The image's top row is the largest y: grid row 1.
  EXPECT_EQ(g.value().at(0, 1), O);
  EXPECT_EQ(g.value().at(0, 0), F);
  EXPECT_EQ(g.value().resolution, 0.05);
}

TEST(MapServer, Depot205IsFreeUnderItsOwnThresholds) {
  TempDir dir;
  auto g = loadPgm(dir, test::pgmP5(3, 1, 255, {0, 205, 254}),
                   "mode: trinary\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n");
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(imageOrder(g.value()), (std::vector<CellState>{O, F, F}));
}

TEST(MapServer, Negate) {
  TempDir dir;
  auto g = loadPgm(dir, test::pgmP5(3, 1, 255, {0, 205, 255}),
                   "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ASSERT_TRUE(g) << g.status().toString();
  // p = v / 255: 0 -> free, 205 -> 0.804 occupied, 255 -> occupied.
  EXPECT_EQ(imageOrder(g.value()), (std::vector<CellState>{F, O, O}));
  auto t = loadPgm(dir, test::pgmP5(1, 1, 255, {0}), "negate: true\n");
  ASSERT_TRUE(t);
  EXPECT_EQ(t.value().at(0, 0), F);
}

TEST(MapServer, ThresholdEdgesAreStrict) {
  TempDir dir;
  // occupied_thresh 0.8: v = 51 gives p = 204/255 = 0.8 exactly (not occupied), v = 50 gives
  // 0.8039. free_thresh 0.2: v = 204 gives p = 0.2 exactly (not free), v = 205 gives 0.196.
  for (const char* mode : {"trinary", "scale"}) {
    auto g = loadPgm(dir, test::pgmP5(4, 1, 255, {50, 51, 204, 205}),
                     std::string("mode: ") + mode + "\noccupied_thresh: 0.8\nfree_thresh: 0.2\n");
    ASSERT_TRUE(g) << g.status().toString();
    EXPECT_EQ(imageOrder(g.value()), (std::vector<CellState>{O, U, U, F})) << mode;
  }
  // Defaults when the thresholds are absent: 0.65 / 0.25 (205 is free then).
  auto d = loadPgm(dir, test::pgmP5(3, 1, 255, {0, 205, 100}), "");
  ASSERT_TRUE(d) << d.status().toString();
  EXPECT_EQ(imageOrder(d.value()), (std::vector<CellState>{O, F, U}));
}

TEST(MapServer, RawModeIsThePercentage) {
  TempDir dir;
  auto g = loadPgm(dir, test::pgmP5(9, 1, 255, {0, 19, 20, 65, 66, 100, 101, 255, 50}),
                   "mode: raw\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(imageOrder(g.value()), (std::vector<CellState>{F, F, U, U, O, O, U, U, U}));
}

TEST(MapServer, PlainAndSixteenBitPgm) {
  TempDir dir;
  const std::string th = "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  auto p5 = loadPgm(dir, test::pgmP5(3, 2, 255, {0, 205, 254, 255, 100, 127}), th);
  auto p2 = loadPgm(dir, test::pgmP2(3, 2, 255, {0, 205, 254, 255, 100, 127}), th);
  ASSERT_TRUE(p5);
  ASSERT_TRUE(p2) << p2.status().toString();
  EXPECT_EQ(p5.value().cells, p2.value().cells);
  // 16-bit: 205 * 257 keeps p = 50/255 exactly.
  auto w = loadPgm(
      dir, test::pgmP5(3, 2, 65535, {0, 205 * 257, 65534, 65535, 100 * 257, 127 * 257}), th);
  ASSERT_TRUE(w) << w.status().toString();
  EXPECT_EQ(w.value().cells, p5.value().cells);
  auto w2 = loadPgm(dir, test::pgmP2(2, 1, 65535, {0, 65535}), th);
  ASSERT_TRUE(w2) << w2.status().toString();
  EXPECT_EQ(imageOrder(w2.value()), (std::vector<CellState>{O, F}));
  // Any maxval: 15 is white.
  auto m = loadPgm(dir, test::pgmP2(3, 1, 15, {0, 15, 8}), th);
  ASSERT_TRUE(m) << m.status().toString();
  EXPECT_EQ(imageOrder(m.value()), (std::vector<CellState>{O, F, U}));
}

TEST(MapServer, YamlOriginAndRelativeImage) {
  TempDir dir;
  dir.write("img.pgm", test::pgmP5(2, 2, 255, {0, 254, 254, 254}));
  auto g = loadMapServerMap(
      dir.write("m.yaml", yamlText("img.pgm", 0.1, "negate: 0\n", "[-19.2, 3.5, 0.000000]")));
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(g.value().origin.x, -19.2);
  EXPECT_EQ(g.value().origin.y, 3.5);
  EXPECT_EQ(g.value().resolution, 0.1);
  // The top-left pixel (col 0, image row 0) covers y in [oy + (H-1)*res, oy + H*res].
  EXPECT_EQ(g.value().at(0, 1), O);
  const Bounds b = g.value().cellBounds(0, 1);
  EXPECT_DOUBLE_EQ(b.min.y, 3.5 + 0.1);
  EXPECT_DOUBLE_EQ(b.max.y, 3.5 + 0.2);
  // An absolute image path works too.
  auto a = loadMapServerMap(dir.write("a.yaml", yamlText(dir.file("img.pgm"))));
  ASSERT_TRUE(a) << a.status().toString();
  EXPECT_EQ(a.value().cells, g.value().cells);
}

// ---- PNG --------------------------------------------------------------------------------

Result<OccupancyGrid> loadPngMap(const TempDir& dir, const std::string& extra = "") {
  return loadMapServerMap(dir.write(
      "p.yaml", yamlText("p.png", 0.05, "occupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra)));
}

TEST(MapServerPng, GreyEightAndSixteenBitAndLowBitDepth) {
  TempDir dir;
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 3, 2, PNG_COLOR_TYPE_GRAY, 8,
                             {0, 205, 254, 255, 100, 127}));
  auto g8 = loadPngMap(dir);
  ASSERT_TRUE(g8) << g8.status().toString();
  EXPECT_EQ(imageOrder(g8.value()), (std::vector<CellState>{O, U, F, F, U, U}));
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 3, 2, PNG_COLOR_TYPE_GRAY, 16,
                             {0, 205 * 257, 65534, 65535, 100 * 257, 127 * 257}));
  auto g16 = loadPngMap(dir);
  ASSERT_TRUE(g16) << g16.status().toString();
  EXPECT_EQ(g16.value().cells, g8.value().cells);
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 4, 1, PNG_COLOR_TYPE_GRAY, 1, {0, 1, 1, 0}));
  auto g1 = loadPngMap(dir);
  ASSERT_TRUE(g1) << g1.status().toString();
  EXPECT_EQ(imageOrder(g1.value()), (std::vector<CellState>{O, F, F, O}));
}

TEST(MapServerPng, ColourIsTheMeanOfTheChannels) {
  TempDir dir;
  // (255,0,0): mean 85, p = 0.667 occupied; (255,255,0): mean 170, p = 0.333 unknown;
  // (254,254,254) free; (0,0,0) occupied.
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 4, 1, PNG_COLOR_TYPE_RGB, 8,
                             {255, 0, 0, 255, 255, 0, 254, 254, 254, 0, 0, 0}));
  auto g = loadPngMap(dir);
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(imageOrder(g.value()), (std::vector<CellState>{O, U, F, O}));
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 2, 1, PNG_COLOR_TYPE_RGB, 16,
                             {65535, 0, 0, 65535, 65535, 65535}));
  auto g16 = loadPngMap(dir);
  ASSERT_TRUE(g16) << g16.status().toString();
  EXPECT_EQ(imageOrder(g16.value()), (std::vector<CellState>{O, F}));
  // A palette image reads through its colours.
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 3, 1, PNG_COLOR_TYPE_PALETTE, 8, {0, 1, 2},
                             {0, 0, 0, 255, 255, 255, 205, 205, 205}));
  auto gp = loadPngMap(dir);
  ASSERT_TRUE(gp) << gp.status().toString();
  EXPECT_EQ(imageOrder(gp.value()), (std::vector<CellState>{O, F, U}));
}

TEST(MapServerPng, AlphaZeroIsUnknownOtherwiseAlphaIsIgnored) {
  TempDir dir;
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 4, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8,
                             {0, 255, 255, 255, 255, 0, 0, 10}));
  auto g = loadPngMap(dir);
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(imageOrder(g.value()), (std::vector<CellState>{O, F, U, O}));
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 2, 1, PNG_COLOR_TYPE_RGB_ALPHA, 8,
                             {255, 255, 255, 0, 255, 255, 255, 255}));
  auto ga = loadPngMap(dir, "mode: raw\n");
  ASSERT_TRUE(ga) << ga.status().toString();
  EXPECT_EQ(imageOrder(ga.value()), (std::vector<CellState>{U, U}));  // transparent; 255 > 100 %
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 2, 1, PNG_COLOR_TYPE_RGB_ALPHA, 16,
                             {0, 0, 0, 65535, 65535, 65535, 65535, 0}));
  auto g16 = loadPngMap(dir);
  ASSERT_TRUE(g16) << g16.status().toString();
  EXPECT_EQ(imageOrder(g16.value()), (std::vector<CellState>{O, U}));
}

TEST(MapServerPng, InterlacedMatchesPlain) {
  TempDir dir;
  std::vector<int> px;
  for (int k = 0; k < 13 * 11; ++k) px.push_back((k * 37) % 256);
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 13, 11, PNG_COLOR_TYPE_GRAY, 8, px));
  auto plain = loadPngMap(dir);
  ASSERT_TRUE(test::writePng(dir.file("p.png"), 13, 11, PNG_COLOR_TYPE_GRAY, 8, px, {}, true));
  auto inter = loadPngMap(dir);
  ASSERT_TRUE(plain) << plain.status().toString();
  ASSERT_TRUE(inter) << inter.status().toString();
  EXPECT_EQ(plain.value().cells, inter.value().cells);
  dir.write("p.pgm", test::pgmP5(13, 11, 255, px));
  auto pgm = loadMapServerMap(
      dir.write("q.yaml", yamlText("p.pgm", 0.05, "occupied_thresh: 0.65\nfree_thresh: 0.196\n")));
  ASSERT_TRUE(pgm);
  EXPECT_EQ(pgm.value().cells, plain.value().cells);
}

// ---- malformed map_server input ---------------------------------------------------------

TEST(MapServerErrors, ImageFiles) {
  TempDir dir;
  const std::string pgm = dir.file("m.pgm");
  // Truncated raster.
  std::string t = test::pgmP5(10, 10, 255, std::vector<int>(100, 254));
  t.resize(t.size() - 30);
  expectError(loadPgm(dir, t, "").status(), StatusCode::InvalidMap,
              {pgm, "raster", "truncated", "expected 100 bytes", "got 70"});
  std::string t16 = test::pgmP5(2, 2, 65535, {0, 0, 0, 0});
  t16.pop_back();
  expectError(loadPgm(dir, t16, "").status(), StatusCode::InvalidMap,
              {pgm, "raster", "expected 8 bytes"});
  expectError(loadPgm(dir, "P2\n3 2\n255\n0 0 0 0\n", "").status(), StatusCode::InvalidMap,
              {pgm, "raster", "expected 6 values, got 4"});
  expectError(loadPgm(dir, "P2\n2 1\n255\n0 x\n", "").status(), StatusCode::InvalidMap,
              {pgm, "raster", "value 1", "expected a decimal number"});
  // Wrong sizes and header fields.
  expectError(loadPgm(dir, "P5\n0 10\n255\n", "").status(), StatusCode::InvalidMap,
              {pgm, "header", "size 0 x 10"});
  expectError(loadPgm(dir, "P5\n10\n", "").status(), StatusCode::InvalidMap,
              {pgm, "header", "height"});
  expectError(loadPgm(dir, "P5\n2 2\n0\n", "").status(), StatusCode::InvalidMap,
              {pgm, "header", "maxval"});
  expectError(loadPgm(dir, "P5\n2 2\n70000\n", "").status(), StatusCode::InvalidMap,
              {pgm, "header", "maxval", "70000"});
  expectError(loadPgm(dir, "P5\n100000 100000\n255\n", "").status(), StatusCode::InvalidMap,
              {pgm, "header", "size"});
  expectError(loadPgm(dir, test::pgmP2(2, 1, 15, {3, 16}), "").status(), StatusCode::InvalidMap,
              {pgm, "raster", "pixel (1, 0)", "exceeds maxval 15"});
  expectError(loadPgm(dir, "GIF89a....", "").status(), StatusCode::InvalidMap,
              {pgm, "header", "unsupported image format"});
  expectError(loadPgm(dir, "", "").status(), StatusCode::InvalidMap, {pgm, "empty"});
  expectError(loadPgm(dir, "P6\n1 1\n255\n...", "").status(), StatusCode::InvalidMap,
              {pgm, "unsupported image format"});
}

TEST(MapServerErrors, PngFiles) {
  TempDir dir;
  const std::string png = dir.file("p.png");
  std::vector<int> px(64 * 64);
  for (std::size_t k = 0; k < px.size(); ++k) px[k] = static_cast<int>((k * 7919) % 256);
  ASSERT_TRUE(test::writePng(png, 64, 64, PNG_COLOR_TYPE_GRAY, 8, px));
  std::string bytes;
  {
    std::ifstream in(png, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  dir.write("p.png", bytes.substr(0, bytes.size() / 2));
  expectError(loadPngMap(dir).status(), StatusCode::InvalidMap, {png, "PNG"});
  std::string corrupt = bytes;
  corrupt[45] = static_cast<char>(corrupt[45] ^ 0x55);  // inside IDAT: CRC error
  dir.write("p.png", corrupt);
  expectError(loadPngMap(dir).status(), StatusCode::InvalidMap, {png, "PNG"});
  dir.write("p.png", bytes.substr(0, 8));
  expectError(loadPngMap(dir).status(), StatusCode::InvalidMap, {png, "PNG"});
}

TEST(MapServerErrors, YamlFields) {
  TempDir dir;
  dir.write("m.pgm", test::pgmP5(1, 1, 255, {0}));
  auto y = [&](const std::string& text) {
    return loadMapServerMap(dir.write("m.yaml", text)).status();
  };
  const std::string f = dir.file("m.yaml");
  expectError(y("image: [m.pgm\nresolution: 0.05\n"), StatusCode::InvalidMap,
              {f, "line", "YAML syntax error"});
  expectError(y("- just\n- a list\n"), StatusCode::InvalidMap, {f, "expected a YAML mapping"});
  expectError(y("resolution: 0.05\norigin: [0, 0, 0]\n"), StatusCode::InvalidMap,
              {f, "image: missing"});
  expectError(y("image: m.pgm\norigin: [0, 0, 0]\n"), StatusCode::InvalidMap,
              {f, "resolution: missing"});
  expectError(y("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n"), StatusCode::InvalidMap,
              {f, "resolution", "> 0", "-1"});
  expectError(y("image: m.pgm\nresolution: fast\norigin: [0, 0, 0]\n"), StatusCode::InvalidMap,
              {f, "resolution", "expected a number", "fast"});
  expectError(y("image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n"), StatusCode::InvalidMap,
              {f, "resolution", "finite"});
  expectError(y("image: m.pgm\nresolution: 0.05\n"), StatusCode::InvalidMap,
              {f, "origin: missing"});
  expectError(y("image: m.pgm\nresolution: 0.05\norigin: [0, 0]\n"), StatusCode::InvalidMap,
              {f, "origin", "[x, y, yaw]", "2 values"});
  expectError(y("image: m.pgm\nresolution: 0.05\norigin: [0, a, 0]\n"), StatusCode::InvalidMap,
              {f, "origin[1]", "expected a number"});
  expectError(y("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\n"), StatusCode::InvalidMap,
              {f, "origin[2]", "rotated", "0.5"});
  expectError(y("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 2\n"),
              StatusCode::InvalidMap, {f, "negate", "'2'"});
  expectError(y("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n"),
              StatusCode::InvalidMap, {f, "occupied_thresh", "[0, 1]", "1.5"});
  expectError(y("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.5\n"
                "free_thresh: 0.6\n"),
              StatusCode::InvalidMap, {f, "free_thresh", "0.6"});
  expectError(y("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n"),
              StatusCode::InvalidMap, {f, "mode", "trinary, scale or raw", "fancy"});
  expectError(y("image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"),
              StatusCode::InvalidRequest, {dir.file("missing.pgm"), "cannot open", "image"});
  expectError(loadMapServerMap(dir.file("nope.yaml")).status(), StatusCode::InvalidRequest,
              {dir.file("nope.yaml"), "cannot open"});
  // Unknown keys are ignored (map_server YAMLs carry comments and extra keys).
  EXPECT_TRUE(loadMapServerMap(dir.write("m.yaml",
                                         "# c\nimage: m.pgm\nresolution: 0.05\n"
                                         "origin: [0, 0, 0]\nextra: 1\n")));
}

// ---- MovingAI ---------------------------------------------------------------------------

TEST(MovingAi, EveryCharacterAndRowOrder) {
  const std::string text = "type octile\nheight 2\nwidth 7\nmap\n.GS@OTW\n@......\n";
  auto g = parseMovingAiMap(text, "t.map");
  ASSERT_TRUE(g) << g.status().toString();
  EXPECT_EQ(g.value().width, 7u);
  EXPECT_EQ(g.value().height, 2u);
  EXPECT_EQ(g.value().resolution, 1.0);
  EXPECT_EQ(g.value().origin, (Vec2{0, 0}));
  EXPECT_EQ(imageOrder(g.value()),
            (std::vector<CellState>{F, F, F, O, O, O, O, O, F, F, F, F, F, F}));
  // File row 0 is the top: scenario cell (x, y) = grid cell (x, H - 1 - y).
  EXPECT_EQ(g.value().at(3, 1), O);
  EXPECT_EQ(g.value().at(0, 0), O);
}

TEST(MovingAi, CrlfAndHeaderOrder) {
  const std::string lf = "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n";
  const std::string crlf = "type octile\r\nwidth 3\r\nheight 2\r\nmap\r\n.@.\r\n...\r\n";
  auto a = parseMovingAiMap(lf, "a.map");
  auto b = parseMovingAiMap(crlf, "b.map");
  ASSERT_TRUE(a) << a.status().toString();
  ASSERT_TRUE(b) << b.status().toString();
  EXPECT_EQ(a.value().cells, b.value().cells);
  EXPECT_TRUE(parseMovingAiMap("type octile\nheight 1\nwidth 1\nmap\n.", "c.map"));  // no final LF
}

TEST(MovingAi, Errors) {
  auto e = [](const std::string& text) { return parseMovingAiMap(text, "x.map").status(); };
  expectError(e("type octile\nheight 2\nwidth 3\nmap\n.x.\n...\n"), StatusCode::InvalidMap,
              {"x.map", "line 5, column 2", "unknown terrain 'x'"});
  expectError(e("type octile\nheight 2\nwidth 3\nmap\n..\n...\n"), StatusCode::InvalidMap,
              {"x.map", "line 5", "expected 3 characters (got 2)"});
  expectError(e("type octile\nheight 3\nwidth 3\nmap\n...\n...\n"), StatusCode::InvalidMap,
              {"x.map", "map", "expected 3 rows (got 2)"});
  expectError(e("type octile\nheight 1\nwidth 3\nmap\n...\n...\n"), StatusCode::InvalidMap,
              {"x.map", "more than the 1 rows"});
  expectError(e("type hex\nheight 1\nwidth 1\nmap\n.\n"), StatusCode::InvalidMap,
              {"x.map", "line 1", "type", "octile"});
  expectError(e("type octile\nheight -1\nwidth 1\nmap\n.\n"), StatusCode::InvalidMap,
              {"x.map", "height", "-1"});
  expectError(e("type octile\nwidth 1\nmap\n.\n"), StatusCode::InvalidMap, {"x.map", "height"});
  expectError(e("type octile\nheight 1\nwidth 1\n"), StatusCode::InvalidMap, {"x.map", "map"});
  expectError(e("height 1\nwidth 1\nmap\n.\n"), StatusCode::InvalidMap, {"x.map", "type octile"});
  expectError(e("type octile\nheight 1\nwidth 1\ncolour red\nmap\n.\n"), StatusCode::InvalidMap,
              {"x.map", "line 4", "unknown line"});
  expectError(loadMovingAiMap("/nonexistent/y.map").status(), StatusCode::InvalidRequest,
              {"/nonexistent/y.map"});
}

TEST(GridFiles, KindByExtension) {
  EXPECT_EQ(gridFileKind("a/b.yaml"), GridFileKind::MapServer);
  EXPECT_EQ(gridFileKind("a/b.YML"), GridFileKind::MapServer);
  EXPECT_EQ(gridFileKind("arena.map"), GridFileKind::MovingAi);
  EXPECT_EQ(gridFileKind("paper.map.json"), std::nullopt);
  EXPECT_EQ(gridFileKind("image.pgm"), std::nullopt);
  expectError(loadGridFile("x.png").status(), StatusCode::InvalidRequest,
              {"x.png", "not a grid map"});
}

}  // namespace
}  // namespace hppm::common
