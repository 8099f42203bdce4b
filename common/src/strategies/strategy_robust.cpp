// Robust strategy ("beyond the paper: complete and honest").
//
// 1. The straight segment A -> B, checked exactly: when free it is the optimum.
// 2. Free-space grids (strategy_grid.hpp). The over-approximation flood fill on the coarse
//    grids first: if start and goal lie in different over-approximated components they
//    provably lie in different free components -> NoPath naming the circles of the
//    separating chain. Then the exact lattice A* (roadmap) at the base resolution and its
//    neighbours, in parallel; each roadmap is shortened (shortcut + vertex relaxation, exact
//    checks) into a corridor and the shortest corridor picks the homotopy class. When no
//    lattice connects the points: flood fill again, refine the resolution, up to
//    kMaxRoadmapCells; still undecided -> Failed, saying so.
// 3. Auxiliary points are roadmap vertices about one leg length apart (leg length from the
//    obstacle density). Every leg is traced by HPPM on its local confined map, all legs in
//    parallel; a failed leg is split at its middle roadmap vertex and retried; as a last
//    resort its roadmap sub-polyline (exactly free lattice edges) is used, which the submap
//    statistics and failed_tracks report.
// 4. The assembled HPPM path is shortened (shortcut + vertex relaxation, exact checks) and
//    returned; the roadmap corridor stands in only for failed legs (step 3) or when the
//    assembly fails the exact check, both reported in failed_tracks (plan() runs the
//    independent validator last).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>

#include "hppm/common/tuning.hpp"
#include "numerics/spatial_grid.hpp"
#include "planner/prepared_map_data.hpp"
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

}  // namespace

