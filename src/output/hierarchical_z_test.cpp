// TileDepthBounds: bounds seeded from the depth buffer, then kept by the
// writes a tile makes; exact again once writes have reached every pixel of a
// block, however many triangles made them.
#include "output/hierarchical_z.hpp"

#include <gtest/gtest.h>

#include "output/depth_stencil.hpp"

namespace tessera::output {
namespace {

constexpr uint32_t kCleared = 1000, kNear = 10, kFar = 20;

struct Fixture {
  DepthStencilTarget ds{kTileSize, kTileSize};
  TileDepthBounds hiz;
  Fixture() {
    for (int y = 0; y < kTileSize; ++y) {
      for (int x = 0; x < kTileSize; ++x) ds.depthRow(y)[x] = kCleared;
    }
    hiz.reset(&ds, 0, 0);
  }
  // Writes `w` at the pixels of block (0, 0) where keep(x, y), into the
  // buffer and into a record, as the back end does for one triangle.
  template <class Keep> BlockDepthWrites write(uint32_t w, Keep keep) {
    BlockDepthWrites writes;
    for (int y = 0; y < kBlockSize; ++y) {
      for (int x = 0; x < kBlockSize; ++x) {
        if (!keep(x, y)) continue;
        ds.depthRow(y)[x] = w;
        writes.add(w, x, y);
      }
    }
    return writes;
  }
};

TEST(HierarchicalZ, SeedsFromTheBufferAndScansPartialBlocks) {
  Fixture f;
  f.ds.depthRow(3)[5] = 7;
  f.ds.depthRow(kTileSize - 1)[kTileSize - 1] = 2000;
  f.hiz.reset(&f.ds, 0, 0);
  EXPECT_EQ(f.hiz.get(0, 0).lo, 7u);
  EXPECT_EQ(f.hiz.get(0, 0).hi, kCleared);
  EXPECT_EQ(f.hiz.get(kTileBlocks - 1, kTileBlocks - 1).hi, 2000u);
  EXPECT_EQ(f.hiz.tile().lo, 7u);
  EXPECT_EQ(f.hiz.tile().hi, 2000u);
}

TEST(HierarchicalZ, TwoTrianglesMeetingOnADiagonalMakeTheBoundsExact) {
  Fixture f;
  // The first half only widens: the other half still holds the cleared depth.
  f.hiz.update(0, 0, f.write(kNear, [](int x, int y) { return x > y; }));
  EXPECT_EQ(f.hiz.get(0, 0).lo, kNear);
  EXPECT_EQ(f.hiz.get(0, 0).hi, kCleared);
  // The second half completes the block: every pixel now holds kNear or kFar.
  f.hiz.update(0, 0, f.write(kFar, [](int x, int y) { return x <= y; }));
  EXPECT_EQ(f.hiz.get(0, 0).lo, kNear);
  EXPECT_EQ(f.hiz.get(0, 0).hi, kFar);
  EXPECT_TRUE(rejectsBlock(CompareOp::Less, kFar, kFar + 5, f.hiz.get(0, 0)));
  EXPECT_FALSE(rejectsBlock(CompareOp::Less, kFar - 1, kFar + 5, f.hiz.get(0, 0)));
}

TEST(HierarchicalZ, AWholeBlockWriteRestartsTheRange) {
  Fixture f;
  f.hiz.update(0, 0, f.write(kFar, [](int x, int) { return x < 4; }));
  f.hiz.update(0, 0, f.write(kNear, [](int, int) { return true; }));
  EXPECT_EQ(f.hiz.get(0, 0).lo, kNear);
  EXPECT_EQ(f.hiz.get(0, 0).hi, kNear);
  // A later partial write widens the exact bounds, which then stay exact.
  f.hiz.update(0, 0, f.write(kFar, [](int, int y) { return y == 0; }));
  EXPECT_EQ(f.hiz.get(0, 0).lo, kNear);
  EXPECT_EQ(f.hiz.get(0, 0).hi, kFar);
}

TEST(HierarchicalZ, WritesThatMissAPixelLeaveItsOldDepthInTheBounds) {
  Fixture f;
  // Two triangles that together cover all but pixel (7, 7).
  f.hiz.update(0, 0, f.write(kNear, [](int x, int y) { return x > y; }));
  f.hiz.update(0, 0, f.write(kFar, [](int x, int y) { return x < y || (x == y && x < 7); }));
  EXPECT_EQ(f.hiz.get(0, 0).hi, kCleared);
  EXPECT_FALSE(rejectsBlock(CompareOp::Less, kFar, kFar, f.hiz.get(0, 0)));
  // Reset forgets the writes: the next batch scans the buffer again.
  f.hiz.reset(&f.ds, 0, 0);
  f.hiz.update(0, 0, f.write(kNear, [](int x, int y) { return x == 7 && y == 7; }));
  EXPECT_EQ(f.hiz.get(0, 0).hi, kFar);
  EXPECT_EQ(f.hiz.get(0, 0).lo, kNear);
}

TEST(HierarchicalZ, AUniformResetTakesTheClearedWordAndForgetsTheLastBatch) {
  Fixture f;
  // A batch that completes block (0, 0), then a fast clear to kFar: the
  // bounds come from the cleared word, not from the buffer (which the tile
  // clears later) nor from the last batch's writes.
  f.hiz.update(0, 0, f.write(kNear, [](int, int) { return true; }));
  EXPECT_EQ(f.hiz.get(0, 0).hi, kNear);
  f.hiz.resetUniform(&f.ds, 0, 0, kFar);
  EXPECT_EQ(f.hiz.get(0, 0).lo, kFar);
  EXPECT_EQ(f.hiz.get(0, 0).hi, kFar);
  EXPECT_EQ(f.hiz.tile().lo, kFar);
  EXPECT_EQ(f.hiz.tile().hi, kFar);
  // A partial write widens the uniform bounds; the next plain reset scans.
  for (int y = 0; y < kBlockSize; ++y) {
    for (int x = 0; x < kBlockSize; ++x) f.ds.depthRow(y)[x] = kFar;
  }
  f.hiz.update(0, 0, f.write(kCleared, [](int x, int) { return x == 0; }));
  EXPECT_EQ(f.hiz.get(0, 0).lo, kFar);
  EXPECT_EQ(f.hiz.get(0, 0).hi, kCleared);
  f.hiz.reset(&f.ds, 0, 0);
  EXPECT_EQ(f.hiz.get(1, 0).lo, kCleared);  // the buffer outside block (0, 0)
  EXPECT_EQ(f.hiz.get(0, 0).lo, kFar);
}

TEST(HierarchicalZ, ABlockCutByTheTargetEdgeIsCompleteWithItsPixelsInside) {
  DepthStencilTarget ds(12, 12);  // block (1, 1) has 4 x 4 pixels in the target
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 12; ++x) ds.depthRow(y)[x] = kCleared;
  }
  TileDepthBounds hiz;
  hiz.reset(&ds, 0, 0);
  BlockDepthWrites writes;
  for (int y = 8; y < 12; ++y) {
    for (int x = 8; x < 12; ++x) {
      ds.depthRow(y)[x] = kNear;
      writes.add(kNear, x, y);
    }
  }
  hiz.update(1, 1, writes);
  EXPECT_EQ(hiz.get(1, 1).lo, kNear);
  EXPECT_EQ(hiz.get(1, 1).hi, kNear);
}

