// The fast triangle rasterizer: tile -> 8x8 blocks -> 2x2 quads.
//
// Edge functions are linear, so over a block their extremes lie at the
// block's corner pixel centres: four evaluations decide whether a block is
// outside an edge (skip it), inside all three (every pixel covered, no
// per-pixel test) or crossed by an edge (test its pixels). Per-pixel values
// are stepped from exact int64 values by exact integer adds, so every pixel
// gets the same edge values, coverage and interpolated inputs as the
// reference rasterizer computes directly (triangle_rasterizer.cpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "output/fragment_backend_spans.hpp"
#include "raster/rasterizer.hpp"
#include "setup/interpolation.hpp"

namespace tessera::raster {

namespace {

using output::kBlockSize;
using Int64x4 = simd::detail::VectorOf<int64_t, 4>;

// The triangle's window depth range as depth words, widened by more than the
// rounding error of interpolateTriangle, so that every fragment's word lies
// inside it. For covered pixels the barycentrics lie in [0, 1] up to a few
// ulps, so the interpolated depth is within a few ulps of the vertices' range;
// 2^-18 of the magnitudes involved is a wide margin.
struct DepthRange {
  uint32_t lo, hi;
};
DepthRange depthRange(const setup::TriangleSetup& t, const output::FragmentBackend& backend) {
  const float zmin = std::min({t.z[0], t.z[1], t.z[2]}), zmax = std::max({t.z[0], t.z[1], t.z[2]});
  const float margin = (std::max(std::abs(zmin), std::abs(zmax)) + 2.0f * (zmax - zmin)) * 0x1p-18f;
  return {backend.depthWord(zmin + t.depthBias - margin), backend.depthWord(zmax + t.depthBias + margin)};
}

// float(e) for exact edge values |e| < 2^51, lane-wise. AVX-512DQ converts
// int64 lanes to float directly, rounding once as the scalar conversion does.
// Without it, e becomes a double exactly (added to the bits of 1.5 * 2^52,
// whose ulp is 1), and that double rounds to the same float as the integer
// would.
template <int N> Float<N> edgeToFloat(simd::detail::VectorOf<int64_t, N> e) {
#if defined(__AVX512DQ__)
  return Float<N>::fromVector(__builtin_convertvector(e, typename Float<N>::Vec));
#else
  using D = simd::detail::VectorOf<double, N>;
  const int64_t magicBits = 0x4338000000000000;  // 1.5 * 2^52
  const auto biased = e + magicBits;
  D d;
  std::memcpy(&d, &biased, sizeof(d));
  d = d - 6755399441055744.0;
  return Float<N>::fromVector(__builtin_convertvector(d, typename Float<N>::Vec));
#endif
}

// An edge function's values at a block row's 8 pixels, as two halves of 4
// (AVX2 compares int64 lanes 4 at a time; GCC scalarises a compare of 8).
struct EdgeRow {
  Int64x4 left, right;
  EdgeRow& operator+=(int64_t step) {
    left += step;
    right += step;
    return *this;
  }
};

// Bit k set where lane k (a pixel of a block row, or a block of a row of
// blocks) has E > bound, for one edge.
uint32_t edgeBits(const EdgeRow& e, int64_t bound) {
#if defined(__AVX512VL__)
  const __m256i b = _mm256_set1_epi64x(bound);
  return uint32_t(_mm256_cmpgt_epi64_mask(__m256i(e.left), b)) |
         uint32_t(_mm256_cmpgt_epi64_mask(__m256i(e.right), b)) << 4;
#elif defined(__AVX__)
  const Int64x4 left = e.left > bound, right = e.right > bound;
  return uint32_t(_mm256_movemask_pd(__m256d(left))) | uint32_t(_mm256_movemask_pd(__m256d(right))) << 4;
#else
  uint32_t bits = 0;
  for (int k = 0; k < 4; ++k)
    bits |= uint32_t(e.left[k] > bound) << k | uint32_t(e.right[k] > bound) << (k + 4);
  return bits;
#endif
}

// Bit k set where pixel k of the row has E > bound for all three edges.
uint32_t rowCoverage(const EdgeRow e[3], const int64_t bound[3]) {
  return edgeBits(e[0], bound[0]) & edgeBits(e[1], bound[1]) & edgeBits(e[2], bound[2]);
}

// kLaneBit[b][k]: all ones where bit b of lane number k is set. Offsets s * k
// are built from these with ands and adds; the vectors load from the table,
// where lane-by-lane inserts would be stored to the stack and read back as
// one vector, which stalls store forwarding on every triangle.
alignas(64) constexpr int64_t kLaneBit[4][16] = {
    {0, -1, 0, -1, 0, -1, 0, -1, 0, -1, 0, -1, 0, -1, 0, -1},
    {0, 0, -1, -1, 0, 0, -1, -1, 0, 0, -1, -1, 0, 0, -1, -1},
    {0, 0, 0, 0, -1, -1, -1, -1, 0, 0, 0, 0, -1, -1, -1, -1},
    {0, 0, 0, 0, 0, 0, 0, 0, -1, -1, -1, -1, -1, -1, -1, -1},
};
template <int N> simd::detail::VectorOf<int64_t, N> laneBit(int b) {
  simd::detail::VectorOf<int64_t, N> m;
  std::memcpy(&m, kLaneBit[b], sizeof(m));
  return m;
}

}  // namespace

template <int N> const SpanOffsets<N>& SpanOffsets<N>::get(const int64_t stepX[3], const int64_t stepY[3]) {
  if (!ready) {
    // Lane k is pixel (2 (k / 4) + (k & 1), (k >> 1) & 1): x from lane bits
    // 0, 2 and 3, y from lane bit 1. Exact int64 ands and adds (int64 lane
    // multiplies are not AVX2 instructions).
    using V = simd::detail::VectorOf<int64_t, N>;
    const V bit0 = laneBit<N>(0), bit1 = laneBit<N>(1), bit2 = laneBit<N>(2), bit3 = laneBit<N>(3);
    for (int i = 0; i < 3; ++i) {
      const V sx = V{} + stepX[i], sy = V{} + stepY[i];
      edge[i] = (sx & bit0) + ((sx + sx) & bit2) + ((sx * 4) & bit3) + (sy & bit1);
    }
    ready = true;
  }
  return *this;
}

namespace {

// The lanes of an 8-lane span from a block's coverage: quad q (q = 0, 1)
// takes bits 2q, 2q + 1 of the row at `shift` and of the row below, as its
// lanes (0,0), (1,0), (0,1), (1,1).
uint32_t spanCoverage8(uint64_t mask, int shift) {
  const uint32_t top = uint32_t(mask >> shift) & 0xfu, bottom = uint32_t(mask >> (shift + kBlockSize)) & 0xfu;
  return (top & 3u) | (bottom & 3u) << 2 | (top & 0xcu) << 2 | (bottom & 0xcu) << 4;
}

// The blocks and pixels of r that a triangle covers, counted as the block
// loop of rasterizeTriangleBlocks counts them (a block where it covers a
// pixel of r), for a triangle that fails the depth test everywhere in the
// tile: its blocks need no shading, only their count. Blocks are judged a
// row of up to eight at a time, one int64 lane each, by each edge's least and
// greatest value over a whole block's 64 pixel centres: outside an edge,
// inside it, or crossed by it. A block is then tested pixel by pixel against
// the edges that cross it alone (W1's hidden quads: the one diagonal edge in
// the tiles it crosses), with the block loop's exact values.
struct Coverage {
  uint32_t blocks = 0, pixels = 0;
};
[[gnu::noinline]] Coverage countCoverage(const setup::TriangleSetup& t, const setup::PixelRect& r,
                                         const int64_t stepX[3], const int64_t stepY[3],
                                         const int64_t coverBound[3], const bool edgeInside[3],
                                         const EdgeRow rowSteps[3]) {
  constexpr int64_t kHalf = kSubpixelOne / 2;
  constexpr int kLanes = 8;  // blocks judged at once: an EdgeRow's lanes
  const int bx0 = r.x0 & ~(kBlockSize - 1), by0 = r.y0 & ~(kBlockSize - 1);
  // E at the top-left pixel centre of a row's first block, and lane k's offset
  // from it (k blocks to the right). A block is inside edge i at all its
  // pixels where its corner value exceeds insideAbove[i], and outside it at
  // all of them where the value does not exceed crossedAbove[i]. An edge that
  // all of r is inside takes no part (bounds at INT64_MIN).
  int64_t rowCorner[3], insideAbove[3], crossedAbove[3];
  EdgeRow blockOffsets[3];
  for (int i = 0; i < 3; ++i) {
    rowCorner[i] = t.edge(i, int64_t(bx0) * kSubpixelOne + kHalf, int64_t(by0) * kSubpixelOne + kHalf);
    blockOffsets[i] = {rowSteps[i].left * kBlockSize, rowSteps[i].right * kBlockSize};
    const int64_t dx = (kBlockSize - 1) * stepX[i], dy = (kBlockSize - 1) * stepY[i];
    const int64_t least = std::min<int64_t>(dx, 0) + std::min<int64_t>(dy, 0);
    const int64_t greatest = std::max<int64_t>(dx, 0) + std::max<int64_t>(dy, 0);
    insideAbove[i] = edgeInside[i] ? INT64_MIN : coverBound[i] - least;
    crossedAbove[i] = edgeInside[i] ? INT64_MIN : coverBound[i] - greatest;
  }
  Coverage c;
  for (int by = by0; by < r.y1; by += kBlockSize) {
    const int y0 = std::max(by, r.y0), y1 = std::min(by + kBlockSize, r.y1);
    // The block bits of r's rows y0..y1 - 1.
    const uint64_t rows = (~uint64_t(0) >> (kBlockSize * (kBlockSize - (y1 - y0))))
                          << ((y0 - by) * kBlockSize);
    for (int cx = bx0; cx < r.x1; cx += kLanes * kBlockSize) {
      const int lanes = std::min(kLanes, (r.x1 - cx + kBlockSize - 1) / kBlockSize);
      uint32_t candidates = (1u << lanes) - 1u, insideEdge[3];  // bit k: block k
      for (int i = 0; i < 3; ++i) {
        EdgeRow corners = blockOffsets[i];
        corners += rowCorner[i] + int64_t(cx - bx0) * stepX[i];
        candidates &= edgeBits(corners, crossedAbove[i]);
        insideEdge[i] = edgeBits(corners, insideAbove[i]);
      }
      for (; candidates; candidates &= candidates - 1) {
        const int k = std::countr_zero(candidates);
        const int bx = cx + k * kBlockSize;
        const int x0 = std::max(bx, r.x0), x1 = std::min(bx + kBlockSize, r.x1);
        // r's pixels of the block, less those outside an edge that crosses it.
        uint64_t mask = (((1ull << (x1 - x0)) - 1) << (x0 - bx)) * 0x0101010101010101ull & rows;
        for (int i = 0; i < 3; ++i) {
          if ((insideEdge[i] >> k) & 1u) continue;
          EdgeRow e = rowSteps[i];
          e += rowCorner[i] + int64_t(bx - bx0) * stepX[i] + int64_t(y0 - by) * stepY[i];
          uint64_t covered = 0;
          for (int y = y0; y < y1; ++y) {
            covered |= uint64_t(edgeBits(e, coverBound[i])) << ((y - by) * kBlockSize);
            e += stepY[i];
          }
          mask &= covered;
        }
        c.blocks += mask != 0;
        c.pixels += uint32_t(std::popcount(mask));
      }
    }
    for (int i = 0; i < 3; ++i) rowCorner[i] += kBlockSize * stepY[i];
  }
  return c;
}

// The span's inputs, interpolated into `in` at the lanes whose edge values
// are e + offsets; returns their window depths. Nothing where `needed` is
// false (no varying to interpolate, and the back end reads no depth): the
// depths are then NaN, which the back end does not read.
template <int N>
[[gnu::always_inline]] inline Float<N> interpolateSpan(const setup::TriangleInterpolator& interpolate,
                                                       const SpanOffsets<N>& offsets, const int64_t e[3],
                                                       bool needed, FragmentInput<Float<N>>& in) {
  if (!needed) return Float<N>(std::numeric_limits<float>::quiet_NaN());
  Float<N> l[3];
  for (int i = 0; i < 3; ++i) l[i] = edgeToFloat<N>(offsets.edge[i] + e[i]);
  Float<N> z;
  interpolate(l, in, z);
  return z;
}

template <int N>
void shadeSpan(const setup::TriangleInterpolator& interpolate, const SpanOffsets<N>& offsets,
               const int64_t e[3], bool interpolates, int qx, int qy, uint32_t coverage,
               FragmentInput<Float<N>>& in, output::FragmentBackend& backend) {
  backend.shadeSpan<N>(qx, qy, coverage, in, interpolateSpan<N>(interpolate, offsets, e, interpolates, in));
}

// A block whose 64 pixels are all covered and inside the targets: its four
// rows of quads as whole spans, one of 16 lanes or two of 8 per row, shaded
// together. A function of its own, where its values stay in registers: in the
// block loop of rasterizeTriangleBlocks they are spilled and reloaded around
// every span.
template <int N>
[[gnu::noinline]] void shadeWholeBlock(const setup::TriangleInterpolator& interpolate,
                                       const SpanOffsets<N>& offsets, const int64_t blockCorner[3],
                                       const int64_t stepX[3], const int64_t stepY[3], bool interpolates,
                                       int bx, int by, FragmentInput<Float<N>>* in,
                                       output::FragmentBackend& backend) {
  using Backend = output::FragmentBackend;
  constexpr int K = Backend::kBlockSpans<N>;
  Float<N> z[K];
#pragma GCC unroll 8
  for (int s = 0; s < K; ++s) {
    const int dx = Backend::blockSpanX<N>(bx, s) - bx, dy = Backend::blockSpanY<N>(by, s) - by;
    int64_t e[3];
    for (int i = 0; i < 3; ++i) e[i] = blockCorner[i] + dx * stepX[i] + dy * stepY[i];
    z[s] = interpolateSpan<N>(interpolate, offsets, e, interpolates, in[s]);
  }
  backend.shadeBlockInline<N>(bx, by, in, z);
}

}  // namespace

void rasterizeTriangleBlocks(const setup::TriangleSetup& t, const InterpolationInfo& info,
                             const setup::PixelRect& tile, output::FragmentBackend& backend,
                             output::TileDepthBounds* hiz, int laneWidth, BlockRasterScratch& scratch,
                             PipelineStats& stats) {
  constexpr int64_t kHalf = kSubpixelOne / 2;
  const setup::PixelRect r{std::max(t.bounds.x0, tile.x0), std::max(t.bounds.y0, tile.y0),
                           std::min(t.bounds.x1, tile.x1), std::min(t.bounds.y1, tile.y1)};
  if (r.x0 >= r.x1 || r.y0 >= r.y1) return;

  // E_i(px + 1, py) - E_i(px, py) and E_i(px, py + 1) - E_i(px, py), per pixel.
  int64_t stepX[3], stepY[3], minInside[3];
  for (int i = 0; i < 3; ++i) {
    const int a = i == 2 ? 0 : i + 1, b = i == 0 ? 2 : (i == 1 ? 0 : 1);
    stepX[i] = -(t.y[b] - t.y[a]) * kSubpixelOne;
    stepY[i] = (t.x[b] - t.x[a]) * kSubpixelOne;
    minInside[i] = t.minInside(i);  // covered: E_i >= minInside[i] (the top-left rule)
  }
  // Covered: E_i >= minInside[i], that is E_i > minInside[i] - 1 (AVX2 has no int64 >=).
  int64_t coverBound[3];
  for (int i = 0; i < 3; ++i) coverBound[i] = minInside[i] - 1;
  // E_i at pixel centre (px, py) from its value at r's first pixel: E_i is linear, so these are
  // TriangleSetup::edge's exact values, a multiply per axis where edge() reloads and subtracts the vertices
  // for every block.
  int64_t edgeAtOrigin[3];
  for (int i = 0; i < 3; ++i) {
    edgeAtOrigin[i] = t.edge(i, int64_t(r.x0) * kSubpixelOne + kHalf, int64_t(r.y0) * kSubpixelOne + kHalf);
  }
  auto edgeAt = [&](int i, int px, int py) {
    return edgeAtOrigin[i] + int64_t(px - r.x0) * stepX[i] + int64_t(py - r.y0) * stepY[i];
  };

  // Edge values of pixels 0..7 of a block row relative to its first pixel.
  EdgeRow rowSteps[3];
  const Int64x4 bit0 = laneBit<4>(0), bit1 = laneBit<4>(1);  // pixel k = 0..3: its bits 0 and 1
  for (int i = 0; i < 3; ++i) {
    const Int64x4 s = Int64x4{} + stepX[i];
    rowSteps[i].left = (s & bit0) + ((s + s) & bit1);
    rowSteps[i].right = rowSteps[i].left + (s * 4);
  }

  // The covered pixels of columns x0..x1 - 1 and rows y0..y1 - 1 of the block
  // at (bx, by), bit (y - by) * 8 + (x - bx): a block row's 8 pixels at once,
  // the same exact int64 values compared lane-wise.
  auto coveredPixels = [&](int bx, int by, int x0, int x1, int y0, int y1) {
    const uint64_t rowMask = ((1ull << (x1 - x0)) - 1) << (x0 - bx);
    EdgeRow rowStart[3];
    for (int i = 0; i < 3; ++i) rowStart[i] = rowSteps[i], rowStart[i] += edgeAt(i, bx, y0);
    uint64_t mask = 0;
    for (int y = y0; y < y1; ++y) {
      mask |= (rowCoverage(rowStart, coverBound) & rowMask) << ((y - by) * kBlockSize);
      for (int i = 0; i < 3; ++i) rowStart[i] += stepY[i];
    }
    return mask;
  };

  // Where r lies in one block (most triangles of a dense mesh), its pixels
  // are tested at once, and a triangle that covers none of them (a fifth of
  // W4's) costs nothing more.
  const bool singleBlock = (r.x0 & ~(kBlockSize - 1)) == ((r.x1 - 1) & ~(kBlockSize - 1)) &&
                           (r.y0 & ~(kBlockSize - 1)) == ((r.y1 - 1) & ~(kBlockSize - 1));
  uint64_t singleMask = 0;
  if (singleBlock) {
    singleMask = coveredPixels(r.x0 & ~(kBlockSize - 1), r.y0 & ~(kBlockSize - 1), r.x0, r.x1, r.y0, r.y1);
    if (!singleMask) return;
  }
  // The level above the blocks (for r of more than one block): r lies outside
  // an edge (nothing to do), or inside some edges, which then need no test in
  // any block.
  bool edgeInside[3] = {false, false, false};
  for (int i = 0; i < 3 && !singleBlock; ++i) {
    const setup::TriangleSetup::EdgeRange e = t.edgeRange(i, r);
    if (e.hi < minInside[i]) return;
    edgeInside[i] = e.lo >= minInside[i];
  }
  const bool inside = edgeInside[0] && edgeInside[1] && edgeInside[2];
  // The edges each block is tested against: those r is not inside, and none where r is one block (its
  // pixels are tested at once).
  uint32_t edgesToTest = 0;
  for (int i = 0; i < 3 && !singleBlock; ++i) edgesToTest |= uint32_t(!edgeInside[i]) << i;

  const bool useHiZ = hiz && backend.hierarchicalZ();
  DepthRange range{};
  bool tileRejected = false;
  if (useHiZ) {
    range = depthRange(t, backend);
    // The triangle fails against the whole tile's bounds. Where it covers
    // all of r, counted as the blocks would be; else only its covered blocks
    // are found and counted, without a look at their bounds. The tile's
    // bounds are asked for only where r spans a quarter of the tile or more:
    // they cost a pass over all 64 blocks whenever a write has changed them
    // (a dense mesh's one-pixel triangles, "inside" their one-pixel r, would
    // pay it every time).
    const uint64_t blocksX = uint64_t((r.x1 - 1) / kBlockSize - r.x0 / kBlockSize + 1);
    const uint64_t blocksY = uint64_t((r.y1 - 1) / kBlockSize - r.y0 / kBlockSize + 1);
    const bool wide = blocksX * blocksY >= uint64_t(output::kTileBlocks * output::kTileBlocks / 4);
    tileRejected = wide && output::rejectsBlock(backend.depthCompare(), range.lo, range.hi, hiz->tile());
    if (inside && tileRejected) {
      stats.blocksRasterized += blocksX * blocksY;
      stats.blocksRejectedHiZ += blocksX * blocksY;
      backend.rejectFragments(uint32_t((r.x1 - r.x0) * (r.y1 - r.y0)));
      return;
    }
  }

  if (tileRejected) {
    const Coverage c = countCoverage(t, r, stepX, stepY, coverBound, edgeInside, rowSteps);
    stats.blocksRasterized += c.blocks;
    stats.blocksRejectedHiZ += c.blocks;
    backend.rejectFragments(c.pixels);
    return;
  }

  FragmentInput<FragmentLanes>& in = scratch.in4;
  FragmentInput<Float<8>>* const in8 = scratch.in8.data();
  FragmentInput<Float<16>>* const in16 = scratch.in16.data();
  // A shader that does not read fragCoord sees NaN there (its default), not what an earlier draw left.
  if (backend.readsFragCoord()) {
    scratch.fragCoordWritten = true;
  } else if (scratch.fragCoordWritten) {
    in = FragmentInput<FragmentLanes>{};
    scratch.in8.fill(FragmentInput<Float<8>>{});
    scratch.in16.fill(FragmentInput<Float<16>>{});
    scratch.fragCoordWritten = false;
  }
  const bool spans = laneWidth > 4 && backend.spans();
  SpanOffsets<8>& offsets8 = scratch.offsets8;
  SpanOffsets<16>& offsets16 = scratch.offsets16;
  offsets8.ready = offsets16.ready = false;  // this triangle's are computed on its first span
  const std::optional<setup::VaryingGroups> ownGroups =
      info.groups ? std::nullopt
                  : std::optional<setup::VaryingGroups>(std::in_place, info.varyingCount, info.modes);
  const setup::TriangleInterpolator interpolate(t, info.groups ? *info.groups : *ownGroups,
                                                backend.readsFragCoord());
  // Spans of a draw with only flat varyings that reads no depth (W2) need no interpolation at all.
  const bool spansInterpolate = backend.readsDepth() || interpolate.interpolatesVaryings();
  // The triangle's own values (facing, primitive id, flat varyings) go into
  // the inputs once, on their first use: inputs [0, count) of a width whose
  // first `ready` have them.
  int ready4 = 0, ready8 = 0, ready16 = 0;
  auto withTriangle = [&](auto* inputs, int count, int& ready) -> const setup::TriangleInterpolator& {
    for (; ready < count; ++ready) {
      inputs[ready].frontFacing = t.frontFacing;
      inputs[ready].primitiveId = info.primitiveId;
      interpolate.writeFlat(info.flat, inputs[ready]);
    }
    return interpolate;
  };
  // Edge steps between a block's rows of quads and between the two 8-lane
  // spans of a row.
  int64_t quadStepY[3], halfStepX[3], blockStepX[3];
  for (int i = 0; i < 3; ++i)
    quadStepY[i] = 2 * stepY[i], halfStepX[i] = 4 * stepX[i], blockStepX[i] = 8 * stepX[i];
  // Read once: the shading calls might change them, as far as the compiler knows.
  const int targetWidth = backend.width(), targetHeight = backend.height();

  for (int by = r.y0 & ~(kBlockSize - 1); by < r.y1; by += kBlockSize) {
    // E_i at the top-left pixel of each block of the row, an add from one block to the next.
    int64_t corner[3];
    for (int i = 0; i < 3; ++i) corner[i] = edgeAt(i, r.x0 & ~(kBlockSize - 1), by);
    for (int bx = r.x0 & ~(kBlockSize - 1); bx < r.x1; bx += kBlockSize, corner[0] += blockStepX[0],
             corner[1] += blockStepX[1], corner[2] += blockStepX[2]) {
      // The block's pixels inside r.
      const int x0 = std::max(bx, r.x0), x1 = std::min(bx + kBlockSize, r.x1);
      const int y0 = std::max(by, r.y0), y1 = std::min(by + kBlockSize, r.y1);
      bool outside = false, blockInside = true;  // (a single block's mask is singleMask)
      for (uint32_t left = edgesToTest; left && !outside; left &= left - 1) {
        const int i = std::countr_zero(left);
        const setup::TriangleSetup::EdgeRange e = t.edgeRange(i, {x0, y0, x1, y1});
        outside = e.hi < minInside[i];
        blockInside = blockInside && e.lo >= minInside[i];
      }
      if (outside) continue;

      // Coverage of the block, bit (y - by) * 8 + (x - bx).
      uint64_t mask = 0;
      if (singleBlock) {
        mask = singleMask;
      } else if (blockInside && x1 - x0 == kBlockSize && y1 - y0 == kBlockSize) {
        mask = ~uint64_t(0);
      } else if (blockInside) {
        const uint64_t row = ((1ull << (x1 - x0)) - 1) << (x0 - bx);
        for (int y = y0; y < y1; ++y) mask |= row << ((y - by) * kBlockSize);
      } else {
        mask = coveredPixels(bx, by, x0, x1, y0, y1);
      }
      if (!mask) continue;
      ++stats.blocksRasterized;

      // bx >= tile.x0 and by >= tile.y0: unsigned division is a shift.
      const int tbx = int(unsigned(bx - tile.x0) / kBlockSize),
                tby = int(unsigned(by - tile.y0) / kBlockSize);
      const output::DepthBounds bounds = useHiZ && !tileRejected ? hiz->get(tbx, tby) : output::DepthBounds{};
      if (tileRejected ||
          (useHiZ && output::rejectsBlock(backend.depthCompare(), range.lo, range.hi, bounds))) {
        ++stats.blocksRejectedHiZ;
        backend.rejectFragments(uint32_t(std::popcount(mask)));
        continue;
      }

      if (useHiZ) {
        backend.beginDepthWrites();
        backend.acceptDepth(output::acceptsBlock(backend.depthCompare(), range.lo, range.hi, bounds));
      }
      const int qx0 = x0 & ~1, qy0 = y0 & ~1;
      // The block's rows of quads as spans: every pixel of the rows lies in the targets.
      const bool blockSpans = spans && bx + kBlockSize <= targetWidth;
      // A whole block (most of a large triangle's) has whole spans: no bits to pick.
      const bool whole = mask == ~uint64_t(0);
      int64_t quadRow[3], spanRow[3];
      for (int i = 0; i < 3; ++i) {
        spanRow[i] = corner[i] + (qy0 - by) * stepY[i];
        quadRow[i] = spanRow[i] + (qx0 - bx) * stepX[i];
      }
      if (whole && blockSpans && by + kBlockSize <= targetHeight) {
        if (laneWidth == 16) {
          shadeWholeBlock<16>(withTriangle(in16, output::FragmentBackend::kBlockSpans<16>, ready16),
                              offsets16.get(stepX, stepY), spanRow, stepX, stepY, spansInterpolate, bx, by,
                              in16, backend);
        } else {
          shadeWholeBlock<8>(withTriangle(in8, output::FragmentBackend::kBlockSpans<8>, ready8),
                             offsets8.get(stepX, stepY), spanRow, stepX, stepY, spansInterpolate, bx, by, in8,
                             backend);
        }
      } else {
        for (int qy = qy0; qy < y1; qy += 2) {
          if (blockSpans && qy + 1 < targetHeight) {
            // The block's row of four quads as one span of 16 lanes or two of 8.
            // At 16 lanes a row with one half empty (most rows of small
            // triangles) runs the other half at 8: the same bits, half the lanes.
            const int shift = (qy - by) * kBlockSize;
            const uint32_t left = whole ? 0xffu : spanCoverage8(mask, shift);
            const uint32_t right = whole ? 0xffu : spanCoverage8(mask, shift + 4);
            if (laneWidth == 16 && left && right) {
              shadeSpan<16>(withTriangle(in16, 1, ready16), offsets16.get(stepX, stepY), spanRow,
                            spansInterpolate, bx, qy, left | (right << 8), *in16, backend);
            } else {
              if (left)
                shadeSpan<8>(withTriangle(in8, 1, ready8), offsets8.get(stepX, stepY), spanRow,
                             spansInterpolate, bx, qy, left, *in8, backend);
              if (right) {
                int64_t e[3];
                for (int i = 0; i < 3; ++i) e[i] = spanRow[i] + halfStepX[i];
                shadeSpan<8>(withTriangle(in8, 1, ready8), offsets8.get(stepX, stepY), e, spansInterpolate,
                             bx + 4, qy, right, *in8, backend);
              }
            }
          } else {
            int64_t e[3] = {quadRow[0], quadRow[1], quadRow[2]};
            for (int qx = qx0; qx < x1; qx += 2) {
              const int shift = (qy - by) * kBlockSize + (qx - bx);
              // Quad lanes (0,0), (1,0), (0,1), (1,1) from the block's bits.
              const uint32_t coverage =
                  uint32_t((mask >> shift) & 3) | uint32_t(((mask >> (shift + kBlockSize)) & 3) << 2);
              if (coverage) {
                FragmentLanes l[3];
                for (int i = 0; i < 3; ++i) {
                  l[i].set(0, float(e[i]));
                  l[i].set(1, float(e[i] + stepX[i]));
                  l[i].set(2, float(e[i] + stepY[i]));
                  l[i].set(3, float(e[i] + stepX[i] + stepY[i]));
                }
                FragmentLanes z;
                withTriangle(&in, 1, ready4)(l, in, z);
                backend.shadeQuad(qx, qy, coverage, in, z);
              }
              for (int i = 0; i < 3; ++i) e[i] += 2 * stepX[i];
            }
          }
          for (int i = 0; i < 3; ++i) quadRow[i] += quadStepY[i], spanRow[i] += quadStepY[i];
        }
      }
      if (useHiZ) {
        const output::BlockDepthWrites writes = backend.endDepthWrites();
        backend.acceptDepth(false);
        hiz->update(tbx, tby, writes);
      }
    }
  }
}

}  // namespace tessera::raster
