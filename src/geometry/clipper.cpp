#include "geometry/clipper.hpp"

#include <utility>

namespace tessera::geometry {

float ClipPlanes::distance(int plane, const float* v, bool guard) const {
  const float x = v[0], y = v[1], z = v[2], w = v[3];
  const float gx = guard ? guardX : 1.0f, gy = guard ? guardY : 1.0f;
  switch (plane) {
    case 0: return gx * w + x;
    case 1: return gx * w - x;
    case 2: return gy * w + y;
    case 3: return gy * w - y;
    case 4: return zeroToOneDepth ? z : z + w;
    case 5: return w - z;
    default: return v[clipDistanceOffset + plane - 6];
  }
}

namespace {
// The point where the edge from `in` (inside, distance dIn >= 0) to `out`
// (outside, dOut < 0) crosses the plane.
void intersect(const ClipPlanes& cp, const ClipVertex& in, float dIn, const ClipVertex& out, float dOut,
               ClipVertex& result) {
  const float t = dIn / (dIn - dOut);
  for (int i = 0; i < cp.floatCount; ++i) result.f[i] = in.f[i] + t * (out.f[i] - in.f[i]);
}
}  // namespace

uint32_t ClipPlanes::outsideCode(const float* v) const {
  return detail::planeCode<float, uint32_t>(*this, v[0], v[1], v[2], v[3], v + clipDistanceOffset, false);
}
uint32_t ClipPlanes::clipCode(const float* v) const {
  return detail::planeCode<float, uint32_t>(*this, v[0], v[1], v[2], v[3], v + clipDistanceOffset, true);
}

int clipPolygon(const ClipPlanes& cp, uint32_t planes, ClipVertex* poly, int n, ClipVertex* scratch) {
  ClipVertex* src = poly;
  ClipVertex* dst = scratch;
  for (uint32_t m = planes; m != 0 && n > 0; m &= m - 1) {
    const int plane = __builtin_ctz(m);
    int out = 0;
    for (int i = 0; i < n; ++i) {
      const ClipVertex& a = src[i];
      const ClipVertex& b = src[(i + 1) % n];
      const float da = cp.distance(plane, a.f, true);
      const float db = cp.distance(plane, b.f, true);
      const bool aIn = da >= 0.0f, bIn = db >= 0.0f;
      if (aIn) dst[out++] = a;
      if (aIn && !bIn) intersect(cp, a, da, b, db, dst[out++]);
      if (!aIn && bIn) intersect(cp, b, db, a, da, dst[out++]);
    }
    n = out;
    std::swap(src, dst);
  }
  if (src != poly) {
    for (int i = 0; i < n; ++i) poly[i] = src[i];
  }
  return n;
}

bool clipLine(const ClipPlanes& cp, uint32_t planes, ClipVertex& a, ClipVertex& b) {
  for (uint32_t m = planes; m != 0; m &= m - 1) {
    const int plane = __builtin_ctz(m);
    const float da = cp.distance(plane, a.f, true);
    const float db = cp.distance(plane, b.f, true);
    const bool aIn = da >= 0.0f, bIn = db >= 0.0f;
    if (!aIn && !bIn) return false;
    if (aIn && !bIn) {
      ClipVertex r;
      intersect(cp, a, da, b, db, r);
      b = r;
    } else if (!aIn && bIn) {
      ClipVertex r;
      intersect(cp, b, db, a, da, r);
      a = r;
    }
  }
  return true;
}

}  // namespace tessera::geometry
