// Hierarchical Z (R9, P6): conservative bounds of the stored depth words of
// each 8x8-pixel block of one tile, so that a triangle whose depth range
// fails the depth test against a whole block is rejected before any of its
// fragments is interpolated or shaded.
//
// The bounds live only while one tile renders one batch of triangles: they
// are computed from the depth buffer the first time a block is asked for and
// kept up to date by the writes the tile itself makes. Nothing persists
// between batches, so writes made elsewhere (another draw, the application
// through DepthStencilTarget::depthRow) can never leave them stale.
//
// Depth words compare as unsigned integers in the order of the depths they
// encode (fixed point directly; non-negative floats by their bits), so the
// bounds are kept as words.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>

#include <tessera/core/limits.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/simd/lanes.hpp>

#include "output/pixel_window.hpp"

namespace tessera::output {

inline constexpr int kBlockSize = 8;  // pixels per block side
inline constexpr int kTileBlocks = kTileSize / kBlockSize;
static_assert(kTileSize % kBlockSize == 0);

struct DepthBounds {
  uint32_t lo = 0, hi = 0;  // every stored word w of the block has lo <= w <= hi
};

// The least lane of `lo` and the greatest of `hi`, by halving in registers:
// reading the lanes back one by one goes through the stack, and each such
// load of a vector just stored stalls store forwarding.
using BlockRowWords = simd::detail::VectorOf<uint32_t, kBlockSize>;
[[gnu::always_inline]] inline DepthBounds laneRange(BlockRowWords lo, BlockRowWords hi) {
  using W4 = simd::detail::VectorOf<uint32_t, 4>;
  W4 l = __builtin_shufflevector(lo, lo, 0, 1, 2, 3), l2 = __builtin_shufflevector(lo, lo, 4, 5, 6, 7);
  W4 h = __builtin_shufflevector(hi, hi, 0, 1, 2, 3), h2 = __builtin_shufflevector(hi, hi, 4, 5, 6, 7);
  l = l < l2 ? l : l2;
  h = h > h2 ? h : h2;
  l2 = __builtin_shufflevector(l, l, 2, 3, 0, 1);
  h2 = __builtin_shufflevector(h, h, 2, 3, 0, 1);
  l = l < l2 ? l : l2;
  h = h > h2 ? h : h2;
  l2 = __builtin_shufflevector(l, l, 1, 0, 3, 2);
  h2 = __builtin_shufflevector(h, h, 1, 0, 3, 2);
  l = l < l2 ? l : l2;
  h = h > h2 ? h : h2;
  return {l[0], h[0]};
}

// Whether no fragment with a depth word in [triLo, triHi] can pass `op`
// against any stored word in `b` (incoming OP stored passes).
inline bool rejectsBlock(CompareOp op, uint32_t triLo, uint32_t triHi, DepthBounds b) {
  switch (op) {
    case CompareOp::Never: return true;
    case CompareOp::Less: return triLo >= b.hi;
    case CompareOp::LessOrEqual: return triLo > b.hi;
    case CompareOp::Greater: return triHi <= b.lo;
    case CompareOp::GreaterOrEqual: return triHi < b.lo;
    case CompareOp::Equal: return triHi < b.lo || triLo > b.hi;
    case CompareOp::NotEqual: return b.lo == b.hi && triLo == triHi && triLo == b.lo;
    case CompareOp::Always: return false;
  }
  return false;
}

// Whether every fragment with a depth word in [triLo, triHi] passes `op`
// against every stored word in `b`: the block's depth test is decided without
// reading the buffer (HyperZ's trivial accept).
inline bool acceptsBlock(CompareOp op, uint32_t triLo, uint32_t triHi, DepthBounds b) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return triHi < b.lo;
    case CompareOp::LessOrEqual: return triHi <= b.lo;
    case CompareOp::Greater: return triLo > b.hi;
    case CompareOp::GreaterOrEqual: return triLo >= b.hi;
    case CompareOp::Equal: return b.lo == b.hi && triLo == triHi && triLo == b.lo;
    case CompareOp::NotEqual: return triHi < b.lo || triLo > b.hi;
    case CompareOp::Always: return true;
  }
  return false;
}

