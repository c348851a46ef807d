// The tile write-out (streamPixels): the same bytes as copyPixels for every
// alignment of the destination rows and every tile width, nothing outside the
// window touched; and the render targets' storage on cache lines, so that a
// 1080p target's rows and tile columns start on lines of their own.
#include "output/tile_memory.hpp"

#include <cstdint>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/pipeline/resources.hpp>

namespace tessera::output {
namespace {

TEST(TileMemory, StreamPixelsCopiesWhatCopyPixelsCopiesAtEveryAlignment) {
  constexpr int kPitch = 100;  // words: the rows' alignment changes from row to row
  TileMemory memory;
  memory.reserve(1);
  const PixelWindow tile = memory.window(0, 0, 0);
  for (int y = 0; y < kTileSize; ++y) {
    for (int x = 0; x < kTileSize; ++x) *tile.at(x, y) = uint32_t(y * 1000 + x);
  }
  // Targets starting 0..15 words past a cache line, tiles 1..64 pixels wide.
  std::vector<uint32_t, CacheLineAllocator<uint32_t>> streamed(size_t(kPitch) * 8 + 16),
      copied(streamed.size());
  for (int offset = 0; offset < 16; ++offset) {
    for (int w = 1; w <= kTileSize; ++w) {
      std::iota(streamed.begin(), streamed.end(), 0xabc00000u);
      copied = streamed;
      const PixelWindow a{streamed.data() + offset, size_t(kPitch), 0, 0};
      const PixelWindow b{copied.data() + offset, size_t(kPitch), 0, 0};
      streamPixels(tile, a, 0, 2, w, 5);
      finishStreaming();
      copyPixels(tile, b, 0, 2, w, 5);
      ASSERT_EQ(streamed, copied) << "offset " << offset << " words, width " << w;
    }
  }
}

TEST(TileMemory, TargetsStartOnACacheLine) {
  for (const int width : {1, 7, 16, 1920}) {
    const ColorTarget color(width, 3);
    DepthStencilTarget depth(width, 3, DepthFormat::D32_Float);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(color.pixel(0, 0)) % kCacheLine, 0u) << width;
    EXPECT_EQ(reinterpret_cast<uintptr_t>(depth.depthRow(0)) % kCacheLine, 0u) << width;
  }
}

}  // namespace
}  // namespace tessera::output
