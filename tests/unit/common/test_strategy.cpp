// Unit tests of the paper and robust strategies and their parts (grids, no_path proof,
// auxiliary points, local confined maps, shortening), through plan() and the private headers.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>
#include <thread>

#include "eventually.hpp"
#include "hppm/common/map_io.hpp"
#include "hppm/common/path_validator.hpp"
#include "hppm/common/planner.hpp"
#include "hppm/common/task_executor.hpp"
#include "hppm/common/tuning.hpp"
#include "hppm/common/worker_pool.hpp"
#include "numerics/spatial_grid.hpp"
#include "planner/prepared_map_data.hpp"
#include "strategies/strategy_aux.hpp"
#include "strategies/strategy_grid.hpp"
#include "strategies/strategy_legs.hpp"
#include "strategies/strategy_shorten.hpp"

namespace hppm::common {
namespace {

using detail::CircleIndex;

struct Family {
  std::shared_ptr<const PreparedMap> map;
  QuerySet queries;
  std::vector<double> optimum;  // < 0: no_path
};

const Family& family(const std::string& name) {
  static std::map<std::string, Family> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const std::string dir = std::string(HPPM_TEST_DATA_DIR) + "/maps/";
  Family f;
  auto m = loadMapFile(dir + name + ".map.json");
  EXPECT_TRUE(m.isOk()) << m.status().toString();
  auto pm = PreparedMap::build(m.value());
  EXPECT_TRUE(pm.isOk()) << pm.status().toString();
  f.map = pm.value();
  auto q = loadQueriesFile(dir + name + ".queries.json");
  EXPECT_TRUE(q.isOk()) << q.status().toString();
  f.queries = q.value();
  std::ifstream in(dir + name + ".optimal.json");
  const nlohmann::json opt = nlohmann::json::parse(in);
  for (const auto& e : opt.at("queries")) {
    f.optimum.push_back(e.at("status") == "ok" ? e.at("length").get<double>() : -1.0);
  }
  EXPECT_EQ(f.optimum.size(), f.queries.queries.size());
  return cache.emplace(name, std::move(f)).first->second;
}

// Query q of the family with default options.
PlanRequest requestFor(const Family& f, std::size_t q) {
  return {f.queries.queries[q].start, f.queries.queries[q].goal, {}};
}

PlanResult planWith(const Family& f, std::size_t q, Strategy s, TaskExecutor& ex,
                    const StopCondition& stop = {}) {
  PlanRequest req = requestFor(f, q);
  req.options.strategy = s;
  return plan(*f.map, req, stop, ex);
}

// ------------------------------------------------------------------------------------
// no_path proof

TEST(RobustStrategy, EnclosedUnsolvableQueriesAreProvedNoPathWithTheChain) {
  const Family& f = family("enclosed-s1");
  InlineExecutor ex;
  for (std::size_t q = 0; q < 2; ++q) {
    ASSERT_LT(f.optimum[q], 0.0);
    const PlanResult r = planWith(f, q, Strategy::Robust, ex);
    EXPECT_EQ(r.status, StatusCode::NoPath) << "query " << q << ": " << r.message;
    EXPECT_TRUE(r.path.empty());
    EXPECT_NE(r.message.find("overlapping circles (ids "), std::string::npos) << r.message;
    EXPECT_EQ(r.strategy, Strategy::Robust);
  }
  // Query 0: the goal (1, 1) is cut off by a quarter ring closed against top and right.
  const PlanResult r0 = planWith(f, 0, Strategy::Robust, ex);
  EXPECT_NE(r0.message.find("top"), std::string::npos) << r0.message;
  EXPECT_NE(r0.message.find("right"), std::string::npos) << r0.message;
  // Query 1: the goal lies inside a full ring.
  const PlanResult r1 = planWith(f, 1, Strategy::Robust, ex);
  EXPECT_NE(r1.message.find("closed ring"), std::string::npos) << r1.message;
}

TEST(RobustStrategy, NamedChainCirclesReallyCoverTheFrontier) {
  // The ids named in the reason must be circles of the map that lie near the goal's ring.
  const Family& f = family("enclosed-s1");
  InlineExecutor ex;
  const PlanResult r = planWith(f, 1, Strategy::Robust, ex);
  ASSERT_EQ(r.status, StatusCode::NoPath);
  const std::size_t open = r.message.find("(ids ");
  ASSERT_NE(open, std::string::npos);
  std::string ids = r.message.substr(open + 5, r.message.find(')', open) - open - 5);
  const Vec2 goal = f.queries.queries[1].goal;
  std::size_t pos = 0, count = 0;
  while (pos < ids.size() && std::isdigit(static_cast<unsigned char>(ids[pos]))) {
    std::size_t used = 0;
    const unsigned long id = std::stoul(ids.substr(pos), &used);
    ASSERT_LT(id, f.map->space().circles.size());
    const Circle& c = f.map->space().circles[id];
    EXPECT_LT(distance({c.x, c.y}, goal), 0.3) << "circle " << id << " is far from the ring";
    ++count;
    pos += used;
    while (pos < ids.size() && (ids[pos] == ',' || ids[pos] == ' ')) ++pos;
  }
  EXPECT_GE(count, 3u);
}

TEST(RobustStrategy, NoSolvableQueryIsAnsweredNoPath) {
  const Family& f = family("enclosed-s1");
  InlineExecutor ex;
  for (std::size_t q = 2; q < f.queries.queries.size(); ++q) {
    ASSERT_GT(f.optimum[q], 0.0);
    const PlanResult r = planWith(f, q, Strategy::Robust, ex);
    EXPECT_NE(r.status, StatusCode::NoPath) << "query " << q << ": " << r.message;
    EXPECT_EQ(r.status, StatusCode::Ok) << "query " << q << ": " << r.message;
  }
}

// The map's one circle index (PreparedMap's grid, viewed with the strategies' clearance)
// answers exactly like a brute-force scan over every grown circle, with and without the
// clearance, on random points and segments of all lengths.
TEST(CircleIndex, MapViewAgreesWithBruteForceWithAndWithoutClearance) {
  const Family& f = family("paper-2000-s1");
  const detail::PreparedMapData& d = detail::PreparedMapAccess::data(*f.map);
  const detail::CircleIndex view = d.strategyIndex();
  const ConfigSpace& space = f.map->space();
  ASSERT_GT(view.clearance(), 0.0);
  auto bruteSegment = [&](Vec2 a, Vec2 b, double cl) {
    for (const Circle& c : space.circles) {
      const double r = c.r + cl;
      if (detail::segmentDistanceSquared(a, b, {c.x, c.y}) <= r * r) return false;
    }
    return true;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(space.bounds.min.x, space.bounds.max.x);
  std::uniform_real_distribution<double> uy(space.bounds.min.y, space.bounds.max.y);
  std::uniform_real_distribution<double> len(0.0, 0.05);
  int hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 a{ux(rng), uy(rng)};
    Vec2 b = k % 2 == 0 ? Vec2{ux(rng), uy(rng)} : Vec2{a.x + len(rng), a.y - len(rng)};
    b = {std::clamp(b.x, space.bounds.min.x, space.bounds.max.x),
         std::clamp(b.y, space.bounds.min.y, space.bounds.max.y)};
    const bool free0 = bruteSegment(a, b, 0.0);
    ASSERT_EQ(d.grid.segmentFree(a, b), free0) << k;
    ASSERT_EQ(d.grid.firstHitBySegment(a, b) < 0, free0) << k;
    ASSERT_EQ(view.segmentFree(a, b), bruteSegment(a, b, view.clearance())) << k;
    ASSERT_EQ(view.pointFree(a), bruteSegment(a, a, view.clearance())) << k;
    ASSERT_EQ(f.map->isFree(a), bruteSegment(a, a, 0.0)) << k;
    hits += free0 ? 0 : 1;
  }
  EXPECT_GT(hits, 100);  // both outcomes exercised
  EXPECT_LT(hits, 3900);
  // A point just inside the clearance band of a circle: free for the validator's grid, not
  // for the strategies' view.
  const Circle& c = space.circles.front();
  const Vec2 p{c.x + c.r + 0.5 * view.clearance(), c.y};
  if (space.bounds.contains(p) && bruteSegment(p, p, 0.0)) {
    EXPECT_TRUE(d.grid.pointFree(p));
    EXPECT_FALSE(view.pointFree(p));
  }
}

// The robust strategy's free-space grids are built once per map and resolution and shared
// by concurrent queries.
TEST(FreeSpaceGrid, BuiltOncePerMapAndResolution) {
  const Family& f = family("paper-200-s1");
  const detail::RoadmapCache& cache = *detail::PreparedMapAccess::data(*f.map).roadmaps;
  std::shared_ptr<const detail::FreeSpaceGrid> g1, g2;
  std::thread t1([&] { g1 = cache.grid(64); });
  std::thread t2([&] { g2 = cache.grid(64); });
  t1.join();
  t2.join();
  ASSERT_NE(g1, nullptr);
  EXPECT_EQ(g1.get(), g2.get());
  EXPECT_EQ(cache.grid(64).get(), g1.get());
  EXPECT_NE(cache.grid(128).get(), g1.get());
  EXPECT_EQ(g1->nx(), 64);
  // Not a power of two: built afresh on every call.
  EXPECT_NE(cache.grid(96).get(), cache.grid(96).get());
  // The base resolution is computed once, a power of two in the tuned range.
  const int base = cache.baseResolution();
  EXPECT_EQ(cache.baseResolution(), base);
  EXPECT_EQ(base & (base - 1), 0);
  EXPECT_GE(base, tuning::kMinRoadmapCells);
  EXPECT_LE(base, tuning::kMaxRoadmapCells);
}

TEST(FreeSpaceGrid, OverApproximationNeverSeparatesConnectedPoints) {
  // Two overlapping circles and a gap: points on both sides stay connected at any level.
  ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}}, {{0.5, 0.3, 0.2}, {0.5, 0.75, 0.2}}};
  CircleIndex index(space, 0.0);
  for (int n : {8, 16, 64, 256}) {
    detail::FreeSpaceGrid g(space, n, 0.0);
    EXPECT_FALSE(detail::proveSeparated(g, space, index, {0.1, 0.5}, {0.9, 0.5}).separated)
        << "level " << n;
  }
  // A full ring around the goal separates it.
  ConfigSpace ring{{{0.0, 0.0}, {1.0, 1.0}}, {}};
  for (int k = 0; k < 40; ++k) {
    const double t = 2.0 * std::numbers::pi * k / 40;
    ring.circles.push_back({0.5 + 0.2 * std::cos(t), 0.5 + 0.2 * std::sin(t), 0.03});
  }
  CircleIndex ri(ring, 0.0);
  bool proved = false;
  for (int n = 16; n <= 512 && !proved; n *= 2) {
    detail::FreeSpaceGrid g(ring, n, 0.0);
    proved = detail::proveSeparated(g, ring, ri, {0.05, 0.05}, {0.5, 0.5}).separated;
  }
  EXPECT_TRUE(proved);
}

