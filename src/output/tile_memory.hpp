// Tile-local memory (P6): one worker's copy of a tile's colour and depth
// words, 64 words to a row. A 1080p target's rows lie 7680 bytes apart, so a
// tile's rows of colour and depth fall into a few of the L1 cache's sets and
// evict each other; the compact copy (32 KiB for one colour target and depth)
// stays in L1 while the tile's triangles are shaded, and the target is
// written once, when the tile is done.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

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
  struct alignas(64) Plane {
    uint32_t words[kWords];
  };
  std::vector<Plane> planes_;
};

// The w x h pixels at (x, y), from one window to another.
inline void copyPixels(const PixelWindow& from, const PixelWindow& to, int x, int y, int w, int h) {
  for (int row = y; row < y + h; ++row) std::memcpy(to.at(x, row), from.at(x, row), size_t(w) * 4);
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