// The depth words written into one block, and which of its pixels they
// went to (bit (y % 8) * 8 + x % 8): gathered by the back end while one
// triangle shades the block, and accumulated per block over a batch.
struct BlockDepthWrites {
  uint32_t lo = ~0u, hi = 0;
  uint64_t pixels = 0;
  void add(uint32_t w, int x, int y) {
    lo = std::min(lo, w);
    hi = std::max(hi, w);
    pixels |= uint64_t(1) << ((y & (kBlockSize - 1)) * kBlockSize + (x & (kBlockSize - 1)));  // x, y >= 0
  }
  void add(const BlockDepthWrites& w) {
    lo = std::min(lo, w.lo);
    hi = std::max(hi, w.hi);
    pixels |= w.pixels;
  }
  static constexpr uint64_t kAllPixels = ~uint64_t(0);
};
static_assert(kBlockSize * kBlockSize == 64);

class TileDepthBounds {
 public:
  // Forgets every block; the tile's top-left pixel is (x0, y0). O(1): a tile
  // is reset for every batch it has triangles in (hundreds of times a frame
  // for a dense mesh), so the per-block state is marked stale by bits, not
  // rewritten.
  void reset(DepthStencilTarget* ds, int x0, int y0) {
    if (ds) {
      reset(PixelWindow::of(ds->depthRow(0), ds->width()), ds->width(), ds->height(), x0, y0);
    } else {
      reset(PixelWindow{}, 0, 0, x0, y0);
    }
  }
  // As above, the depth words read through `depth` (the target's, or tile
  // memory's), of a width x height target.
  void reset(const PixelWindow& depth, int width, int height, int x0, int y0) {
    depth_ = depth;
    width_ = width;
    height_ = height;
    x0_ = x0;
    y0_ = y0;
    known_ = 0;
    writtenSince_ = 0;
    uniform_ = false;
    tileKnown_ = false;
  }

  // As reset, for a tile that holds `word` everywhere (just cleared): the
  // bounds are known without reading the buffer.
  void resetUniform(const PixelWindow& depth, int width, int height, int x0, int y0, uint32_t word) {
    reset(depth, width, height, x0, y0);
    uniform_ = true;
    uniformWord_ = word;
  }
  void resetUniform(DepthStencilTarget* ds, int x0, int y0, uint32_t word) {
    reset(ds, x0, y0);
    uniform_ = true;
    uniformWord_ = word;
  }

  // Bounds over the whole tile (the level above the blocks).
  DepthBounds tile() {
    if (!tileKnown_) {
      for (uint64_t unknown = ~known_; unknown; unknown &= unknown - 1) {
        const int i = std::countr_zero(unknown);
        get(i % kTileBlocks, i / kTileBlocks);
      }
      // Every block known: a branch-free pass, which the compiler vectorises
      // (the bounds are recomputed after each write to the tile).
      uint32_t lo = ~0u, hi = 0;
      for (const DepthBounds& b : bounds_) lo = std::min(lo, b.lo), hi = std::max(hi, b.hi);
      tile_ = {lo, hi};
      tileKnown_ = true;
    }
    return tile_;
  }

  // Bounds of block (bx, by) of the tile (0..kTileBlocks-1), from the depth
  // buffer on first use (or the cleared word of a uniform tile).
  DepthBounds get(int bx, int by) {
    const int i = by * kTileBlocks + bx;
    const uint64_t bit = uint64_t(1) << i;
    if (!(known_ & bit)) {
      bounds_[size_t(i)] = uniform_ ? DepthBounds{uniformWord_, uniformWord_} : scan(bx, by);
      known_ |= bit;
    }
    return bounds_[size_t(i)];
  }