// The per-map component labels give exactly the flood fill's proof (answer and message), and
// PreparedMap::build labels the proof resolutions up front.
TEST(FreeSpaceGrid, ComponentLabelsProveWhatTheFloodFillProves) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int separated = 0, connected = 0;
  for (int map_k = 0; map_k < 12; ++map_k) {
    ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}}, {}};
    // Random circles plus a ring (an enclosed pocket) at a random place.
    for (int k = 0; k < 60; ++k) space.circles.push_back({u(rng), u(rng), 0.01 + 0.05 * u(rng)});
    const double cx = 0.3 + 0.4 * u(rng), cy = 0.3 + 0.4 * u(rng);
    for (int k = 0; k < 30; ++k) {
      const double t = 2.0 * std::numbers::pi * k / 30;
      space.circles.push_back({cx + 0.15 * std::cos(t), cy + 0.15 * std::sin(t), 0.0232});
    }
    CircleIndex index(space, 0.0);
    for (int n : {16, 64, 256}) {
      detail::FreeSpaceGrid g(space, n, 0.0);
      const detail::OverComponents comps(g);
      for (int q = 0; q < 40; ++q) {
        Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
        if (q % 4 == 0) b = {cx + 0.05 * (u(rng) - 0.5), cy + 0.05 * (u(rng) - 0.5)};
        if (!index.pointFree(a) || !index.pointFree(b)) continue;
        const auto flood = detail::proveSeparated(g, space, index, a, b);
        const auto labels = detail::proveSeparated(g, comps, space, index, a, b);
        ASSERT_EQ(flood.separated, labels.separated) << "map " << map_k << " level " << n;
        EXPECT_EQ(flood.reason, labels.reason);
        (flood.separated ? separated : connected)++;
      }
    }
  }
  EXPECT_GT(separated, 20);
  EXPECT_GT(connected, 20);
  // Built with the map: asking again returns the same labels.
  const Family& f = family("enclosed-s1");
  const detail::RoadmapCache& cache = *detail::PreparedMapAccess::data(*f.map).roadmaps;
  const int base = cache.baseResolution();
  const auto c1 = cache.components(base);
  EXPECT_EQ(cache.components(base).get(), c1.get());
  EXPECT_GE(c1->count(), 2u);  // the enclosed pockets
  EXPECT_GT(cache.heapBytes(), c1->heapBytes());
}

