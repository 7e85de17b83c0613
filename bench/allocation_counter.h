#pragma once

// Counts heap allocations in a benchmark program: include this header in
// exactly one file of the program. It replaces malloc and its kin with
// counting wrappers around glibc's own, so every allocation counts (C++ new,
// Eigen's and OpenCV's internal ones included). Sanitizer builds replace
// them themselves; there HeapAllocations() stays 0 and kCountsAllocations
// is false.

#include <atomic>
#include <cerrno>
#include <cstddef>

namespace takeoff::bench {
namespace internal {
inline std::atomic<long> heap_allocations{0};
}  // namespace internal

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kCountsAllocations = false;
#else
inline constexpr bool kCountsAllocations = true;
#endif

// Allocations so far in this process.
inline long HeapAllocations() { return internal::heap_allocations.load(std::memory_order_relaxed); }

}  // namespace takeoff::bench

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
inline void CountAllocation() {
  takeoff::bench::internal::heap_allocations.fetch_add(1, std::memory_order_relaxed);
}
void* malloc(size_t size) {
  CountAllocation();
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  CountAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  CountAllocation();
  return __libc_realloc(pointer, size);
}
void* memalign(size_t alignment, size_t size) {
  CountAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  CountAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** pointer, size_t alignment, size_t size) {
  CountAllocation();
  *pointer = __libc_memalign(alignment, size);
  return *pointer != nullptr ? 0 : ENOMEM;
}
}
#endif
