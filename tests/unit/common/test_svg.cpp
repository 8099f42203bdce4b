#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hppm/common/svg.hpp"

namespace hppm::common {
namespace {

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) {
    ++n;
  }
  return n;
}

// A small well-formedness check: every element opened is closed, in order, and the
// document is one <svg> root (no XML library in the project).
bool wellFormed(const std::string& svg) {
  std::vector<std::string> stack;
  std::size_t roots = 0;
  const std::regex tag(R"(<(/?)([a-zA-Z][a-zA-Z0-9]*)[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tag); it != std::sregex_iterator();
       ++it) {
    const std::string closing = (*it)[1], name = (*it)[2], self = (*it)[3];
    if (!self.empty()) continue;
    if (closing.empty()) {
      if (stack.empty()) ++roots;
      stack.push_back(name);
    } else {
      if (stack.empty() || stack.back() != name) return false;
      stack.pop_back();
    }
  }
  return stack.empty() && roots == 1;
}

Map sampleMap(double robot_radius) {
  Map m;
  m.name = "svg <&> test";
  m.bounds = {{0.0, 0.0}, {2.0, 1.0}};
  m.robot_radius = robot_radius;
  m.circles = {{0.5, 0.5, 0.1}, {1.5, 0.5, 0.2}, {1.99, 0.99, 0.05}};
  return m;
}

TEST(Svg, DrawsAllElements) {
  PlanResult ok;
  ok.status = StatusCode::Ok;
  ok.path = {{0, 0}, {1, 0.2}, {2, 1}};
  ok.length = polylineLength(ok.path);
  PlanResult failed;
  failed.status = StatusCode::Stagnation;
  failed.failed_tracks.push_back(
      {{{0.1, 0.9}, {0.4, 0.8}, {0.6, 0.7}}, StatusCode::Stagnation, ""});
  failed.failed_tracks.push_back({{{0.1, 0.9}, {0.2, 0.6}}, StatusCode::StepLimit, ""});
  const std::vector<SvgQuery> queries = {{{0, 0}, {2, 1}, &ok}, {{0.1, 0.9}, {1.9, 0.1}, &failed}};
  const std::string svg = renderSvg(sampleMap(0.0), queries);

  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_EQ(count(svg, "class=\"bounds\""), 1u);
  EXPECT_EQ(count(svg, "<circle class=\"obstacle\""), 3u);
  EXPECT_EQ(count(svg, "class=\"grown\""), 0u);  // robot_radius 0: nothing grown
  EXPECT_EQ(count(svg, "<polyline class=\"path\""), 1u);
  EXPECT_EQ(count(svg, "<polyline class=\"failed-track\""), 2u);
  EXPECT_EQ(count(svg, "class=\"failed-end\""), 2u);
  EXPECT_EQ(count(svg, "class=\"start\""), 2u);
  EXPECT_EQ(count(svg, "class=\"goal\""), 2u);
  EXPECT_NE(svg.find("svg &lt;&amp;&gt; test"), std::string::npos);  // escaped title
  EXPECT_EQ(svg.find("<&>"), std::string::npos);
  EXPECT_NE(svg.find("q1 stagnation"), std::string::npos);
  EXPECT_NE(svg.find("1/2 ok"), std::string::npos);
}

TEST(Svg, PathEndpointsScaleIntoThePicture) {
  PlanResult ok;
  ok.status = StatusCode::Ok;
  ok.path = {{0, 0}, {2, 1}};
  SvgOptions opt;
  opt.size_px = 500;
  const std::string svg = renderSvg(sampleMap(0.0), {{{0, 0}, {2, 1}, &ok}}, opt);
  // The map is 2 x 1 with 3% padding of the longer side: width 2.12 -> 500 px.
  const double s = 500.0 / 2.12;
  std::ostringstream expect;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f,%.2f %.2f,%.2f", 24 + 0.06 * s, 52 + 1.06 * s, 24 + 2.06 * s,
                52 + 0.06 * s);
  EXPECT_NE(svg.find(buf), std::string::npos) << buf;
}

TEST(Svg, RobotRadiusShowsGrownCircles) {
  const std::string svg = renderSvg(sampleMap(0.05), {});
  EXPECT_TRUE(wellFormed(svg));
  EXPECT_EQ(count(svg, "<circle class=\"grown\""), 3u);
  EXPECT_EQ(count(svg, "class=\"shrunk-bounds\""), 1u);
  EXPECT_EQ(count(svg, "<circle class=\"obstacle\""), 3u);
}

TEST(Svg, WriteTextFile) {
  const std::string path = ::testing::TempDir() + "svg_test.svg";
  ASSERT_TRUE(writeTextFile(path, "abc"));
  std::ifstream in(path);
  std::string back;
  in >> back;
  EXPECT_EQ(back, "abc");
  const Status bad = writeTextFile("/nonexistent/dir/x.svg", "x");
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.message(), "/nonexistent/dir/x.svg: cannot open for writing");
}

}  // namespace
}  // namespace hppm::common