// sameWinding (the robust strategy's test whether two roadmap corridors lie in one homotopy
// class, strategy_robust.cpp): corridors passing a circle on opposite sides differ, corridors
// passing every circle on the same side (however different their vertices) agree, and a
// detour around one circle makes them differ even when another is passed alike.
TEST(FreeSpaceGrid, SameWindingSeparatesHomotopyClasses) {
  const std::vector<Circle> circles{{0.5, 0.5, 0.1}, {0.5, 0.9, 0.05}};
  const Vec2 a{0.0, 0.5}, b{1.0, 0.5};
  const Polyline over{a, {0.5, 0.7}, b};
  const Polyline over_wide{a, {0.3, 0.75}, {0.7, 0.75}, b};
  const Polyline under{a, {0.5, 0.3}, b};
  const Polyline over_both{a, {0.45, 0.98}, {0.55, 0.98}, b};
  EXPECT_TRUE(detail::sameWinding(over, over, circles));
  EXPECT_TRUE(detail::sameWinding(over, over_wide, circles));
  EXPECT_TRUE(detail::sameWinding(over_wide, over, circles));
  EXPECT_FALSE(detail::sameWinding(over, under, circles));
  EXPECT_FALSE(detail::sameWinding(under, over_wide, circles));
  // Above the small circle too: the loop with `over` encloses the small circle only.
  EXPECT_FALSE(detail::sameWinding(over, over_both, circles));
  EXPECT_FALSE(detail::sameWinding(under, over_both, circles));
  // Only the big circle: over_both and over are alike around it.
  EXPECT_TRUE(detail::sameWinding(over, over_both, {circles[0]}));
  // A circle outside both corridors' box does not matter.
  EXPECT_TRUE(detail::sameWinding(over, over_wide, {{5.0, 5.0, 1.0}}));
}

// The lattice decided once per map (LatticeEdges) is the lattice roadmapPath decides as it
// goes: same free nodes and edges (every decided edge re-checked exactly from both ends), same
// roadmap paths; PreparedMap::build decides the base resolution's lattice.
TEST(FreeSpaceGrid, LatticeDecidedOnceIsTheLazyLattice) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int moves[16][2] = {{1, 0},   {-1, 0},  {0, 1},  {0, -1}, {1, 1},  {1, -1},
                            {-1, 1},  {-1, -1}, {2, 1},  {1, 2},  {-1, 2}, {-2, 1},
                            {-2, -1}, {-1, -2}, {1, -2}, {2, -1}};
  int paths = 0, free_edges = 0;
  for (int map_k = 0; map_k < 6; ++map_k) {
    ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}}, {}};
    for (int k = 0; k < 150; ++k) space.circles.push_back({u(rng), u(rng), 0.01 + 0.04 * u(rng)});
    CircleIndex index(space, 1e-9);
    for (int n : {32, 64}) {
      detail::FreeSpaceGrid g(space, n, 1e-9);
      const detail::LatticeEdges edges(g, index);
      for (int j = 0; j < g.ny(); ++j) {
        for (int i = 0; i < g.nx(); ++i) {
          const std::size_t c = g.index(i, j);
          const bool node = g.underFree(c) || index.pointFree(g.centre(i, j));
          ASSERT_EQ(edges.nodeFree(c), node);
          for (int k = 0; k < 16; ++k) {
            const int a = i + moves[k][0], b = j + moves[k][1];
            const bool bit = (edges.moves(c) >> k) & 1u;
            if (a < 0 || b < 0 || a >= g.nx() || b >= g.ny() || !node) {
              EXPECT_FALSE(bit);
              continue;
            }
            const bool target = g.underFree(g.index(a, b)) || index.pointFree(g.centre(a, b));
            const bool exact = target && index.segmentFree(g.centre(i, j), g.centre(a, b)) &&
                               index.segmentFree(g.centre(a, b), g.centre(i, j));
            // A free box implies an exactly free segment; the converse need not hold.
            if (bit) {
              EXPECT_TRUE(exact) << "cell " << i << "," << j << " move " << k;
              ++free_edges;
            } else {
              EXPECT_FALSE(exact) << "cell " << i << "," << j << " move " << k;
            }
          }
        }
      }
      for (int q = 0; q < 10; ++q) {
        const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
        if (!index.pointFree(a) || !index.pointFree(b)) continue;
        StatusCode sc1 = StatusCode::Ok, sc2 = StatusCode::Ok;
        const auto lazy = detail::roadmapPath(g, index, a, b, StopCondition{}, sc1);
        const auto pre = detail::roadmapPath(g, index, a, b, StopCondition{}, sc2, &edges);
        ASSERT_EQ(lazy.has_value(), pre.has_value());
        if (lazy) {
          EXPECT_EQ(*lazy, *pre);
          ++paths;
        }
      }
    }
  }
  EXPECT_GT(paths, 30);
  EXPECT_GT(free_edges, 10000);
  const Family& f = family("paper-200-s1");
  const detail::RoadmapCache& cache = *detail::PreparedMapAccess::data(*f.map).roadmaps;
  EXPECT_NE(cache.edges(cache.baseResolution()), nullptr);
  EXPECT_EQ(cache.edges(96), nullptr);
}

