#pragma once
/// @file latency_stats.hpp
/// Latency percentiles over the most recent requests (a fixed ring; no unbounded growth).

#include <cstddef>
#include <mutex>
#include <vector>

namespace hppm::server {

struct LatencyPercentiles {
  double p50_ms = 0.0;
  double p90_ms = 0.0;
  double p99_ms = 0.0;
  std::size_t samples = 0;
};

/// Thread-safe.
class LatencyStats {
 public:
  /// Remembers the last `window` (>= 1) samples.
  explicit LatencyStats(std::size_t window = 4096);
  void add(double ms);
  /// Nearest-rank percentiles of the remembered samples (all 0 when empty).
  LatencyPercentiles percentiles() const;

 private:
  mutable std::mutex mutex_;
  std::vector<double> ring_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace hppm::server
