#pragma once
/// @file bench_clock.hpp
/// CPU-time clocks for the benchmarks' HPPM_BENCH_CLOCK=cpu mode (POSIX clock_gettime).

#include <time.h>

namespace hppm::bench {

/// Seconds on a POSIX clock (e.g. a thread's CPU clock from pthread_getcpuclockid).
inline double clockSeconds(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time of the calling thread, seconds.
inline double threadCpuSeconds() {
  return clockSeconds(CLOCK_THREAD_CPUTIME_ID);
}

/// CPU time of the whole process (all threads), seconds.
inline double processCpuSeconds() {
  return clockSeconds(CLOCK_PROCESS_CPUTIME_ID);
}

}  // namespace hppm::bench