// The reach memo of the refinement levels (RoadmapCache::knownApart / recordReach): an
// exhausted search records what it reached, later queries starting there skip the search,
// and every answer is the one a search without the memo gives. A closed ring of circles
// makes a pocket whose lattice component no search from inside leaves.
TEST(FreeSpaceGrid, ReachMemoAnswersWhatTheSearchAnswers) {
  ConfigSpace ring{{{0.0, 0.0}, {1.0, 1.0}}, {}};
  for (int k = 0; k < 24; ++k) {
    const double t = 2.0 * std::numbers::pi * k / 24.0;
    ring.circles.push_back({0.5 + 0.25 * std::cos(t), 0.5 + 0.25 * std::sin(t), 0.05});
  }
  {
    const CircleIndex index(ring, 1e-9);
    const detail::RoadmapCache cache(ring, 1e-9);
    const auto g = cache.grid(64);
    const detail::ReachMemo memo{&cache, 64};
    const Vec2 in1{0.45, 0.5}, in2{0.55, 0.58}, out{0.05, 0.05};
    StatusCode sc = StatusCode::Ok;
    const std::size_t bytes0 = cache.heapBytes();
    EXPECT_FALSE(detail::roadmapPath(*g, index, in1, out, StopCondition{}, sc, nullptr,
                                     tuning::kLatticeHeuristicWeight, memo));
    EXPECT_GT(cache.heapBytes(), bytes0);  // the pocket's component is recorded
    int i, j;
    g->cellOf(in2, i, j);
    const std::size_t c_in2 = g->index(i, j);
    g->cellOf(out, i, j);
    const std::size_t c_out = g->index(i, j);
    EXPECT_TRUE(cache.knownApart(64, c_in2, c_out));
    EXPECT_FALSE(cache.knownApart(64, c_out, c_in2));  // the outside was never searched
    EXPECT_FALSE(cache.knownApart(32, c_in2, c_out));  // another resolution knows nothing
    EXPECT_FALSE(detail::roadmapPath(*g, index, in2, out, StopCondition{}, sc, nullptr,
                                     tuning::kLatticeHeuristicWeight, memo));
    const auto inside = detail::roadmapPath(*g, index, in2, in1, StopCondition{}, sc, nullptr,
                                            tuning::kLatticeHeuristicWeight, memo);
    ASSERT_TRUE(inside);
    EXPECT_EQ(*inside, *detail::roadmapPath(*g, index, in2, in1, StopCondition{}, sc));
  }
  // Random maps, random queries in sequence: with and without the memo the same answers.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int apart = 0, found = 0;
  for (int map_k = 0; map_k < 4; ++map_k) {
    ConfigSpace space = ring;
    for (int k = 0; k < 120; ++k) space.circles.push_back({u(rng), u(rng), 0.01 + 0.05 * u(rng)});
    const CircleIndex index(space, 1e-9);
    const detail::RoadmapCache cache(space, 1e-9);
    for (int n : {32, 64}) {
      const auto g = cache.grid(n);
      for (int q = 0; q < 40; ++q) {
        const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
        if (!index.pointFree(a) || !index.pointFree(b)) continue;
        StatusCode sc1 = StatusCode::Ok, sc2 = StatusCode::Ok;
        const auto plain = detail::roadmapPath(*g, index, a, b, StopCondition{}, sc1);
        const auto memo =
            detail::roadmapPath(*g, index, a, b, StopCondition{}, sc2, nullptr,
                                tuning::kLatticeHeuristicWeight, detail::ReachMemo{&cache, n});
        ASSERT_EQ(plain.has_value(), memo.has_value()) << "map " << map_k << " query " << q;
        if (plain) {
          EXPECT_EQ(*plain, *memo);
          ++found;
        } else {
          ++apart;
        }
      }
    }
  }
  EXPECT_GT(apart, 20);
  EXPECT_GT(found, 25);
}

// The caches a map's queries fill after build stay within the bound the map reports when it
// is built (what a registry counts at upload): every refinement grid up to 2 kMaxRoadmapCells
// built and a reach memo recorded at every memo resolution, as refining queries would.
TEST(PreparedMap, QueriesNeverGrowTheCachesBeyondTheUploadTimeBound) {
  Map m;
  m.name = "pocket";
  m.bounds = {{0.0, 0.0}, {1.0, 1.0}};
  for (int k = 0; k < 20; ++k) {  // a closed ring: its inside is a pocket
    const double t = 2.0 * std::numbers::pi * k / 20.0;
    m.circles.push_back({0.5 + 0.15 * std::cos(t), 0.5 + 0.15 * std::sin(t), 0.0245});
  }
  auto pm = PreparedMap::build(m);
  ASSERT_TRUE(pm.isOk()) << pm.status().toString();
  const PreparedMap& map = *pm.value();
  const detail::PreparedMapData& data = detail::PreparedMapAccess::data(map);
  const detail::RoadmapCache& cache = *data.roadmaps;
  const CircleIndex index = data.strategyIndex();
  const std::size_t held = cache.heapBytes();
  const std::size_t bound = map.lazyHeapBound();
  EXPECT_GT(bound, 0u);
  EXPECT_LT(bound, std::size_t{8} << 20);
  const Vec2 in{0.5, 0.52}, out{0.05, 0.05};
  for (int level = 2; level <= 2 * tuning::kMaxRoadmapCells; level *= 2) {
    const auto g = cache.grid(level);
    if (g->cells() <= detail::RoadmapCache::kReachMemoMaxCells) {
      StatusCode sc = StatusCode::Ok;
      EXPECT_FALSE(detail::roadmapPath(*g, index, in, out, StopCondition{}, sc, nullptr,
                                       tuning::kLatticeHeuristicWeight,
                                       detail::ReachMemo{&cache, level}));
    }
    EXPECT_LE(cache.heapBytes(), held + bound) << level << " cells per side";
    // What is left of the bound shrinks by what was allocated.
    EXPECT_LE(cache.heapBytes() + map.lazyHeapBound(), held + bound) << level;
  }
  // The memo did record (at 1024 cells per side it alone takes 2 MB).
  EXPECT_GT(cache.heapBytes(), held + (std::size_t{2} << 20));
}

// Small maps plan serially whatever executor is given (their tasks are too short to hand
// off); large ones use it. Same path either way.
class CountingExecutor final : public TaskExecutor {
 public:
  void runAll(std::vector<std::function<void()>>& tasks) override {
    ++batches;
    for (auto& t : tasks) t();
  }
  unsigned concurrency() const override { return 2; }
  int batches = 0;
};

TEST(RobustStrategy, SerialOnSmallMapsParallelOnLargeOnes) {
  for (const std::string name : {"paper-200-s1", "scale-20000-s1"}) {
    const Family& f = family(name);
    const bool large = f.map->space().circles.size() >= tuning::kParallelMinCircles;
    for (std::size_t q = 0; q < 3; ++q) {
      const PlanRequest req = requestFor(f, q);
      CountingExecutor counting;
      InlineExecutor inline_exec;
      const PlanResult a = plan(*f.map, req, StopCondition{}, counting);
      const PlanResult b = plan(*f.map, req, StopCondition{}, inline_exec);
      ASSERT_EQ(a.status, StatusCode::Ok) << name << " query " << q;
      EXPECT_EQ(a.path, b.path);
      if (large) {
        EXPECT_GT(counting.batches, 0) << name;
      } else {
        EXPECT_EQ(counting.batches, 0) << name;
      }
    }
  }
}

// Whichever thread runs which task and in which order, a large map's path is the serial one:
// the two-sided lattice searches hand their sides out in rounds (LatticeRounds), and an
// executor that runs every batch last task first, on two threads, changes nothing.
class ReversingExecutor final : public TaskExecutor {
 public:
  void runAll(std::vector<std::function<void()>>& tasks) override {
    ++batches;
    max_batch = std::max(max_batch, tasks.size());
    if (tasks.size() < 2) {
      for (auto& t : tasks) t();
      return;
    }
    // The last task on another thread while this one runs the rest backwards.
    std::thread other(tasks.back());
    for (std::size_t k = tasks.size() - 1; k-- > 0;) tasks[k]();
    other.join();
  }
  unsigned concurrency() const override { return 2; }
  int batches = 0;
  std::size_t max_batch = 0;
};