PlanResult planRobust(const PreparedMapData& map, const PlanRequest& request,
                      const StopCondition& stop, TaskExecutor& executor) {
  PlanResult res;
  res.strategy = Strategy::Robust;
  const ConfigSpace& space = map.space;
  const double L = std::max(space.bounds.width(), space.bounds.height());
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

  // 2. Roadmap / separation proof. First the base resolution's flood fill (cheap on coarse
  //    grids: an enclosed start or goal is answered before any search runs), then the
  //    lattice search at the base resolution and its neighbours in parallel: each resolution
  //    closes different narrow gaps, so their shortened corridors can lie in different
  //    homotopy classes; the shortest wins (ties: the lower resolution). Then refinement.
  auto stopResult = [&](StatusCode sc, const std::string& where) {
    res.status = sc;
    res.message = std::string("robust: ") + std::string(statusName(sc)) + " " + where;
    return res;
  };
  auto proved = [&](SeparationProof& proof) {
    res.status = StatusCode::NoPath;
    res.message = std::move(proof.reason);
    return res;
  };
  const int base = map.roadmaps->baseResolution();
  bool base_proof_done = false;
  for (int level = base; level <= 2 * base && level <= tuning::kProofFirstCells; level *= 2) {
    const auto grid = map.roadmaps->grid(level);
    if (SeparationProof proof = proveSeparated(*grid, space, index, a, b); proof.separated) {
      return proved(proof);
    }
    base_proof_done = true;
  }
  struct Attempt {
    int level = 0;
    std::optional<Polyline> roadmap;
    Polyline corridor;
    StatusCode stop_code = StatusCode::Ok;
  };
  std::vector<Attempt> attempts;
  if (base / 2 >= tuning::kMinAlternativeCells) attempts.push_back({base / 2, {}, {}, {}});
  attempts.push_back({base, {}, {}, {}});
  if (base * 2 <= tuning::kMaxAlternativeCells) attempts.push_back({base * 2, {}, {}, {}});
  {
    std::vector<std::function<void()>> jobs;
    for (Attempt& at : attempts) {
      jobs.emplace_back([&, ptr = &at]() noexcept {
        try {
          const auto grid = map.roadmaps->grid(ptr->level);
          ptr->roadmap = roadmapPath(*grid, index, a, b, stop, ptr->stop_code);
          if (ptr->roadmap) ptr->corridor = shortenPath(*ptr->roadmap, index, stop);
        } catch (...) {
          ptr->roadmap.reset();
          ptr->stop_code = StatusCode::Internal;
        }
      });
    }
    executor.runAll(jobs);
  }
  const Attempt* best = nullptr;
  for (const Attempt& at : attempts) {
    if (at.stop_code == StatusCode::Internal) {
      return stopResult(StatusCode::Internal, "roadmap search threw");
    }
    if (at.roadmap &&
        (best == nullptr || polylineLength(at.corridor) < polylineLength(best->corridor))) {
      best = &at;
    }
  }
  Attempt refined;
  if (best == nullptr) {
    for (const Attempt& at : attempts) {
      if (at.stop_code != StatusCode::Ok) {
        return stopResult(at.stop_code, "during the roadmap search at " + std::to_string(at.level) +
                                            " cells per side");
      }
    }
    if (!base_proof_done) {
      const auto grid = map.roadmaps->grid(base);
      if (SeparationProof proof = proveSeparated(*grid, space, index, a, b); proof.separated) {
        return proved(proof);
      }
    }
    for (int level = attempts.back().level * 2;; level *= 2) {
      if (const StatusCode sc = stop.check(); sc != StatusCode::Ok) {
        return stopResult(
            sc, "while refining the roadmap at " + std::to_string(level) + " cells per side");
      }
      const auto grid_ptr = map.roadmaps->grid(level);
      const FreeSpaceGrid& grid = *grid_ptr;
      if (level <= tuning::kProofFirstCells) {
        if (SeparationProof proof = proveSeparated(grid, space, index, a, b); proof.separated) {
          return proved(proof);
        }
      }
      refined.level = level;
      refined.roadmap = roadmapPath(grid, index, a, b, stop, refined.stop_code);
      if (refined.stop_code != StatusCode::Ok) {
        return stopResult(refined.stop_code, "during the roadmap search at " +
                                                 std::to_string(level) + " cells per side");
      }
      if (refined.roadmap) {
        refined.corridor = shortenPath(*refined.roadmap, index, stop);
        best = &refined;
        break;
      }
      if (level > tuning::kProofFirstCells) {
        if (SeparationProof proof = proveSeparated(grid, space, index, a, b); proof.separated) {
          return proved(proof);
        }
      }
      if (level >= tuning::kMaxRoadmapCells) {
        res.status = StatusCode::Failed;
        res.message = "robust: undecided at the finest resolution (" + std::to_string(level) +
                      " cells per side): no roadmap path through the free cells and no "
                      "separation proof; the free passage, if any, is narrower than the grid "
                      "resolves";
        return res;
      }
    }
  }

  // 3. HPPM legs between auxiliary points taken from the roadmap. The roadmap's vertices
  //    are lattice nodes (cell centres, off the obstacles) and its edges are exactly free,
  //    so a failed leg can always be subdivided at an intermediate roadmap vertex and, as a
  //    last resort, replaced by its roadmap sub-polyline.
  const Polyline& rm = *best->roadmap;
  const Polyline& corridor = best->corridor;
  struct Piece {
    std::size_t i, j;  // roadmap vertex indices, i < j
    int depth;
  };
  std::vector<Piece> pending;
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
        pending.push_back({i, k, 0});
        i = k;
        acc = 0.0;
      }
    }
  }
  std::vector<std::pair<std::size_t, Polyline>> pieces;  // (first roadmap index, curve)
  std::uint32_t task_id = 0;
  for (int round = 0; !pending.empty(); ++round) {
    std::vector<LegTask> tasks;
    for (const Piece& pc : pending) {
      LegTask t;
      t.a = rm[pc.i];
      t.b = rm[pc.j];
      const double margin =
          tuning::kLegMarginFactor * distance(t.a, t.b) + tuning::kLegMarginAbs * L;
      t.roi = legRegion(t.a, t.b, margin, space.bounds);
      t.max_steps =
          request.options.max_steps != 0 ? request.options.max_steps : tuning::kRobustLegMaxSteps;
      tasks.push_back(t);
    }
    const std::vector<LegOutcome> legs =
        runLegs(map, index, tasks, request.options, stop, executor);
    std::vector<Piece> next;
    const bool stopped = stop.check() != StatusCode::Ok;
    for (std::size_t k = 0; k < legs.size(); ++k) {
      const LegOutcome& o = legs[k];
      const Piece& pc = pending[k];
      res.steps += o.track.steps;
      res.submaps.push_back(legStats(task_id++, tasks[k], o));
      if (o.usable()) {
        pieces.emplace_back(pc.i, o.track.points);
        continue;
      }
      if (!stopped && pc.depth < tuning::kRobustMaxSubdivision && pc.j - pc.i >= 2) {
        const std::size_t mid = pc.i + (pc.j - pc.i) / 2;
        next.push_back({pc.i, mid, pc.depth + 1});
        next.push_back({mid, pc.j, pc.depth + 1});
        continue;
      }
      pieces.emplace_back(pc.i, Polyline(rm.begin() + static_cast<std::ptrdiff_t>(pc.i),
                                         rm.begin() + static_cast<std::ptrdiff_t>(pc.j) + 1));
      const std::string why =
          o.track.reason.empty() ? std::string(statusName(o.track.status)) : o.track.reason;
      res.failed_tracks.push_back(
          {o.track.points,
           o.track.status == StatusCode::Ok ? StatusCode::InvalidPath : o.track.status,
           "leg " + std::to_string(task_id - 1) + ": HPPM " +
               std::string(statusName(o.track.status)) + " (" + why +
               "); the exactly verified roadmap segment is used instead"});
    }
    pending.swap(next);
  }
  std::sort(pieces.begin(), pieces.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  Polyline assembled{a};
  for (const auto& [first, curve] : pieces) {
    assembled.insert(assembled.end(), curve.begin() + 1, curve.end());
  }

  // 4. The path is the HPPM assembly, shortened (shortcut + vertex relaxation, every change
  //    checked exactly). The corridor never replaces it for being shorter: it is used only
  //    where legs failed (above, reported in failed_tracks) or, below, when neither the
  //    shortened nor the raw assembly passes the exact check, which failed_tracks records.
  Polyline final_path = shortenPath(assembled, index, stop);
  if (!exactlyFree(index, final_path)) {
    res.failed_tracks.push_back({final_path, StatusCode::InvalidPath,
                                 "shortened HPPM assembly failed the exact segment check; the "
                                 "unshortened assembly is used"});
    final_path = assembled;
    if (!exactlyFree(index, final_path)) {
      res.failed_tracks.push_back({final_path, StatusCode::InvalidPath,
                                   "HPPM assembly failed the exact segment check; the "
                                   "shortened roadmap corridor is used instead"});
      final_path = corridor;
    }
  }
  final_path.front() = a;
  final_path.back() = b;
  res.status = StatusCode::Ok;
  res.path = std::move(final_path);
  return res;
}

}  // namespace hppm::common::detail
