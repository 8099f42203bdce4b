// Paper strategy (section V, Figs. 5-6, Table II).
//
// 1. Auxiliary points: Newton-Raphson on (FS, DT) (eqs. 17-18) from seeds spread evenly
//    along the direct path (strategy_aux.hpp); a seed inside circles is pushed out into free
//    space along DT.
// 2. Auxiliary paths A -> aux_1 -> ... -> B. Every segment is solved by HPPM on its local
//    confined map (only the obstacles of its region of interest, four superellipse walls of
//    eqs. 15-16 just outside the region, repulsions chosen by the rule so that the curve stays
//    inside), with several repulsion settings: one task per (segment, variant), all in
//    parallel on the executor.
// 3. The shortest successful variant of every segment; their combination is the path
//    (Table II's "shortest path using local maps"). Beyond the paper: a segment without any
//    successful variant is split at a new auxiliary point (the same N-R on that segment) and
//    retried, at most kPaperMaxSubdivision times; then the strategy fails with the reason.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <string>

#include "hppm/common/tuning.hpp"
#include "numerics/spatial_grid.hpp"
#include "planner/prepared_map_data.hpp"
#include "strategies/leg_rounds.hpp"
#include "strategies/strategies.hpp"
#include "strategies/strategy_aux.hpp"
#include "strategies/strategy_legs.hpp"

namespace hppm::common::detail {

PlanResult planPaper(const PreparedMapData& map, const PlanRequest& request,
                     const StopCondition& stop, TaskExecutor& executor) {
  PlanResult res;
  res.strategy = Strategy::Paper;
  const ConfigSpace& space = map.space;
  const double L = std::max(space.bounds.width(), space.bounds.height());
  const Vec2 a = request.start, b = request.goal;
  const CircleIndex index = map.strategyIndex();

  const int seeds =
      std::clamp(static_cast<int>(std::ceil(distance(a, b) / (tuning::kPaperSeedSpacing * L))) - 1,
                 tuning::kPaperMinAux, tuning::kPaperMaxAux);
  Polyline waypoints{a};
  for (const AuxPoint& ap : auxPointsNewton(index, a, b, seeds)) waypoints.push_back(ap.p);
  waypoints.push_back(b);

  // Segments in path order (leg_rounds.hpp). A segment whose variants all fail is split at a
  // new auxiliary point (N-R on FS/DT of that segment, seeded at its midpoint) and its halves
  // are traced in the next round, at most kPaperMaxSubdivision times; then it is retried once
  // on the whole map.
  constexpr std::size_t kVariants = std::size(tuning::kPaperVariants);
  struct Segment {
    Vec2 a, b;
    int depth = 0;
    bool global = false;  // last resort: the whole map instead of a local one
  };
  std::vector<Segment> segs;
  for (std::size_t k = 1; k < waypoints.size(); ++k) {
    segs.push_back({waypoints[k - 1], waypoints[k], 0, false});
  }
  const std::uint32_t max_steps =
      request.options.max_steps != 0 ? request.options.max_steps : tuning::kPaperLegMaxSteps;
  auto tasks_of = [&](const Segment& sg, std::vector<LegTask>& tasks) {
    const std::size_t variants = sg.global ? 1 : kVariants;
    for (std::size_t v = 0; v < variants; ++v) {
      LegTask t;
      t.a = sg.a;
      t.b = sg.b;
      const tuning::PaperVariant& var = tuning::kPaperVariants[v];
      const double margin = var.margin_factor * distance(t.a, t.b) + tuning::kPaperMarginAbs * L;
      t.roi = sg.global ? space.bounds : legRegion(t.a, t.b, margin, space.bounds);
      t.repulsion_scale = var.repulsion_scale;
      t.max_steps = max_steps;
      tasks.push_back(t);
    }
  };
  auto settle = [&](const Segment& sg, const PieceRun& run) {
    // The shortest successful variant (ties: the first).
    const LegOutcome* best = nullptr;
    for (const LegOutcome& o : run.outcomes) {
      if (o.usable() && (best == nullptr || o.track.length < best->track.length)) best = &o;
    }
    if (best != nullptr) return Settlement<Segment>::done(best->track.points);
    std::vector<AuxPoint> mid;
    if (!run.stopped && sg.depth < tuning::kPaperMaxSubdivision) {
      mid = auxPointsNewton(index, sg.a, sg.b, 1, 0.1);
    }
    if (!mid.empty()) {
      return Settlement<Segment>::replace(
          {{sg.a, mid.front().p, sg.depth + 1, false}, {mid.front().p, sg.b, sg.depth + 1, false}});
    }
    if (!run.stopped && !sg.global) {
      // Last resort: the segment on the whole map, confined by the map's bounds only
      // (the scheme of the paper's reference [7]).
      return Settlement<Segment>::replace({{sg.a, sg.b, sg.depth, true}});
    }
    // Report the rule's variant failure, keep all traces.
    const LegOutcome& o = run.outcomes.front();
    res.status = o.track.status == StatusCode::Ok ? StatusCode::InvalidPath : o.track.status;
    if (const StatusCode sc = stop.check(); sc != StatusCode::Ok) res.status = sc;
    res.message =
        "paper: segment (" + std::to_string(sg.a.x) + ", " + std::to_string(sg.a.y) + ") -> (" +
        std::to_string(sg.b.x) + ", " + std::to_string(sg.b.y) + ") failed in all " +
        std::to_string(kVariants) + " variants (repulsion x region) after " +
        std::to_string(sg.depth) +
        " subdivisions and on the whole map; last: " + std::string(statusName(o.track.status)) +
        (o.track.reason.empty() ? std::string() : ": " + o.track.reason);
    for (const LegOutcome& f : run.outcomes) {
      res.failed_tracks.push_back({f.track.points, f.track.status, f.track.reason});
    }
    return Settlement<Segment>::fail();
  };
  std::optional<Polyline> path = traceInRounds(std::move(segs), a, tasks_of, settle, map, index,
                                               request.options, stop, executor, res);
  if (!path) return res;
  path->back() = b;
  res.status = StatusCode::Ok;
  res.path = std::move(*path);
  return res;
}

}  // namespace hppm::common::detail
