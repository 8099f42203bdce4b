// Robust strategy ("beyond the paper: complete and honest").
//
// 1. The straight segment A -> B, checked exactly: when free it is the optimum.
// 2. Free-space grids (strategy_grid.hpp). The over-approximation's components first,
//    labelled once per map at the base resolution (and twice it when coarse) by
//    PreparedMap::build: if start and goal lie in different over-approximated components they
//    provably lie in different free components -> NoPath naming the circles of the
//    separating chain, at the cost of one label comparison. Then the exact lattice A* (roadmap;
//    its lattice decided once per map, LatticeEdges) at the base resolution and half it, and at
//    twice it when those two disagree (different homotopy classes, sameWinding, with lengths
//    more than kFineLevelAgreement apart, or one found none; that third opinion on the class
//    is a greedy search, kFineLatticeHeuristicWeight; on maps of kParallelMinCircles or more
//    each level's search runs from both ends, LatticeRounds); each roadmap is shortcut (greedy
//    visibility, exact checks; tuning::kCorridorShortenPasses relaxation passes) into a corridor
//    and the shortest corridor picks the homotopy class. When no lattice connects the points: flood
//    fill again, refine the resolution, up to kMaxRoadmapCells; still undecided -> Failed, saying
//    so.
// 3. Auxiliary points are roadmap vertices about one leg length apart (leg length from the
//    obstacle density). A leg whose straight segment is exactly free is that segment; every
//    other leg is traced by HPPM on its local confined map, all legs in parallel (issue 9: on
//    paper-200 140 of 215 legs are straight, a third fewer instructions, same path quality); a
//    failed leg is split at its middle roadmap vertex and retried; as a last resort its roadmap
//    sub-polyline (exactly free lattice edges) is used, which the submap statistics and
//    failed_tracks report.
// 4. The assembled HPPM path is shortened (shortcut + vertex relaxation, exact checks) and
//    returned; the roadmap corridor stands in only for failed legs (step 3) or when the
//    assembly fails the exact check, both reported in failed_tracks (plan() runs the
//    independent validator last).
// Tasks (resolutions, legs) go to the executor only on maps of kParallelMinCircles or more;
// smaller maps run serially (same tasks, same order, same path). On those large maps each leg
// task also shortens its own curve, and step 4 relaxes only around the joints between the legs,
// in windows that run in parallel too (shortenJoints); the roadmap levels are handed out
// finest first (the caller takes the longest search).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "hppm/common/tuning.hpp"
#include "numerics/spatial_grid.hpp"
#include "planner/prepared_map_data.hpp"
#include "strategies/leg_rounds.hpp"
#include "strategies/strategies.hpp"
#include "strategies/strategy_aux.hpp"
#include "strategies/strategy_grid.hpp"
#include "strategies/strategy_legs.hpp"
#include "strategies/strategy_shorten.hpp"

namespace hppm::common::detail {

namespace {

bool exactlyFree(const CircleIndex& index, const Polyline& p) {
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (!index.segmentFree(p[k - 1], p[k])) return false;
  }
  return p.size() >= 2;
}

// A roadmap at one resolution: its path (exactly free lattice polyline) and that path
// shortened, the corridor.
struct Roadmap {
  int level = 0;
  std::optional<Polyline> path;
  Polyline corridor;
  StatusCode stop_code = StatusCode::Ok;
  double weight = tuning::kLatticeHeuristicWeight;
};

// The roadmap search of step 2 on one map, A -> B. Each refusal fills `res` (the final
// answer) and returns nullopt.
class RoadmapSearch {
 public:
  RoadmapSearch(const PreparedMapData& map, const CircleIndex& index, Vec2 a, Vec2 b,
                const StopCondition& stop, PlanResult& res)
      : map_(map), index_(index), a_(a), b_(b), stop_(stop), res_(res) {}