TEST(RobustStrategy, LargeMapPathDoesNotDependOnTaskOrderOrThread) {
  const Family& f = family("scale-20000-s1");
  for (std::size_t q = 0; q < 3; ++q) {
    ReversingExecutor reversing;
    InlineExecutor inline_exec;
    const PlanResult a = planWith(f, q, Strategy::Robust, reversing);
    const PlanResult b = planWith(f, q, Strategy::Robust, inline_exec);
    ASSERT_EQ(a.status, StatusCode::Ok) << "query " << q << ": " << a.message;
    EXPECT_EQ(a.path, b.path) << "query " << q;
    // The roadmap rounds alone are several batches of both levels' two sides.
    EXPECT_GT(reversing.batches, 4);
    EXPECT_GE(reversing.max_batch, 4u);
  }
}

// A large-map query keeps the executor warm from before its first batch until it returns,
// one scope per query; a small map opens none (it never uses the executor).
class WarmRecordingExecutor final : public TaskExecutor {
 public:
  void runAll(std::vector<std::function<void()>>& tasks) override {
    ++batches;
    if (open == 0) ++batches_outside;
    for (auto& t : tasks) t();
  }
  unsigned concurrency() const override { return 2; }
  int opened = 0, open = 0, batches = 0, batches_outside = 0;

 private:
  std::shared_ptr<void> openWarmScope() override {
    ++opened;
    ++open;
    return std::shared_ptr<void>(
        this, [](void* self) { --static_cast<WarmRecordingExecutor*>(self)->open; });
  }
};

TEST(RobustStrategy, LargeMapQueryKeepsTheExecutorWarmUntilItReturns) {
  for (const std::string name : {"paper-200-s1", "scale-20000-s1"}) {
    const Family& f = family(name);
    const bool large = f.map->space().circles.size() >= tuning::kParallelMinCircles;
    for (std::size_t q = 0; q < 3; ++q) {
      const PlanRequest req = requestFor(f, q);
      WarmRecordingExecutor rec;
      ASSERT_EQ(plan(*f.map, req, StopCondition{}, rec).status, StatusCode::Ok) << name << q;
      EXPECT_EQ(rec.open, 0) << name << " query " << q;
      EXPECT_EQ(rec.batches_outside, 0) << name << " query " << q;
      EXPECT_EQ(rec.opened, large && rec.batches > 0 ? 1 : 0) << name << " query " << q;
      if (large) {
        EXPECT_GT(rec.batches, 0) << name << " query " << q;
      }
    }
  }
  // With a real pool: no scope left open after the query, and the worker sleeps again.
  const Family& f = family("scale-20000-s1");
  WorkerPool pool(1);
  const PlanRequest req = requestFor(f, 0);
  ASSERT_EQ(plan(*f.map, req, StopCondition{}, pool).status, StatusCode::Ok);
  EXPECT_EQ(pool.warmScopes(), 0u);
  EXPECT_TRUE(hppm::test::eventually([&] { return pool.sleepingWorkers() == 1; }));
}

// A real pool (roadmap levels and legs on several threads, legs shortened in their tasks)
// gives the serial answer bit for bit, whichever thread ran which task.
TEST(RobustStrategy, PoolOfAnySizeGivesTheSerialPathOnALargeMap) {
  const Family& f = family("scale-20000-s1");
  ASSERT_GE(f.map->space().circles.size(), tuning::kParallelMinCircles);
  WorkerPool one(1), three(3);
  InlineExecutor serial;
  for (std::size_t q = 0; q < 4; ++q) {
    const PlanRequest req = requestFor(f, q);
    const PlanResult s = plan(*f.map, req, StopCondition{}, serial);
    ASSERT_EQ(s.status, StatusCode::Ok) << "query " << q << ": " << s.message;
    for (int round = 0; round < 2; ++round) {
      EXPECT_EQ(plan(*f.map, req, StopCondition{}, one).path, s.path) << "query " << q;
      EXPECT_EQ(plan(*f.map, req, StopCondition{}, three).path, s.path) << "query " << q;
    }
  }
}

// ------------------------------------------------------------------------------------
// Every family: valid paths within a generous factor of the optimum (quality regression
// guard, not a speed test).

void checkFamily(const std::string& name, Strategy s, double factor, double min_success) {
  const Family& f = family(name);
  WorkerPool pool(2);
  std::size_t solvable = 0, ok = 0;
  for (std::size_t q = 0; q < f.queries.queries.size(); ++q) {
    const PlanResult r = planWith(f, q, s, pool);
    if (f.optimum[q] < 0.0) continue;
    ++solvable;
    if (r.status != StatusCode::Ok) {
      ADD_FAILURE() << name << " query " << q << ": " << statusName(r.status) << " " << r.message;
      continue;
    }
    ++ok;
    const Query& qq = f.queries.queries[q];
    EXPECT_TRUE(validatePath(f.map->space(), r.path, qq.start, qq.goal).isOk()) << name << q;
    EXPECT_GE(r.length, f.optimum[q] * (1.0 - 1e-9)) << name << " query " << q;
    EXPECT_LE(r.length, factor * f.optimum[q]) << name << " query " << q;
    EXPECT_EQ(r.strategy, s);
  }
  EXPECT_GE(static_cast<double>(ok), min_success * static_cast<double>(solvable)) << name;
}

TEST(RobustStrategy, Paper200) {
  checkFamily("paper-200-s1", Strategy::Robust, 1.2, 1.0);
}
TEST(RobustStrategy, Paper2000) {
  checkFamily("paper-2000-s1", Strategy::Robust, 1.2, 1.0);
}
TEST(RobustStrategy, Scale20000) {
  checkFamily("scale-20000-s1", Strategy::Robust, 1.2, 1.0);
}
TEST(RobustStrategy, Narrow) {
  checkFamily("narrow-s1", Strategy::Robust, 1.2, 1.0);
}
TEST(RobustStrategy, EnclosedSolvable) {
  checkFamily("enclosed-s1", Strategy::Robust, 1.2, 1.0);
}

