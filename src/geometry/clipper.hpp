// Clipping in homogeneous clip space (G3, G6).
//
// Planes, as signed distances d(v) >= 0 inside:
//   0..3  x and y against the guard band: gx w +- x, gy w +- y (gx, gy >= 1)
//   4     near: z + w (OpenGL) or z (Direct3D)
//   5     far:  w - z
//   6..13 user clip distances
// Trivial reject uses the real frustum (gx = gy = 1): a primitive entirely
// outside one plane is discarded. Clipping uses the guard band instead, so a
// triangle that merely crosses a viewport edge is left to the rasterizer's
// scissor; only those leaving the guard band or crossing near/far are cut.
#pragma once

#include <cstdint>

#include <tessera/math/vec.hpp>
#include <tessera/simd/lanes.hpp>

#include "geometry/clip_vertex.hpp"

namespace tessera::geometry {

constexpr int kPlaneCount = 6 + kMaxClipDistances;
// Vertices a polygon can have after clipping a triangle against every plane.
constexpr int kMaxClippedVertices = 3 + kPlaneCount;

struct ClipPlanes {
  float guardX = 1, guardY = 1;  // guard band half extents in NDC units
  bool zeroToOneDepth = false;   // Direct3D's 0 <= z <= w
  bool clipDepth = true;         // false with depth clamping: no near/far planes
  uint32_t userMask = 0;         // enabled clip distances
  int clipDistanceOffset = 0;    // where they are in ClipVertex::f
  int floatCount = 5;            // floats to interpolate

  float distance(int plane, const float* v, bool guard) const;
  // Bit p set when v is outside plane p of the frustum (for trivial reject).
  uint32_t outsideCode(const float* v) const;
  // Bit p set when v is outside plane p of the clipping volume (guard band).
  uint32_t clipCode(const float* v) const;
  // Both, lane by lane, for N vertices at once (clip position p, clip distances d): the same
  // comparisons per lane as the one-vertex forms.
  template <int N> simd::Int<N> outsideCodes(const Vec4<Float<N>>& p, const Float<N>* d) const;
  template <int N> simd::Int<N> clipCodes(const Vec4<Float<N>>& p, const Float<N>* d) const;
};

namespace detail {
inline uint32_t bitIf(bool m, int p) { return uint32_t(m) << p; }
template <int N> simd::Int<N> bitIf(simd::Mask<N> m, int p) {
  return simd::select(m, simd::Int<N>(int32_t(1) << p), simd::Int<N>(0));
}

// The code of outsideCode (guard false) or clipCode (guard true), lane-generic: F is float or
// Float<N>, I uint32_t or Int<N>; d[i] is clip distance i. The six frustum planes are spelt out (every
// shaded vertex needs two codes; a call and a switch per plane would cost more than the planes), and
// `!(distance >= 0)` counts NaN as outside.
template <class F, class I>
I planeCode(const ClipPlanes& cp, const F& x, const F& y, const F& z, const F& w, const F* d, bool guard) {
  const F gx(guard ? cp.guardX : 1.0f), gy(guard ? cp.guardY : 1.0f), zero(0.0f);
  I code = bitIf(!(gx * w + x >= zero), 0) | bitIf(!(gx * w - x >= zero), 1) |
           bitIf(!(gy * w + y >= zero), 2) | bitIf(!(gy * w - y >= zero), 3);
  if (cp.clipDepth) {
    code = code | bitIf(!((cp.zeroToOneDepth ? z : z + w) >= zero), 4);
    code = code | bitIf(!(w - z >= zero), 5);
  }
  for (uint32_t m = cp.userMask; m != 0; m &= m - 1) {
    const int i = __builtin_ctz(m);
    code = code | bitIf(!(d[i] >= zero), 6 + i);
  }
  return code;
}
}  // namespace detail

template <int N> simd::Int<N> ClipPlanes::outsideCodes(const Vec4<Float<N>>& p, const Float<N>* d) const {
  return detail::planeCode<Float<N>, simd::Int<N>>(*this, p.x, p.y, p.z, p.w, d, false);
}
template <int N> simd::Int<N> ClipPlanes::clipCodes(const Vec4<Float<N>>& p, const Float<N>* d) const {
  return detail::planeCode<Float<N>, simd::Int<N>>(*this, p.x, p.y, p.z, p.w, d, true);
}

// Clips the convex polygon poly[0..n) against the planes in `planes` (clip
// codes), using scratch of the same capacity. Returns the new vertex count
// (0 when nothing is left); the result is in poly. Cut points are computed
// from the inside vertex towards the outside one, so an edge shared by two
// triangles is cut at the same point whichever way each traverses it.
int clipPolygon(const ClipPlanes& cp, uint32_t planes, ClipVertex* poly, int n, ClipVertex* scratch);

// Clips the segment (a, b) in place; returns false when nothing is left.
bool clipLine(const ClipPlanes& cp, uint32_t planes, ClipVertex& a, ClipVertex& b);

}  // namespace tessera::geometry