  // First the no_path proof from the labelled components (an enclosed start or goal is
  // answered before any search runs), then the lattice search at the base resolution and half
  // it in parallel, and at twice it when those disagree: each resolution closes different
  // narrow gaps, so their shortened corridors can lie in different homotopy classes; the
  // shortest wins (ties: the lower resolution). Then refinement.
  std::optional<Roadmap> run(TaskExecutor& executor) {
    const int base = map_.roadmaps->baseResolution();
    // The components of these grids were labelled when the map was prepared
    // (RoadmapCache::warm), so each proof is one label comparison.
    for (int level = base; level <= 2 * base && level <= tuning::kProofFirstCells; level *= 2) {
      if (separatedByComponents(level)) return std::nullopt;
    }
    if (base > tuning::kProofFirstCells && separatedByComponents(base)) return std::nullopt;
    std::vector<Roadmap> attempts;
    if (base / 2 >= tuning::kMinAlternativeCells)
      attempts.push_back({base / 2, {}, {}, {}, tuning::kLatticeHeuristicWeight});
    attempts.push_back({base, {}, {}, {}, tuning::kLatticeHeuristicWeight});
    searchInParallel(attempts, executor);
    // The finer neighbour only when the coarse ones disagree (their shortened corridors lie in
    // different homotopy classes and differ by more than kFineLevelAgreement, or one found no
    // path): then a gap that only the finer lattice resolves may decide the homotopy class.
    // When they agree it rarely does, and it costs more than both coarse searches together.
    // Corridors of one class differ in length too (shortcuts only, kCorridorShortenPasses):
    // the class test keeps that unevenness from triggering the fine search (issue 9: it ran
    // on 21 of paper-200's 25 bench queries, 14 with the class test).
    if (base * 2 <= tuning::kMaxAlternativeCells) {
      bool need = attempts.size() < 2;
      double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
      for (const Roadmap& at : attempts) {
        if (!at.path) {
          need = true;
          continue;
        }
        const double len = polylineLength(at.corridor);
        lo = std::min(lo, len);
        hi = std::max(hi, len);
      }
      if (!need && hi > lo * (1.0 + tuning::kFineLevelAgreement) &&
          sameWinding(attempts[0].corridor, attempts[1].corridor, map_.space.circles)) {
        // Same homotopy class (the loop corridor 1 + reversed corridor 2 winds around no
        // circle): the length difference is the shortcuts' unevenness, not a different gap.
        hi = lo;
      }
      if (need || hi > lo * (1.0 + tuning::kFineLevelAgreement)) {
        std::vector<Roadmap> fine{{base * 2, {}, {}, {}, tuning::kFineLatticeHeuristicWeight}};
        searchInParallel(fine, executor);
        attempts.push_back(std::move(fine.front()));
      }
    }
    const Roadmap* best = nullptr;
    for (const Roadmap& at : attempts) {
      if (at.stop_code == StatusCode::Internal) {
        return stopped(StatusCode::Internal, "roadmap search threw");
      }
      if (at.path &&
          (best == nullptr || polylineLength(at.corridor) < polylineLength(best->corridor))) {
        best = &at;
      }
    }
    if (best != nullptr) return *best;
    for (const Roadmap& at : attempts) {
      if (at.stop_code != StatusCode::Ok) {
        return stopped(at.stop_code, "during the roadmap search at " + std::to_string(at.level) +
                                         " cells per side");
      }
    }
    return refine(attempts.back().level * 2);
  }

 private:
  // The levels' lattice searches, then their corridors. On maps that run in parallel
  // (kParallelMinCircles) each search runs from both ends (searchTwoSided); smaller maps run
  // serially, where the one-sided search is the cheaper (issue 9, callgrind over the bench
  // queries: two-sided paper-200 +28 % instructions, narrow +45 %, mostly in the legs its
  // differently shaped lattice paths give), so it stays. Decided by the map: the same path for
  // any thread count.
  void searchInParallel(std::vector<Roadmap>& attempts, TaskExecutor& executor) {
    if (map_.space.circles.size() >= tuning::kParallelMinCircles) {
      searchTwoSided(attempts, executor);
      return;
    }
    std::vector<std::function<void()>> jobs;
    for (auto it = attempts.rbegin(); it != attempts.rend(); ++it) {
      jobs.emplace_back([this, ptr = &*it]() noexcept {
        try {
          const auto grid = map_.roadmaps->grid(ptr->level);
          ptr->path = roadmapPath(*grid, index_, a_, b_, stop_, ptr->stop_code,
                                  map_.roadmaps->edges(ptr->level), ptr->weight);
          if (ptr->path) ptr->corridor = corridorOf(*ptr->path);
        } catch (...) {
          ptr->path.reset();
          ptr->stop_code = StatusCode::Internal;
        }
      });
    }
    executor.runAll(jobs);
  }

