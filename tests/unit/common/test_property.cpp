// Seeded random maps: every Ok path is valid (independent brute-force validator), failures
// carry a reason, results are deterministic. Size from HPPM_PROPERTY_CASES (default 20).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "hppm/common/map_io.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/planner.hpp"

namespace hppm::common {
namespace {

int propertyCases() {
  const char* env = std::getenv("HPPM_PROPERTY_CASES");
  if (env == nullptr) return 20;
  const int n = std::atoi(env);
  return n > 0 ? n : 20;
}

TEST(Property, RandomMapsOkPathsAreValid) {
  const int cases = propertyCases();
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int ok = 0;
  InlineExecutor ex;
  for (int k = 0; k < cases; ++k) {
    Map m;
    m.name = "random-" + std::to_string(k);
    const double w = 0.5 + 100.0 * u(rng), h = w * (0.5 + u(rng));
    const Vec2 o{-50.0 + 100.0 * u(rng), -50.0 + 100.0 * u(rng)};
    m.bounds = {o, {o.x + w, o.y + h}};
    const int n = static_cast<int>(300 * u(rng));
    const double rmax = std::max(w, h) * (0.01 + 0.04 * u(rng));
    for (int i = 0; i < n; ++i) {
      m.circles.push_back({o.x + w * (1.2 * u(rng) - 0.1), o.y + h * (1.2 * u(rng) - 0.1),
                           rmax * (0.2 + 0.8 * u(rng))});
    }
    m.robot_radius = u(rng) < 0.3 ? rmax * 0.2 * u(rng) : 0.0;
    auto built = PreparedMap::build(m);
    ASSERT_TRUE(built.isOk()) << built.status().toString();
    const PreparedMap& pm = *built.value();
    auto randomFree = [&]() {
      for (;;) {
        const Vec2 p{o.x + w * u(rng), o.y + h * u(rng)};
        if (pm.isFree(p)) return p;
      }
    };
    PlanRequest req{randomFree(), randomFree(), {}};
    req.options.strategy = Strategy::Direct;
    const PlanResult r = plan(pm, req, {}, ex);
    SCOPED_TRACE("case " + std::to_string(k) + ": " + std::string(statusName(r.status)) + " " +
                 r.message);
    if (std::getenv("HPPM_PROPERTY_VERBOSE") != nullptr) {
      // By hand: print every case and dump the map to reproduce failures.
      std::printf("case %d: n=%d start (%.17g, %.17g) goal (%.17g, %.17g) %s %s\n", k, n,
                  req.start.x, req.start.y, req.goal.x, req.goal.y,
                  std::string(statusName(r.status)).c_str(), r.message.c_str());
      std::ofstream("hppm-property-case-" + std::to_string(k) + ".map.json") << serializeMap(m);
    }
    if (r.status == StatusCode::Ok) {
      ++ok;
      EXPECT_TRUE(r.path.front() == req.start);
      EXPECT_TRUE(r.path.back() == req.goal);
      const Status v = validatePath(pm.space(), r.path, req.start, req.goal);
      EXPECT_TRUE(v.isOk()) << v.message();
    } else {
      EXPECT_FALSE(r.message.empty());
      EXPECT_TRUE(r.path.empty());
      const auto code = static_cast<unsigned>(r.status);
      EXPECT_TRUE(code >= 200 && code < 300) << code;
      EXPECT_EQ(r.failed_tracks.size(), 1u);
    }
    if (k < 5) {
      const PlanResult again = plan(pm, req, {}, ex);
      EXPECT_EQ(again.status, r.status);
      ASSERT_EQ(again.path.size(), r.path.size());
      for (std::size_t i = 0; i < r.path.size(); ++i) EXPECT_TRUE(again.path[i] == r.path[i]);
    }
  }
  RecordProperty("ok", ok);
  std::printf("property: %d of %d random queries Ok\n", ok, cases);
}

}  // namespace
}  // namespace hppm::common
