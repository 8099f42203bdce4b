// PreparedMap: validated map in configuration space, normalised frame, spatial index.
#include <algorithm>
#include <utility>

#include "hppm/common/planner.hpp"
#include "hppm/common/tuning.hpp"
#include "planner/prepared_map_data.hpp"

namespace hppm::common {

Result<std::shared_ptr<const PreparedMap>> PreparedMap::build(Map map) {
  if (Status s = validateMap(map); !s) return s;
  ConfigSpace space = toConfigSpace(map);
  const double longer = std::max(space.bounds.width(), space.bounds.height());
  auto data =
      std::make_unique<detail::PreparedMapData>(space.circles, tuning::kStrategyClearance * longer);
  data->free_space_grids = detail::makeFreeSpaceGridCache();
  data->origin = space.bounds.min;
  data->scale = longer;
  data->norm_bounds = {data->toNormalised(space.bounds.min), data->toNormalised(space.bounds.max)};
  data->norm_circles.reserve(space.circles.size());
  for (const Circle& c : space.circles) {
    const Vec2 u = data->toNormalised({c.x, c.y});
    data->norm_circles.push_back({u.x, u.y, c.r / data->scale});
  }
  if (!data->norm_circles.empty()) {
    data->norm_grid = std::make_shared<const detail::CircleGrid>(data->norm_circles);
  }
  data->map = std::move(map);
  data->space = std::move(space);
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

bool PreparedMap::isFree(Vec2 p) const noexcept {
  return data_->space.bounds.contains(p) && data_->grid.pointFree(p);
}

}  // namespace hppm::common
