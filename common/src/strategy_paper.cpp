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
//    (Table II's "shortest path using local maps"). A segment without any successful variant
//    fails the strategy, with the reason.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "strategies.hpp"
#include "strategy_aux.hpp"
#include "strategy_circle_index.hpp"
#include "strategy_legs.hpp"
#include "strategy_tuning.hpp"

namespace hppm::common::detail {

namespace st = strategy_tuning;

PlanResult planPaper(const PreparedMap& map, const PlanRequest& request,
                     const StopCondition& stop, TaskExecutor& executor) {
  PlanResult res;
  res.strategy = Strategy::Paper;
  const ConfigSpace& space = map.space();
  const double L = std::max(space.bounds.width(), space.bounds.height());
  const Vec2 a = request.start, b = request.goal;
  const CircleIndex index(space, st::kClearance * L);

  const int seeds = std::clamp(
      static_cast<int>(std::ceil(distance(a, b) / (st::kPaperSeedSpacing * L))) - 1,
      st::kPaperMinAux, st::kPaperMaxAux);
  Polyline waypoints{a};
  for (const AuxPoint& ap : auxPointsNewton(index, a, b, seeds)) waypoints.push_back(ap.p);
  waypoints.push_back(b);

  constexpr std::size_t kVariants = std::size(st::kPaperVariants);
  std::vector<LegTask> tasks;
  for (std::size_t k = 1; k < waypoints.size(); ++k) {
    for (std::size_t v = 0; v < kVariants; ++v) {
      LegTask t;
      t.a = waypoints[k - 1];
      t.b = waypoints[k];
      const st::PaperVariant& var = st::kPaperVariants[v];
      const double margin = var.margin_factor * distance(t.a, t.b) + st::kPaperMarginAbs * L;
      t.roi = legRegion(t.a, t.b, margin, space.bounds);
      t.repulsion_scale = var.repulsion_scale;
      t.max_steps = request.options.max_steps != 0 ? request.options.max_steps
                                                   : st::kPaperLegMaxSteps;
      tasks.push_back(t);
    }
  }
  const std::vector<LegOutcome> out = runLegs(map, index, tasks, request.options, stop, executor);
  for (std::size_t k = 0; k < out.size(); ++k) {
    res.steps += out[k].track.steps;
    res.submaps.push_back(legStats(static_cast<std::uint32_t>(k), tasks[k], out[k]));
  }

  Polyline path{a};
  const std::size_t segments = waypoints.size() - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    std::ptrdiff_t best = -1;
    for (std::size_t v = 0; v < kVariants; ++v) {
      const std::size_t k = s * kVariants + v;
      if (out[k].usable() &&
          (best < 0 || out[k].track.length < out[static_cast<std::size_t>(best)].track.length)) {
        best = static_cast<std::ptrdiff_t>(k);
      }
    }
    if (best < 0) {
      // Report the first variant's failure (the rule's repulsion), keep all traces.
      const LegOutcome& o = out[s * kVariants];
      res.status = o.track.status == StatusCode::Ok ? StatusCode::InvalidPath : o.track.status;
      if (const StatusCode sc = stop.check(); sc != StatusCode::Ok) res.status = sc;
      res.message = "paper: segment " + std::to_string(s) + " of " + std::to_string(segments) +
                    " failed in all " + std::to_string(kVariants) +
                    " variants (repulsion x region); first: " + std::string(statusName(o.track.status)) +
                    (o.track.reason.empty() ? std::string() : ": " + o.track.reason);
      for (std::size_t v = 0; v < kVariants; ++v) {
        const LegOutcome& f = out[s * kVariants + v];
        res.failed_tracks.push_back({f.track.points, f.track.status, f.track.reason});
      }
      return res;
    }
    const Polyline& pts = out[static_cast<std::size_t>(best)].track.points;
    path.insert(path.end(), pts.begin() + 1, pts.end());
  }
  path.back() = b;
  res.status = StatusCode::Ok;
  res.path = std::move(path);
  return res;
}

}  // namespace hppm::common::detail