  // Accounts for the words a triangle wrote into block (bx, by). Every
  // pixel now holds the last word written to it, so once the writes since
  // some point have reached all 64 pixels, their range bounds the block
  // exactly as well as conservatively: a triangle that overwrote the whole
  // block restarts that range, and partial writes (two triangles meeting
  // along a diagonal) complete it. Until then the old bounds widen.
  void update(int bx, int by, const BlockDepthWrites& w) {
    if (w.pixels == 0) return;
    tileKnown_ = false;
    const size_t i = size_t(by * kTileBlocks + bx);
    const uint64_t bit = uint64_t(1) << i;
    BlockDepthWrites& since = written_[i];
    const uint64_t all = pixelsInTarget(bx, by);
    if ((w.pixels & all) == all || !(writtenSince_ & bit)) {
      since = w;
      writtenSince_ |= bit;
    } else {
      since.add(w);
    }
    if ((since.pixels & all) == all) {
      bounds_[i] = {since.lo, since.hi};
    } else {
      const DepthBounds b = get(bx, by);
      bounds_[i] = {std::min(b.lo, w.lo), std::max(b.hi, w.hi)};
    }
    known_ |= bit;
  }

 private:
  // The pixels of block (bx, by) that lie in the target (all 64 but at a
  // right or bottom edge that cuts the block).
  uint64_t pixelsInTarget(int bx, int by) const {
    const int w = std::clamp(width_ - (x0_ + bx * kBlockSize), 0, kBlockSize);
    const int h = std::clamp(height_ - (y0_ + by * kBlockSize), 0, kBlockSize);
    if (w == kBlockSize && h == kBlockSize) return BlockDepthWrites::kAllPixels;
    const uint64_t row = (uint64_t(1) << w) - 1;
    uint64_t m = 0;
    for (int y = 0; y < h; ++y) m |= row << (y * kBlockSize);
    return m;
  }

  DepthBounds scan(int bx, int by) const {
    DepthBounds b{~0u, 0};
    const int px0 = x0_ + bx * kBlockSize, py0 = y0_ + by * kBlockSize;
    const int px1 = std::min(px0 + kBlockSize, width_), py1 = std::min(py0 + kBlockSize, height_);
    if (px1 - px0 == kBlockSize) {
      // A whole block row is one vector: min and max lane-wise, then across.
      BlockRowWords lo{}, hi{};
      lo += ~0u;
      for (int y = py0; y < py1; ++y) {
        BlockRowWords w;
        std::memcpy(&w, depth_.at(px0, y), sizeof(w));
        lo = lo < w ? lo : w;
        hi = hi > w ? hi : w;
      }
      return laneRange(lo, hi);
    }
    for (int y = py0; y < py1; ++y) {
      for (int x = px0; x < px1; ++x) {
        const uint32_t word = *depth_.at(x, y);
        b.lo = std::min(b.lo, word);
        b.hi = std::max(b.hi, word);
      }
    }
    return b;
  }

  static_assert(kTileBlocks * kTileBlocks == 64, "one bit per block of a tile");
  PixelWindow depth_;
  int width_ = 0, height_ = 0;  // the target's
  int x0_ = 0, y0_ = 0;
  uint64_t known_ = 0;         // bit i: bounds_[i] is valid
  uint64_t writtenSince_ = 0;  // bit i: written_[i] holds this batch's writes
  bool uniform_ = false;       // the tile holds uniformWord_ everywhere (at reset)
  uint32_t uniformWord_ = 0;
  bool tileKnown_ = false;
  DepthBounds tile_{};
  std::array<DepthBounds, kTileBlocks * kTileBlocks> bounds_{};
  std::array<BlockDepthWrites, kTileBlocks * kTileBlocks> written_{};
};

}  // namespace tessera::output
