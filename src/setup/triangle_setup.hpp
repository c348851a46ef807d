// Triangle setup (S1, S3): snapping to sub-pixel fixed point, face and area
// culling, edge functions with the top-left fill rule, and the per-vertex
// values that interpolation reads.
//
// Fixed point: image-space coordinates with kSubpixelBits (8) fractional bits,
// held in int64. The guard band bounds |x|, |y| below 2^16 pixels, so values
// are below 2^24 and an edge function (a difference times a difference, plus
// another) below 2^51: exact in int64.
//
// Orientation: vertices are reordered so that area2 > 0, i.e. clockwise as
// seen in the image (y down). Edge i is opposite vertex i and runs from
// vertex i+1 to vertex i+2; inside is E_i > 0. Top-left rule (as the image is
// seen): a pixel centre exactly on an edge belongs to the triangle when the
// edge is a top edge (horizontal, the triangle below it) or a left edge.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include <tessera/core/limits.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>

#include "geometry/clip_vertex.hpp"
#include "setup/viewport_transform.hpp"

namespace tessera::setup {

// The pixel rectangle primitives may touch: [x0, x1) x [y0, y1), image space.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Whole cache lines (alignas): the parallel back end copies a triangle's
// first lines, up to its last varying, a line at a time (pipeline/renderer.cpp).
struct alignas(64) TriangleSetup {
  int64_t x[3], y[3];  // fixed-point image coordinates, reordered so that area2 > 0
  int64_t area2;       // twice the signed area, in fixed-point units squared
  bool topLeft[3];     // edge i is a top or left edge
  float z[3];          // window depth
  float invW[3];       // 1 / clip w
  float invArea;       // 1 / float(area2)
  float depthBias;     // polygon offset, added to the interpolated depth
  bool frontFacing;
  PixelRect bounds;  // pixels whose centres (or samples) may be inside, clipped to the scissor
  // varyings[k][i]: varying k at vertex i. Last, and the three vertices'
  // values of a varying side by side, so that a triangle with few varyings
  // touches few cache lines: a million-triangle draw writes and reads every
  // set-up triangle once, and the bytes moved limit its set-up.
  std::array<std::array<float, 3>, kMaxVaryings> varyings;

  // E_i at the fixed-point point (px, py).
  int64_t edge(int i, int64_t px, int64_t py) const {
    const int a = i == 2 ? 0 : i + 1, b = i == 0 ? 2 : (i == 1 ? 0 : 1);
    return (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a]);
  }
  // The least and greatest E_i over the pixel centres of the non-empty pixel
  // rectangle r: E_i is linear, so they lie at r's corner pixels.
  struct EdgeRange {
    int64_t lo, hi;
  };
  EdgeRange edgeRange(int i, const PixelRect& r) const {
    constexpr int64_t kHalf = kSubpixelOne / 2;
    const int a = i == 2 ? 0 : i + 1, b = i == 0 ? 2 : (i == 1 ? 0 : 1);
    const int64_t stepX = -(y[b] - y[a]) * kSubpixelOne, stepY = (x[b] - x[a]) * kSubpixelOne;
    const int64_t c00 = edge(i, int64_t(r.x0) * kSubpixelOne + kHalf, int64_t(r.y0) * kSubpixelOne + kHalf);
    const int64_t dx = stepX * (r.x1 - 1 - r.x0), dy = stepY * (r.y1 - 1 - r.y0);
    return {c00 + std::min<int64_t>(dx, 0) + std::min<int64_t>(dy, 0),
            c00 + std::max<int64_t>(dx, 0) + std::max<int64_t>(dy, 0)};
  }
  // The least E_i of a covered pixel centre (the top-left rule).
  int64_t minInside(int i) const { return topLeft[i] ? 0 : 1; }
  // Whether no pixel centre of the non-empty rectangle r is covered by an
  // edge test (a conservative reject: r may still miss the triangle).
  bool missesRect(const PixelRect& r) const {
    for (int i = 0; i < 3; ++i) {
      if (edgeRange(i, r).hi < minInside(i)) return true;
    }
    return false;
  }
  // Whether the pixel centre with edge values e is covered (top-left rule).
  bool covers(const int64_t e[3]) const {
    for (int i = 0; i < 3; ++i) {
      if (e[i] < 0 || (e[i] == 0 && !topLeft[i])) return false;
    }
    return true;
  }
};

struct TriangleSetupContext {
  ViewportTransform viewport;
  PixelRect scissor;  // target, viewport and scissor rectangles intersected
  CullMode cullMode = CullMode::None;
  FrontFace frontFace = FrontFace::CounterClockwise;
  float biasConstant = 0, biasSlope = 0, biasClamp = 0;
  int depthBits = 32;  // of the depth target (r of the polygon offset)
  bool floatDepth = true;
  int varyingCount = 0;
  int samples = 1;  // > 1: bounds take in every pixel whose area the triangle may touch
};

enum class SetupResult { Ok, CulledFace, CulledArea };

// Sets up the triangle (v0, v1, v2): each points at a vertex in the ClipVertex
// layout (clip position, then varyings), after clipping.
SetupResult setupTriangle(const TriangleSetupContext& ctx, const float* const v[3], TriangleSetup& out);

// One lane of the front of setup (setup/triangle_cull.hpp) for a triangle it
// did not cull.
struct SnappedTriangle {
  int32_t x[3], y[3];  // fixed point, vertices in their given order
  float z[3], invW[3];
  bool counterClockwise, frontFacing;
  PixelRect bounds;
};
// The rest of setupTriangle for such a triangle: the same TriangleSetup.
void completeSetup(const TriangleSetupContext& ctx, const float* const v[3], const SnappedTriangle& s,
                   TriangleSetup& out);

// Fixed-point coordinate for an image-space float coordinate (round to nearest even).
int64_t toFixed(float v);

}  // namespace tessera::setup
