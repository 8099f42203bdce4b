#pragma once
/// @file bench_clock.hpp
/// CPU-time clocks for the benchmarks' HPPM_BENCH_CLOCK=cpu mode (POSIX clock_gettime), and
/// the machine's steal time (Linux /proc/stat).

#include <time.h>
#include <unistd.h>

#include <fstream>
#include <string>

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

/// CPU seconds the hypervisor gave to other guests while this virtual machine's CPUs wanted
/// to run, summed over its CPUs since boot (the `steal` column of /proc/stat's `cpu` line;
/// 10 ms resolution). 0 where it is not available. Two threads need both virtual CPUs at
/// once, so steal slows a 2-thread call more than a 1-thread one: benchmarks report it.
inline double stealSeconds() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  unsigned long long user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0,
                     steal = 0;
  if (!(in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal) ||
      cpu != "cpu") {
    return 0.0;
  }
  const long hz = sysconf(_SC_CLK_TCK);
  return hz > 0 ? static_cast<double>(steal) / static_cast<double>(hz) : 0.0;
}

}  // namespace hppm::bench
