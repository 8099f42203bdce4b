// Unit tests of the two-sided lattice search (detail::LatticeRounds, strategy_grid.hpp): the
// same answer whichever thread runs which side and in which order, exactly free lattice paths
// near the lattice optimum, the connectivity the one-sided search finds, no_path and stops.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "hppm/common/geometry.hpp"
#include "hppm/common/stop_condition.hpp"
#include "hppm/common/tuning.hpp"
#include "numerics/spatial_grid.hpp"
#include "strategies/strategy_grid.hpp"

namespace hppm::common {
namespace {

using detail::CircleIndex;
using detail::LatticeRounds;

// How a test drives the rounds: both sides on this thread in either order, or side 1 on a
// second thread while this one runs side 0.
enum class Drive { Forward, Backward, TwoThreads };

struct Answer {
  std::optional<Polyline> path;
  StatusCode stop_code = StatusCode::Ok;
  int rounds = 0;
};

Answer runRounds(const detail::FreeSpaceGrid& g, const CircleIndex& index, Vec2 a, Vec2 b,
                 const detail::LatticeEdges* edges, Drive drive, std::size_t pops,
                 const StopCondition& stop = {}, double weight = tuning::kLatticeHeuristicWeight) {
  LatticeRounds search(g, index, a, b, edges, weight);
  Answer out;
  while (!search.finished()) {
    switch (drive) {
      case Drive::Forward:
        search.advance(0, pops);
        search.advance(1, pops);
        break;
      case Drive::Backward:
        search.advance(1, pops);
        search.advance(0, pops);
        break;
      case Drive::TwoThreads: {
        std::thread other([&] { search.advance(1, pops); });
        search.advance(0, pops);
        other.join();
        break;
      }
    }
    search.settle(stop);
    ++out.rounds;
  }
  out.path = search.path();
  out.stop_code = search.stopCode();
  return out;
}

ConfigSpace randomMap(std::mt19937_64& rng, int circles) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ConfigSpace space{{{0.0, 0.0}, {1.0, 1.0}}, {}};
  for (int k = 0; k < circles; ++k) space.circles.push_back({u(rng), u(rng), 0.01 + 0.04 * u(rng)});
  return space;
}

TEST(LatticeRounds, SameAnswerOnOneThreadOrTwoInAnyOrder) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int paths = 0, long_searches = 0;
  for (int map_k = 0; map_k < 4; ++map_k) {
    const ConfigSpace space = randomMap(rng, 180);
    const CircleIndex index(space, 1e-9);
    for (int n : {48, 128}) {
      const detail::FreeSpaceGrid g(space, n, 1e-9);
      const detail::LatticeEdges edges(g, index);
      for (int q = 0; q < 30; ++q) {
        const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
        if (!index.pointFree(a) || !index.pointFree(b)) continue;
        // The lattice decided in advance and the one decided as the sides go.
        for (const detail::LatticeEdges* e :
             {&edges, static_cast<const detail::LatticeEdges*>(nullptr)}) {
          // Small rounds: many of them, so that the sides really interleave.
          const Answer fwd = runRounds(g, index, a, b, e, Drive::Forward, 16);
          const Answer bwd = runRounds(g, index, a, b, e, Drive::Backward, 16);
          const Answer two = runRounds(g, index, a, b, e, Drive::TwoThreads, 16);
          ASSERT_EQ(fwd.path.has_value(), bwd.path.has_value());
          ASSERT_EQ(fwd.path.has_value(), two.path.has_value());
          EXPECT_EQ(fwd.stop_code, StatusCode::Ok);
          EXPECT_EQ(two.stop_code, StatusCode::Ok);
          EXPECT_EQ(fwd.rounds, bwd.rounds);
          EXPECT_EQ(fwd.rounds, two.rounds);
          long_searches += fwd.rounds >= 5;
          if (!fwd.path) continue;
          EXPECT_EQ(*fwd.path, *bwd.path) << "map " << map_k << " n " << n << " query " << q;
          EXPECT_EQ(*fwd.path, *two.path) << "map " << map_k << " n " << n << " query " << q;
          ++paths;
        }
      }
    }
  }
  EXPECT_GT(paths, 120);
  EXPECT_GT(long_searches, 60);
}

