// Admission of one plan request (see admission.hpp).
#include "hppm/server/admission.hpp"

#include <algorithm>
#include <utility>

#include "hppm/common/stop_condition.hpp"

namespace hppm::server {

common::PlannerOptions completeOptions(common::PlannerOptions o, const ServerConfig& config) {
  const common::PlannerOptions& d = config.planner;
  if (o.deadline_ms <= 0.0) o.deadline_ms = d.deadline_ms;
  o.deadline_ms = std::min(o.deadline_ms, config.limits.max_deadline_ms);
  if (o.max_steps == 0) o.max_steps = d.max_steps;
  if (o.obstacle_repulsion == 0.0) o.obstacle_repulsion = d.obstacle_repulsion;
  if (o.wall_repulsion == 0.0) o.wall_repulsion = d.wall_repulsion;
  if (o.initial_step == 0.0) o.initial_step = d.initial_step;
  return o;
}

common::Result<PlanJob> admit(ReceivedRequest in, const ServerConfig& config,
                              const MapRegistry& maps, const PlannerBackend& backend) {
  PlanJob job;
  job.id = in.id;
  job.received = in.received;
  if (!backend.servesWithoutMap(in.map_id)) {
    common::Result<MapVersion> found = maps.find(in.map_id, in.map_version);
    if (!found) return found.status();
    MapVersion held = std::move(found).value();
    job.map = std::move(held.map);
    job.grid = std::move(held.grid);
    job.map_version = held.version;
  }
  job.map_id = std::move(in.map_id);
  job.request = std::move(in.request);
  job.request.options = completeOptions(job.request.options, config);
  if (job.grid) {
    // Imported grid: start and goal are judged on the grid itself (a point in the cover's
    // tolerance band is a valid start; planOnGrid joins it to the circles).
    if (common::Status s = common::validateGridRequest(*job.grid, job.request); !s) return s;
  } else if (job.map) {
    if (common::Status s = common::validateRequest(*job.map, job.request); !s) return s;
  }
  job.deadline =
      common::StopCondition::deadlineAfter(job.received, job.request.options.deadline_ms);
  return job;
}

}  // namespace hppm::server
