// The counting global operator new/delete behind AllocationMeter (memory_meter.hpp). Every
// form of the replaceable allocation functions is defined here so that each allocation and
// each release goes through the same count; blocks come from malloc / aligned_alloc.
#include "hppm/server/memory_meter.hpp"

#include <malloc.h>

#include <cstdlib>
#include <new>

// ThreadSanitizer's runtime defines the global operator new/delete itself (its own allocator
// tracks every block), so under TSan (the tsan lane of .ci/sanitizers.sh) they are not
// replaced: the meter then counts nothing and map versions are accounted as 0 bytes. The
// tsan lane runs no budget test; every other build, ASan's included, counts.
#if defined(__SANITIZE_THREAD__)
#define HPPM_COUNTING_NEW 0
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define HPPM_COUNTING_NEW 0
#endif
#endif
#ifndef HPPM_COUNTING_NEW
#define HPPM_COUNTING_NEW 1
#endif

namespace {

// Constant-initialised: no TLS wrapper, safe from any allocation (also during thread exit).
thread_local std::int64_t t_net_bytes = 0;

void* allocate(std::size_t size) {
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p != nullptr) t_net_bytes += static_cast<std::int64_t>(malloc_usable_size(p));
  return p;
}

void* allocateAligned(std::size_t size, std::align_val_t align) {
  const auto a = static_cast<std::size_t>(align);
  void* p = nullptr;
  if (posix_memalign(&p, a < sizeof(void*) ? sizeof(void*) : a, size == 0 ? 1 : size) != 0) {
    return nullptr;
  }
  t_net_bytes += static_cast<std::int64_t>(malloc_usable_size(p));
  return p;
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  t_net_bytes -= static_cast<std::int64_t>(malloc_usable_size(p));
  std::free(p);
}

void* allocateOrThrow(std::size_t size) {
  for (;;) {
    if (void* p = allocate(size)) return p;
    std::new_handler h = std::get_new_handler();
    if (h == nullptr) throw std::bad_alloc();
    h();
  }
}

void* allocateAlignedOrThrow(std::size_t size, std::align_val_t align) {
  for (;;) {
    if (void* p = allocateAligned(size, align)) return p;
    std::new_handler h = std::get_new_handler();
    if (h == nullptr) throw std::bad_alloc();
    h();
  }
}

}  // namespace

namespace hppm::server {

std::int64_t threadNetAllocatedBytes() noexcept {
  return t_net_bytes;
}

}  // namespace hppm::server

#if HPPM_COUNTING_NEW
void* operator new(std::size_t size) {
  return allocateOrThrow(size);
}
void* operator new[](std::size_t size) {
  return allocateOrThrow(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return allocate(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return allocate(size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return allocateAlignedOrThrow(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return allocateAlignedOrThrow(size, a);
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateAligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateAligned(size, a);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
#endif  // HPPM_COUNTING_NEW

bool hppm::server::releaseFreeHeap() noexcept {
  return malloc_trim(0) != 0;
}
