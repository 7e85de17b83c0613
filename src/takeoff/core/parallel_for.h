#pragma once

// ParallelFor: the one way the library spreads work over cores.
//
// Items [0, num_items) are cut into chunks whose boundaries depend only on
// num_items and `chunk_size`, never on the number of threads, so a stage that
// keeps one workspace (and one random stream) per chunk gives the same result
// with one thread or many. Threads come from one process-wide pool created on
// first use; nothing is allocated per call.
//
// The body must not throw: if it does, the first exception is captured and
// rethrown on the calling thread after every chunk has finished.

#include <cstdint>
#include <exception>
#include <type_traits>
#include <utility>

namespace takeoff {

// Number of chunks ParallelFor cuts `num_items` into.
inline int NumChunks(int num_items, int chunk_size) {
  return num_items <= 0 ? 0 : (num_items + chunk_size - 1) / chunk_size;
}

namespace internal {
using ChunkFn = void (*)(void* context, int chunk, int begin, int end);
// Runs fn(context, chunk, begin, end) for every chunk on up to `num_threads`
// threads (the caller's included). num_threads <= 0 means all cores.
void RunChunks(int num_items, int chunk_size, int num_threads, ChunkFn fn, void* context);
}  // namespace internal

// Calls body(chunk, begin, end) for consecutive ranges of at most
// `chunk_size` items covering [0, num_items).
template <typename Body>
void ParallelFor(int num_items, int chunk_size, int num_threads, Body&& body) {
  using BodyType = std::remove_reference_t<Body>;
  internal::RunChunks(
      num_items, chunk_size, num_threads,
      [](void* context, int chunk, int begin, int end) {
        (*static_cast<BodyType*>(context))(chunk, begin, end);
      },
      const_cast<void*>(static_cast<const void*>(&body)));
}

// Number of hardware threads (at least 1).
int HardwareThreads();

}  // namespace takeoff