  // Each level's search from both ends (LatticeRounds), in rounds, then the corridors. A round
  // hands every unfinished search's two sides to the executor at once, the finest level first
  // (its sides are the longest), so two threads share the levels and each level's two halves
  // (the one-sided base search alone took 1.5-3x the coarser level's, which capped 2 threads
  // near 1.5x); settle() runs between rounds on this thread. Each job writes only its own side
  // or attempt, so which thread runs which does not change the result.
  void searchTwoSided(std::vector<Roadmap>& attempts, TaskExecutor& executor) {
    const std::size_t n = attempts.size();
    std::vector<std::unique_ptr<LatticeRounds>> searches(n);
    std::vector<std::shared_ptr<const FreeSpaceGrid>> grids(n);
    std::vector<std::atomic<bool>> broken(n);  // a side or settle() threw: Internal
    std::size_t pops = 0;
    for (std::size_t k = 0; k < n; ++k) {
      try {
        grids[k] = map_.roadmaps->grid(attempts[k].level);
        searches[k] = std::make_unique<LatticeRounds>(
            *grids[k], index_, a_, b_, map_.roadmaps->edges(attempts[k].level), attempts[k].weight);
        pops = std::max(pops, roundPops(grids[k]->cells()));
      } catch (...) {
        broken[k].store(true, std::memory_order_relaxed);
      }
    }
    std::vector<std::function<void()>> jobs;
    for (;;) {
      jobs.clear();
      for (std::size_t k = n; k-- > 0;) {
        if (broken[k].load(std::memory_order_relaxed) || searches[k]->finished()) continue;
        for (int side = 0; side < 2; ++side) {
          jobs.emplace_back([&, k, side]() noexcept {
            try {
              searches[k]->advance(side, pops);
            } catch (...) {
              broken[k].store(true, std::memory_order_relaxed);
            }
          });
        }
      }
      if (jobs.empty()) break;
      executor.runAll(jobs);
      for (std::size_t k = 0; k < n; ++k) {
        if (broken[k].load(std::memory_order_relaxed) || searches[k]->finished()) continue;
        try {
          searches[k]->settle(stop_);
        } catch (...) {
          broken[k].store(true, std::memory_order_relaxed);
        }
      }
    }
    jobs.clear();
    for (std::size_t k = n; k-- > 0;) {
      Roadmap& at = attempts[k];
      if (broken[k].load(std::memory_order_relaxed)) {
        at.stop_code = StatusCode::Internal;
        continue;
      }
      at.path = searches[k]->path();
      at.stop_code = searches[k]->stopCode();
      if (!at.path) continue;
      jobs.emplace_back([this, ptr = &at]() noexcept {
        try {
          ptr->corridor = corridorOf(*ptr->path);
        } catch (...) {
          ptr->path.reset();
          ptr->stop_code = StatusCode::Internal;
        }
      });
    }
    executor.runAll(jobs);
  }

  // Cells each side of a lattice search closes per round: about a thousandth of the grid,
  // 32 to 1024. Rounds of 0.1-0.2 ms on the large grids keep the hand-off cost small; the
  // round also bounds how far a side runs past the meeting before settle() sees it.
  static std::size_t roundPops(std::size_t cells) {
    return std::clamp<std::size_t>(cells >> 10, 32, 1024);
  }

  // No lattice connected A and B: finer and finer grids, each with the flood fill, up to
  // kMaxRoadmapCells.
  std::optional<Roadmap> refine(int first_level) {
    for (int level = first_level;; level *= 2) {
      if (const StatusCode sc = stop_.check(); sc != StatusCode::Ok) {
        return stopped(
            sc, "while refining the roadmap at " + std::to_string(level) + " cells per side");
      }
      const auto grid_ptr = map_.roadmaps->grid(level);
      const FreeSpaceGrid& grid = *grid_ptr;
      if (level <= tuning::kProofFirstCells && separated(grid)) return std::nullopt;
      Roadmap refined;
      refined.level = level;
      // Refinement levels remember the lattice components their exhausted searches closed
      // (ReachMemo): on a map whose rooms hang on passages only a finer lattice threads, the
      // next query from the same room skips the level instead of flooding it again.
      refined.path =
          roadmapPath(grid, index_, a_, b_, stop_, refined.stop_code, map_.roadmaps->edges(level),
                      tuning::kLatticeHeuristicWeight, ReachMemo{map_.roadmaps.get(), level});
      if (refined.stop_code != StatusCode::Ok) {
        return stopped(refined.stop_code,
                       "during the roadmap search at " + std::to_string(level) + " cells per side");
      }
      if (refined.path) {
        refined.corridor = corridorOf(*refined.path);
        return refined;
      }
      if (level > tuning::kProofFirstCells && separated(grid)) return std::nullopt;
      if (level >= tuning::kMaxRoadmapCells) {
        res_.status = StatusCode::Failed;
        res_.message = "robust: undecided at the finest resolution (" + std::to_string(level) +
                       " cells per side): no roadmap path through the free cells and no "
                       "separation proof; the free passage, if any, is narrower than the grid "
                       "resolves";
        return std::nullopt;
      }
    }
  }