// Every answer is an exactly free polyline from a to b through lattice cell centres, found
// exactly when the one-sided search finds one, and no longer than w^2 times the lattice
// optimum (the one-sided search at weight 1): the stop rule allows w over the least open f,
// which is itself within w of the optimum.
TEST(LatticeRounds, PathsAreExactlyFreeAndNearTheLatticeOptimum) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double w = tuning::kLatticeHeuristicWeight;
  int paths = 0, apart = 0;
  double worst = 0.0;
  for (int map_k = 0; map_k < 6; ++map_k) {
    const ConfigSpace space = randomMap(rng, 220);
    const CircleIndex index(space, 1e-9);
    for (int n : {64, 128}) {
      const detail::FreeSpaceGrid g(space, n, 1e-9);
      const detail::LatticeEdges edges(g, index);
      for (int q = 0; q < 50; ++q) {
        const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
        if (!index.pointFree(a) || !index.pointFree(b)) continue;
        const Answer two = runRounds(g, index, a, b, &edges, Drive::Forward, 64);
        StatusCode sc = StatusCode::Ok;
        const auto optimal = detail::roadmapPath(g, index, a, b, StopCondition{}, sc, &edges, 1.0);
        ASSERT_EQ(two.path.has_value(), optimal.has_value()) << "map " << map_k << " query " << q;
        if (!two.path) {
          ++apart;
          continue;
        }
        const Polyline& p = *two.path;
        ASSERT_GE(p.size(), 2u);
        EXPECT_EQ(p.front(), a);
        EXPECT_EQ(p.back(), b);
        for (std::size_t k = 1; k < p.size(); ++k) {
          EXPECT_TRUE(index.segmentFree(p[k - 1], p[k])) << "segment " << k;
        }
        for (std::size_t k = 1; k + 1 < p.size(); ++k) {
          int i, j;
          g.cellOf(p[k], i, j);
          EXPECT_EQ(p[k], g.centre(i, j)) << "vertex " << k << " is not a cell centre";
        }
        const double ratio = polylineLength(p) / polylineLength(*optimal);
        EXPECT_LE(ratio, w * w + 1e-9) << "map " << map_k << " n " << n << " query " << q;
        worst = std::max(worst, ratio);
        ++paths;
      }
    }
  }
  EXPECT_GT(paths, 80);
  EXPECT_GT(apart, 0);  // some ends lie in pockets the lattice does not connect
  RecordProperty("worst_length_over_lattice_optimum", std::to_string(worst));
}

// Ends the lattice does not connect: no path and no stop; a search stopped by its deadline
// reports Timeout, and a cancelled one Cancelled, at the next settle().
TEST(LatticeRounds, NoPathBetweenSeparatedEndsAndStopsAreReported) {
  ConfigSpace ring{{{0.0, 0.0}, {1.0, 1.0}}, {}};
  for (int k = 0; k < 24; ++k) {
    const double t = 2.0 * std::numbers::pi * k / 24.0;
    ring.circles.push_back({0.5 + 0.25 * std::cos(t), 0.5 + 0.25 * std::sin(t), 0.05});
  }
  const CircleIndex index(ring, 1e-9);
  const detail::FreeSpaceGrid g(ring, 64, 1e-9);
  const detail::LatticeEdges edges(g, index);
  const Vec2 in{0.45, 0.5}, out{0.05, 0.05}, far{0.95, 0.9};
  for (const Drive d : {Drive::Forward, Drive::TwoThreads}) {
    const Answer apart = runRounds(g, index, in, out, &edges, d, 32);
    EXPECT_FALSE(apart.path);
    EXPECT_EQ(apart.stop_code, StatusCode::Ok);
    const Answer outside = runRounds(g, index, out, far, &edges, d, 32);
    ASSERT_TRUE(outside.path);
    EXPECT_GT(outside.rounds, 3);
  }
  const Answer late = runRounds(g, index, out, far, &edges, Drive::Forward, 1,
                                StopCondition::after(std::chrono::nanoseconds(0)));
  EXPECT_FALSE(late.path);
  EXPECT_EQ(late.stop_code, StatusCode::Timeout);
  EXPECT_EQ(late.rounds, 1);
  CancelToken token;
  token.cancel();
  const Answer cancelled = runRounds(g, index, out, far, &edges, Drive::TwoThreads, 1,
                                     StopCondition(StopCondition::Clock::time_point::max(), token));
  EXPECT_FALSE(cancelled.path);
  EXPECT_EQ(cancelled.stop_code, StatusCode::Cancelled);
  // An end with no free lattice node in reach: finished before any round, no path.
  ConfigSpace blocked{{{0.0, 0.0}, {1.0, 1.0}}, {{0.5, 0.5, 0.2}}};
  const CircleIndex bindex(blocked, 1e-9);
  const detail::FreeSpaceGrid bg(blocked, 8, 1e-9);
  LatticeRounds none(bg, bindex, {0.5, 0.5}, {0.05, 0.05}, nullptr, 1.0);
  EXPECT_TRUE(none.finished());
  EXPECT_FALSE(none.path());
}

}  // namespace
}  // namespace hppm::common
