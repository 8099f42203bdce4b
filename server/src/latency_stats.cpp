#include "hppm/server/latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace hppm::server {

LatencyStats::LatencyStats(std::size_t window) : ring_(window == 0 ? 1 : window, 0.0) {}

void LatencyStats::add(double ms) {
  std::lock_guard lock(mutex_);
  ring_[next_] = ms;
  next_ = (next_ + 1) % ring_.size();
  count_ = std::min(count_ + 1, ring_.size());
}

LatencyPercentiles LatencyStats::percentiles() const {
  std::vector<double> v;
  {
    std::lock_guard lock(mutex_);
    v.assign(ring_.begin(), ring_.begin() + static_cast<std::ptrdiff_t>(count_));
  }
  LatencyPercentiles p;
  p.samples = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(k, 1, v.size()) - 1];
  };
  p.p50_ms = rank(0.50);
  p.p90_ms = rank(0.90);
  p.p99_ms = rank(0.99);
  return p;
}

}  // namespace hppm::server
