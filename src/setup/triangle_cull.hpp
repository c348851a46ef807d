// The front of triangle setup, lane-generic: the viewport transform, snapping
// to fixed point, the signed area, face culling and the bounding box of the
// pixel centres (or samples) a triangle may cover, and, where those are at
// most 2x2 single-sampled centres, whether it covers one. It decides, before
// any other setup work, whether a triangle is drawn at all.
//
// setupTriangle runs it on one triangle (N = 1). The fast path's front end
// runs it on 16 triangles at once to drop the culled ones (three in four of a
// closed mesh's small triangles: its back faces, and front faces that cover
// no pixel centre) before the scalar setup of the rest. One source, the same
// operations per lane, so both decide every triangle alike.
#pragma once

#include <cstdint>

#include <tessera/core/limits.hpp>
#include <tessera/simd/lanes.hpp>

#include "setup/triangle_setup.hpp"

namespace tessera::setup {

// Vertex i of N triangles in clip coordinates, lane k being triangle k.
template <int N> struct ClipTriangles { Float<N> x[3], y[3], z[3], w[3]; };

// What the front of setup found, per lane.
template <int N> struct SnappedTriangles {
  simd::Int<N> x[3], y[3];         // fixed-point image coordinates, vertices in their given order
  Float<N> z[3], invW[3];          // window depth, 1 / clip w
  simd::Mask<N> counterClockwise;  // as seen in the image (the signed area is negative)
  simd::Mask<N> frontFacing;
  simd::Int<N> x0, y0, x1, y1;  // TriangleSetup::bounds
  simd::Int<N> result;          // a SetupResult
};

// The sign of integer-valued doubles below 2^52, as floats: rounding keeps a
// sign and a nonzero integer stays nonzero, and float compares stay in
// vectors (GCC 12 compares 16 doubles lane by lane: 100 instructions more).
template <int N> Float<N> signOf(simd::detail::VectorOf<double, N> d) {
  return Float<N>::fromVector(__builtin_convertvector(d, typename Float<N>::Vec));
}

// Lanes whose bounds hold at most 2x2 pixel centres, none of which the
// triangle covers (a dense mesh has many: slivers between the centres). The
// rasterizer's test exactly: edge i from vertex a to b of the triangle ordered
// to a positive area, covered where E_i > 0, or E_i = 0 on a top or left edge
// (completeSetup, TriangleSetup::covers). E_i, a difference of products of
// 25-bit differences, is exact in double, and so are its steps of 256 times a
// difference from one centre to the next.
template <int N> simd::Mask<N> missesItsFewPixels(const SnappedTriangles<N>& s, simd::Mask<N> candidates) {
  using F = Float<N>;
  using I = simd::Int<N>;
  using M = simd::Mask<N>;
  using D = simd::detail::VectorOf<double, N>;
  const I w = s.x1 - s.x0, h = s.y1 - s.y0;
  const M few = candidates & (w < I(3)) & (h < I(3));
  if (simd::none(few)) return M(false);
  auto toDouble = [](I v) { return __builtin_convertvector(v.v, D); };
  // Vertices 1 and 2 swapped where the given order has a negative area (completeSetup's order).
  const I x[3] = {s.x[0], simd::select(s.counterClockwise, s.x[2], s.x[1]),
                  simd::select(s.counterClockwise, s.x[1], s.x[2])};
  const I y[3] = {s.y[0], simd::select(s.counterClockwise, s.y[2], s.y[1]),
                  simd::select(s.counterClockwise, s.y[1], s.y[2])};
  const I px = (s.x0 << kSubpixelBits) + I(kSubpixelOne / 2),
          py = (s.y0 << kSubpixelBits) + I(kSubpixelOne / 2);
  // Per edge: E at the first centre, its steps to the next centre right and down, and whether a zero covers.
  D e[3], stepX[3], stepY[3];
  M topLeft[3];
  for (int i = 0; i < 3; ++i) {
    const int a = i == 2 ? 0 : i + 1, b = i == 0 ? 2 : (i == 1 ? 0 : 1);
    const I dx = x[b] - x[a], dy = y[b] - y[a];
    e[i] = toDouble(dx) * toDouble(py - y[a]) - toDouble(dy) * toDouble(px - x[a]);
    stepX[i] = toDouble(I(0) - dy) * double(kSubpixelOne);
    stepY[i] = toDouble(dx) * double(kSubpixelOne);
    topLeft[i] = (dy < I(0)) | ((dy == I(0)) & (dx > I(0)));
  }
  M anyCovered(false);
  for (int cy = 0; cy < 2; ++cy) {
    for (int cx = 0; cx < 2; ++cx) {
      M covered = (I(cx) < w) & (I(cy) < h);
      for (int i = 0; i < 3; ++i) {
        const F ei = signOf<N>(e[i] + double(cx) * stepX[i] + double(cy) * stepY[i]);
        covered = covered & ((ei > F(0.0f)) | ((ei == F(0.0f)) & topLeft[i]));
      }
      anyCovered = anyCovered | covered;
    }
  }
  return few & !anyCovered;
}

// Inside the guard band (as every triangle that reaches setup is), window
// coordinates times 2^kSubpixelBits stay below 2^24 in magnitude: exact in
// float once rounded, and in int32; the signed area, a difference of
// products of 25-bit differences, is exact in double.
// Written into `s`, which the caller keeps: a group's results are over a
// kilobyte, and a copy of them cost as much as the rest of a culled group.
template <int N>
[[gnu::always_inline]] inline void snapTriangles(const TriangleSetupContext& ctx, const ClipTriangles<N>& c,
                                                 SnappedTriangles<N>& s) {
  using F = Float<N>;
  using I = simd::Int<N>;
  using M = simd::Mask<N>;
  for (int i = 0; i < 3; ++i) {
    F wx, wy;
    ctx.viewport.apply(c.x[i], c.y[i], c.z[i], c.w[i], wx, wy, s.z[i], s.invW[i]);
    // toFixed: round to nearest even of v * 2^kSubpixelBits.
    s.x[i] = simd::toInt(simd::roundEven(wx * F(float(kSubpixelOne))));
    s.y[i] = simd::toInt(simd::roundEven(wy * F(float(kSubpixelOne))));
  }
  using D = simd::detail::VectorOf<double, N>;
  auto toDouble = [](I v) { return __builtin_convertvector(v.v, D); };
  const D area2 = toDouble(s.x[1] - s.x[0]) * toDouble(s.y[2] - s.y[0]) -
                  toDouble(s.x[2] - s.x[0]) * toDouble(s.y[1] - s.y[0]);
  const F areaSign = signOf<N>(area2);
  const M zeroArea = areaSign == F(0.0f);
  s.counterClockwise = areaSign < F(0.0f);
  s.frontFacing = ctx.frontFace == FrontFace::CounterClockwise ? s.counterClockwise : !s.counterClockwise;
  M culledFace(false);
  switch (ctx.cullMode) {
    case CullMode::None: break;
    case CullMode::Front: culledFace = s.frontFacing; break;
    case CullMode::Back: culledFace = !s.frontFacing; break;
    case CullMode::FrontAndBack: culledFace = M(true); break;
  }

  // Pixels px whose centre px * 256 + 128 lies within the bounding box; with
  // samples anywhere in [px, px + 1), every pixel the box touches.
  const I minX = simd::min(simd::min(s.x[0], s.x[1]), s.x[2]),
          maxX = simd::max(simd::max(s.x[0], s.x[1]), s.x[2]);
  const I minY = simd::min(simd::min(s.y[0], s.y[1]), s.y[2]),
          maxY = simd::max(simd::max(s.y[0], s.y[1]), s.y[2]);
  constexpr int kBits = kSubpixelBits;
  if (ctx.samples > 1) {
    s.x0 = minX >> kBits, s.y0 = minY >> kBits;
    s.x1 = (maxX >> kBits) + I(1), s.y1 = (maxY >> kBits) + I(1);
  } else {
    const I half(kSubpixelOne / 2);
    // ceil(a / 256) = -floor(-a / 256); >> is arithmetic.
    s.x0 = I(0) - ((half - minX) >> kBits), s.y0 = I(0) - ((half - minY) >> kBits);
    s.x1 = ((maxX - half) >> kBits) + I(1), s.y1 = ((maxY - half) >> kBits) + I(1);
  }
  s.x0 = simd::max(s.x0, I(ctx.scissor.x0)), s.y0 = simd::max(s.y0, I(ctx.scissor.y0));
  s.x1 = simd::min(s.x1, I(ctx.scissor.x1)), s.y1 = simd::min(s.y1, I(ctx.scissor.y1));
  M empty = !((s.x0 < s.x1) & (s.y0 < s.y1));
  // Only triangles nothing else culls are tested: a group of back faces costs nothing more.
  if (ctx.samples == 1) empty = empty | missesItsFewPixels(s, !(zeroArea | culledFace | empty));

  const I face(int32_t(SetupResult::CulledFace)), area(int32_t(SetupResult::CulledArea));
  s.result = simd::select(zeroArea, area, simd::select(culledFace, face, simd::select(empty, area, I(0))));
}
template <int N>
SnappedTriangles<N> snapTriangles(const TriangleSetupContext& ctx, const ClipTriangles<N>& c) {
  SnappedTriangles<N> s;
  snapTriangles(ctx, c, s);
  return s;
}

// Lane g of s.
template <int N> SnappedTriangle snappedLane(const SnappedTriangles<N>& s, int g) {
  SnappedTriangle t;
  for (int i = 0; i < 3; ++i) {
    t.x[i] = s.x[i][g], t.y[i] = s.y[i][g];
    t.z[i] = s.z[i][g], t.invW[i] = s.invW[i][g];
  }
  t.counterClockwise = s.counterClockwise[g];
  t.frontFacing = s.frontFacing[g];
  t.bounds = {s.x0[g], s.y0[g], s.x1[g], s.y1[g]};
  return t;
}

}  // namespace tessera::setup
