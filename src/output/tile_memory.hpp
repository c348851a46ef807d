// Tile-local memory (P6): one worker's copy of a tile's colour and depth
// words, 64 words to a row. A 1080p target's rows lie 7680 bytes apart, so a
// tile's rows of colour and depth fall into a few of the L1 cache's sets and
// evict each other; the compact copy (32 KiB for one colour target and depth)
// stays in L1 while the tile's triangles are shaded, and the target is
// written once, when the tile is done.
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include <tessera/core/cache_line_allocator.hpp>
#include <tessera/core/limits.hpp>

#include "output/pixel_window.hpp"

namespace tessera::output {

class TileMemory {
 public:
  static constexpr size_t kWords = size_t(kTileSize) * size_t(kTileSize);

  // Room for `planes` tiles of words (colour targets and depth); kept
  // between draws, so that a frame's draws page none of it in again.
  void reserve(int planes) {
    if (planes_.size() < size_t(planes)) planes_.resize(size_t(planes));
  }
  // Plane i as the window of the tile whose top-left pixel is (x0, y0).
  PixelWindow window(int i, int x0, int y0) { return {planes_[size_t(i)].words, size_t(kTileSize), x0, y0}; }

 private:
  struct alignas(kCacheLine) Plane {
    uint32_t words[kWords];
  };
  std::vector<Plane> planes_;
};

// One 64-byte line, to a line-aligned destination, by non-temporal stores.
inline void streamLine(char* to, const char* from) {
#if defined(__AVX512F__)
  _mm512_stream_si512(reinterpret_cast<__m512i*>(to), _mm512_loadu_si512(from));
#elif defined(__AVX__)
  for (int i = 0; i < 64; i += 32) {
    _mm256_stream_si256(reinterpret_cast<__m256i*>(to + i),
                        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(from + i)));
  }
#else
  for (int i = 0; i < 64; i += 16) {
    _mm_stream_si128(reinterpret_cast<__m128i*>(to + i),
                     _mm_loadu_si128(reinterpret_cast<const __m128i*>(from + i)));
  }
#endif
}
// Orders the streaming stores made so far before the stores that follow.
inline void finishStreaming() { _mm_sfence(); }

// The w x h pixels at (x, y), from one window to another.
inline void copyPixels(const PixelWindow& from, const PixelWindow& to, int x, int y, int w, int h) {
  for (int row = y; row < y + h; ++row) std::memcpy(to.at(x, row), from.at(x, row), size_t(w) * 4);
}

// copyPixels for the end of a tile, whose rows go back to a target that is
// not read again soon: its whole 64-byte lines by non-temporal stores, which
// write a line without first reading it in for ownership and evict nothing
// to make room for it (W1 writes 16.6 MB of targets a frame this way); the
// partial lines at the ends of a row by ordinary copies. The streaming stores
// are weakly ordered: call finishStreaming() before another thread may read
// the target.
inline void streamPixels(const PixelWindow& from, const PixelWindow& to, int x, int y, int w, int h) {
  for (int row = y; row < y + h; ++row) {
    char* d = reinterpret_cast<char*>(to.at(x, row));
    const char* s = reinterpret_cast<const char*>(from.at(x, row));
    const size_t n = size_t(w) * 4;
    const size_t head = std::min(n, (kCacheLine - reinterpret_cast<uintptr_t>(d) % kCacheLine) % kCacheLine);
    const size_t lines = (n - head) / kCacheLine * kCacheLine;
    std::memcpy(d, s, head);
    for (size_t i = head; i < head + lines; i += kCacheLine) streamLine(d + i, s + i);
    std::memcpy(d + head + lines, s + head + lines, n - head - lines);
  }
}

// The w x h pixels at (x, y) set to `word`, 16 words to a store (a plain
// loop of 32-bit stores is not vectorised at -O2).
inline void fillPixels(const PixelWindow& to, int x, int y, int w, int h, uint32_t word) {
  using Words16 [[gnu::vector_size(64)]] = uint32_t;
  const Words16 v = Words16{} + word;
  for (int row = y; row < y + h; ++row) {
    uint32_t* p = to.at(x, row);
    int i = 0;
    for (; i + 16 <= w; i += 16) std::memcpy(p + i, &v, sizeof(v));
    for (; i < w; ++i) p[i] = word;
  }
}

}  // namespace tessera::output
