#pragma once
/// @file memory_meter.hpp
/// Measures the heap bytes a piece of code leaves allocated: hppm's server library replaces
/// the global operator new/delete (memory_meter.cpp) with versions that count, per thread,
/// the usable size of every block allocated minus every block freed (malloc_usable_size).
/// MapRegistry uses it to account the memory of each held map version (the PreparedMap with
/// its indexes, the grid of a grid map) against its byte budget.
///
///   AllocationMeter meter;                  // on this thread, from now
///   auto prepared = PreparedMap::build(m);  // everything it allocates and keeps...
///   std::size_t bytes = meter.retained();   // ...is counted here
///
/// Only allocations through operator new (every std container) and only this thread's are
/// counted; a block freed here that was allocated elsewhere lowers the count (retained() is
/// clamped at 0).

#include <cstddef>
#include <cstdint>

namespace hppm::server {

/// Net bytes allocated by this thread through operator new since it started.
std::int64_t threadNetAllocatedBytes() noexcept;

/// Gives the free memory inside malloc's heaps back to the system (glibc malloc_trim(0): every
/// arena, whole free pages in the middle of a heap too). hppmd calls it periodically: under
/// client churn glibc kept ~18 MB free inside its arenas next to ~19 MB in use, and one call
/// took RSS from 45.6 to 33.3 MiB (tests/soak/README.md). Takes each arena's lock in turn.
/// @return whether any memory was released.
bool releaseFreeHeap() noexcept;

class AllocationMeter {
 public:
  AllocationMeter() noexcept : start_(threadNetAllocatedBytes()) {}
  /// Bytes allocated and not freed by this thread since construction (>= 0).
  std::size_t retained() const noexcept {
    const std::int64_t d = threadNetAllocatedBytes() - start_;
    return d > 0 ? static_cast<std::size_t>(d) : 0;
  }

 private:
  std::int64_t start_;
};

}  // namespace hppm::server