  // A roadmap's corridor: its path shortcut (exact checks) tuning::kCorridorShortenPasses
  // relaxation passes deep; enough to compare homotopy classes.
  Polyline corridorOf(const Polyline& path) const {
    return shortenPath(path, index_, stop_, tuning::kCorridorShortenPasses);
  }

  // The flood fill's proof on `grid`; when it proves A and B apart, res is NoPath.
  bool separated(const FreeSpaceGrid& grid) {
    return settle(proveSeparated(grid, map_.space, index_, a_, b_));
  }
  // The same proof from the map's labelled components at `level`.
  bool separatedByComponents(int level) {
    return settle(proveSeparated(*map_.roadmaps->grid(level), *map_.roadmaps->components(level),
                                 map_.space, index_, a_, b_));
  }
  bool settle(SeparationProof proof) {
    if (!proof.separated) return false;
    res_.status = StatusCode::NoPath;
    res_.message = std::move(proof.reason);
    return true;
  }

  std::nullopt_t stopped(StatusCode sc, const std::string& where) {
    res_.status = sc;
    res_.message = std::string("robust: ") + std::string(statusName(sc)) + " " + where;
    return std::nullopt;
  }

  const PreparedMapData& map_;
  const CircleIndex& index_;
  const Vec2 a_, b_;
  const StopCondition& stop_;
  PlanResult& res_;
};

// Step 3: HPPM legs between roadmap vertices about one leg length apart, traced in rounds
// (leg_rounds.hpp). The roadmap's vertices are lattice nodes (cell centres, off the
// obstacles) and its edges are exactly free, so a failed leg can always be subdivided at an
// intermediate roadmap vertex and, as a last resort, replaced by its roadmap sub-polyline.
// Returns the assembled path from rm.front() to rm.back(). When every piece of it was
// shortened already (large maps, below), `joints` receives where the pieces meet (for
// shortenJoints); otherwise it is left empty.
Polyline traceLegsAlong(const PreparedMapData& map, const CircleIndex& index, const Polyline& rm,
                        const PlanRequest& request, const StopCondition& stop,
                        TaskExecutor& executor, PlanResult& res, std::vector<std::size_t>& joints) {
  const ConfigSpace& space = map.space;
  const double L = std::max(space.bounds.width(), space.bounds.height());
  struct Piece {
    std::size_t i, j;  // roadmap vertex indices, i < j
    int depth;
  };
  std::vector<Piece> pieces;
  {
    const double area = std::max(space.bounds.width() * space.bounds.height(), 1e-300);
    const double density = static_cast<double>(space.circles.size()) / area;
    const double side = density > 0.0 ? std::sqrt(tuning::kLegTargetObstacles / density) : L;
    const double leg_len =
        std::clamp(side / (1.0 + 2.0 * tuning::kLegMarginFactor), tuning::kRobustMinLegLength * L,
                   tuning::kRobustMaxLegLength * L);
    std::size_t i = 0;
    double acc = 0.0;
    for (std::size_t k = 1; k < rm.size(); ++k) {
      acc += distance(rm[k - 1], rm[k]);
      if (acc >= leg_len || k + 1 == rm.size()) {
        pieces.push_back({i, k, 0});
        i = k;
        acc = 0.0;
      }
    }
  }
  const std::uint32_t max_steps =
      request.options.max_steps != 0 ? request.options.max_steps : tuning::kRobustLegMaxSteps;
  // On maps large enough to run in parallel each leg shortens its own curve in its task, so
  // most of the shortening runs on every thread; the final pass over the assembly (step 4)
  // then only relaxes around the joints, in parallel windows (shortenJoints). Decided by the
  // map, not the executor: the same path for any thread count.
  const bool shorten_legs = space.circles.size() >= tuning::kParallelMinCircles;
  auto tasks_of = [&](const Piece& pc, std::vector<LegTask>& tasks) {
    LegTask t;
    t.a = rm[pc.i];
    t.b = rm[pc.j];
    const double margin = tuning::kLegMarginFactor * distance(t.a, t.b) + tuning::kLegMarginAbs * L;
    t.roi = legRegion(t.a, t.b, margin, space.bounds);
    t.max_steps = max_steps;
    t.shorten = shorten_legs;
    t.straight_when_free = true;
    tasks.push_back(t);
  };
  auto settle = [&](const Piece& pc, const PieceRun& run) {
    const LegOutcome& o = run.outcomes.front();
    if (o.usable()) return Settlement<Piece>::done(o.track.points);
    if (!run.stopped && pc.depth < tuning::kRobustMaxSubdivision && pc.j - pc.i >= 2) {
      const std::size_t mid = pc.i + (pc.j - pc.i) / 2;
      return Settlement<Piece>::replace({{pc.i, mid, pc.depth + 1}, {mid, pc.j, pc.depth + 1}});
    }
    // Last resort: the roadmap's own sub-polyline (exactly free lattice edges).
    const std::string why =
        o.track.reason.empty() ? std::string(statusName(o.track.status)) : o.track.reason;
    res.failed_tracks.push_back(
        {o.track.points,
         o.track.status == StatusCode::Ok ? StatusCode::InvalidPath : o.track.status,
         "leg " + std::to_string(run.first_task_id) + ": HPPM " +
             std::string(statusName(o.track.status)) + " (" + why +
             "); the exactly verified roadmap segment is used instead"});
    Polyline segment(rm.begin() + static_cast<std::ptrdiff_t>(pc.i),
                     rm.begin() + static_cast<std::ptrdiff_t>(pc.j) + 1);
    // Shortened like the legs, so that every piece of the assembly is (shortenJoints).
    if (shorten_legs) segment = shortenPath(segment, index, stop);
    return Settlement<Piece>::done(std::move(segment));
  };
  // Never nullopt: every piece settles (its HPPM curve or its roadmap segment).
  return *traceInRounds(std::move(pieces), rm.front(), tasks_of, settle, map, index,
                        request.options, stop, executor, res, shorten_legs ? &joints : nullptr);
}

}  // namespace

