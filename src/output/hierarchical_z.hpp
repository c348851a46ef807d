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
#include <cstdint>

#include <tessera/core/limits.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/state.hpp>

namespace tessera::output {

inline constexpr int kBlockSize = 8;  // pixels per block side
inline constexpr int kTileBlocks = kTileSize / kBlockSize;
static_assert(kTileSize % kBlockSize == 0);

struct DepthBounds {
  uint32_t lo = 0, hi = 0;  // every stored word w of the block has lo <= w <= hi
};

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

// The depth words one block's shading wrote, gathered by the back end.
struct BlockDepthWrites {
  uint32_t lo = ~0u, hi = 0;
  int count = 0;  // pixels written (each at most once per triangle)
  void add(uint32_t w) {
    lo = std::min(lo, w);
    hi = std::max(hi, w);
    ++count;
  }
};

class TileDepthBounds {
 public:
  // Forgets every block; the tile's top-left pixel is (x0, y0).
  void reset(DepthStencilTarget* ds, int x0, int y0) {
    ds_ = ds;
    x0_ = x0;
    y0_ = y0;
    known_.fill(false);
    tileKnown_ = false;
  }

  // Bounds over the whole tile (the level above the blocks).
  DepthBounds tile() {
    if (!tileKnown_) {
      tile_ = {~0u, 0};
      for (int by = 0; by < kTileBlocks; ++by) {
        for (int bx = 0; bx < kTileBlocks; ++bx) {
          const DepthBounds b = get(bx, by);
          tile_ = {std::min(tile_.lo, b.lo), std::max(tile_.hi, b.hi)};
        }
      }
      tileKnown_ = true;
    }
    return tile_;
  }

  // Bounds of block (bx, by) of the tile (0..kTileBlocks-1), from the depth
  // buffer on first use.
  DepthBounds get(int bx, int by) {
    const int i = by * kTileBlocks + bx;
    if (!known_[size_t(i)]) {
      bounds_[size_t(i)] = scan(bx, by);
      known_[size_t(i)] = true;
    }
    return bounds_[size_t(i)];
  }

  // Accounts for the words a triangle wrote into block (bx, by): exact when
  // it overwrote all 64 pixels, else the old bounds widened to include them.
  void update(int bx, int by, const BlockDepthWrites& w) {
    if (w.count == 0) return;
    tileKnown_ = false;
    const size_t i = size_t(by * kTileBlocks + bx);
    if (w.count == kBlockSize * kBlockSize) {
      bounds_[i] = {w.lo, w.hi};
    } else {
      const DepthBounds b = get(bx, by);
      bounds_[i] = {std::min(b.lo, w.lo), std::max(b.hi, w.hi)};
    }
    known_[i] = true;
  }

 private:
  DepthBounds scan(int bx, int by) const {
    DepthBounds b{~0u, 0};
    const int px0 = x0_ + bx * kBlockSize, py0 = y0_ + by * kBlockSize;
    const int px1 = std::min(px0 + kBlockSize, ds_->width()), py1 = std::min(py0 + kBlockSize, ds_->height());
    for (int y = py0; y < py1; ++y) {
      const uint32_t* row = ds_->depthRow(y);
      for (int x = px0; x < px1; ++x) {
        b.lo = std::min(b.lo, row[x]);
        b.hi = std::max(b.hi, row[x]);
      }
    }
    return b;
  }

  DepthStencilTarget* ds_ = nullptr;
  int x0_ = 0, y0_ = 0;
  std::array<bool, kTileBlocks * kTileBlocks> known_{};
  bool tileKnown_ = false;
  DepthBounds tile_{};
  std::array<DepthBounds, kTileBlocks * kTileBlocks> bounds_{};
};

}  // namespace tessera::output
