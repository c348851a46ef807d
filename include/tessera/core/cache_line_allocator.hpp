// An allocator whose storage starts on a 64-byte (cache-line) boundary.
//
// The render targets use it: with a width of 16 pixels or a multiple (RGBA8
// or 32-bit depth), every row and every 64-pixel tile column then starts on
// a line of its own, so that the tile write-out streams whole lines
// (output/tile_memory.hpp) and no two tiles share a line at their boundary.
#pragma once

#include <cstddef>
#include <new>

namespace tessera {

inline constexpr std::size_t kCacheLine = 64;

template <class T> struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <class U> CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kCacheLine)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(kCacheLine)); }
  friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
};

}  // namespace tessera
