// PreparedMap: validated map in configuration space, normalised frame, circle index, caches.
#include "hppm/common/prepared_map.hpp"

#include <algorithm>
#include <utility>

#include "hppm/common/tuning.hpp"
#include "planner/prepared_map_data.hpp"
#include "strategies/strategy_grid.hpp"

namespace hppm::common {
namespace detail {
namespace {

double longerSide(const Bounds& b) {
  return std::max(b.width(), b.height());
}

}  // namespace

PreparedMapData::PreparedMapData(Map m, ConfigSpace s)
    : map(std::move(m)),
      space(std::move(s)),
      origin(space.bounds.min),
      scale(longerSide(space.bounds)),
      strategy_clearance(tuning::kStrategyClearance * scale),
      grid(space.circles, strategy_clearance),
      validation(map) {
  norm_bounds = {toNormalised(space.bounds.min), toNormalised(space.bounds.max)};
  norm_circles.reserve(space.circles.size());
  for (const Circle& c : space.circles) {
    const Vec2 u = toNormalised({c.x, c.y});
    norm_circles.push_back({u.x, u.y, c.r / scale});
  }
  if (!norm_circles.empty()) norm_grid = std::make_shared<const CircleGrid>(norm_circles);
  roadmaps = std::make_unique<RoadmapCache>(space, strategy_clearance);
  roadmaps->warm(strategyIndex());
}

PreparedMapData::~PreparedMapData() = default;

}  // namespace detail

Result<std::shared_ptr<const PreparedMap>> PreparedMap::build(Map map) {
  if (Status s = validateMap(map); !s) return s;
  ConfigSpace space = toConfigSpace(map);
  auto data = std::make_unique<detail::PreparedMapData>(std::move(map), std::move(space));
  return std::shared_ptr<const PreparedMap>(new PreparedMap(std::move(data)));
}

PreparedMap::PreparedMap(std::unique_ptr<detail::PreparedMapData> data) : data_(std::move(data)) {}
PreparedMap::~PreparedMap() = default;

const Map& PreparedMap::map() const noexcept {
  return data_->map;
}
const ConfigSpace& PreparedMap::space() const noexcept {
  return data_->space;
}

std::size_t PreparedMap::lazyHeapBound() const {
  return data_->roadmaps->lazyBytesBound();
}

bool PreparedMap::isFree(Vec2 p) const noexcept {
  return data_->space.bounds.contains(p) && data_->grid.pointFree(p);
}

}  // namespace hppm::common