// rejectsBlock and acceptsBlock against the per-fragment comparison over a
// small domain of words: a block is rejected exactly when no pair of an
// incoming word in [triLo, triHi] and a stored word in [b.lo, b.hi] passes,
// and accepted exactly when every pair passes.
TEST(HierarchicalZ, RejectAndAcceptDecideABlockExactlyWhenEveryPairAgrees) {
  constexpr uint32_t kWords = 6;
  for (int o = 0; o <= int(CompareOp::Always); ++o) {
    const CompareOp op = CompareOp(o);
    for (uint32_t triLo = 0; triLo < kWords; ++triLo) {
      for (uint32_t triHi = triLo; triHi < kWords; ++triHi) {
        for (uint32_t lo = 0; lo < kWords; ++lo) {
          for (uint32_t hi = lo; hi < kWords; ++hi) {
            bool anyPass = false, allPass = true;
            for (uint32_t a = triLo; a <= triHi; ++a) {
              for (uint32_t b = lo; b <= hi; ++b) {
                const bool pass = compare(op, a, b);
                anyPass = anyPass || pass;
                allPass = allPass && pass;
              }
            }
            const DepthBounds bounds{lo, hi};
            EXPECT_EQ(rejectsBlock(op, triLo, triHi, bounds), !anyPass)
                << "op " << o << ", incoming [" << triLo << ", " << triHi << "], stored [" << lo << ", " << hi
                << "]";
            EXPECT_EQ(acceptsBlock(op, triLo, triHi, bounds), allPass)
                << "op " << o << ", incoming [" << triLo << ", " << triHi << "], stored [" << lo << ", " << hi
                << "]";
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::output