TEST(RobustStrategy, ScaledMapWithRobotRadius) {
  // The same scenario in metres, shifted, with a robot disk: strategies work in any frame.
  const Family& f = family("paper-200-s1");
  Map m = f.map->map();
  const double s = 40.0;
  const Vec2 off{-12.0, 7.5};
  m.bounds = {off + s * m.bounds.min, off + s * m.bounds.max};
  m.robot_radius = 0.1;
  for (Circle& c : m.circles) c = {off.x + s * c.x, off.y + s * c.y, s * c.r - 0.1};
  auto pm = PreparedMap::build(m);
  ASSERT_TRUE(pm.isOk()) << pm.status().toString();
  WorkerPool pool(2);
  for (std::size_t q = 0; q < 6; ++q) {
    const Vec2 a = off + s * f.queries.queries[q].start, b = off + s * f.queries.queries[q].goal;
    // Keep the end points inside the shrunk bounds.
    auto inside = [&](Vec2 p) {
      return Vec2{std::clamp(p.x, m.bounds.min.x + 0.1, m.bounds.max.x - 0.1),
                  std::clamp(p.y, m.bounds.min.y + 0.1, m.bounds.max.y - 0.1)};
    };
    PlanRequest req{inside(a), inside(b), {}};
    const PlanResult r = plan(*pm.value(), req, {}, pool);
    ASSERT_EQ(r.status, StatusCode::Ok) << "query " << q << ": " << r.message;
    EXPECT_TRUE(validatePath(pm.value()->space(), r.path, req.start, req.goal).isOk());
    EXPECT_LE(r.length, 1.2 * s * f.optimum[q] + 1.0) << "query " << q;
  }
}

TEST(RobustStrategy, IsTheDefault) {
  EXPECT_EQ(PlannerOptions{}.strategy, Strategy::Robust);
}

TEST(RobustStrategy, StraightSegmentWhenFree) {
  Map m;
  m.bounds = {{0.0, 0.0}, {1.0, 1.0}};
  m.circles = {{0.5, 0.9, 0.05}};
  auto pm = PreparedMap::build(m);
  ASSERT_TRUE(pm.isOk());
  InlineExecutor ex;
  const PlanResult r = plan(*pm.value(), {{0.1, 0.1}, {0.9, 0.2}, {}}, {}, ex);
  ASSERT_EQ(r.status, StatusCode::Ok) << r.message;
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_DOUBLE_EQ(r.length, distance({0.1, 0.1}, {0.9, 0.2}));
}

TEST(PaperStrategy, SolvesTheMainDiagonalOfPaper200And2000) {
  for (const char* name : {"paper-200-s1", "paper-2000-s1"}) {
    const Family& f = family(name);
    WorkerPool pool(2);
    const PlanResult r = planWith(f, 0, Strategy::Paper, pool);
    ASSERT_EQ(r.status, StatusCode::Ok) << name << ": " << r.message;
    EXPECT_EQ(r.strategy, Strategy::Paper);
    const Query& q = f.queries.queries[0];
    EXPECT_TRUE(validatePath(f.map->space(), r.path, q.start, q.goal).isOk());
    EXPECT_LE(r.length, 2.0 * f.optimum[0]);
    EXPECT_GT(r.steps, 0u);
    // One submap per (segment, variant); segments >= 3 (at least two auxiliary points).
    EXPECT_GE(r.submaps.size(), 3u * 4u);
    for (const SubmapStats& s : r.submaps) {
      EXPECT_LT(s.obstacles, f.map->space().circles.size()) << "local maps must be local";
    }
  }
}

TEST(PaperStrategy, MostQueriesOfPaper200Succeed) {
  const Family& f = family("paper-200-s1");
  WorkerPool pool(2);
  std::size_t ok = 0;
  for (std::size_t q = 0; q < f.queries.queries.size(); ++q) {
    const PlanResult r = planWith(f, q, Strategy::Paper, pool);
    if (r.status == StatusCode::Ok) {
      ++ok;
      const Query& qq = f.queries.queries[q];
      EXPECT_TRUE(validatePath(f.map->space(), r.path, qq.start, qq.goal).isOk());
    } else {
      EXPECT_FALSE(r.message.empty());
      EXPECT_TRUE(r.path.empty());
    }
  }
  EXPECT_GE(ok, f.queries.queries.size() * 2 / 3);
}

// ------------------------------------------------------------------------------------
// Auxiliary points (eqs. 17-18) and local confined maps

TEST(AuxPoints, NewtonRaphsonLandsInFreeSpaceOnTheDirectLine) {
  ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}},
                    {{0.3, 0.3, 0.08}, {0.52, 0.5, 0.1}, {0.7, 0.72, 0.05}, {0.45, 0.42, 0.06}}};
  CircleIndex index(space, 1e-9);
  const Vec2 a{0.0, 0.0}, b{1.0, 1.0};
  for (double grow : {0.0, 0.5}) {
    const auto pts = detail::auxPointsNewton(index, a, b, 5, 0.02, grow);
    ASSERT_FALSE(pts.empty());
    bool some_moved = false;
    double last_t = 0.0;
    for (const auto& ap : pts) {
      EXPECT_TRUE(isFree(space, ap.p)) << ap.p.x << "," << ap.p.y;
      // DT = 0 (eq. 18, scaled by a - x0): on the direct line up to rounding.
      const double dt = (b.y - a.y) * (ap.p.x - a.x) - (b.x - a.x) * (ap.p.y - a.y);
      EXPECT_LT(std::abs(dt), 1e-9);
      EXPECT_GT(ap.t, last_t);
      EXPECT_LT(ap.t, 1.0);
      last_t = ap.t;
      some_moved |= ap.iterations > 0;
    }
    EXPECT_TRUE(some_moved) << "seeds at t = 1/3 and 1/2 lie inside circles";
  }
}

TEST(AuxPoints, ClearanceMarginKeepsPointsOffTheRim) {
  // Where the grown circles leave room on the line, points keep grow * r from the circle.
  ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}}, {{0.45, 0.45, 0.1}}};
  CircleIndex index(space, 0.0);
  const auto pts = detail::auxPointsNewton(index, {0.0, 0.0}, {1.0, 1.0}, 1, 0.02, 0.5);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_GT(distance(pts[0].p, {0.45, 0.45}), 0.15 - 1e-12);
  EXPECT_GT(pts[0].iterations, 0);
}

TEST(AuxPoints, SeedOnACircleCentreIsPushedOutAlongTheLine) {
  // The seed at t = 1/2 sits exactly on the centre (singular Jacobian).
  ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}}, {{0.5, 0.5, 0.1}}};
  CircleIndex index(space, 0.0);
  const auto pts = detail::auxPointsNewton(index, {0.0, 0.0}, {1.0, 1.0}, 1, 0.02, 0.0);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_TRUE(isFree(space, pts[0].p));
  EXPECT_NEAR(pts[0].p.x, pts[0].p.y, 1e-12);
  EXPECT_GT(pts[0].iterations, 0);
}

