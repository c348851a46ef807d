// Where the back end finds a target's 32-bit pixels (RGBA8 colours or depth
// words): in the target itself, or in a tile-local copy of one tile
// (output/tile_memory.hpp). Both are addressed by image coordinates, so that
// nothing that shades or tests a pixel knows which one it writes.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tessera::output {

struct PixelWindow {
  uint32_t* base = nullptr;  // the word of pixel (x0, y0)
  size_t pitch = 0;          // words from one row to the next
  int x0 = 0, y0 = 0;

  // A whole target: pixel (0, 0) at `words`, rows `width` words apart.
  static PixelWindow of(uint32_t* words, int width) { return {words, size_t(width), 0, 0}; }

  uint32_t* at(int x, int y) const { return base + size_t(y - y0) * pitch + size_t(x - x0); }
};

}  // namespace tessera::output
