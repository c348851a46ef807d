// Cache hints for the data that one thread of the parallel pipeline writes and
// another reads: the front end's shaded vertices and set-up triangles, which
// the next pass takes on whichever thread picks up the work.
//
// A line the other core holds costs far more than a line from memory to read
// (it comes from that core's cache) or to write (its copy is invalidated
// first): on the 2-vCPU virtual machine of docs/performance.md a round trip
// between the cores took 390 ns. The hardware prefetchers do not see these
// accesses coming, because the back end follows lists and the front end
// writes where the last pass read. So the loops that walk such data ask for
// the lines a few elements ahead. A hint changes no result.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tessera::pipeline {

constexpr std::size_t kCacheLine = 64;

// fn(line) for the address of each cache line that [p, p + bytes) touches.
template <class Fn> void forEachLine(const void* p, std::size_t bytes, Fn&& fn) {
  if (bytes == 0) return;
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(p) & ~std::uintptr_t(kCacheLine - 1);
  const std::uintptr_t last =
      (reinterpret_cast<std::uintptr_t>(p) + bytes - 1) & ~std::uintptr_t(kCacheLine - 1);
  for (std::uintptr_t a = first; a <= last; a += kCacheLine) fn(reinterpret_cast<const char*>(a));
}

// The prefetches are asm statements: GCC at -O2 deletes loops of
// __builtin_prefetch whose end it cannot prove, and did so here.

// Asks for the lines of [p, p + bytes) for reading.
inline void prefetchForRead(const void* p, std::size_t bytes) {
#if defined(__SSE__)
  forEachLine(p, bytes, [](const char* line) { asm volatile("prefetcht0 %0" : : "m"(*line)); });
#endif
}

// Asks for the lines of [p, p + bytes) for writing: PREFETCHW, which takes the
// line away from the other caches, where the build targets a CPU that has it
// (-mprfchw, CMakeLists.txt), else a read prefetch.
inline void prefetchForWrite(const void* p, std::size_t bytes) {
#if defined(__PRFCHW__)
  forEachLine(p, bytes, [](const char* line) { asm volatile("prefetchw %0" : : "m"(*line)); });
#else
  prefetchForRead(p, bytes);
#endif
}

}  // namespace tessera::pipeline