TEST(LocalMap, ContainsExactlyTheObstaclesOfTheRegion) {
  const Family& f = family("paper-2000-s1");
  const ConfigSpace& space = f.map->space();
  CircleIndex index(space, 0.0);
  const Bounds roi = detail::legRegion({0.3, 0.2}, {0.45, 0.4}, 0.05, space.bounds);
  EXPECT_DOUBLE_EQ(roi.min.x, 0.25);
  EXPECT_DOUBLE_EQ(roi.max.y, 0.45);
  const auto ids = detail::circlesInRegion(index, roi);
  std::vector<std::uint32_t> brute;
  for (std::uint32_t k = 0; k < space.circles.size(); ++k) {
    const Circle& c = space.circles[k];
    const double dx = c.x - std::clamp(c.x, roi.min.x, roi.max.x);
    const double dy = c.y - std::clamp(c.y, roi.min.y, roi.max.y);
    if (dx * dx + dy * dy <= c.r * c.r) brute.push_back(k);
  }
  EXPECT_EQ(ids, brute);
  EXPECT_GT(ids.size(), 10u);
  EXPECT_LT(ids.size(), space.circles.size() / 4);
}

TEST(LocalMap, WallsKeepTheLegInsideItsRegion) {
  const Family& f = family("paper-200-s1");
  const ConfigSpace& space = f.map->space();
  CircleIndex index(space, 1e-9);
  // Legs between free points, each confined to its region.
  const auto aux = detail::auxPointsNewton(index, {0.0, 0.0}, {1.0, 1.0}, 4);
  Polyline pts{{0.0, 0.0}};
  for (const auto& ap : aux) pts.push_back(ap.p);
  pts.push_back({1.0, 1.0});
  std::vector<detail::LegTask> tasks;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    detail::LegTask t;
    t.a = pts[k - 1];
    t.b = pts[k];
    t.roi = detail::legRegion(t.a, t.b, 0.2 * distance(t.a, t.b) + 0.02, space.bounds);
    tasks.push_back(t);
  }
  InlineExecutor ex;
  const auto out =
      detail::runLegs(detail::PreparedMapAccess::data(*f.map), index, tasks, {}, {}, ex);
  ASSERT_EQ(out.size(), tasks.size());
  std::size_t ok = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].obstacles, detail::circlesInRegion(index, tasks[k].roi).size());
    for (const Vec2& p : out[k].track.points) {
      EXPECT_TRUE(tasks[k].roi.contains(p))
          << "leg " << k << " left its region at " << p.x << ", " << p.y;
    }
    if (out[k].usable()) ++ok;
  }
  EXPECT_GE(ok, 1u);
}

// ------------------------------------------------------------------------------------
// Shortening

TEST(Shortening, KeepsEndpointsValidityAndNeverGrows) {
  const Family& f = family("paper-200-s1");
  const ConfigSpace& space = f.map->space();
  CircleIndex index(space, 1e-9);
  detail::FreeSpaceGrid grid(space, 128, 1e-9);
  StatusCode sc;
  const auto rm = detail::roadmapPath(grid, index, {0.0, 0.0}, {1.0, 1.0}, {}, sc);
  ASSERT_TRUE(rm.has_value());
  EXPECT_TRUE(validatePath(space, *rm, {0.0, 0.0}, {1.0, 1.0}).isOk());
  const Polyline s = detail::shortenPath(*rm, index, {});
  EXPECT_TRUE(validatePath(space, s, {0.0, 0.0}, {1.0, 1.0}).isOk());
  EXPECT_LE(polylineLength(s), polylineLength(*rm));
  EXPECT_LT(s.size(), rm->size());
  EXPECT_LE(polylineLength(s), 1.05 * f.optimum[0]);
}

// The galloping shortcut (O(log jump) checks per kept vertex): a dense polyline along a free
// straight line collapses to its end points; around an obstacle the result stays exactly
// free, keeps the end points, never grows, and keeps only vertices of the input.
TEST(Shortening, ShortcutGallopsToTheFarthestVisibleVertex) {
  ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}}, {{0.5, 0.5, 0.1}}};
  const CircleIndex index(space, 1e-9);
  Polyline straight;
  for (int k = 0; k <= 1000; ++k) straight.push_back({0.05 + 0.0009 * k, 0.1});
  EXPECT_EQ(detail::shortcutPath(straight, index), (Polyline{straight.front(), straight.back()}));
  // Half a circle of radius 0.2 around the obstacle, 2001 points, from (0.3, 0.5) to (0.7, 0.5).
  Polyline arc;
  for (int k = 0; k <= 2000; ++k) {
    const double t = std::numbers::pi * (1.0 - k / 2000.0);
    arc.push_back({0.5 + 0.2 * std::cos(t), 0.5 + 0.2 * std::sin(t)});
  }
  std::vector<std::size_t> kept;
  const Polyline cut = detail::shortcutPath(arc, index, &kept);
  ASSERT_GE(cut.size(), 3u);  // the chord through the obstacle is blocked
  ASSERT_EQ(kept.size(), cut.size());
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), arc.size() - 1);
  for (std::size_t k = 0; k < cut.size(); ++k) {
    EXPECT_EQ(cut[k], arc[kept[k]]);
    if (k > 0) {
      EXPECT_LT(kept[k - 1], kept[k]);
    }
  }
  EXPECT_EQ(cut.front(), arc.front());
  EXPECT_EQ(cut.back(), arc.back());
  EXPECT_TRUE(validatePath(space, cut, arc.front(), arc.back()).isOk());
  EXPECT_LT(polylineLength(cut), polylineLength(arc));
  for (const Vec2& v : cut) EXPECT_NE(std::find(arc.begin(), arc.end(), v), arc.end());
  // Chords of 0.2 x 2 sin(theta / 2) stay outside the r = 0.1 disk while theta < 120 degrees:
  // the greedy cut needs at most a handful of vertices, not hundreds.
  EXPECT_LE(cut.size(), 5u);
}