PlanResult planRobust(const PreparedMapData& map, const PlanRequest& request,
                      const StopCondition& stop, TaskExecutor& executor) {
  PlanResult res;
  res.strategy = Strategy::Robust;
  const Vec2 a = request.start, b = request.goal;
  const CircleIndex index = map.strategyIndex();

  // 1. Straight segment.
  if (index.segmentFree(a, b)) {
    res.status = StatusCode::Ok;
    res.path = {a, b};
    SubmapStats s;
    s.start = a;
    s.goal = b;
    s.length = distance(a, b);
    res.submaps.push_back(s);
    return res;
  }

  // Small maps run serially: a whole query there costs about a millisecond, in tasks of tens
  // of microseconds, and handing them to other threads (wake-up, queue, cold caches) cost more
  // than the second core saved (issue 9: 2 threads 15-40 % slower than 1 on paper-200,
  // enclosed, narrow). The tasks and their order are the same either way, so the path does not
  // depend on it.
  InlineExecutor serial;
  TaskExecutor& tasks = map.space.circles.size() >= tuning::kParallelMinCircles ? executor : serial;
  // A large-map query hands over batches 1-5 ms apart: the pool's idle threads poll for them
  // until this query returns instead of sleeping in between (a no-op on small maps).
  const TaskExecutor::KeepWarm warm = tasks.keepWarm();

  // 2. Roadmap / separation proof.
  const std::optional<Roadmap> roadmap = RoadmapSearch(map, index, a, b, stop, res).run(tasks);
  if (!roadmap) return res;

  // 3. HPPM legs between auxiliary points taken from the roadmap.
  std::vector<std::size_t> joints;
  const Polyline assembled =
      traceLegsAlong(map, index, *roadmap->path, request, stop, tasks, res, joints);

  // 4. The path is the HPPM assembly, shortened (shortcut + vertex relaxation, every change
  //    checked exactly). The corridor never replaces it for being shorter: it is used only
  //    where legs failed (above, reported in failed_tracks) or, below, when neither the
  //    shortened nor the raw assembly passes the exact check, which failed_tracks records.
  Polyline final_path = joints.empty() ? shortenPath(assembled, index, stop)
                                       : shortenJoints(assembled, joints, index, stop, tasks);
  if (!exactlyFree(index, final_path)) {
    res.failed_tracks.push_back({final_path, StatusCode::InvalidPath,
                                 "shortened HPPM assembly failed the exact segment check; the "
                                 "unshortened assembly is used"});
    final_path = assembled;
    if (!exactlyFree(index, final_path)) {
      res.failed_tracks.push_back({final_path, StatusCode::InvalidPath,
                                   "HPPM assembly failed the exact segment check; the "
                                   "shortened roadmap corridor is used instead"});
      final_path = shortenPath(roadmap->corridor, index, stop);
    }
  }
  final_path.front() = a;
  final_path.back() = b;
  res.status = StatusCode::Ok;
  res.path = std::move(final_path);
  return res;
}

}  // namespace hppm::common::detail