// A path joined from pieces each shortened with its ends fixed (the robust legs on large
// maps): relaxing from the joints only, in windows around them run as one batch, gives a
// valid path, shorter than the joined one (the joints moved), as short as shortening the
// whole path again, and the same path whichever thread runs which window in which order.
TEST(Shortening, JointsOnlyShortensAsWellAsTheWholePath) {
  const Family& f = family("paper-200-s1");
  const ConfigSpace& space = f.map->space();
  const CircleIndex index(space, 1e-9);
  detail::FreeSpaceGrid grid(space, 128, 1e-9);
  StatusCode sc;
  const Vec2 a{0.0, 0.0}, b{1.0, 1.0};
  const auto rm = detail::roadmapPath(grid, index, a, b, {}, sc);
  ASSERT_TRUE(rm.has_value());
  ASSERT_GE(rm->size(), 30u);
  Polyline joined{rm->front()};
  std::vector<std::size_t> joints{0};
  for (std::size_t i = 0; i + 1 < rm->size();) {
    const std::size_t j = std::min(i + 6, rm->size() - 1);
    const Polyline piece =
        detail::shortenPath(Polyline(rm->begin() + static_cast<std::ptrdiff_t>(i),
                                     rm->begin() + static_cast<std::ptrdiff_t>(j) + 1),
                            index, {});
    joined.insert(joined.end(), piece.begin() + 1, piece.end());
    joints.push_back(joined.size() - 1);
    i = j;
  }
  ASSERT_GE(joints.size(), 5u);
  InlineExecutor serial;
  ReversingExecutor reversing;
  const Polyline s = detail::shortenJoints(joined, joints, index, {}, serial);
  EXPECT_EQ(detail::shortenJoints(joined, joints, index, {}, reversing), s);
  EXPECT_EQ(reversing.max_batch, joints.size() - 2);  // one window per interior joint
  EXPECT_TRUE(validatePath(space, s, a, b).isOk());
  EXPECT_LT(polylineLength(s), 0.997 * polylineLength(joined));  // 1.4542 vs 1.4619
  EXPECT_LE(polylineLength(s), 1.001 * polylineLength(detail::shortenPath(joined, index, {})));
  EXPECT_LE(polylineLength(s), 1.05 * f.optimum[0]);
}

// A robust leg whose straight segment is exactly free is that segment (steps 0, no curve),
// the others are HPPM curves: on paper-200 both kinds occur, and the result is the same
// valid path for any executor.
TEST(RobustStrategy, LegsWithAFreeSegmentAreThatSegment) {
  const Family& f = family("paper-200-s1");
  InlineExecutor serial;
  std::size_t straight = 0, traced = 0;
  for (std::size_t q = 0; q < f.queries.queries.size(); ++q) {
    if (f.optimum[q] < 0.0) continue;
    const PlanResult r = planWith(f, q, Strategy::Robust, serial);
    ASSERT_EQ(r.status, StatusCode::Ok) << "query " << q << ": " << r.message;
    if (r.submaps.size() < 2) continue;  // A-B itself was free
    for (const SubmapStats& s : r.submaps) {
      if (s.steps == 0) {
        ASSERT_EQ(s.status, StatusCode::Ok) << "query " << q;
        EXPECT_DOUBLE_EQ(s.length, distance(s.start, s.goal)) << "query " << q;
        EXPECT_TRUE(CircleIndex(f.map->space(), 1e-9).segmentFree(s.start, s.goal));
        ++straight;
      } else {
        ++traced;
      }
    }
  }
  EXPECT_GT(straight, 0u);
  EXPECT_GT(traced, 0u);
}

// ------------------------------------------------------------------------------------
// Seeded randomized property: on dense random maps every answer is a valid path or a
// correct no_path (an independent fine lattice search must find nothing), never Failed.

TEST(RobustProperty, RandomDenseMapsGiveValidPathsOrCorrectNoPath) {
  const char* env = std::getenv("HPPM_PROPERTY_CASES");
  const int cases = env != nullptr ? std::max(1, std::atoi(env)) : 40;
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  auto uniform = [&](double lo, double hi) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  WorkerPool pool(2);
  int ok = 0, no_path = 0;
  for (int c = 0; c < cases; ++c) {
    Map m;
    m.bounds = {{0.0, 0.0}, {1.0, 1.0}};
    const int n = static_cast<int>(uniform(20, 90));
    for (int k = 0; k < n; ++k) {
      m.circles.push_back({uniform(0.0, 1.0), uniform(0.0, 1.0), uniform(0.03, 0.13)});
    }
    auto pm = PreparedMap::build(m);
    ASSERT_TRUE(pm.isOk());
    const ConfigSpace& space = pm.value()->space();
    Vec2 a, b;
    do a = {uniform(0.0, 1.0), uniform(0.0, 1.0)};
    while (!isFree(space, a));
    do b = {uniform(0.0, 1.0), uniform(0.0, 1.0)};
    while (!isFree(space, b));
    const PlanResult r = plan(*pm.value(), {a, b, {}}, {}, pool);
    if (r.status == StatusCode::Ok) {
      ++ok;
      EXPECT_TRUE(validatePath(space, r.path, a, b).isOk()) << "case " << c;
    } else {
      ASSERT_EQ(r.status, StatusCode::NoPath) << "case " << c << ": " << r.message;
      ++no_path;
      CircleIndex index(space, 0.0);
      detail::FreeSpaceGrid g(space, 512, 0.0);
      StatusCode sc;
      EXPECT_FALSE(detail::roadmapPath(g, index, a, b, {}, sc).has_value())
          << "case " << c << ": no_path claimed but a fine roadmap connects start and goal";
    }
  }
  EXPECT_GT(ok, 0);
  RecordProperty("ok", ok);
  RecordProperty("no_path", no_path);
}

// ------------------------------------------------------------------------------------
// Determinism, deadline, cancel

TEST(Strategies, DeterministicAcrossExecutors) {
  for (const char* name : {"paper-200-s1", "paper-2000-s1"}) {
    const Family& f = family(name);
    for (Strategy s : {Strategy::Robust, Strategy::Paper}) {
      for (std::size_t q : {std::size_t{0}, std::size_t{3}}) {
        InlineExecutor inl;
        WorkerPool pool(2);
        const PlanResult r1 = planWith(f, q, s, inl);
        const PlanResult r2 = planWith(f, q, s, pool);
        ASSERT_EQ(r1.status, r2.status) << name << " q" << q;
        ASSERT_EQ(r1.path.size(), r2.path.size()) << name << " q" << q;
        for (std::size_t k = 0; k < r1.path.size(); ++k) {
          ASSERT_EQ(r1.path[k].x, r2.path[k].x);
          ASSERT_EQ(r1.path[k].y, r2.path[k].y);
        }
        EXPECT_EQ(r1.steps, r2.steps);
        EXPECT_EQ(r1.submaps.size(), r2.submaps.size());
      }
    }
  }
}

TEST(Strategies, DeadlineAndCancelAreHonoured) {
  const Family& f = family("scale-20000-s1");
  WorkerPool pool(2);
  for (Strategy s : {Strategy::Robust, Strategy::Paper}) {
    const PlanResult late =
        planWith(f, 0, s, pool, StopCondition::after(std::chrono::nanoseconds(0)));
    EXPECT_EQ(late.status, StatusCode::Timeout) << strategyName(s) << ": " << late.message;
    EXPECT_TRUE(late.path.empty());
    CancelToken token;
    token.cancel();
    const PlanResult cancelled =
        planWith(f, 0, s, pool, StopCondition(StopCondition::Clock::time_point::max(), token));
    EXPECT_EQ(cancelled.status, StatusCode::Cancelled) << strategyName(s);
    EXPECT_TRUE(cancelled.path.empty());
  }
}

}  // namespace
}  // namespace hppm::common
